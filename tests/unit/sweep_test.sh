#!/usr/bin/env bash
# scripts/sweep.py end to end, with short in-process runs:
#  1. bad specs are refused with one line naming the key, before any run directory exists;
#  2. a 2-point x 2-seed grid writes its rows, table and plot, and each point is a run directory
#     holding the scenario it was asked for; a heat map for a 2-axis grid;
#  3. a second call runs nothing; a spec with one more seed runs only the new points; a spec
#     that would change finished points is refused;
#  4. a point whose process is killed is a row with its error while the other completes;
#  5. SIGINT and SIGTERM stop the sweep: every point's process gone, finished rows kept;
#  6. distributed modes (against a stand-in run_swarm.sh, no DDS): one point at a time by
#     default, at most 2 with --jobs 3 and then on distinct domains in [30, 230], --speed passed
#     to realtime points, a mode run_swarm.sh --help does not list refused.
set -uo pipefail
BIN="${WILDFIRE_BIN:?}"; ROOT="${WILDFIRE_ROOT:?}"
work="$(mktemp -d /tmp/wildfire_sweep.XXXXXX)"
SWEEP_PIDS=()
cleanup() {
  local p
  for p in "${SWEEP_PIDS[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for p in "${SWEEP_PIDS[@]}"; do wait "$p" 2>/dev/null; done
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
ok() { echo "ok: $*"; }
# (Started in the background, the sweep runs as python3 itself, so that signals reach it.)
sweep() { /usr/bin/python3 "$ROOT/scripts/sweep.py" "$@"; }
# Pid of the process whose command line runs the point in run directory $1 (waits up to 30 s).
point_pid() {
  local i pid
  for i in $(seq 1 300); do
    pid=$(pgrep -f -- "--out $1( |$)" | head -1)
    [ -n "$pid" ] && { echo "$pid"; return 0; }
    sleep 0.1
  done
  return 1
}
no_process_of() {  # dir: nothing may still run with it on its command line
  local left
  left=$(pgrep -af -- "$1" | grep -v pgrep)
  [ -z "$left" ] || fail "processes outlived the sweep: $left"
}
csv_check() {  # csv python-assertions: runs the assertions with `rows` (list of dicts) defined
  /usr/bin/python3 - "$1" "$2" <<'PY' || exit 1
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
try:
    exec(sys.argv[2])
except Exception as e:
    print("FAIL: %s: %s: %s" % (sys.argv[1], type(e).__name__, e)); sys.exit(1)
PY
}

# 1. Bad specs: exit 2, one line naming the key, nothing created.
refuse() {  # spec-text expected-substring
  printf '%b' "$1" > "$work/bad.yaml"
  sweep "$work/bad.yaml" --out "$work/bad_out" > "$work/bad.out" 2> "$work/bad.err"; rc=$?
  [ $rc -eq 2 ] || fail "spec '$1': exit $rc, not 2 ($(cat "$work/bad.err"))"
  grep -qF -- "$2" "$work/bad.err" || fail "spec '$1': message does not name '$2': $(cat "$work/bad.err")"
  [ "$(wc -l < "$work/bad.err")" -eq 1 ] || fail "spec '$1': not one line: $(cat "$work/bad.err")"
  [ ! -e "$work/bad_out" ] || fail "spec '$1': created $work/bad_out"
  pgrep -f -- "$work/bad_out" > /dev/null && fail "spec '$1': started a run"
  return 0
}
refuse 'axes:\n  comm.loss: [0, 0.1]\nseedz: [1]\n' "bad.yaml: unknown key 'seedz'"
refuse 'axes:\n  comm.lss: [0, 0.1]\n' "axes.comm.lss: unknown scenario key"
refuse 'axes:\n  comm.loss: []\n' "axes.comm.loss = []: must be a non-empty list"
refuse 'axes:\n  comm.loss: [0, 1.5]\n' "axes.comm.loss = 1.5 (point inprocess__comm.loss=1.5__seed=1): must be in [0, 1]"
refuse 'set:\n  camera: {theta1_deg: 95}\n' "set.camera.theta1_deg = 95"
refuse 'modes: [inprocess, warp]\n' "modes = [inprocess, warp]: warp is not a mode"
refuse 'axes:\n  comm.loss: [0, 0.1]\nemulate: {comm.loss: network.loss}\n' "emulate.comm.loss: only realtime-netns points use it"
refuse 'axes:\n  comm.loss: [0]\nmodes: [realtime-netns]\nemulate: {comm.loss: network.los}\n' "emulate.comm.loss = network.los: unknown scenario key"
if ! bash "$ROOT/scripts/run_swarm.sh" --help | grep -q -- '--netns'; then
  refuse 'modes: [inprocess, realtime-netns]\n' "realtime-netns is not supported"
fi
ok "bad specs refused before anything ran"

# 2. A 2-point x 2-seed grid.
cat > "$work/grid.yaml" <<'EOF'
title: sweep test grid
set:
  steps: 300
  team.uavs: 4
  output.fire_every: 100
axes:
  comm.loss: [0, 0.3]
seeds: [1, 2]
figures: [mean_border_covered_frac_from_1500, msgs_dropped]
EOF
out="$work/grid"
t0=$(date +%s.%N)
sweep "$work/grid.yaml" --out "$out" --jobs 2 > "$work/grid.log" 2>&1 || { cat "$work/grid.log"; fail "grid sweep failed"; }
t_grid=$(echo "$(date +%s.%N) - $t0" | bc)
csv_check "$out/sweep.csv" '
assert len(rows) == 4, "%d rows, not 4" % len(rows)
for r in rows:
    assert r["status"] == "ok" and r["exit_status"] == "0", r
    for f in ("mean_cost", "mean_border_covered_frac", "msgs_delivered", "wall_time_s", "wall_s"):
        float(r[f])
    assert r["mean_border_covered_frac_from_1500"] == "", "a 300-step run has no coverage from 1500"
    assert r["point"] == "inprocess__comm.loss=%s__seed=%s" % (r["comm.loss"], r["seed"]), r["point"]
    assert r["run_dir"] == "runs/" + r["point"], r["run_dir"]
    dropped = int(r["msgs_dropped"])
    assert (dropped == 0) == (r["comm.loss"] == "0"), "loss %s dropped %d" % (r["comm.loss"], dropped)
assert sorted((r["comm.loss"], r["seed"]) for r in rows) == [("0", "1"), ("0", "2"), ("0.3", "1"), ("0.3", "2")]
'
for d in "$out"/runs/*/; do  # each point is a run directory of the scenario it was asked for
  name=$(basename "$d")
  for f in config.yaml metrics.csv uavs.csv events.csv summary.json fire/300.npy; do
    [ -f "$d/$f" ] || fail "$name has no $f"
  done
  "$BIN/wildfire_sim" --config "$d/config.yaml" --dump-config > "$work/dump.yaml" || fail "$name/config.yaml does not load"
  /usr/bin/python3 - "$work/dump.yaml" "$name" <<'PY' || fail "$name: config.yaml is not the point's scenario"
import re, sys
text, name = open(sys.argv[1]).read(), sys.argv[2]
loss, seed = re.match(r"inprocess__comm.loss=([0-9.]+)__seed=(\d+)", name).groups()
assert re.search(r"^seed: %s$" % seed, text, re.M), "seed"
assert re.search(r"^steps: 300$", text, re.M), "steps"
assert abs(float(re.search(r"^  loss: (\S+)$", text, re.M).group(1)) - float(loss)) < 1e-12, "loss"
PY
done
grep -q '^| inprocess | 0 | 2/2 |' "$out/sweep.md" && grep -q '^| inprocess | 0.3 | 2/2 |' "$out/sweep.md" ||
  { cat "$out/sweep.md"; fail "sweep.md has no row per point"; }
grep -q "min-max" "$out/sweep.md" || fail "sweep.md does not say what the spread is"
grep -q "^title: sweep test grid" "$out/spec.yaml" || fail "the spec is not recorded"
grep -q '"spec_sha256": "[0-9a-f]\{64\}"' "$out/sweep.json" || fail "the spec hash is not recorded"
/usr/bin/python3 - "$out" <<'PY' || fail "plots (above)"
import os, sys
import matplotlib.image as mpimg
for name in ("mean_border_covered_frac_from_1500", "msgs_dropped"):
    img = mpimg.imread(os.path.join(sys.argv[1], name + ".png"))
    assert img.ndim == 3 and img.shape[0] > 200 and img[..., :3].std() > 0.01, name + " is blank"
PY
ok "2 points x 2 seeds: rows, run directories, table and plots (${t_grid} s)"

cat > "$work/heat.yaml" <<'EOF'
set: {steps: 200, team.uavs: 4, output.fire_every: 0}
axes:
  comm.loss: [0, 0.3]
  comm.range_m: [50, 100]
figures: [msgs_delivered]
EOF
sweep "$work/heat.yaml" --out "$work/heat" > "$work/heat.log" 2>&1 || { cat "$work/heat.log"; fail "2-axis sweep failed"; }
/usr/bin/python3 -c "
import matplotlib.image as m, sys; i = m.imread(sys.argv[1]); assert i.shape[1] > 300 and i[..., :3].std() > 0.01
" "$work/heat/msgs_delivered.png" || fail "no heat map"
ok "2-axis grid: heat map"

# 3. Resume: nothing to do; one more seed runs only its points; a changed scenario is refused.
stamps() { stat -c '%n %Y.%y' "$out"/runs/*/summary.json; }
before=$(stamps)
sweep "$work/grid.yaml" --out "$out" > "$work/again.log" 2>&1 || { cat "$work/again.log"; fail "second call failed"; }
grep -q "4 finished before, 0 to run" "$work/again.log" || { cat "$work/again.log"; fail "second call did not skip"; }
grep -q "start" "$work/again.log" && fail "second call started a point"
[ "$before" = "$(stamps)" ] || fail "second call rewrote a run"
sed 's/^seeds: \[1, 2\]/seeds: [1, 2, 3]/' "$work/grid.yaml" > "$work/grid3.yaml"
sweep "$work/grid3.yaml" --out "$out" > "$work/more.log" 2>&1 || { cat "$work/more.log"; fail "extended sweep failed"; }
[ "$(grep -c 'sweep: start' "$work/more.log")" -eq 2 ] || { cat "$work/more.log"; fail "not exactly the 2 new points ran"; }
[ "$(grep 'sweep: start' "$work/more.log" | grep -vc 'seed=3$')" -eq 0 ] || fail "an old point ran again"
grep -q "spec changed" "$work/more.log" || fail "the changed spec was not reported"
csv_check "$out/sweep.csv" 'assert len(rows) == 6 and all(r["status"] == "ok" for r in rows), rows'
before=$(stamps)
sed 's/steps: 300/steps: 350/' "$work/grid3.yaml" > "$work/grid350.yaml"
sweep "$work/grid350.yaml" --out "$out" > "$work/changed.log" 2>&1; rc=$?
[ $rc -eq 2 ] || fail "a spec changing finished points: exit $rc, not 2"
grep -q "the spec changes point inprocess__comm.loss=0__seed=1, which already finished" "$work/changed.log" ||
  { cat "$work/changed.log"; fail "the refusal does not name the point"; }
