# Helpers for the multi-process tests: a DDS domain per test derived from the
# process id (in the tests' own range [120, 231], apart from the [20, 119] that
# run_swarm.sh and sweep.py pick themselves: scripts/wildfire/supervisor.py), a
# scratch directory, and a trap that kills every process the test started and
# removes their Fast DDS shared-memory files, even on failure.
# With WILDFIRE_KEEP_FAILED=DIR, a failed test's scratch directory (its run
# directories and their logs) is copied to DIR/<test>.<pid> before it is removed
# (scripts/stress.sh sets it, and keeps what the test printed beside it).
set -uo pipefail
BIN="${WILDFIRE_BIN:?set WILDFIRE_BIN to build/bin}"
ROOT="${WILDFIRE_ROOT:?set WILDFIRE_ROOT to the source tree}"
SUPERVISOR=(/usr/bin/python3 "$ROOT/scripts/wildfire/supervisor.py")
DOMAIN="$("${SUPERVISOR[@]}" test-domain $$)" || { echo "lib.sh: no test domain" >&2; exit 1; }
WORK="$(mktemp -d /tmp/wildfire_it.XXXXXX)"
TEST_NAME="$(basename "$0" .sh)"
SHM_BEFORE="$(ls /dev/shm 2>/dev/null | sort)"  # (every file: tests compare against it)
PIDS=()
cleanup() {
  local rc=$?
  for p in "${PIDS[@]}"; do kill -KILL "$p" 2>/dev/null; done
  pkill -KILL -f -- "--domain $DOMAIN( |$)" 2>/dev/null
  pkill -KILL -f -- "$WORK/" 2>/dev/null  # anything else run on the scratch directory (a browser's profile)
  wait 2>/dev/null
  # Processes that were not our children may still be exiting: wait until they are gone.
  for _ in $(seq 1 50); do pgrep -f -- "--domain $DOMAIN( |$)" > /dev/null || break; sleep 0.1; done
  printf '%s\n' "$SHM_BEFORE" | "${SUPERVISOR[@]}" shm-clean --prog "$TEST_NAME"
  if [ $rc -ne 0 ] && [ -n "${WILDFIRE_KEEP_FAILED:-}" ]; then
    mkdir -p "$WILDFIRE_KEEP_FAILED" && cp -a "$WORK" "$WILDFIRE_KEEP_FAILED/$TEST_NAME.$$" 2>/dev/null &&
      echo "kept: $WILDFIRE_KEEP_FAILED/$TEST_NAME.$$" >&2
  fi
  [ "${KEEP_WORK:-0}" = 1 ] || rm -rf "$WORK"
  return $rc
}
trap cleanup EXIT
# On failure, show the last lines of every log the test's runs wrote, and before them the
# lines of its start-up (who was missing, who joined late, which participant was replaced):
# a start-up failure is told there, not in the last lines.
fail() {
  echo "FAIL: $*" >&2
  find "$WORK" \( -name '*.log' -o -name events.csv -o -name partitions.csv \) 2>/dev/null | sort | head -n 60 |
    while read -r f; do
      echo "--- ${f#$WORK/}" >&2
      grep -nE 'start-up|starting:|joined at|a new participant|missing' "$f" 2>/dev/null | head -n 6 | cut -c 1-600 >&2
      tail -n 4 "$f" >&2
    done
  exit 1
}
ok() { echo "ok: $*"; }
# A test of the network lab: lab LAB (= the test's domain), removed on exit,
# even on failure; the test is skipped unless root.
LAB=$DOMAIN
nl() { bash "$ROOT/scripts/netlab.sh" "$@"; }
lab_cleanup() { local rc=$?; nl down "$LAB" > /dev/null 2>&1; (exit $rc); cleanup; }
use_lab() {
  LAB_USED=1
  trap lab_cleanup EXIT
  [ "$(id -u)" -eq 0 ] || { echo "SKIP: the network lab needs root"; exit 0; }
  # A lab of this number now is a test's that ctest killed at its timeout (its trap never ran):
  # the lab tests run one at a time (RUN_SERIAL), so none is using it.
  nl down "$LAB" > /dev/null 2>&1
}
# A test of the Slurm paths: a private Slurm (scripts/slurm_here.sh, its ports below the DDS
# range, a pair per test domain) under $WORK/slurm, SLURM_CONF exported; stopped on exit, even
# on failure, before the lab if the test has one. Skipped unless root. ARGS go to its `up`.
SLURM_DIR="$WORK/slurm"
slurm_down() { local rc=$?; bash "$ROOT/scripts/slurm_here.sh" down "$SLURM_DIR" > /dev/null 2>&1; (exit $rc); "$1"; }
use_slurm() {
  if [ "${LAB_USED:-0}" = 1 ]; then trap 'slurm_down lab_cleanup' EXIT; else trap 'slurm_down cleanup' EXIT; fi
  [ "$(id -u)" -eq 0 ] || { echo "SKIP: the Slurm daemons run as root"; exit 77; }
  bash "$ROOT/scripts/slurm_here.sh" up "$SLURM_DIR" --port $((6400 + 2 * (DOMAIN - 120))) "$@" \
    > "$WORK/slurm_up.log" 2>&1 || { cat "$WORK/slurm_up.log"; fail "the private Slurm did not start"; }
  export SLURM_CONF="$SLURM_DIR/slurm.conf"
}
# Rows (steps) the ground station has written so far.
rows() { local n; n=$(cat "$1/metrics.csv" 2>/dev/null | wc -l); echo $(( n > 0 ? n - 1 : 0 )); }
wait_rows() {  # dir n timeout_s
  local t=0
  while [ "$(rows "$1")" -lt "$2" ]; do sleep 0.05; t=$((t + 1)); [ $t -gt $(( $3 * 20 )) ] && return 1; done
  return 0
}
