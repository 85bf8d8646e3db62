#!/usr/bin/env bash
# Free-running figures on this machine: for each team size N and speed X, one run
# of the paper scenario (K simulated steps) with the range filter and, with
# --compare, one without (--interest none), and:
#   overruns   agent loops that missed their period, % of agent steps run
#   steps      agent steps run, % of the loops their schedules called for (an overrun
#              runs one late loop and skips the others it spans: they are counted as due)
#   recv/step  peer states an agent received per step it ran (after the writers' range filter)
#   heard      % of received states the radio rule accepted (in range, not lost)
#   cpu        user + system CPU seconds of all processes per wall second
# --beacon S: one more run per case with comm.beacon_period_s S (a UAV's state to its
# peers every S simulated s; interest shown as range/bS).
# --multicast: one more run per case with --peer-multicast (each state one datagram to a
# group the peer readers share; interest shown as range/mc).
#
#   scripts/bench_realtime.sh [--steps K] [--compare] [--beacon S] [--multicast] N:X ...
#                                                    (default 10:10 30:10 30:5 30:2)
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
steps=1500 compare=0 beacon="" multicast=0
while [ $# -gt 0 ]; do
  case "$1" in
    --steps) steps="$2"; shift 2 ;;
    --compare) compare=1; shift ;;
    --beacon) beacon="$2"; shift 2 ;;
    --multicast) multicast=1; shift ;;
    *) break ;;
  esac
done
cases=("$@"); [ ${#cases[@]} -gt 0 ] || cases=(10:10 30:10 30:5 30:2)
bash "$root/scripts/build_if_missing.sh" uav_agent || exit 1
work="$(mktemp -d /tmp/wildfire_rt.XXXXXX)"
trap 'rm -rf "$work"' EXIT
[ -n "$beacon" ] && printf 'comm:\n  beacon_period_s: %s\n' "$beacon" > "$work/beacon.yaml"
echo "== $(nproc) cores, $(uname -m), $(date -u +%F), $steps steps per run, the paper scenario"
printf '%6s %6s %8s %10s %8s %10s %7s %6s %7s\n' agents speed interest overruns steps recv/step heard cpu wall_s
for c in "${cases[@]}"; do
  n="${c%%:*}" x="${c##*:}"
  interests=(range); [ $compare -eq 1 ] && interests+=(none)
  [ -n "$beacon" ] && interests+=("range/b$beacon")
  [ $multicast -eq 1 ] && interests+=("range/mc")
  for interest in "${interests[@]}"; do
    out="$work/n$n-x$x-${interest//\//-}"
    cfg=(); [ "${interest#*/b}" != "$interest" ] && cfg=(--config "$work/beacon.yaml")
    [ "$interest" = range/mc ] && cfg=(--peer-multicast 239.255.0.4)
    t0=$(date +%s.%N)
    bash "$root/scripts/run_swarm.sh" --realtime --uavs "$n" --speed "$x" --interest "${interest%%/*}" --steps "$steps" \
      "${cfg[@]}" --no-plots --quiet --out "$out" > "$out.log" 2>&1
    rc=$?
    wall=$(echo "$(date +%s.%N) - $t0" | bc)
    # Children's CPU (the run's processes were waited for by run_swarm, a child of ours).
    cpu=$(awk -v t="$(getconf CLK_TCK)" '{print ($16 + $17) / t}' /proc/$$/stat)
    [ $rc -eq 0 ] || { printf '%6s %6s %8s  FAILED: %s\n' "$n" "$x" "$interest" "$(tail -1 "$out.log")"; continue; }
    WILDFIRE_SCRIPTS="$root/scripts" /usr/bin/python3 - "$out" "$n" "$x" "$interest" "$steps" "$wall" "$cpu" "${prev_cpu:-0}" <<'PY'
import os, sys
sys.dont_write_bytecode = True
sys.path.insert(0, os.environ["WILDFIRE_SCRIPTS"])
from wildfire import agent_reports
out, n, x, interest, steps, wall, cpu, prev = sys.argv[1:]
t = agent_reports.totals(out, int(n), int(steps))
ran, over, recv, heard, due = t["ran"], t["overruns"], t["received"], t["heard"], t["due"]
cpu_s = float(cpu) - float(prev)
print("%6s %6s %8s %9.2f%% %7.1f%% %10.1f %6.1f%% %6.2f %7.1f" % (
    n, x, interest, 100.0 * over / max(1, ran), 100.0 * ran / max(1, due), recv / max(1, ran),
    100.0 * heard / max(1, recv), cpu_s / float(wall), float(wall)))
PY
    prev_cpu="$cpu"
  done
done