[ "$before" = "$(stamps)" ] || fail "a refused spec rewrote a run"
ok "resume: second call ran nothing, a new seed ran 2 points, a changed scenario refused"

# 4. One point's process is killed: that row carries the error, the other point completes.
cat > "$work/kill.yaml" <<'EOF'
set: {team.uavs: 4, output.fire_every: 0}
axes:
  steps: [300, 200000]
EOF
out="$work/kill"
/usr/bin/python3 "$ROOT/scripts/sweep.py" "$work/kill.yaml" --out "$out" > "$work/kill.log" 2>&1 &
sp=$!; SWEEP_PIDS+=($sp)
victim=$(point_pid "$out/runs/inprocess__steps=200000__seed=1") || fail "the long point never started"
kill -KILL "$victim"
wait $sp; rc=$?
[ $rc -eq 1 ] || { cat "$work/kill.log"; fail "a sweep with a failed point exited $rc, not 1"; }
csv_check "$out/sweep.csv" '
assert len(rows) == 2, rows
by = {r["steps"]: r for r in rows}
assert by["300"]["status"] == "ok" and by["300"]["mean_cost"], by["300"]
bad = by["200000"]
assert bad["status"] == "failed" and bad["exit_status"] == "-9" and "SIGKILL" in bad["error"], bad
assert bad["logs"] == "logs/inprocess__steps=200000__seed=1.err", bad["logs"]
'
[ -f "$out/logs/inprocess__steps=200000__seed=1.err" ] || fail "the failed point has no log"
grep -q "FAILED inprocess__steps=200000__seed=1: killed by SIGKILL" "$work/kill.log" || { cat "$work/kill.log"; fail "not reported"; }
grep -q "Failed points" "$out/sweep.md" || fail "sweep.md does not list the failed point"
ok "killed point: a row with its error, the other point completed"

