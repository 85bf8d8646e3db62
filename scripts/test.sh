#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite. The exit status
# is the verdict.
#
#   scripts/test.sh [CTEST_ARG ...]
#       the Release build's suite (unit, slow and integration), then, unless ctest
#       arguments were given, the C++ unit tests and the fuzz corpora again under
#       AddressSanitizer + UBSan (ctest -L cpp) and every fuzzer for 5 s (what CI runs)
#   scripts/test.sh --sanitize address,undefined|thread [CTEST_ARG ...]
#       the suite (or what the ctest arguments select) on that sanitized build
#       (scripts/build.sh --sanitize), every process's sanitizer report a failure
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
sanitize=""
if [ "${1:-}" = --sanitize ]; then
  [ $# -ge 2 ] || { echo "test: --sanitize needs address,undefined or thread" >&2; exit 2; }
  sanitize="$2"; shift 2
fi
bash "$root/scripts/setup.sh"
if [ -n "$sanitize" ]; then
  dir="$(bash "$root/scripts/build.sh" --sanitize "$sanitize" | tail -n 1)"
  dir="${dir#build: }"
  cd "$dir"
  # (The sanitized programs are 2-10x slower: the build scales every test's timeout.)
  exec ctest --output-on-failure --timeout 900 -j 2 "$@"
fi
bash "$root/scripts/build.sh"
# common/ is the middleware-free core: no DDS header may appear in it.
if grep -rlE '#include *[<"](fastdds|fastrtps|fastcdr)/' "$root/common"; then
  echo "test: common/ includes a DDS header (the core stays free of DDS; README.md, Layout)" >&2
  exit 1
fi
# Nothing built is tracked: no build folder, object, archive, CMake cache or CTest output.
if tracked="$(cd "$root" && git ls-files 2>/dev/null |
    grep -E '(^|/)(build[^/]*|CMakeFiles|Testing)/|(^|/)CMakeCache\.txt$|\.(o|a|so|obj)$')" &&
    [ -n "$tracked" ]; then
  printf '%s\n' "$tracked" | head -n 5 >&2
  echo "test: build output is tracked in git ($(printf '%s\n' "$tracked" | wc -l) files; git rm -r --cached them)" >&2
  exit 1
fi
# The house style (.clang-format): every C++ source formatted.
if ! (cd "$root" && git ls-files '*.cc' '*.h' 2>/dev/null || find common dds fire_server uav_agent ground_station tests \( -name '*.cc' -o -name '*.h' \)) |
    (cd "$root" && xargs clang-format --dry-run --Werror) 2> "$root/build/clang-format.log"; then
  head -n 20 "$root/build/clang-format.log" >&2
  echo "test: unformatted C++ (clang-format -i the files above)" >&2
  exit 1
fi
(cd "$root/build" && ctest --output-on-failure --timeout 300 -j 2 "$@")
[ $# -eq 0 ] || exit 0
# Under AddressSanitizer + UBSan: the C++ unit tests (with the fuzz corpora and every kept
# crash input; only their targets are built), then each fuzzer for a few seconds on its corpus.
echo "test: the C++ unit tests under AddressSanitizer + UBSan"
bash "$root/scripts/build.sh" --sanitize address,undefined --target cpp_unit_tests
(cd "$root/build-address-undefined" && ctest --output-on-failure --timeout 600 -j 2 -L cpp)
echo "test: every fuzzer, 5 s each"
bash "$root/scripts/fuzz.sh" --seconds 5
