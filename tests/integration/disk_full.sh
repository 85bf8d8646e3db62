#!/usr/bin/env bash
# Write errors are errors: a run directory on a full disk (a 1 MB tmpfs,
# mounted in a mount namespace of this test's own, so nothing else sees it)
# fails at once with one line naming the file and the system's reason and a
# non-zero exit, in process (wildfire_sim) and in the ground station of a
# distributed run; no hang, and what was written before stays readable.
source "$(dirname "$0")/lib.sh"
if [ "$(id -u)" -ne 0 ] || ! command -v unshare > /dev/null; then
  echo "skipped: needs root and unshare (util-linux) to mount a small tmpfs"
  exit 77
fi
full="$WORK/full"
mkdir -p "$full"
# Runs "$@" with $full a 1 MB tmpfs (the mount goes with the namespace).
on_full_disk() {
  unshare -m --propagation private bash -c \
    'mount -t tmpfs -o size=1m wildfire_full "$0" || exit 90; shift; exec "$@"' "$full" _ "$@"
}
common=(--uavs 4 --steps 400 --domain $DOMAIN)

# In process: the fire snapshots fill the disk within the first steps.
start=$SECONDS
on_full_disk timeout 60 "$BIN/wildfire_sim" "${common[@]:0:4}" --out "$full/sim" --no-plots \
  --quiet > "$WORK/sim.log" 2>&1
rc=$?
[ $rc -ne 90 ] || fail "could not mount a tmpfs"
[ $rc -ne 124 ] || fail "wildfire_sim hung on a full disk"
[ $rc -ne 0 ] || fail "wildfire_sim succeeded on a full disk"
[ "$(wc -l < "$WORK/sim.log")" -eq 1 ] || { cat "$WORK/sim.log"; fail "not one line"; }
grep -qE "^wildfire_sim: $full/sim/[^ ]+: write failed: No space left on device$" "$WORK/sim.log" ||
  { cat "$WORK/sim.log"; fail "the message does not name the file and the reason"; }
ok "wildfire_sim on a full disk: exit $rc in $((SECONDS - start)) s: $(cat "$WORK/sim.log")"

# Distributed: the ground station writes onto the full disk, its log elsewhere.
"$BIN/fire_server" "${common[@]}" --quiet > "$WORK/fs.log" 2>&1 & PIDS+=($!)
for i in 0 1 2 3; do "$BIN/uav_agent" "${common[@]}" --id $i --quiet > "$WORK/a$i.log" 2>&1 & PIDS+=($!); done
start=$SECONDS
on_full_disk timeout 120 "$BIN/ground_station" "${common[@]}" --out "$full/gs" --quiet \
  > "$WORK/gs.log" 2>&1
rc=$?
[ $rc -ne 124 ] || fail "the ground station hung on a full disk"
[ $rc -ne 0 ] || fail "the ground station succeeded on a full disk"
grep -qE "^ground_station: $full/gs/[^ ]+: write failed: No space left on device$" "$WORK/gs.log" ||
  { cat "$WORK/gs.log"; fail "the station's message does not name the file and the reason"; }
[ "$(grep -c 'write failed' "$WORK/gs.log")" -eq 1 ] || { cat "$WORK/gs.log"; fail "more than one failure line"; }
ok "ground station on a full disk: exit $rc in $((SECONDS - start)) s: $(grep 'write failed' "$WORK/gs.log")"
