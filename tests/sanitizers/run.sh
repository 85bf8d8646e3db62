#!/usr/bin/env bash
# Runs one test of a sanitized build (build-address-undefined, build-thread: the
# launcher tests/CMakeLists.txt puts before every test command there) with the
# project's sanitizer options, and fails it if any process it started wrote a
# sanitizer report, even one whose exit status the test did not look at (an agent
# of a run, a child of a script): the reports go to a folder of this test's own
# as well, and are printed here.
set -uo pipefail
reports="$(mktemp -d /tmp/wildfire_sanitizer.XXXXXX)"
source "$(dirname "${BASH_SOURCE[0]}")/options.sh" "$reports"
"$@"
rc=$?
if [ -n "$(ls -A "$reports")" ]; then
  for f in "$reports"/*; do
    echo "=== sanitizer report $(basename "$f")" >&2
    head -n 60 "$f" >&2
  done
  echo "FAIL: $(ls "$reports" | wc -l) sanitizer report(s) (above)" >&2
  [ $rc -ne 0 ] || rc=1
fi
rm -rf "$reports"
exit $rc
