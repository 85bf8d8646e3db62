#!/usr/bin/env bash
# Scale figures of the distributed system, lockstep, on this machine: for each
# team size N (default 10 30 60 100), one run of K steps (default 1000), and:
#   start-up   first process started -> step 0 recorded
#   stepping   steps/s between step 0 and the last step (the ground station's clock)
#   peak RSS   per process (VmHWM), fire server, ground station, agents (median, max)
#   where the fire server's time went (its own timers)
#
#   scripts/bench_scale.sh [--steps K] [N ...]
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
steps=1000
if [ "${1:-}" = "--steps" ]; then steps="$2"; shift 2; fi
sizes=("$@"); [ ${#sizes[@]} -gt 0 ] || sizes=(10 30 60 100)
bash "$root/scripts/build_if_missing.sh" fire_server || exit 1
work="$(mktemp -d /tmp/wildfire_scale.XXXXXX)"
echo "== $(nproc) cores, $(uname -m), $(date -u +%F), $steps steps per run"
printf '%6s %10s %10s %9s %9s %13s  %s\n' agents start-up steps/s "fs MiB" "gs MiB" "agent MiB" "fire server time"
for n in "${sizes[@]}"; do
  out="$work/n$n"
  t0=$(date +%s.%N)
  bash "$root/scripts/run_swarm.sh" --uavs "$n" --steps "$steps" --no-plots --quiet --out "$out" > "$work/n$n.log" 2>&1 &
  swarm=$!
  startup="" rss_fs=0 rss_gs=0
  declare -A rss_agent=()
  # Sampled once a second with bash builtins only: forking a reader per process (awk, cat)
  # five times a second cost the 100-agent run a fifth of its steps/s on 2 cores.
  polls=0
  while kill -0 $swarm 2>/dev/null; do
    if [ -z "$startup" ] && { { read -r _ && read -r _; } < "$out/metrics.csv"; } 2>/dev/null; then
      startup=$(echo "$(date +%s.%N) - $t0" | bc)
    fi
    if [ -f "$out/processes.txt" ] && [ $((polls % 5)) -eq 0 ]; then
      while read -r role id pid; do
        kb=0
        { while read -r key value _; do
            [ "$key" = VmHWM: ] && { kb=$value; break; }
          done < "/proc/$pid/status"; } 2>/dev/null || continue
        case "$role" in
          fire_server) [ "$kb" -gt "$rss_fs" ] && rss_fs=$kb ;;
          ground_station) [ "$kb" -gt "$rss_gs" ] && rss_gs=$kb ;;
          uav_agent) [ "$kb" -gt "${rss_agent[$id]:-0}" ] && rss_agent[$id]=$kb ;;
        esac
      done < "$out/processes.txt"
    fi
    polls=$((polls + 1))
    sleep 0.2
  done
  wait $swarm; rc=$?
  if [ $rc -ne 0 ]; then echo "N = $n: FAILED: $(grep -m1 FAILED "$work/n$n.log")"; continue; fi
  rate=$(/usr/bin/python3 -c "import json;print(json.load(open('$out/summary.json'))['steps_per_s'])")
  agents=$(printf '%s\n' "${rss_agent[@]}" | sort -n | awk '{a[NR]=$1} END{printf "%.0f, %.0f", a[int((NR+1)/2)]/1024, a[NR]/1024}')
  timers=$(grep -o 'time: .*' "$out/logs/fire_server_0.log" | head -1)
  printf '%6d %9.1fs %10s %9.0f %9.0f %13s  %s\n' "$n" "${startup:-0}" "$rate" "$(echo "$rss_fs/1024" | bc)" \
    "$(echo "$rss_gs/1024" | bc)" "$agents" "${timers#time: }"
  unset rss_agent
done
rm -rf "$work"
