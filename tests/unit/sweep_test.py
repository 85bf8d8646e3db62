"""scripts/sweep.py end to end, with short in-process runs (pytest; replaces sweep_test.sh):
 1. bad specs are refused with one line naming the key, before any run directory exists;
 2. a 2-point x 2-seed grid writes its rows, table and plot, and each point is a run directory
    holding the scenario it was asked for; a heat map for a 2-axis grid;
 3. a second call runs nothing; a spec with one more seed runs only the new points; a spec
    that would change finished points is refused;
 4. a point whose process is killed is a row with its error while the other completes;
 5. SIGINT and SIGTERM stop the sweep: every point's process gone, finished rows kept;
 6. distributed modes (against a stand-in run_swarm.sh, no DDS): one point at a time by
    default, at most 2 with --jobs 3 and then on distinct domains of the supervisor's automatic
    range, --speed passed to realtime points, a mode run_swarm.sh --help does not list refused.
"""
import csv
import hashlib
import json
import os
import re
import shutil
import signal
import stat
import subprocess
import time

import pytest
import yaml

from conftest import BIN, ROOT, processes_with
from wildfire import supervisor

PY = "/usr/bin/python3"
SWEEP = os.path.join(ROOT, "scripts", "sweep.py")


def sweep(*args, script=SWEEP, env=None, timeout=150):
    """Runs a sweep to its end: (exit status, stdout, stderr)."""
    p = subprocess.run([PY, script] + list(args), stdin=subprocess.DEVNULL, capture_output=True,
                       text=True, timeout=timeout, env=env)
    return p.returncode, p.stdout, p.stderr


def sweep_bg(*args, log):
    """Starts a sweep in the background (as python3 itself, so that signals reach it)."""
    f = open(log, "w")
    p = subprocess.Popen([PY, SWEEP] + list(args), stdin=subprocess.DEVNULL, stdout=f,
                         stderr=subprocess.STDOUT)
    f.close()
    return p


def point_pid(run_dir, timeout_s=30.0):
    """Pid of the process whose command line runs the point in run_dir (waits up to 30 s)."""
    pattern = re.compile(r"--out %s( |$)" % re.escape(run_dir))
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        for pid, cmd in processes_with(run_dir):
            if pattern.search(cmd):
                return pid
        time.sleep(0.1)
    pytest.fail("no process runs %s after %g s" % (run_dir, timeout_s))


def wait_running(run_dir, timeout_s=30.0):
    """Waits until the point in run_dir has recorded a step (its metrics.csv has a row)."""
    path = os.path.join(run_dir, "metrics.csv")
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if os.path.isfile(path) and read(path).count("\n") >= 2:
            return
        time.sleep(0.05)
    pytest.fail("%s has no recorded step after %g s" % (run_dir, timeout_s))


def no_process_of(text):
    left = processes_with(text)
    assert not left, "processes outlived the sweep: %s" % left


