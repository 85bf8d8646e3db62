#!/usr/bin/env bash
# A SIGKILLed agent: the fire server drops it within the deadline, events.csv and
# summary.json record it, agents_alive falls, the others go on and the run exits 0.
source "$(dirname "$0")/lib.sh"
out="$WORK/run"
# Paced (20 simulated s a wall s, 2 s or more): unpaced, a fast machine can run the 300
# steps after step 100 before the kill lands.
"$ROOT/scripts/run_swarm.sh" --uavs 4 --steps 400 --pace 20 --domain $DOMAIN --out "$out" --no-plots --quiet > "$WORK/swarm.log" 2>&1 &
PIDS+=($!)
swarm=$!
wait_rows "$out" 100 60 || fail "the run did not reach step 100"
victim=$(awk '$1=="uav_agent" && $2==2 {print $3}' "$out/processes.txt")
[ -n "$victim" ] || fail "no pid for agent 2"
kill -KILL "$victim"
wait $swarm; rc=$?
[ $rc -eq 0 ] || { cat "$WORK/swarm.log"; fail "run_swarm.sh exited $rc after an agent was killed"; }
[ "$(rows "$out")" -eq 401 ] || fail "the run did not complete ($(rows "$out") rows)"
lost_step=$(awk -F, '$2=="agent_lost" && $3==2 {print $1}' "$out/events.csv")
[ -n "$lost_step" ] || fail "events.csv does not record agent 2 lost"
/usr/bin/python3 -c "import json,sys; s=json.load(open('$out/summary.json')); sys.exit(0 if [a['uav_id'] for a in s['agents_lost']]==[2] else 1)" ||
  { grep -v '^0,' "$out/events.csv"; tail -n 3 "$out"/logs/*.log; fail "summary.json does not list only agent 2 as lost"; }
grep -qF "lost: 1, 1 not back (uav 2 at step $lost_step, not back)" "$WORK/swarm.log" ||
  { tail -n 2 "$WORK/swarm.log"; fail "the summary line does not say uav 2 was lost for good"; }
alive_end=$(tail -1 "$out/metrics.csv" | cut -d, -f12)
[ "$alive_end" -eq 3 ] || fail "agents_alive at the end is $alive_end, expected 3"
# The world stalled once, for about the deadline (1 s), not for the 20 s lease.
stall=$(grep -o 'no state within [0-9]* ms' "$out/logs/fire_server_0.log" | grep -o '[0-9]*' | head -1)
[ "${stall:-0}" -le 1000 ] || fail "deadline $stall ms"
ok "agent 2 lost at step $lost_step, run completed with 3 agents"
