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
cd "$root/build"
ctest --output-on-failure --timeout 300 -j 2 "$@"
