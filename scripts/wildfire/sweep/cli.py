"""Runs a parameter sweep: a grid of scenarios x seeds x modes, each point a normal run directory.

usage: scripts/sweep.py SPEC.yaml --out DIR [--jobs J] [--modes M1,M2] [--dry-run]
                        [--backend local|slurm [--partition P] [--slurm-arg ARG ...]]

The spec (see README, "Parameter sweeps"):
  title: "..."                       optional, shown in sweep.md and on the plots
  base: default                      the embedded scenario, or a scenario file (relative to the spec)
  set: {steps: 3000, ...}            scenario keys fixed for every point
  axes: {comm.loss: [0, 0.1, 0.3]}   scenario keys to vary; the grid is their product (in this order)
  variants: {network: {ideal: {}, lossy: {comm.loss: 0.3}}}
                                     axes of named sets of keys (after the axes; the csv shows the name)
  seeds: [1, 2, 3]                   the scenario seed of each replica
  modes: [inprocess, lockstep]       inprocess, lockstep, realtime, realtime-netns
  speed: 10                          realtime modes only: run_swarm.sh --speed
  figures: [mean_border_covered_frac_from_1500, min_sep_after_500_m]   what the plots show
  timeout_s: 3600                    a point running longer is stopped and recorded as failed

Writes DIR/runs/<point>/ (run directories), DIR/points/<point>.yaml (the scenario each point ran)
and .json (its command and result), DIR/logs/<point>.out|.err, DIR/sweep.csv, DIR/sweep.md,
DIR/<figure>.png, DIR/spec.yaml and DIR/sweep.json (the spec and its hash).
Exit status: 0 every point completed, 1 some point failed, 2 the spec or the command line is wrong,
130/143 stopped by SIGINT/SIGTERM. Needs Debian's python3-yaml, numpy and matplotlib.
"""
import argparse
import os
import sys
import tempfile

from wildfire.sweep.points import Scenarios, check_modes, make_points
from wildfire.sweep.progress import Reporter
from wildfire.sweep.report import rows_for, write_csv, write_markdown, write_plots
from wildfire.sweep.runner import Runner, signal_name
from wildfire.sweep.slurm import SlurmBackend, task_main
from wildfire.sweep.spec import EXIT_FAILED_POINTS, EXIT_USAGE, SpecError, load_spec
from wildfire.sweep.store import SweepDir


