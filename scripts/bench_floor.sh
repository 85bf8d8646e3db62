#!/usr/bin/env bash
# Each distributed mode beside its floor, in one run: what Fast DDS alone does
# on this machine for the mode's traffic (build/bin/dds_floor: the project's own
# participants, QoS and sample sizes, nothing of the model), and the ratio.
#
#   lockstep       the paper run's stepping rate (summary.json: steps / wall_s)
#                  against the bare barrier (one radio sample out to each of 10
#                  agents and one state back, per step; agents waiting on a
#                  WaitSet, as ours, and answering from the listener)
#   free-running   30 agents at speed 10 (100 loops a wall second each): CPU per
#                  peer delivery and late loops against the bare all-to-all
#                  exchange of 30 processes at 100 Hz, and that exchange raised
#                  (doubling, to 1600 Hz) until 1% of its loops start late:
#                  deliveries/s, CPU per delivery, late loops
#   100 in real time  100 agents at speed 1 (10 loops a wall second each) against
#                  the bare exchange of 100 processes at 10 Hz, all to all (the
#                  paper's every-step beacon with no range filter: the most the
#                  mode can be sent)
#
#   scripts/bench_floor.sh [--steps K] [--rt-steps K] [--no-100] [--no-sweep]
#                                        (defaults: the paper's 6000; 1500; both on)
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="$root/build/bin"
steps="" rt_steps=1500 sweep=1 hundred=1
while [ $# -gt 0 ]; do
  case "$1" in
    --steps) steps="$2"; shift 2 ;;
    --rt-steps) rt_steps="$2"; shift 2 ;;
    --no-sweep) sweep=0; shift ;;
    --no-100) hundred=0; shift ;;
    -h|--help) sed -n '2,20p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench_floor: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
bash "$root/scripts/build_if_missing.sh" dds_floor || exit 1
work="$(mktemp -d /tmp/wildfire_floor.XXXXXX)"
trap 'rm -rf "$work"' EXIT
domain() { /usr/bin/python3 "$root/scripts/wildfire/supervisor.py" domain --prog bench_floor; }
field() { sed -n "s/.* $1=\([^ ]*\).*/\1/p" <<< "$2"; }
children_cpu() { awk -v t="$(getconf CLK_TCK)" '{print ($16 + $17) / t}' /proc/$$/stat; }
echo "== $(nproc) cores, $(uname -m), $(date -u +%F), Fast DDS $(dpkg-query -W -f='${Version}' libfastrtps2.9 2>/dev/null || echo 2.9)"

# Lockstep.
k="${steps:-6000}"
short=$((k / 10))
# CPU seconds of every process `"$@"` started, into $cpu (not in a subshell: the
# children's CPU is read off this shell's own /proc entry).
cpu_of() { local c0; c0="$(children_cpu)"; "$@" || return 1; cpu="$(echo "$(children_cpu) - $c0" | bc)"; }
# CPU per step, in ms, of `RUN STEPS NAME`, into $ms: a run of k steps less a run of
# k / 10 over the steps between, so start-up and shutdown drop out.
per_step_ms() {
  local long
  cpu_of "$1" "$k" "$2" || return 1; long="$cpu"
  cpu_of "$1" "$short" "$2_short" || return 1
  ms="$(printf %.3f "$(echo "scale=6; 1000 * ($long - $cpu) / ($k - $short)" | bc)")"
}
barrier() {  # STEPS NAME [ANSWER]: the line it prints in $work/NAME.txt
  "$bin/dds_floor" --mode barrier --agents 10 --steps "$1" --answer "${3:-waitset}" --domain "$(domain)" > "$work/$2.txt" ||
    { echo "bench_floor: the barrier failed" >&2; return 1; }
}
lockstep() {  # STEPS NAME
  bash "$root/scripts/run_swarm.sh" --uavs 10 --steps "$1" --no-plots --quiet --out "$work/$2" > "$work/$2.log" 2>&1 ||
    { cat "$work/$2.log" >&2; echo "bench_floor: the lockstep run failed" >&2; return 1; }
}
in_process() {  # STEPS NAME
  "$bin/wildfire_sim" --quiet --no-plots --steps "$1" --out "$work/$2" > /dev/null || { echo "bench_floor: wildfire_sim failed" >&2; return 1; }
}
per_step_ms barrier waitset || exit 1; floor_cpu="$ms"
barrier "$k" listener listener || exit 1
w="$(cat "$work/waitset.txt")" l="$(cat "$work/listener.txt")"
floor_w="$(field steps_per_s "$w")" floor_l="$(field steps_per_s "$l")"
best="$(echo "if ($floor_w > $floor_l) $floor_w else $floor_l" | bc)"
per_step_ms lockstep lockstep || exit 1; ours_cpu="$ms"
per_step_ms in_process sim || exit 1; model_cpu="$ms"
rate="$(/usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print(round(s['steps'] / s['wall_s'], 1))" "$work/lockstep/summary.json")"
echo "lockstep, 10 agents: floor $floor_w steps/s (WaitSet), $floor_l (listener); the paper run steps at $rate steps/s: $(printf %.2f "$(echo "scale=3; $rate / $best" | bc)")x the best floor"
echo "  CPU per step (all processes, runs of $k less runs of $short steps): floor $floor_cpu ms (WaitSet); the paper run $ours_cpu ms; its model alone in one process (wildfire_sim) $model_cpu ms"
echo "  so on $(nproc) cores the paper run cannot step faster than $(echo "scale=0; 1000 * $(nproc) / $ours_cpu" | bc) steps/s at its CPU per step (the floor: $(echo "scale=0; 1000 * $(nproc) / $floor_cpu" | bc))"

