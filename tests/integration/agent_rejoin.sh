#!/usr/bin/env bash
# A killed agent restarted with the same id, as a user would type it (the run's
# config.yaml), rejoins the running world at a frame step and flies on from where
# it was; a second live process claiming a live id is refused and counted. The
# run completes; events.csv has agent_lost then agent_rejoined; summary.json has
# the recovery figure of the loss.
source "$(dirname "$0")/lib.sh"
out="$WORK/run"
# Paced (100 simulated s a wall s, 10 s or more), so that the restarted process has
# the seconds it needs to discover and join on any machine.
"$ROOT/scripts/run_swarm.sh" --uavs 4 --steps 10000 --pace 100 --domain $DOMAIN --out "$out" --no-plots --quiet > "$WORK/swarm.log" 2>&1 &
PIDS+=($!); swarm=$!
wait_rows "$out" 300 60 || fail "the run did not reach step 300"
# A second process for uav 1, which is live: refused, and it says so.
"$BIN/uav_agent" --config "$out/config.yaml" --domain $DOMAIN --id 1 > "$WORK/dup.log" 2>&1 &
PIDS+=($!); dup=$!
victim=$(awk '$1=="uav_agent" && $2==2 {print $3}' "$out/processes.txt")
[ -n "$victim" ] || fail "no pid for agent 2"
kill -KILL "$victim"
wait_event() {  # kind id timeout_s
  local t=0
  until awk -F, -v k="$1" -v i="$2" '$2==k && $3==i {f=1} END{exit !f}' "$out/events.csv" 2>/dev/null; do
    sleep 0.1; t=$((t + 1)); [ $t -gt $(( $3 * 10 )) ] && return 1
  done
  return 0
}
wait_event agent_lost 2 30 || fail "agent 2 was not reported lost"
"$BIN/uav_agent" --config "$out/config.yaml" --domain $DOMAIN --id 2 > "$WORK/restart.log" 2>&1 &
PIDS+=($!); restarted=$!
wait $swarm; rc=$?
[ $rc -eq 0 ] || { cat "$WORK/swarm.log"; fail "run_swarm.sh exited $rc"; }
wait $restarted; rc=$?
[ $rc -eq 0 ] || { cat "$WORK/restart.log"; fail "the restarted agent exited $rc"; }
wait $dup; rc=$?
[ $rc -eq 6 ] || { cat "$WORK/dup.log"; fail "the duplicate of uav 1 exited $rc, expected 6 (refused)"; }
grep -q "flown by another process" "$WORK/dup.log" || fail "the duplicate did not say why it was refused"
grep -q "refused a claim of uav 1" "$out/logs/fire_server_0.log" || fail "the fire server did not log the refused claim"
[ "$(rows "$out")" -eq 10001 ] || fail "the run did not complete ($(rows "$out") rows)"
lost=$(awk -F, '$2=="agent_lost" && $3==2 {print $1; exit}' "$out/events.csv")
back=$(awk -F, '$2=="agent_rejoined" && $3==2 {print $1; exit}' "$out/events.csv")
[ -n "$back" ] && [ "$back" -gt "$lost" ] || fail "no agent_rejoined after agent_lost for uav 2 (lost $lost)"
[ $(( back % 10 )) -eq 0 ] || fail "uav 2 rejoined at step $back, not at a frame step"
# It flew on from where it was: its first row after the rejoin continues its last before the loss.
/usr/bin/python3 - "$out" "$lost" "$back" <<'PY' || fail "the rejoin figures are wrong"
import csv, json, sys
out, lost, back = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
rows = {int(r["step"]): r for r in csv.DictReader(open(out + "/uavs.csv")) if r["uav_id"] == "2"}
before, after = rows[lost - 1], rows[back]
d = sum((float(before[k]) - float(after[k])) ** 2 for k in ("x_m", "y_m", "z_m")) ** 0.5
assert d < 1e-6, "uav 2 re-entered %.2f m from where it was lost" % d
assert float(after["z_m"]) > 10, "the rejoined uav is not in the air"
assert max(int(s) for s in rows) == 10000, "uav 2 did not fly to the end"
s = json.load(open(out + "/summary.json"))
loss = [a for a in s["agents_lost"] if a["uav_id"] == 2][0]
assert loss["step"] == lost and loss["rejoined_step"] == back, loss
assert loss["recovery_steps"] is not None, loss
assert s["dropped_samples"]["fire_server"] >= 1, s["dropped_samples"]
assert (s["losses"], s["losses_not_back"]) == (1, 0), (s["losses"], s["losses_not_back"])
print("uav 2 lost at %d, rejoined at %d, coverage back in %d steps" % (lost, back, loss["recovery_steps"]))
PY
# The one-line summary says the agent came back (it used to say "lost: 2": the id, read as a count).
grep -qF "lost: 1, all back (uav 2 at step $lost, back at $back)" "$WORK/swarm.log" ||
  { tail -n 2 "$WORK/swarm.log"; fail "the summary line does not say uav 2 was lost and came back"; }
ok "agent 2 rejoined; the duplicate of uav 1 was refused"
