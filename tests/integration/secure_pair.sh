#!/usr/bin/env bash
# The keystore against real Fast DDS: makes a keystore and the bad identities with the
# real scripts in a scratch directory, then runs `secure_pair checks` (see secure_pair.cc)
# on the test domain of this shell's pid (scripts/wildfire/supervisor.py). Removes the scratch directory and
# the Fast DDS shared-memory files the run left, even on failure.
set -uo pipefail
BIN="${WILDFIRE_BIN:?set WILDFIRE_BIN to build/bin}"
ROOT="${WILDFIRE_ROOT:?set WILDFIRE_ROOT to the source tree}"
SUPERVISOR=(/usr/bin/python3 "$ROOT/scripts/wildfire/supervisor.py")
DOMAIN="$("${SUPERVISOR[@]}" test-domain $$)" || { echo "secure_pair: no test domain" >&2; exit 1; }
WORK="$(mktemp -d /tmp/wildfire_secure_pair.XXXXXX)"
SHM_BEFORE="$("${SUPERVISOR[@]}" shm-list)"
PID=""
cleanup() {
  [ -z "$PID" ] || { kill -KILL "$PID" 2>/dev/null; wait "$PID" 2>/dev/null; }
  # Only files this run made, and only those no live process still maps.
  printf '%s\n' "$SHM_BEFORE" | "${SUPERVISOR[@]}" shm-clean --prog secure_pair
  [ "${KEEP_WORK:-0}" = 1 ] || rm -rf "$WORK"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

ks="$WORK/keystore"
bash "$ROOT/scripts/make_keystore.sh" "$ks" --uavs 3 > "$WORK/make.log" 2>&1 || { cat "$WORK/make.log"; fail "make_keystore.sh"; }
for kind in expired foreign; do
  bash "$ROOT/scripts/make_bad_identity.sh" "$ks" "$kind" "bad_$kind" >> "$WORK/make.log" 2>&1 ||
    { cat "$WORK/make.log"; fail "make_bad_identity.sh $kind"; }
done
export SKIP_DEFAULT_XML_FILE=1
timeout 180 "$BIN/secure_pair" checks --keystore "$ks" --domain "$DOMAIN" > "$WORK/checks.log" 2>&1 &
PID=$!
wait "$PID"
rc=$?
PID=""
# Fast DDS's own error lines (the refusals) go to the same log: show only the verdicts.
grep -E '^(ok|FAIL): |failed$' "$WORK/checks.log"
[ "$rc" -eq 0 ] || { tail -n 20 "$WORK/checks.log" >&2; fail "secure_pair checks exited $rc (domain $DOMAIN)"; }
echo "ok: secure_pair checks on domain $DOMAIN"