# 5. SIGINT, then SIGTERM on the resumed sweep: every point stopped, rows kept, non-zero exit.
cat > "$work/stop.yaml" <<'EOF'
set: {team.uavs: 4, output.fire_every: 0}
axes:
  steps: [300, 200000, 200001]
EOF
out="$work/stop"
for sig in INT TERM; do
  /usr/bin/python3 "$ROOT/scripts/sweep.py" "$work/stop.yaml" --out "$out" > "$work/stop_$sig.log" 2>&1 &
  sp=$!; SWEEP_PIDS+=($sp)
  point_pid "$out/runs/inprocess__steps=200001__seed=1" > /dev/null || fail "SIG$sig: the points never started"
  t0=$(date +%s.%N)
  kill -$sig $sp
  wait $sp; rc=$?
  took=$(echo "$(date +%s.%N) - $t0" | bc)
  [ $rc -ne 0 ] || fail "SIG$sig: the sweep exited 0"
  no_process_of "$out/runs"
  csv_check "$out/sweep.csv" '
by = {r["steps"]: r for r in rows}
assert by["300"]["status"] == "ok", by
assert by["200000"]["status"] == "interrupted" and by["200001"]["status"] == "interrupted", by
'
  # The point that ran longest was asked to stop (SIGTERM), not killed: its summary says so.
  grep -q '"completed": false' "$out/runs/inprocess__steps=200000__seed=1/summary.json" ||
    fail "SIG$sig: the running point was not stopped by SIGTERM"
  ok "SIG$sig: exit $rc after ${took} s, no process left, finished row kept"
