#!/usr/bin/env bash
# 30 agent processes on this 2-core machine, 300 steps: the run completes with no agent lost.
source "$(dirname "$0")/lib.sh"
out="$WORK/run"
"$ROOT/scripts/run_swarm.sh" --uavs 30 --steps 300 --domain $DOMAIN --out "$out" --no-plots --quiet > "$WORK/swarm.log" 2>&1 ||
  { cat "$WORK/swarm.log"; fail "run_swarm.sh failed with 30 agents"; }
[ "$(rows "$out")" -eq 301 ] || fail "wrote $(rows "$out") rows"
[ "$(grep -c '^uav_agent ' "$out/processes.txt")" -eq 30 ] || fail "processes.txt does not list 30 agents"
[ "$(tail -1 "$out/metrics.csv" | cut -d, -f12)" -eq 30 ] || fail "agents were lost"
tail -1 "$WORK/swarm.log"
ok "30 agents, 300 steps"