# Free running.
e="$("$bin/dds_floor" --mode exchange --agents 30 --rate 100 --seconds 6 --domain "$(domain)")" || { echo "bench_floor: the exchange failed" >&2; exit 1; }
floor_us="$(field cpu_us_per_delivery "$e")" floor_late="$(field late_loops "$e")"
# free_running N X K: a free-running run of N agents at speed X for K steps, its
# whole processes' CPU in $cpu and wall time in $wall; then its agents' closing
# reports summed (scripts/wildfire/agent_reports.py): peer states received, loops
# run, overruns and the loops due.
realtime() {
  bash "$root/scripts/run_swarm.sh" --realtime --uavs "$1" --speed "$2" --steps "$3" --no-plots --quiet --out "$work/rt$1" > "$work/rt$1.log" 2>&1 ||
    { cat "$work/rt$1.log" >&2; echo "bench_floor: the free-running run of $1 agents failed" >&2; return 1; }
}
free_running() {
  local t0
  t0=$(date +%s.%N)
  cpu_of realtime "$@" || exit 1
  wall=$(echo "$(date +%s.%N) - $t0" | bc)
  read -r loops overruns _ received _ due _ < <(cd "$root/scripts" && /usr/bin/python3 -B -m wildfire.agent_reports "$work/rt$1" "$1" "$3")
  [ "${received:-0}" -gt 0 ] || { echo "bench_floor: no agent reported its deliveries" >&2; exit 1; }
  us="$(echo "scale=1; 1000000 * $cpu / $received" | bc)"
  late="$(printf %.2f "$(echo "scale=4; 100 * $overruns / $loops" | bc)")"
}
free_running 30 10 "$rt_steps"
echo "free-running, 30 agents at 100 Hz: floor $floor_us us of CPU per delivery, $floor_late late loops ($(field deliveries_per_s "$e") deliveries/s, $(field cpu_cores "$e") cores)"
echo "  the mode ($rt_steps steps, whole processes, start-up included): $us us per delivery ($(printf %.2f "$(echo "scale=3; $us / $floor_us" | bc)")x the floor), ${late}% overruns, $received deliveries in $(printf %.1f "$wall") s wall"

# 100 agents in real time.
if [ "$hundred" -eq 1 ]; then
  h="$("$bin/dds_floor" --mode exchange --agents 100 --rate 10 --seconds 10 --domain "$(domain)")" || { echo "bench_floor: the exchange of 100 failed" >&2; exit 1; }
  echo "100 agents in real time: the bare all-to-all exchange of 100 processes at 10 Hz: $(field cpu_us_per_delivery "$h") us per delivery, $(field late_loops "$h") late loops, $(field loops_run "$h") of the loops due run ($(field deliveries_per_s "$h") deliveries/s, $(field cpu_cores "$h") cores)"
  free_running 100 1 300
  echo "  the mode (300 steps, the paper's every-step beacon, the range filter; whole processes, start-up included): ${late}% overruns, $(printf %.1f "$(echo "scale=3; 100 * $loops / $due" | bc)")% of its loops due run, $(printf %.1f "$(echo "scale=2; $received / $loops" | bc)") peer states a loop, $(printf %.2f "$(echo "scale=3; $cpu / $wall" | bc)") cores, $us us per delivery"
fi

# The bare exchange raised until the machine saturates: doubling the rate (at most
# 1600 Hz) until 1% of the loops start late or fewer than 99% of those due run.
[ "$sweep" -eq 1 ] || exit 0
echo "the bare exchange of 30 processes, raised until 1% of the loops start late:"
for hz in 100 200 400 800 1600; do
  if [ "$hz" -eq 100 ]; then x="$e"; else
    x="$("$bin/dds_floor" --mode exchange --agents 30 --rate "$hz" --seconds 6 --domain "$(domain)")" ||
      { echo "bench_floor: the exchange at $hz Hz failed" >&2; exit 1; }
  fi
  l="$(field late_loops "$x")" run="$(field loops_run "$x")"
  printf '  %5d Hz: %8.0f deliveries/s, %5s cores, %5s us per delivery, %6s late, %6s of the loops due run\n' \
    "$hz" "$(field deliveries_per_s "$x")" "$(field cpu_cores "$x")" "$(field cpu_us_per_delivery "$x")" "$l" "$run"
  if [ "$(echo "${l%\%} >= 1 || ${run%\%} < 99" | bc)" -eq 1 ]; then
    echo "  so 30 processes keep up to below $hz Hz here ($(field deliveries_per_s "$x") deliveries/s at $hz Hz)"
    exit 0
  fi
done
echo "  30 processes kept up at every rate tried (1600 Hz)"