done
grep -q "2 to run" "$work/stop_TERM.log" || fail "the resumed sweep did not rerun the interrupted points"

# 6. Distributed scheduling against a stand-in run_swarm.sh (a copy of the tree: no DDS here).
tree="$work/tree"
mkdir -p "$tree/scripts" "$tree/build/bin"
cp "$ROOT/scripts/sweep.py" "$tree/scripts/"
for b in fire_server uav_agent ground_station; do printf '#!/bin/sh\nexit 1\n' > "$tree/build/bin/$b"; chmod +x "$tree/build/bin/$b"; done
cat > "$tree/scripts/run_swarm.sh" <<'EOF'
#!/usr/bin/env bash
# Stand-in: lists --realtime and --speed (not --netns), logs its arguments, runs wildfire_sim
# and leaves a process behind (which the sweep must end).
case " $* " in *" --help "*) echo "[--domain D] [--realtime] [--speed X] [--no-plots] [--quiet]"; exit 0 ;; esac
all="$*"
while [ $# -gt 0 ]; do case "$1" in --config) c=$2; shift 2 ;; --out) o=$2; shift 2 ;; --domain) d=$2; shift 2 ;; *) shift ;; esac; done
echo "start $(date +%s.%N) $d $o" >> "$FAKE_LOG"
echo "args $o $all" >> "$FAKE_LOG"
"$WILDFIRE_BIN/wildfire_sim" --config "$c" --out "$o" --no-plots --quiet && sleep 0.5
bash -c 'sleep 60; :' "$o/leftover" < /dev/null > /dev/null 2>&1 &
rc=$?
echo "end $(date +%s.%N) $d $o" >> "$FAKE_LOG"
exit $rc
EOF
export FAKE_LOG="$work/fake.log" WILDFIRE_BIN="$BIN"
cat > "$work/dist.yaml" <<'EOF'
set: {steps: 100, team.uavs: 3, output.fire_every: 0}
seeds: [1, 2]
modes: [lockstep, realtime]
speed: 4
EOF
check_fake() {  # max-parallel
  /usr/bin/python3 - "$work/fake.log" "$1" <<'PY' || fail "distributed scheduling (above)"
import sys
ev, args = [], {}
for line in open(sys.argv[1]):
    f = line.split()
    if f[0] == "args":
        args[f[1]] = f[2:]
    else:
        ev.append((float(f[1]), f[0], int(f[2]), f[3]))
ev.sort()
running, most = {}, 0
for t, kind, dom, out in ev:
    assert 30 <= dom <= 230, "domain %d" % dom
    if kind == "start":
        assert dom not in running.values(), "domain %d used by two running points" % dom
        running[out] = dom
        most = max(most, len(running))
    else:
        del running[out]
want = int(sys.argv[2])
assert most == want, "%d points ran at once, expected %d" % (most, want)
for out, a in args.items():
    rt = "realtime__" in out
    assert ("--realtime" in a and a[a.index("--speed") + 1] == "4") if rt else ("--realtime" not in a and "--speed" not in a), (out, a)
    assert "--no-plots" in a and "--quiet" in a and "--domain" in a, a
PY
}
rm -f "$work/fake.log"
/usr/bin/python3 "$tree/scripts/sweep.py" "$work/dist.yaml" --out "$work/dist1" > "$work/dist1.log" 2>&1 ||
  { cat "$work/dist1.log"; fail "distributed sweep failed"; }
check_fake 1
no_process_of "$work/dist1/"
ok "distributed points one at a time by default, --speed to realtime points only, nothing left behind"
rm -f "$work/fake.log"
/usr/bin/python3 "$tree/scripts/sweep.py" "$work/dist.yaml" --out "$work/dist3" --jobs 3 > "$work/dist3.log" 2>&1 ||
  { cat "$work/dist3.log"; fail "distributed sweep --jobs 3 failed"; }
check_fake 2
no_process_of "$work/dist3/"
ok "--jobs 3: at most 2 distributed points at once, on distinct domains"
sed 's/modes: \[lockstep, realtime\]/modes: [lockstep, realtime-netns]/' "$work/dist.yaml" > "$work/netns.yaml"
/usr/bin/python3 "$tree/scripts/sweep.py" "$work/netns.yaml" --out "$work/netns" 2> "$work/netns.err"; rc=$?
[ $rc -eq 2 ] && grep -q "realtime-netns is not supported by this checkout (scripts/run_swarm.sh --help does not list --netns)" "$work/netns.err" &&
  [ ! -e "$work/netns" ] || { cat "$work/netns.err"; fail "an unlisted mode was not refused"; }
ok "a mode run_swarm.sh --help does not list is refused"
echo "sweep_test: all passed"
