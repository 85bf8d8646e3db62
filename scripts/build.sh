#!/usr/bin/env bash
# Configures and builds into a folder of its own (executables in <folder>/bin/):
#
#   scripts/build.sh [--sanitize LIST] [--target T ...] [CMAKE_ARG ...]
#
# Without --sanitize: a Release build into build/ with the system's compiler (g++).
# --sanitize address,undefined: clang-14 with AddressSanitizer and UBSan, every report
#   fatal, into build-address-undefined/; it also builds the libFuzzer harnesses
#   (tests/fuzz, scripts/fuzz.sh).
# --sanitize thread: clang-14 with ThreadSanitizer into build-thread/.
# --target T: build only T (repeatable; default: everything).
# The folder is printed on the last line ("build: <folder>").
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${WILDFIRE_JOBS:-$(nproc)}"
sanitize="" targets=() cmake_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --sanitize) [ $# -ge 2 ] || { echo "build: --sanitize needs a list (address,undefined or thread)" >&2; exit 2; }
      sanitize="$2"; shift 2 ;;
    --target) [ $# -ge 2 ] || { echo "build: --target needs a target name" >&2; exit 2; }
      targets+=(--target "$2"); shift 2 ;;
    -h|--help) sed -n '2,13p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) cmake_args+=("$1"); shift ;;
  esac
done
dir="$root/build"
if [ -n "$sanitize" ]; then
  case "$sanitize" in
    address,undefined|undefined,address) sanitize=address,undefined; fuzz=ON ;;
    address|undefined) fuzz=ON ;;
    thread) fuzz=OFF ;;
    *) echo "build: --sanitize $sanitize: must be address,undefined, address, undefined or thread" >&2; exit 2 ;;
  esac
  command -v clang++-14 > /dev/null || { echo "build: --sanitize needs clang-14 (scripts/setup.sh installs it)" >&2; exit 1; }
  dir="$root/build-${sanitize//,/-}"
  cmake_args=(-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 "-DWILDFIRE_SANITIZE=$sanitize"
              "-DWILDFIRE_FUZZ=$fuzz" "${cmake_args[@]}")
fi
mkdir -p "$dir"
cmake -S "$root" -B "$dir" -DCMAKE_BUILD_TYPE=Release "${cmake_args[@]}" > "$dir/configure.log" 2>&1 || {
  cat "$dir/configure.log" >&2; echo "build: cmake configure failed (log above)" >&2; exit 1; }
# The build's own status (with pipefail, `|| true` after the filter would hide a failure).
set +e
cmake --build "$dir" -j "$jobs" "${targets[@]}" 2>&1 | grep -vE '^\[ *[0-9]+%\]'
rc=${PIPESTATUS[0]}
set -e
[ "$rc" -eq 0 ] || { echo "build: failed ($dir)" >&2; exit 1; }
echo "build: $dir"
