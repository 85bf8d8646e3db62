#!/usr/bin/env bash
# The paper scenario, distributed: 10 agent processes, enough steps to deploy and start tracking.
source "$(dirname "$0")/lib.sh"
out="$WORK/run"
"$ROOT/scripts/run_swarm.sh" --steps 800 --domain $DOMAIN --out "$out" --no-plots --quiet > "$WORK/swarm.log" 2>&1 ||
  { cat "$WORK/swarm.log"; fail "run_swarm.sh failed"; }
[ "$(rows "$out")" -eq 801 ] || fail "wrote $(rows "$out") rows"
/usr/bin/python3 - "$out/summary.json" <<'PY' || fail "paper smoke results"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["completed"] and s["uavs"] == 10, s
assert 0 <= s["all_see_fire_step"] <= 800, s["all_see_fire_step"]
assert not s["agents_lost"], s["agents_lost"]
PY
tail -1 "$WORK/swarm.log"
ok "10 agents deployed and all see fire"
