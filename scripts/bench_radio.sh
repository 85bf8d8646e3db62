#!/usr/bin/env bash
# What the lab's distance radio costs: scripts/lab_control.py keeping the bridge's
# per-pair loss at p(d) for N agents that move, at 10 steps a second, for S seconds.
#
#   sudo scripts/bench_radio.sh [--seconds S] [--lab L] N...     (default: 10 30 100, 20 s)
#
# No DDS and no agents: a lab of N nodes, and a stand-in station writing uavs.csv
# (each UAV a random walk at up to 10 m/s over 300 m x 300 m). Prints, per N: the
# updates a second, the pairs each changed, the time an update takes to be in place
# (median, p95), and the CPU of lab_control.py and its nft processes a second of run.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds=20 lab=254 sizes=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --lab) lab="$2"; shift 2 ;;
    -h|--help) sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) [[ "$1" =~ ^[0-9]+$ ]] || { echo "bench_radio: '$1': a team size" >&2; exit 2; }; sizes+=("$1"); shift ;;
  esac
done
[ ${#sizes[@]} -gt 0 ] || sizes=(10 30 100)
[ "$(id -u)" -eq 0 ] || { echo "bench_radio: needs root (the lab)" >&2; exit 2; }
work="$(mktemp -d /tmp/wildfire_bench_radio.XXXXXX)"
trap 'bash "$root/scripts/netlab.sh" down $lab > /dev/null 2>&1; rm -rf "$work"' EXIT
printf 'network:\n  loss: 0.05\n  radio: {model: distance, range_m: 100, loss_at_range: 0.6, exponent: 2}\n' > "$work/radio.yaml"
echo "lab_control.py, distance radio, 10 steps/s for $seconds s (machine: $(nproc) cores)"
printf '%6s %10s %14s %12s %12s %16s\n' agents updates/s pairs/update median_ms p95_ms cpu_per_s
for n in "${sizes[@]}"; do
  bash "$root/scripts/netlab.sh" up $lab --agents "$n" --config "$work/radio.yaml" > "$work/up.log" 2>&1 ||
    { cat "$work/up.log" >&2; exit 1; }
  rm -rf "$work/run"; mkdir -p "$work/run"
  "$root/build/bin/wildfire_sim" --config "$work/radio.yaml" --uavs "$n" --dump-config --json > "$work/scenario.json" || exit 1
  /usr/bin/python3 - "$root" "$work/run" "$lab" "$n" "$seconds" "$work/scenario.json" <<'PY'
import csv, os, random, resource, subprocess, sys, time
root, run, lab, n, seconds = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), float(sys.argv[5])
radio = subprocess.Popen(["/usr/bin/python3", os.path.join(root, "scripts", "lab_control.py"), run, lab,
                          sys.argv[6]], stdout=subprocess.PIPE, text=True)
radio.stdout.readline()  # ready
rng = random.Random(1)
pos = [[rng.uniform(0, 300), rng.uniform(0, 300), 60.0] for _ in range(n)]
out = open(os.path.join(run, "uavs.csv"), "w")
out.write("step,uav_id,x_m,y_m,z_m\n")
t0 = time.monotonic()
step = 0
while time.monotonic() - t0 < seconds:
    for p in pos:
        p[0] = min(300, max(0, p[0] + rng.uniform(-1, 1)))
        p[1] = min(300, max(0, p[1] + rng.uniform(-1, 1)))
    out.write("".join("%d,%d,%.3f,%.3f,%.3f\n" % (step, i, p[0], p[1], p[2]) for i, p in enumerate(pos)))
    out.flush()
    step += 1
    time.sleep(max(0.0, t0 + 0.1 * step - time.monotonic()))
wall = time.monotonic() - t0
open(os.path.join(run, "summary.json"), "w").write("{}\n")
radio.wait(timeout=60)
cpu = resource.getrusage(resource.RUSAGE_CHILDREN)
rows = list(csv.DictReader(open(os.path.join(run, "radio.csv"))))[1:]  # without the start's
ms = sorted(float(r["apply_ms"]) for r in rows)
pairs = sum(int(r["pairs_changed"]) for r in rows) / max(1, len(rows))
print("%6d %10.1f %14.0f %12.1f %12.1f %14.0f ms" % (
    n, len(rows) / wall, pairs, ms[len(ms) // 2] if ms else 0, ms[int(0.95 * len(ms))] if ms else 0,
    1000 * (cpu.ru_utime + cpu.ru_stime) / wall))
PY
  bash "$root/scripts/netlab.sh" down $lab > /dev/null 2>&1
done
