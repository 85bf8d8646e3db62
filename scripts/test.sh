#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite (unit,
# slow and integration). The exit status is the verdict.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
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
cd "$root/build"
ctest --output-on-failure --timeout 300 -j 2 "$@"
