#!/usr/bin/env bash
# sweep.py --backend slurm on a real Slurm (Debian's munge, slurmctld, slurmd), started here by
# scripts/slurm_here.sh and stopped at the end, even on failure:
#  1. a sweep of 6 points (in-process, lockstep, free-running) as job arrays gives the local
#     backend's sweep.csv: the same rows, every column the same but the wall times for the
#     in-process and lockstep points (free running is not deterministic: its rows complete);
#  2. a point that fails on a node says so: its node, its exit and the tail of its log;
#  3. Ctrl-C cancels what the sweep submitted (scancel: nothing of it left in the queue, no
#     process of it left), and the same command then submits only the points not finished.
source "$(dirname "$0")/lib.sh"
use_slurm --cpus 2
sweep() { /usr/bin/python3 "$ROOT/scripts/sweep.py" "$@"; }

# 1. Six points, both backends.
cat > "$WORK/six.yaml" <<'EOF'
title: slurm test
set: {steps: 120, team.uavs: 3, output.fire_every: 0}
axes:
  comm.loss: [0, 0.2]
modes: [inprocess, lockstep, realtime]
speed: 10
EOF
sweep "$WORK/six.yaml" --out "$WORK/local" > "$WORK/local.log" 2>&1 || { cat "$WORK/local.log"; fail "the local sweep failed"; }
sweep "$WORK/six.yaml" --out "$WORK/slurm6" --backend slurm > "$WORK/slurm6.log" 2>&1 ||
  { cat "$WORK/slurm6.log"; fail "the Slurm sweep failed"; }
grep -q "submitted 6 point(s) to Slurm" "$WORK/slurm6.log" || { cat "$WORK/slurm6.log"; fail "no submission said"; }
/usr/bin/python3 - "$WORK/local/sweep.csv" "$WORK/slurm6/sweep.csv" <<'PY' || fail "the Slurm sweep.csv differs from the local one"
import csv, sys
local, slurm = (list(csv.DictReader(open(p))) for p in sys.argv[1:])
assert [r["point"] for r in local] == [r["point"] for r in slurm], "not the same points"
for a, b in zip(local, slurm):
    assert b["status"] == "ok", b
    if a["mode"] == "realtime":
        continue
    diff = [k for k in a if k not in ("wall_time_s", "wall_s") and a[k] != b[k]]
    assert not diff, (a["point"], diff, [(a[k], b[k]) for k in diff])
print("ok: %d rows, the in-process and lockstep ones equal" % len(slurm))
PY
for p in "$WORK"/slurm6/points/*.json; do
  grep -q '"node": "wf-node0"' "$p" || fail "$(basename "$p"): no node in its record"
done
ok "6 points as Slurm arrays: the local backend's sweep.csv, each record naming its node"

# 2. A point that fails on its node.
cat > "$WORK/bad.yaml" <<'EOF'
set: {team.uavs: 3, output.fire_every: 0, fire.ros_raster: "missing.npy"}
axes:
  steps: [50]
EOF
sweep "$WORK/bad.yaml" --out "$WORK/bad" --backend slurm > "$WORK/bad.log" 2>&1; rc=$?
[ $rc -eq 1 ] || { cat "$WORK/bad.log"; fail "a failing point: exit $rc, not 1"; }
grep -qE "FAILED inprocess__steps=50__seed=1: on node wf-node0: exit [0-9]+: .*missing.npy" "$WORK/bad.log" ||
  { cat "$WORK/bad.log"; fail "the failure does not name the node, the exit and the log's tail"; }
ok "a failed point names its node, its exit and the tail of its log"

# 3. Ctrl-C cancels; the same command resumes with what is left.
cat > "$WORK/long.yaml" <<'EOF'
set: {team.uavs: 3, output.fire_every: 0}
axes:
  steps: [40, 100000]
EOF
/usr/bin/python3 "$ROOT/scripts/sweep.py" "$WORK/long.yaml" --out "$WORK/long" --backend slurm > "$WORK/long.log" 2>&1 &
sw=$!
PIDS+=($sw)
for _ in $(seq 1 300); do
  grep -q '"status": "running"' "$WORK/long/points/inprocess__steps=100000__seed=1.json" 2>/dev/null &&
    grep -q '"status": "ok"' "$WORK/long/points/inprocess__steps=40__seed=1.json" 2>/dev/null && break
  sleep 0.1
done
grep -q '"status": "running"' "$WORK/long/points/inprocess__steps=100000__seed=1.json" || { cat "$WORK/long.log"; fail "the long point never ran"; }
kill -INT $sw
wait $sw; rc=$?
[ $rc -eq 130 ] || { cat "$WORK/long.log"; fail "a sweep stopped by SIGINT exited $rc, not 130"; }
grep -q "cancelling Slurm job" "$WORK/long.log" || { cat "$WORK/long.log"; fail "no cancel said"; }
[ -z "$(squeue -h -o %i)" ] || { squeue; fail "the queue still holds the sweep's jobs"; }
pgrep -f -- "--out $WORK/long/runs/" > /dev/null && fail "a point's process outlived the cancel"
grep -q '"status": "interrupted"' "$WORK/long/points/inprocess__steps=100000__seed=1.json" ||
  fail "the cancelled point is not recorded as interrupted"
sweep "$WORK/long.yaml" --out "$WORK/long" --backend slurm > "$WORK/resume.log" 2>&1 ||
  { cat "$WORK/resume.log"; fail "the resumed sweep failed"; }
grep -q "1 finished before, 1 to run" "$WORK/resume.log" && grep -q "submitted 1 point(s)" "$WORK/resume.log" ||
  { cat "$WORK/resume.log"; fail "the resume did not submit only the unfinished point"; }
ok "Ctrl-C: scancel, nothing left in the queue or running; the resume submits only the point not finished"
