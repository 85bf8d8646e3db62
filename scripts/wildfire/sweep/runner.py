"""Running points: process groups, distinct DDS domains, bounded parallelism, clean stops.

The process groups, the domains and the shared-memory clean-up are the supervisor's
(scripts/wildfire/supervisor.py): one rule for every script.
"""
import json
import os
import select
import shutil
import signal
import subprocess
import time

from wildfire import supervisor
from wildfire.scenario import last_line
from wildfire.sweep.store import SCENARIO_HEADER, now_text, read_json, write_atomic

# A stopped point's run_swarm.sh stops its own processes first: give it that long.
STOP_GRACE_S = 15.0


def write_record(sweep, p, fields):
    """Point p's record (points/NAME.json): what it is, and `fields` (its status, result)."""
    rec = {"name": p.name, "mode": p.mode, "params": p.params, "seed": p.seed,
           "identity": p.identity(), "steps": p.steps,
           "run_dir": os.path.relpath(sweep.run_dir(p), sweep.out),
           "logs": os.path.relpath(sweep.path("logs", p.name + ".err"), sweep.out)}
    rec.update(fields)
    write_atomic(sweep.record_path(p), json.dumps(rec, indent=2) + "\n")
    return rec


class SignalWakeup:
    """SIGINT and SIGTERM to `handler` for the block, and a wait that any signal ends at once
    (`extra`: more signals that only wake it, as SIGCHLD for a child's exit)."""

    def __init__(self, handler, extra=()):
        self.handler, self.extra = handler, extra

    def __enter__(self):
        self.wake_r, self.wake_w = os.pipe()
        os.set_blocking(self.wake_w, False)
        os.set_blocking(self.wake_r, False)
        self.old = {s: signal.signal(s, self.handler) for s in (signal.SIGINT, signal.SIGTERM)}
        for s in self.extra:
            self.old[s] = signal.signal(s, lambda *_: None)
        self.old_fd = signal.set_wakeup_fd(self.wake_w, warn_on_full_buffer=False)
        return self

    def wait(self, timeout_s):
        select.select([self.wake_r], [], [], timeout_s)
        try:
            while os.read(self.wake_r, 512):
                pass
        except BlockingIOError:
            pass

    def __exit__(self, *_):
        signal.set_wakeup_fd(self.old_fd)
        for s, h in self.old.items():
            signal.signal(s, h)
        os.close(self.wake_r)
        os.close(self.wake_w)
        return False


class Running:
    def __init__(self, point, proc, domain, started, deadline, out_f, err_f):
        self.point, self.proc, self.domain, self.started = point, proc, domain, started
        self.deadline, self.out_f, self.err_f = deadline, out_f, err_f
        self.pgid = proc.pid
        self.stop_reason = None


def signal_name(n):
    try:
        return signal.Signals(n).name
    except ValueError:
        return "signal %d" % n


def write_scenario(sweep, p):
    """The point's scenario file (points/NAME.yaml), as it runs; returns its path."""
    path = sweep.path("points", p.name + ".yaml")
    write_atomic(path, "%s%s (scripts/sweep.py)\n%s" % (SCENARIO_HEADER, p.name, p.scenario))
    return path


def point_command(root, sim, p, scenario_path, run_dir, domain=None):
    """The command that runs point p: wildfire_sim, or run_swarm.sh for a distributed mode (on
    `domain`, or one run_swarm.sh takes itself when None)."""
    if not p.distributed:
        return [sim, "--config", scenario_path, "--out", run_dir, "--no-plots", "--quiet"]
    cmd = ["bash", os.path.join(root, "scripts", "run_swarm.sh"), "--config", scenario_path,
           "--out", run_dir]
    if domain is not None:
        cmd += ["--domain", str(domain)]
    return cmd + ["--no-plots", "--quiet"] + p.mode_args()


def outcome(rc, run_dir, err_path, stop_reason=None):
    """A finished point's (status, error): from its exit status, its summary and the last line
    of its stderr."""
    try:
        with open(err_path, errors="replace") as f:
            err = last_line(f.read())
    except OSError:
        err = ""
    summary = read_json(os.path.join(run_dir, "summary.json"))
    status, error = "ok", ""
    if stop_reason:
        status, error = stop_reason
    elif rc != 0:
        status = "failed"
        error = ("exit %d" % rc) if rc > 0 else ("killed by %s" % signal_name(-rc))
    elif summary is None:
        status, error = "failed", "exit 0 but no summary.json"
    elif summary.get("completed") is False:
        status, error = "failed", "exit 0 but summary.json says completed: false"
    if status != "ok" and err:
        error += ": " + err
    return status, error


