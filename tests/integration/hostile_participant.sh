#!/usr/bin/env bash
# A hostile participant on the run's domain changes nothing: its samples are
# dropped and counted, and the results equal wildfire_sim's for the same scenario.
# Among them, samples written by hand whose boolean bytes are 2: before the type
# support refused what fastcdr cannot read (dds/checked_type.h), the first such
# state killed the fire server ("terminate called after throwing an instance of
# 'eprosima::fastcdr::exception::BadParamException'").
# The run is long (10000 steps, paced to 10 s or more): discovering a new participant can
# take seconds, and a fast machine runs the steps unpaced in about 3 s.
source "$(dirname "$0")/lib.sh"
out="$WORK/run"
"$ROOT/scripts/run_swarm.sh" --uavs 4 --steps 10000 --pace 100 --domain $DOMAIN --out "$out" --no-plots --quiet > "$WORK/swarm.log" 2>&1 &
PIDS+=($!); swarm=$!
wait_rows "$out" 50 60 || { tail -n 3 "$out"/logs/*.log; fail "the run did not start"; }
"$BIN/hostile_participant" --uavs 4 --domain $DOMAIN --seconds 60 > "$WORK/hostile.log" 2>&1 & PIDS+=($!); hostile=$!
wait $swarm || { cat "$WORK/swarm.log"; tail -n 3 "$out"/logs/*.log; fail "run_swarm.sh failed with a hostile participant"; }
wait $hostile || { cat "$WORK/hostile.log"; fail "the hostile participant failed"; }
cat "$WORK/hostile.log"
grep -qE 'up to step [1-9]' "$WORK/hostile.log" || fail "the hostile participant never saw the run (it attacked nothing)"
"$BIN/wildfire_sim" --uavs 4 --steps 10000 --out "$WORK/sim" --no-plots --quiet || fail "wildfire_sim failed"
cmp "$WORK/sim/uavs.csv" "$out/uavs.csv" || fail "uavs.csv differs from the clean in-process run"
cmp "$WORK/sim/metrics.csv" "$out/metrics.csv" || fail "metrics.csv differs from the clean in-process run"
/usr/bin/python3 - "$out/summary.json" <<'PY' || fail "dropped samples not counted"
import json, sys
d = json.load(open(sys.argv[1]))["dropped_samples"]
print("dropped:", d)
assert d["fire_server"] > 0 and d["ground_station"] > 0, d
PY
ok "hostile samples dropped; results equal the clean run"
