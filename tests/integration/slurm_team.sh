#!/usr/bin/env bash
# run_swarm.sh --launcher srun: a team spread over the nodes of a real Slurm allocation, each node
# a slurmd in a namespace of the network lab (its own network stack and address in
# 198.18.0.0/15: scripts/slurm_here.sh --lab), started here and stopped at the end, even on
# failure:
#  1. 10 agents over 3 nodes (the fire server and the station on the first, the agents over the
#     other two) in lockstep equal wildfire_sim byte for byte, every process on its node's address;
#  2. a node lost mid-run (every process of its namespace killed, its slurmd too) is lost agents,
#     as killed ones are: the run completes without them and says so.
source "$(dirname "$0")/lib.sh"
use_lab
nl up "$LAB" --agents 2 > "$WORK/lab.log" 2>&1 || { cat "$WORK/lab.log"; fail "no lab"; }
use_slurm --lab "$LAB" --nodes 3 --cpus 2
in_lab() { nl exec "$LAB" watch -- "$@"; }

# 1. Ten agents over three nodes equal wildfire_sim.
in_lab salloc -N 3 --quiet bash "$ROOT/scripts/run_swarm.sh" --launcher srun --uavs 10 --steps 300 --domain $DOMAIN \
  --out "$WORK/team" --no-plots --quiet > "$WORK/team.log" 2>&1 || { cat "$WORK/team.log"; fail "the team over 3 nodes failed"; }
"$BIN/wildfire_sim" --uavs 10 --steps 300 --out "$WORK/sim" --no-plots --quiet > /dev/null || fail "wildfire_sim failed"
diff -r -x logs -x processes.txt -x summary.json "$WORK/sim" "$WORK/team" > "$WORK/diff.txt" || { head "$WORK/diff.txt"; fail "the team over 3 nodes differs from wildfire_sim"; }
placement="$WORK/team/logs/placement.txt"
[ "$(grep -c . "$placement")" -eq 12 ] || { cat "$placement"; fail "not 12 processes placed"; }
grep -qx "fire_server 0 wf-node0 198.18.$LAB.1" "$placement" && grep -qx "ground_station 0 wf-node0 198.18.$LAB.1" "$placement" ||
  { cat "$placement"; fail "the fire server and the station are not on the first node"; }
[ "$(grep -c "^uav_agent .* wf-node1 198.18.$LAB.128$" "$placement")" -eq 5 ] && [ "$(grep -c "^uav_agent .* wf-node2 198.18.$LAB.129$" "$placement")" -eq 5 ] ||
  { cat "$placement"; fail "the agents are not spread over the two other nodes"; }
grep -q "discovery on 198.18.$LAB.1:" "$WORK/team/logs/fire_server_0.log" ||
  { cat "$WORK/team/logs/fire_server_0.log"; fail "the fire server does not say it serves discovery on its node's address"; }
ok "10 agents over 3 Slurm nodes (3 network stacks) equal wildfire_sim byte for byte"

# 2. A node lost mid-run: its agents are lost, the run completes without them.
in_lab salloc -N 3 --quiet bash "$ROOT/scripts/run_swarm.sh" --launcher srun --uavs 6 --steps 3000 --pace 50 --domain $DOMAIN \
  --out "$WORK/lost" --no-plots --quiet > "$WORK/lost.log" 2>&1 &
team=$!
PIDS+=($team)
wait_rows "$WORK/lost" 400 60 || { cat "$WORK/lost.log"; fail "the second team never reached step 400"; }
for p in $(ip netns pids "wf$LAB-a1"); do kill -KILL "$p" 2>/dev/null; done  # node wf-node2: slurmd, its steps, 3 agents
wait $team; rc=$?
[ $rc -eq 0 ] || { cat "$WORK/lost.log"; fail "a run that lost a node exited $rc, not 0"; }
/usr/bin/python3 - "$WORK/lost/summary.json" "$WORK/lost/logs/placement.txt" <<'PY' || { cat "$WORK/lost.log"; fail "the lost node's agents are not the run's losses"; }
import json, sys
s = json.load(open(sys.argv[1]))
on_lost = sorted(int(l.split()[1]) for l in open(sys.argv[2]) if l.startswith("uav_agent") and " wf-node2 " in l)
lost = sorted(a["uav_id"] for a in s["agents_lost"])
assert s["completed"] and s["steps"] == 3000, s
assert lost == on_lost == [1, 3, 5], (lost, on_lost)
print("ok: lost %s, the agents of the lost node; %d steps completed" % (lost, s["steps"]))
PY
ok "a node lost mid-run is its agents lost; the run completes"
