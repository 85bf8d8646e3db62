#!/usr/bin/env bash
# Prints the performance figures: the in-process paper scenario (wall time,
# steps/s, time per step of fire, controller per UAV, metrics, output) and,
# when the DDS processes are built, the distributed paper scenario in the same run.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build_if_missing.sh" wildfire_bench || exit 1
echo "== machine: $(nproc) cores, $(uname -m), $(date -u +%F)"
"$root/build/bin/wildfire_bench" "$@"
sim_start=$(date +%s.%N)
"$root/build/bin/wildfire_sim" --quiet --no-plots --out /tmp/wildfire_bench_sim "$@"
sim_s=$(echo "$(date +%s.%N) - $sim_start" | bc)
echo "wildfire_sim paper scenario: ${sim_s} s wall (process start to exit)"
if [ -x "$root/build/bin/fire_server" ] && [ -x "$root/scripts/run_swarm.sh" ]; then
  dds_start=$(date +%s.%N)
  "$root/scripts/run_swarm.sh" --no-plots --out /tmp/wildfire_bench_swarm "$@" > /tmp/wildfire_bench_swarm.log
  dds_s=$(echo "$(date +%s.%N) - $dds_start" | bc)
  steps=$(/usr/bin/python3 -c "import json;print(json.load(open('/tmp/wildfire_bench_swarm/summary.json'))['steps'])")
  run_s=$(/usr/bin/python3 -c "import json;print(json.load(open('/tmp/wildfire_bench_swarm/summary.json'))['wall_s'])")
  echo "run_swarm.sh paper scenario (10 agent processes, lockstep): ${dds_s} s wall, $(echo "$steps / $dds_s" | bc) steps/s, $(echo "scale=1; $dds_s / $sim_s" | bc)x wildfire_sim"
  echo "  of which stepping (ground station, first tick to last): ${run_s} s, $(echo "$steps / $run_s" | bc) steps/s; the rest is start-up (discovery) and shutdown"
  # The same run secured (DDS Security: authentication, access control, encryption),
  # right after, with a keystore made beforehand (not timed).
  ks=/tmp/wildfire_bench_keystore
  bash "$root/scripts/make_keystore.sh" "$ks" --uavs 10 > /dev/null 2>&1 || bash "$root/scripts/make_keystore.sh" "$ks" --uavs 10 --force > /dev/null
  sec_start=$(date +%s.%N)
  "$root/scripts/run_swarm.sh" --no-plots --secure --keystore "$ks" --out /tmp/wildfire_bench_secure "$@" > /tmp/wildfire_bench_secure.log
  sec_s=$(echo "$(date +%s.%N) - $sec_start" | bc)
  sec_run_s=$(/usr/bin/python3 -c "import json;print(json.load(open('/tmp/wildfire_bench_secure/summary.json'))['wall_s'])")
  same="identical"; for f in uavs.csv metrics.csv events.csv; do cmp -s "/tmp/wildfire_bench_swarm/$f" "/tmp/wildfire_bench_secure/$f" || same="DIFFERENT ($f)"; done
  echo "run_swarm.sh --secure paper scenario: ${sec_s} s wall ($(echo "scale=2; $sec_s / $dds_s" | bc)x unsecured), stepping ${sec_run_s} s ($(echo "scale=2; $sec_run_s / $run_s" | bc)x); results $same"
fi