def rows_of(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def write(path, text):
    with open(path, "w") as f:
        f.write(text)
    return path


def read(path):
    with open(path) as f:
        return f.read()


def finish(p, timeout=120):
    try:
        return p.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        p.kill()
        p.wait()
        pytest.fail("the sweep did not end in %d s" % timeout)


# ---------------------------------------------------------------------------------------------
# 1. Bad specs: exit 2, one line naming the key, nothing created.

BAD_SPECS = [
    ("axes:\n  comm.loss: [0, 0.1]\nseedz: [1]\n", "bad.yaml: unknown key 'seedz'"),
    ("axes:\n  comm.lss: [0, 0.1]\n", "axes.comm.lss: unknown scenario key"),
    ("axes:\n  comm.loss: []\n", "axes.comm.loss = []: must be a non-empty list"),
    ("axes:\n  comm.loss: [0, 1.5]\n",
     "axes.comm.loss = 1.5 (point inprocess__comm.loss=1.5__seed=1): must be in [0, 1]"),
    ("set:\n  camera: {theta1_deg: 95}\n", "set.camera.theta1_deg = 95"),
    ("modes: [inprocess, warp]\n", "modes = [inprocess, warp]: warp is not a mode"),
    ("axes:\n  comm.loss: [0, 0.1]\nemulate: {comm.loss: network.loss}\n",
     "emulate.comm.loss: only realtime-netns points use it"),
    ("axes:\n  comm.loss: [0]\nmodes: [realtime-netns]\nemulate: {comm.loss: network.los}\n",
     "emulate.comm.loss = network.los: unknown scenario key"),
    ("variants:\n  net: {lossy: {comm.lss: 0.3}}\n", "variants.net.lossy.comm.lss: unknown scenario key"),
    ("axes:\n  comm.loss: [0]\nvariants:\n  net: {lossy: {comm.loss: 0.3}}\n",
     "variants.net.lossy.comm.loss: is also an axis"),
    ("variants:\n  net: {bad: {comm.loss: 1.5}}\n",
     "variants.net.bad.comm.loss = 1.5 (point inprocess__net=bad__seed=1): must be in [0, 1]"),
    ("variants:\n  net: []\n", "variants.net = []: must be a non-empty map"),
    ("variants:\n  a: {x: {comm.loss: 0.1}}\n  b: {y: {comm.loss: 0.2}}\n",
     "variants.b.y.comm.loss: is also set by variants.a"),
]


def run_swarm_lists_netns():
    p = subprocess.run(["bash", os.path.join(ROOT, "scripts", "run_swarm.sh"), "--help"],
                       capture_output=True, text=True, timeout=30)
    return "--netns" in p.stdout


def refuse(work, spec, expected):
    out = os.path.join(work, "bad_out")
    rc, _, err = sweep(write(os.path.join(work, "bad.yaml"), spec), "--out", out)
    assert rc == 2, "spec %r: exit %d, not 2 (%s)" % (spec, rc, err)
    assert expected in err, "spec %r: message does not name %r: %s" % (spec, expected, err)
    assert err.count("\n") == 1 and err.endswith("\n"), "spec %r: not one line: %s" % (spec, err)
    assert not os.path.exists(out), "spec %r: created %s" % (spec, out)
    assert not processes_with(out), "spec %r: started a run" % spec


@pytest.mark.parametrize("spec,expected", BAD_SPECS)
def test_bad_spec_refused_before_anything_ran(work, spec, expected):
    refuse(work, spec, expected)


def test_a_beacon_period_runs_in_every_mode(work):
    """comm.beacon_period_s was free running's alone; lockstep and in process run it too."""
    spec = "axes:\n  comm.beacon_period_s: [0, 0.5]\nmodes: [%s]\n"
    for mode in ("inprocess", "lockstep", "realtime"):
        rc, so, se = sweep(write(os.path.join(work, mode + ".yaml"), spec % mode), "--out",
                           os.path.join(work, mode + "_out"), "--dry-run")
        assert rc == 0 and "2 points, 2 to run" in so + se, (mode, so + se)


def test_mode_the_checkout_lacks_refused(work):
    if run_swarm_lists_netns():
        pytest.skip("run_swarm.sh --help lists --netns")
    refuse(work, "modes: [inprocess, realtime-netns]\n", "realtime-netns is not supported")


# ---------------------------------------------------------------------------------------------
# 2. A 2-point x 2-seed grid.

GRID = """title: sweep test grid
set:
  steps: 300
  team.uavs: 4
  output.fire_every: 100
axes:
  comm.loss: [0, 0.3]
seeds: [1, 2]
figures: [mean_border_covered_frac_from_1500, msgs_dropped]
"""


@pytest.fixture(scope="module")
def grid(work):
    """The grid swept once: (spec path, sweep directory)."""
    spec = write(os.path.join(work, "grid.yaml"), GRID)
    out = os.path.join(work, "grid")
    t0 = time.monotonic()
    rc, so, se = sweep(spec, "--out", out, "--jobs", "2")
    assert rc == 0, "grid sweep failed: %s%s" % (so, se)
    print("grid: %.1f s" % (time.monotonic() - t0))
    return spec, out


def test_grid_rows(grid):
    _, out = grid
    rows = rows_of(os.path.join(out, "sweep.csv"))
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
    assert sorted((r["comm.loss"], r["seed"]) for r in rows) == [
        ("0", "1"), ("0", "2"), ("0.3", "1"), ("0.3", "2")]


def test_grid_points_are_run_directories_of_their_scenario(grid):
    _, out = grid
    names = sorted(os.listdir(os.path.join(out, "runs")))
    assert len(names) == 4, names
    for name in names:
        d = os.path.join(out, "runs", name)
        for f in ("config.yaml", "metrics.csv", "uavs.csv", "events.csv", "summary.json",
                  "fire/300.npy"):
            assert os.path.isfile(os.path.join(d, f)), "%s has no %s" % (name, f)
        p = subprocess.run([os.path.join(BIN, "wildfire_sim"), "--config",
                            os.path.join(d, "config.yaml"), "--dump-config"],
                           capture_output=True, text=True, timeout=30)
        assert p.returncode == 0, "%s/config.yaml does not load: %s" % (name, p.stderr)
        dump = yaml.safe_load(p.stdout)
        loss, seed = re.match(r"inprocess__comm.loss=([0-9.]+)__seed=(\d+)", name).groups()
        assert dump["seed"] == int(seed), "seed"
        assert dump["steps"] == 300, "steps"
        assert abs(float(dump["comm"]["loss"]) - float(loss)) < 1e-12, "loss"


def test_grid_table_spec_and_plots(grid):
    _, out = grid
    md = read(os.path.join(out, "sweep.md"))
    assert re.search(r"^\| inprocess \| 0 \| 2/2 \|", md, re.M), md
    assert re.search(r"^\| inprocess \| 0\.3 \| 2/2 \|", md, re.M), md
    assert "min-max" in md, "sweep.md does not say what the spread is"
    assert re.search(r"^title: sweep test grid", read(os.path.join(out, "spec.yaml")), re.M), \
        "the spec is not recorded"
    assert re.search(r'"spec_sha256": "[0-9a-f]{64}"', read(os.path.join(out, "sweep.json"))), \
        "the spec hash is not recorded"
    import matplotlib.image as mpimg
    for name in ("mean_border_covered_frac_from_1500", "msgs_dropped"):
        img = mpimg.imread(os.path.join(out, name + ".png"))
        assert img.ndim == 3 and img.shape[0] > 200 and img[..., :3].std() > 0.01, name + " is blank"


def test_two_axes_give_a_heat_map(work):
    spec = write(os.path.join(work, "heat.yaml"), """set: {steps: 200, team.uavs: 4, output.fire_every: 0}
axes:
  comm.loss: [0, 0.3]
  comm.range_m: [50, 100]
figures: [msgs_delivered]
""")
    rc, so, se = sweep(spec, "--out", os.path.join(work, "heat"))
    assert rc == 0, "2-axis sweep failed: %s%s" % (so, se)
    import matplotlib.image as mpimg
    img = mpimg.imread(os.path.join(work, "heat", "msgs_delivered.png"))
    assert img.shape[1] > 300 and img[..., :3].std() > 0.01, "no heat map"


def test_variant_axis_sets_its_named_keys(work):
    spec = write(os.path.join(work, "variants.yaml"), """set: {steps: 200, team.uavs: 4, output.fire_every: 0}
axes:
  comm.range_m: [100]
variants:
  network:
    ideal: {}
    lossy: {comm.loss: 0.3}
    cut: {network.partitions: [{from_s: 5, until_s: 15, groups: [[0, 1], [2, 3]]}]}
""")
    out = os.path.join(work, "variants")
    rc, so, se = sweep(spec, "--out", out)
    assert rc == 0, "variant sweep failed: %s%s" % (so, se)
    rows = {r["network"]: r for r in rows_of(os.path.join(out, "sweep.csv"))}
    assert sorted(rows) == ["cut", "ideal", "lossy"], rows
    for name, r in rows.items():
        assert r["point"] == "inprocess__comm.range_m=100__network=%s__seed=1" % name, r["point"]
        dump = yaml.safe_load(read(os.path.join(out, "points", r["point"] + ".yaml")))
        assert dump["comm"]["loss"] == (0.3 if name == "lossy" else 0.0), (name, dump["comm"])
        assert bool(dump["network"]["partitions"]) == (name == "cut"), (name, dump["network"])
        # A partition's cut and a loss are dropped states; the ideal network drops none.
        assert (int(r["msgs_dropped"]) == 0) == (name == "ideal"), (name, r["msgs_dropped"])
        assert float(r["msgs_delivered_per_uav_s"]) > 0, r


# ---------------------------------------------------------------------------------------------
# 3. Resume: nothing to do; one more seed runs only its points; a changed scenario is refused.


def stamps(out):
    runs = os.path.join(out, "runs")
    return sorted((n, os.stat(os.path.join(runs, n, "summary.json")).st_mtime_ns)
                  for n in os.listdir(runs))


def test_resume(work, grid):
    spec, out = grid
    before = stamps(out)
    rc, so, se = sweep(spec, "--out", out)
    log = so + se
    assert rc == 0, "second call failed: %s" % log
    assert "4 finished before, 0 to run" in log, "second call did not skip: %s" % log
    assert "start" not in log, "second call started a point: %s" % log
    assert before == stamps(out), "second call rewrote a run"

    spec3 = write(os.path.join(work, "grid3.yaml"),
                  read(spec).replace("seeds: [1, 2]", "seeds: [1, 2, 3]"))
    rc, so, se = sweep(spec3, "--out", out)
    log = so + se
    assert rc == 0, "extended sweep failed: %s" % log
    started = [line for line in log.splitlines() if "sweep: start" in line]
    assert len(started) == 2, "not exactly the 2 new points ran: %s" % log
    assert all(line.endswith("seed=3") for line in started), "an old point ran again: %s" % started
    assert "spec changed" in log, "the changed spec was not reported: %s" % log
    rows = rows_of(os.path.join(out, "sweep.csv"))
    assert len(rows) == 6 and all(r["status"] == "ok" for r in rows), rows

    before = stamps(out)
    spec350 = write(os.path.join(work, "grid350.yaml"),
                    read(spec3).replace("steps: 300", "steps: 350"))
    rc, so, se = sweep(spec350, "--out", out)
    assert rc == 2, "a spec changing finished points: exit %d, not 2" % rc
    assert ("the spec changes point inprocess__comm.loss=0__seed=1, which already finished"
            in so + se), "the refusal does not name the point: %s" % (so + se)
    assert before == stamps(out), "a refused spec rewrote a run"


def test_resume_a_point_written_in_the_old_text_form(work):
    """Before the program wrote the points' files, a value was written as the spec gave it (an
    int 0 for comm.loss, where the dump writes 0.0): such a finished point is the same point,
    and is kept; one whose old file resolves to another scenario is still refused."""
    spec = write(os.path.join(work, "old.yaml"), """set: {steps: 40, team.uavs: 3, output.fire_every: 0}
axes:
  comm.loss: [0]
""")
    out = os.path.join(work, "old")
    rc, so, se = sweep(spec, "--out", out)
    assert rc == 0, so + se
    name = "inprocess__comm.loss=0__seed=1"
    path = os.path.join(out, "points", name + ".yaml")
    record = os.path.join(out, "points", name + ".json")
    header, _, body = read(path).partition("\n")
    comm = body.index("\ncomm:\n")
    assert body[comm:].index("  loss: 0.0\n") > 0, "the dump writes comm.loss as 0.0"
    for old_loss, kept in (("0", True), ("0.1", False)):
        old = body[:comm] + body[comm:].replace("  loss: 0.0\n", "  loss: %s\n" % old_loss, 1)
        write(path, header + "\n" + old)
        rec = json.loads(read(record))
        rec["identity"] = hashlib.sha256(("inprocess\n\n" + old).encode()).hexdigest()
        write(record, json.dumps(rec))
        before = stamps(out)
        rc, so, se = sweep(spec, "--out", out)
        if kept:
            assert rc == 0 and "1 finished before, 0 to run" in so + se, so + se
            assert before == stamps(out), "the point ran again"
            assert json.loads(read(record))["identity"] == hashlib.sha256(
                ("inprocess\n\n" + body).encode()).hexdigest(), "the record kept the old identity"
        else:
            assert rc == 2 and "the spec changes point %s" % name in so + se, so + se


# ---------------------------------------------------------------------------------------------
# 4. One point's process is killed: that row carries the error, the other point completes.


def test_killed_point_is_a_failed_row(work):
    spec = write(os.path.join(work, "kill.yaml"), """set: {team.uavs: 4, output.fire_every: 0}
axes:
  steps: [300, 200000]
""")
    out = os.path.join(work, "kill")
    log = os.path.join(work, "kill.log")
    p = sweep_bg(spec, "--out", out, log=log)
    try:
        victim = point_pid(os.path.join(out, "runs", "inprocess__steps=200000__seed=1"))
        os.kill(victim, signal.SIGKILL)
        rc = finish(p)
    finally:
        if p.poll() is None:
            p.terminate()
            p.wait(timeout=60)
    assert rc == 1, "a sweep with a failed point exited %d, not 1: %s" % (rc, read(log))
    rows = rows_of(os.path.join(out, "sweep.csv"))
    assert len(rows) == 2, rows
    by = {r["steps"]: r for r in rows}
    assert by["300"]["status"] == "ok" and by["300"]["mean_cost"], by["300"]
    bad = by["200000"]
    assert bad["status"] == "failed" and bad["exit_status"] == "-9" and "SIGKILL" in bad["error"], bad
    assert bad["logs"] == "logs/inprocess__steps=200000__seed=1.err", bad["logs"]
    assert os.path.isfile(os.path.join(out, "logs", "inprocess__steps=200000__seed=1.err")), \
        "the failed point has no log"
    assert "FAILED inprocess__steps=200000__seed=1: killed by SIGKILL" in read(log), read(log)
    assert "Failed points" in read(os.path.join(out, "sweep.md")), "sweep.md does not list it"


# ---------------------------------------------------------------------------------------------
# 5. SIGINT, then SIGTERM on the resumed sweep: every point stopped, rows kept, non-zero exit.


def test_sigint_then_sigterm_stop_every_point(work):
    spec = write(os.path.join(work, "stop.yaml"), """set: {team.uavs: 4, output.fire_every: 0}
axes:
  steps: [300, 200000, 200001]
""")
    out = os.path.join(work, "stop")
    for sig in (signal.SIGINT, signal.SIGTERM):
        log = os.path.join(work, "stop_%s.log" % sig.name)
        p = sweep_bg(spec, "--out", out, log=log)
        try:
            point_pid(os.path.join(out, "runs", "inprocess__steps=200001__seed=1"))
            # On the resumed sweep both long points start together: the signal must find the
            # one that ran longest inside its run, not still loading (its summary is asserted).
            wait_running(os.path.join(out, "runs", "inprocess__steps=200000__seed=1"))
            t0 = time.monotonic()
            p.send_signal(sig)
            rc = finish(p)
        finally:
            if p.poll() is None:
                p.kill()
                p.wait()
        took = time.monotonic() - t0
        assert rc != 0, "%s: the sweep exited 0" % sig.name
        no_process_of(os.path.join(out, "runs"))
        by = {r["steps"]: r for r in rows_of(os.path.join(out, "sweep.csv"))}
        assert by["300"]["status"] == "ok", by
        assert by["200000"]["status"] == "interrupted" and by["200001"]["status"] == "interrupted", by
        # The point that ran longest was asked to stop (SIGTERM), not killed: its summary says so.
        assert '"completed": false' in read(os.path.join(
            out, "runs", "inprocess__steps=200000__seed=1", "summary.json")), \
            "%s: the running point was not stopped by SIGTERM" % sig.name
        print("%s: exit %d after %.1f s, no process left, finished row kept" % (sig.name, rc, took))
    assert "2 to run" in read(os.path.join(work, "stop_SIGTERM.log")), \
        "the resumed sweep did not rerun the interrupted points"


# ---------------------------------------------------------------------------------------------
# 6. Distributed scheduling against a stand-in run_swarm.sh (a copy of the tree: no DDS here).

STAND_IN = r"""#!/usr/bin/env bash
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
"""

DIST = """set: {steps: 100, team.uavs: 3, output.fire_every: 0}
seeds: [1, 2]
modes: [lockstep, realtime]
speed: 4
"""


@pytest.fixture(scope="module")
def tree(work):
    """A copy of the sweep's scripts with a stand-in run_swarm.sh and stand-in DDS programs."""
    t = os.path.join(work, "tree")
    os.makedirs(os.path.join(t, "build", "bin"))
    shutil.copytree(os.path.join(ROOT, "scripts"), os.path.join(t, "scripts"),
                    ignore=shutil.ignore_patterns("__pycache__", "run_swarm.sh"))
    for b in ("fire_server", "uav_agent", "ground_station"):
        path = write(os.path.join(t, "build", "bin", b), "#!/bin/sh\nexit 1\n")
        os.chmod(path, os.stat(path).st_mode | stat.S_IXUSR)
    path = write(os.path.join(t, "scripts", "run_swarm.sh"), STAND_IN)
    os.chmod(path, os.stat(path).st_mode | stat.S_IXUSR)
    return t


def check_fake(fake_log, want):
    ev, args = [], {}
    for line in read(fake_log).splitlines():
        f = line.split()
        if f[0] == "args":
            args[f[1]] = f[2:]
        else:
            ev.append((float(f[1]), f[0], int(f[2]), f[3]))
    ev.sort()
    lo, hi = supervisor.AUTO_DOMAINS
    running, most = {}, 0
    for _, kind, dom, out in ev:
        assert lo <= dom <= hi, "domain %d not in [%d, %d]" % (dom, lo, hi)
        if kind == "start":
            assert dom not in running.values(), "domain %d used by two running points" % dom
            running[out] = dom
            most = max(most, len(running))
        else:
            del running[out]
    assert most == want, "%d points ran at once, expected %d" % (most, want)
    for out, a in args.items():
        if "realtime__" in out:
            assert "--realtime" in a and a[a.index("--speed") + 1] == "4", (out, a)
        else:
            assert "--realtime" not in a and "--speed" not in a, (out, a)
        assert "--no-plots" in a and "--quiet" in a and "--domain" in a, a


@pytest.mark.parametrize("jobs,most", [(None, 1), (3, 2)])
def test_distributed_scheduling(work, tree, jobs, most):
    fake_log = os.path.join(work, "fake_%s.log" % jobs)
    out = os.path.join(work, "dist_%s" % jobs)
    env = dict(os.environ, FAKE_LOG=fake_log, WILDFIRE_BIN=BIN)
    extra = [] if jobs is None else ["--jobs", str(jobs)]
    rc, so, se = sweep(write(os.path.join(work, "dist.yaml"), DIST), "--out", out, *extra,
                       script=os.path.join(tree, "scripts", "sweep.py"), env=env)
    assert rc == 0, "distributed sweep %s failed: %s%s" % (extra, so, se)
    check_fake(fake_log, most)
    no_process_of(out + "/")


def test_mode_run_swarm_does_not_list_refused(work, tree):
    spec = write(os.path.join(work, "netns.yaml"),
                 DIST.replace("modes: [lockstep, realtime]", "modes: [lockstep, realtime-netns]"))
    out = os.path.join(work, "netns")
    rc, _, err = sweep(spec, "--out", out, script=os.path.join(tree, "scripts", "sweep.py"),
                       env=dict(os.environ, WILDFIRE_BIN=BIN))
    assert rc == 2 and ("realtime-netns is not supported by this checkout (scripts/run_swarm.sh "
                        "--help does not list --netns)" in err) and not os.path.exists(out), err