def parse_args(argv):
    ap = argparse.ArgumentParser(prog="sweep.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("spec", help="the sweep spec (YAML)")
    ap.add_argument("--out", required=True, help="sweep directory (created; resumed if it exists)")
    ap.add_argument("--jobs", type=int, default=None,
                    help="points at once (default 2 in-process, distributed ones alone; "
                         "never more than 2 distributed)")
    ap.add_argument("--modes", default=None,
                    help="run only these of the spec's modes (comma-separated)")
    ap.add_argument("--dry-run", action="store_true",
                    help="check the spec and every point, list what would run, and stop")
    ap.add_argument("--backend", choices=("local", "slurm"), default="local",
                    help="run the points here (default), or submit them to Slurm as a job array "
                         "(DIR on a file system the nodes share; --jobs J: at most J at once)")
    ap.add_argument("--partition", default=None, help="--backend slurm: the partition")
    ap.add_argument("--slurm-cpus", type=int, default=None, metavar="N",
                    help="--backend slurm: CPUs for each distributed point (default 2; an "
                         "in-process point takes 1)")
    ap.add_argument("--slurm-arg", action="append", default=[], metavar="ARG",
                    help="--backend slurm: one more sbatch argument (repeatable), e.g. "
                         "--slurm-arg=--mem=4G")
    a = ap.parse_args(argv)
    if a.jobs is not None and a.jobs < 1:
        raise SpecError("--jobs = %d: must be >= 1" % a.jobs)
    if a.backend != "slurm" and (a.partition is not None or a.slurm_arg
                                 or a.slurm_cpus is not None):
        raise SpecError("--partition, --slurm-cpus and --slurm-arg take effect only with "
                        "--backend slurm")
    if a.slurm_cpus is not None and a.slurm_cpus < 1:
        raise SpecError("--slurm-cpus = %d: must be >= 1" % a.slurm_cpus)
    a.slurm_cpus = a.slurm_cpus or 2
    return a


def main(argv, root):
    """The sweep of the checkout at `root` (its scripts/run_swarm.sh and build/bin)."""
    args = parse_args(argv)
    sim = os.path.join(os.environ.get("WILDFIRE_BIN") or os.path.join(root, "build", "bin"),
                       "wildfire_sim")
    spec, spec_text = load_spec(args.spec)
    modes = spec["modes"]
    if args.modes is not None:
        modes = [m for m in args.modes.split(",") if m]
        for m in modes:
            if m not in spec["modes"]:
                raise SpecError("--modes: %s is not one of the spec's modes (%s)"
                                % (m, ", ".join(spec["modes"])))
    check_modes(root, args.spec, modes, sim)
    scenarios = Scenarios(sim, spec, args.spec)
    points = make_points(spec, scenarios, spec["modes"])
    with tempfile.TemporaryDirectory(prefix="sweep_check.") as tmp:
        for p in points:
            scenarios.validate(p, tmp)
    names = [p.name for p in points]
    if len(set(names)) != len(names):
        raise SpecError("%s: two points have the same name" % args.spec)
    selected = [p for p in points if p.mode in modes]
    sweep = SweepDir(args.out)
    todo = sweep.check(selected, args.spec, resolve=scenarios.resolve)
    if args.dry_run:
        for p in selected:
            print("%s %s" % ("run " if p in todo else "done", p.name))
        print("sweep: %d points, %d to run (dry run: nothing started)" % (len(selected), len(todo)))
        return 0
    os.makedirs(sweep.out, exist_ok=True)
    sweep.lock()
    before, sha = sweep.prepare(args.spec, spec, spec_text, points)
    if before and before != sha:
        print("sweep: the spec changed since the last call in %s (sha256 %s -> %s): finished points "
              "with the same scenario are kept, the others run" % (sweep.out, before[:12], sha[:12]),
              file=sys.stderr)
    print("sweep: %d points, %d finished before, %d to run; results in %s"
          % (len(selected), len(selected) - len(todo), len(todo), sweep.out), file=sys.stderr)
    jobs = args.jobs if args.jobs is not None else 2

    def write_tables():
        rows = rows_for(sweep, spec, points)
        write_csv(sweep, spec, rows)
        write_markdown(sweep, spec, sha, rows, len(points))
        return rows

    # The tables are rewritten after every point, so even a sweep killed by SIGKILL leaves them.
    reporter = Reporter(sweep, selected, todo)
    if args.backend == "slurm":
        runner = SlurmBackend(root, sweep, sim, todo, reporter, write_tables, args,
                              spec["timeout_s"])
        runner.run()
    else:
        runner = Runner(root, sweep, sim, todo, jobs, args.jobs is not None, reporter,
                        write_tables)
        runner.run(spec["timeout_s"])
    rows = write_tables()
    failed = [r for r in rows if r["status"] != "ok" and r["mode"] in modes]
    if runner.stop_signal is not None:
        print("sweep: stopped by %s; %s and sweep.md hold the %d finished points (plots skipped); "
              "the same command resumes" % (signal_name(runner.stop_signal), sweep.path("sweep.csv"),
                                            sum(r["status"] == "ok" for r in rows)), file=sys.stderr)
        return 128 + runner.stop_signal
    plots_ok = True
    try:
        for path in write_plots(sweep, spec, rows):
            print("sweep: wrote %s" % path, file=sys.stderr)
    except Exception as e:  # the tables stand without the plots
        print("sweep: plotting failed: %s: %s" % (type(e).__name__, e), file=sys.stderr)
        plots_ok = False
    mine = [r for r in rows if r["mode"] in modes]
    print("sweep: %d/%d points completed, %d failed%s; %s" % (
        sum(r["status"] == "ok" for r in mine), len(selected), len(failed),
        "" if len(selected) == len(points) else " (--modes %s: %d of the spec's points)"
        % (",".join(modes), len(selected)), sweep.path("sweep.csv")), file=sys.stderr)
    return EXIT_FAILED_POINTS if failed or not plots_ok else 0


def run(argv, root):
    """main() with its errors as exit statuses: what scripts/sweep.py exits with."""
    if argv[:1] == ["--slurm-task"]:  # one point of a Slurm array, on a node
        return task_main(argv[1:])
    try:
        return main(argv, root)
    except SpecError as e:
        print("sweep: %s" % e, file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:  # outside the runs (checking the spec, drawing the plots)
        print("sweep: interrupted", file=sys.stderr)
        return 130