class Runner:
    def __init__(self, root, sweep, sim, todo, jobs, jobs_given, reporter, after_each):
        self.root = root
        self.sweep, self.sim, self.jobs, self.jobs_given = sweep, sim, jobs, jobs_given
        self.after_each = after_each
        self.pending = list(todo)
        self.running = []
        self.reporter = reporter
        self.stop_signal = None
        self.domain_seed = os.getpid() * 7  # where this sweep starts walking the domains

    def can_start(self, p):
        n = len(self.running)
        n_dist = sum(r.point.distributed for r in self.running)
        if self.jobs_given:
            return n < self.jobs and (not p.distributed or n_dist < min(self.jobs, 2))
        # By default a distributed point has the machine to itself (its processes fill both
        # cores); in-process points run two at a time.
        if p.distributed:
            return n == 0
        return n < self.jobs and n_dist == 0

    def free_domain(self):
        """A free automatic domain (the supervisor's rule) that no running point has."""
        return supervisor.choose_domain(seed=self.domain_seed,
                                        exclude={r.domain for r in self.running})

    def start(self, p, timeout_s):
        sweep = self.sweep
        run_dir = sweep.run_dir(p)
        if os.path.exists(run_dir):
            shutil.rmtree(run_dir)  # an earlier failed or interrupted attempt
        scenario_path = write_scenario(sweep, p)
        domain = self.free_domain() if p.distributed else None
        cmd = point_command(self.root, self.sim, p, scenario_path, run_dir, domain)
        out_f = open(sweep.path("logs", p.name + ".out"), "w")
        err_f = open(sweep.path("logs", p.name + ".err"), "w")
        shm_before = supervisor.shm_files() if p.distributed else None
        try:
            proc = supervisor.start(cmd, stdin=subprocess.DEVNULL, stdout=out_f, stderr=err_f)
        except OSError as e:  # a point that cannot start is a failed point, not a lost sweep
            out_f.close()
            err_f.close()
            rec = self.write_record(p, {"status": "failed", "exit_status": None, "command": cmd,
                                        "error": "cannot start %s: %s" % (cmd[0], e.strerror),
                                        "wall_time_s": 0.0, "finished": now_text()})
            self.reporter.finished(p, rec)
            self.after_each()
            return
        started = time.monotonic()
        r = Running(p, proc, domain, started, started + timeout_s, out_f, err_f)
        r.shm_before = shm_before
        self.running.append(r)
        self.write_record(p, {"status": "running", "pid": proc.pid, "domain": domain,
                              "command": cmd, "started": now_text()})
        self.reporter.started(p, domain)

    def write_record(self, p, fields):
        return write_record(self.sweep, p, fields)

    def finish(self, r):
        p, rc = r.point, r.proc.returncode
        wall = time.monotonic() - r.started
        r.out_f.close()
        r.err_f.close()
        self.running.remove(r)
        leftovers = supervisor.group_members(r.pgid)
        if leftovers:  # nothing of a point outlives it
            supervisor.stop_groups([r.proc], grace_s=2.0)
        if r.shm_before is not None:  # nor its Fast DDS files (run_swarm.sh removes them too)
            supervisor.clean_shm(r.shm_before)
        status, error = outcome(rc, self.sweep.run_dir(p), self.sweep.path("logs", p.name + ".err"),
                                r.stop_reason)
        if leftovers:
            error = (error + "; " if error else "") + "%d leftover processes killed" % len(leftovers)
        rec = self.write_record(p, {"status": status, "exit_status": rc, "error": error,
                                    "wall_time_s": round(wall, 3), "domain": r.domain,
                                    "finished": now_text()})
        self.reporter.finished(p, rec)
        self.after_each()

    def stop(self, runs, reason):
        """SIGTERM to every process group, up to STOP_GRACE_S to exit, then SIGKILL."""
        for r in runs:
            r.stop_reason = r.stop_reason or reason(r)
        supervisor.stop_groups([r.proc for r in runs], grace_s=STOP_GRACE_S)
        for r in list(runs):
            self.finish(r)

    def on_signal(self, signum, _frame):
        if self.stop_signal is None:
            self.stop_signal = signum

    def run(self, timeout_s):
        with SignalWakeup(self.on_signal, extra=(signal.SIGCHLD,)) as wake:
            try:
                while (self.pending or self.running) and self.stop_signal is None:
                    for r in list(self.running):
                        if r.proc.poll() is not None:
                            self.finish(r)
                    while (self.pending and self.can_start(self.pending[0])
                           and self.stop_signal is None):
                        self.start(self.pending.pop(0), timeout_s)
                    late = [r for r in self.running if time.monotonic() > r.deadline]
                    if late:
                        self.stop(late, lambda r: ("failed", "timed out after %g s" % timeout_s))
                    self.reporter.tick(self)
                    if self.running and not any(r.proc.poll() is not None for r in self.running):
                        wake.wait(0.5)
                if self.stop_signal is not None and self.running:
                    name = signal_name(self.stop_signal)
                    self.reporter.note("%s: stopping %d running point(s)" % (name, len(self.running)))
                    self.stop(self.running,
                              lambda r: ("interrupted", "stopped by the sweep's " + name))
            finally:
                self.reporter.close()

