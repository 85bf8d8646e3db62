#!/usr/bin/env bash
# The free-running capacity rule, fitted on this machine (scripts/wildfire/capacity.py):
# Fast DDS's own CPU per delivery here (dds_floor --mode exchange, 30 processes at 100 Hz),
# then free-running runs of the paper scenario (scripts/bench_realtime.sh, each case at
# the every-step beacon and at a 0.5 s beacon), then the least-squares fit of
#   cpu = loops/s x loop_s + loops/s x states a loop x delivery_s + agents x agent_s
# over the runs that kept up, each run's CPU beside its prediction, and the fastest
# speed each team size keeps up at on C cores (predicted CPU <= 0.9 C).
#
#   scripts/bench_capacity.sh [--cores C] [--steps K] [N:X ...]
#        (defaults: this machine's cores; 600 steps, 300 for 100 agents;
#         10:10 30:2 30:5 30:10 50:2 100:1; about 6 minutes on 2 cores)
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="$root/build/bin"
cores="$(nproc)" steps=""
while [ $# -gt 0 ]; do
  case "$1" in
    --cores) cores="$2"; shift 2 ;;
    --steps) steps="$2"; shift 2 ;;
    -h|--help) sed -n '2,12p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "bench_capacity: unknown argument '$1' (see --help)" >&2; exit 2 ;;
    *) break ;;
  esac
done
cases=("$@"); [ ${#cases[@]} -gt 0 ] || cases=(10:10 30:2 30:5 30:10 50:2 100:1)
for c in "${cases[@]}"; do
  [[ "$c" =~ ^[0-9]+:[0-9.]+$ ]] || { echo "bench_capacity: case '$c' is not N:X (agents:speed)" >&2; exit 2; }
done
bash "$root/scripts/build_if_missing.sh" dds_floor || exit 1
work="$(mktemp -d /tmp/wildfire_capacity.XXXXXX)"
trap 'rm -rf "$work"' EXIT
echo "== $(nproc) cores, $(uname -m), $(date -u +%F), Fast DDS $(dpkg-query -W -f='${Version}' libfastrtps2.9 2>/dev/null || echo 2.9)"
domain="$(/usr/bin/python3 "$root/scripts/wildfire/supervisor.py" domain --prog bench_capacity)"
e="$("$bin/dds_floor" --mode exchange --agents 30 --rate 100 --seconds 6 --domain "$domain")" ||
  { echo "bench_capacity: the bare exchange failed" >&2; exit 1; }
floor_us="$(sed -n 's/.* cpu_us_per_delivery=\([^ ]*\).*/\1/p' <<< "$e")"
echo "the bare exchange, 30 processes at 100 Hz: $floor_us us of CPU per delivery"
for c in "${cases[@]}"; do
  k="${steps:-600}"; [ -z "$steps" ] && [ "${c%%:*}" -ge 100 ] && k=300
  bash "$root/scripts/bench_realtime.sh" --steps "$k" --beacon 0.5 "$c" > "$work/$c.txt" 2>&1 ||
    { cat "$work/$c.txt" >&2; echo "bench_capacity: bench_realtime.sh $c failed" >&2; exit 1; }
  grep -v '^==' "$work/$c.txt" | grep -v '^agents' || true
done
echo
cd "$root/scripts" && /usr/bin/python3 -m wildfire.capacity --cores "$cores" --floor-us "$floor_us" "$work"/*.txt
