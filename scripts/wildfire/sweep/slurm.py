"""The Slurm backend (scripts/sweep.py --backend slurm): a sweep's points as job arrays.

The sweep directory is on a file system that every node shares (as on every cluster). The
submitting process writes each point's scenario and record as the local backend does, one line
per point in DIR/slurm/tasks-<stamp>.jsonl (its name and command), and submits the points as
one array (several when the cluster's MaxArraySize is smaller): task i runs line i
(`sweep.py --slurm-task`, below), in a process group of its own, and writes the point's record
itself, with the node it ran on. The submitting process follows the queue (one squeue call every
POLL_S: no polling storm on the controller) and the records, draws the same progress line as
the local backend, and writes the same tables and figures. Ctrl-C (or SIGTERM) cancels what it
submitted (scancel) and records the points that did not finish as interrupted; the same command
then submits only the points without a complete run directory. A point still queued or running
from an earlier call is not submitted twice.

A task's final state is its record; the controller's own word (sacct where the cluster keeps
accounting, else scontrol, which remembers a finished job for MinJobAge) is read only for a task
that ended without one (a node lost, a task killed before it could write).
"""
import json
import math
import os
import signal
import socket
import subprocess
import sys
import time

from wildfire import supervisor
from wildfire.sweep.runner import (SignalWakeup, outcome, point_command, signal_name, write_record,
                                   write_scenario)
from wildfire.sweep.spec import SpecError
from wildfire.sweep.store import now_text, read_json, write_atomic

POLL_S = 5.0
GRACE_POLLS = 3  # a task gone from the queue: this many polls for its record to appear
CANCEL_WAIT_S = 60.0
FINAL = ("ok", "failed", "interrupted")
ACTIVE = ("PENDING", "CONFIGURING", "RUNNING", "COMPLETING", "SUSPENDED", "REQUEUED",
          "RESIZING", "SIGNALING", "STAGE_OUT")


def slurm(args, timeout_s=60):
    """A Slurm command: (exit status, stdout, stderr); a missing command is a SpecError."""
    try:
        p = subprocess.run(args, stdin=subprocess.DEVNULL, capture_output=True, text=True,
                           timeout=timeout_s)
    except FileNotFoundError:
        raise SpecError("--backend slurm: %s not found (Debian: slurm-client; on a cluster, "
                        "load its Slurm module)" % args[0])
    except subprocess.TimeoutExpired:
        return 124, "", "%s did not answer in %g s" % (args[0], timeout_s)
    return p.returncode, p.stdout, p.stderr


def max_array_size():
    rc, out, _ = slurm(["scontrol", "show", "config"])
    for line in out.splitlines() if rc == 0 else ():
        if line.split("=")[0].strip() == "MaxArraySize":
            try:
                return max(1, int(line.split("=", 1)[1]) - 1)  # indices run to MaxArraySize - 1
            except ValueError:
                break
    return 1000


def queue(jobs):
    """{(job, index): (state, node)} of the array tasks of `jobs` still in the queue, or None
    when squeue failed (the controller did not answer: try again later)."""
    if not jobs:
        return {}
    rc, out, _ = slurm(["squeue", "-h", "-r", "-j", ",".join(jobs), "-o", "%F|%K|%T|%N"])
    if rc != 0:
        return None
    tasks = {}
    for line in out.splitlines():
        f = line.strip().split("|")
        if len(f) == 4 and f[1].isdigit():
            tasks[(f[0], int(f[1]))] = (f[2], f[3])
    return tasks


def final_state(job, index):
    """What the controller says of a task that left the queue: sacct, else scontrol."""
    task = "%s_%d" % (job, index)
    rc, out, _ = slurm(["sacct", "-n", "-P", "-X", "-j", task, "-o", "State,ExitCode,NodeList"])
    if rc == 0 and out.strip():
        state, code, node = (out.strip().splitlines()[0].split("|") + ["", "", ""])[:3]
        return "state %s, exit %s, node %s" % (state, code, node)
    rc, out, _ = slurm(["scontrol", "-o", "show", "job", task])
    if rc == 0 and out.strip():
        fields = dict(kv.split("=", 1) for kv in out.split() if "=" in kv)
        return "state %s, exit %s, node %s" % (fields.get("JobState", "?"),
                                               fields.get("ExitCode", "?"),
                                               fields.get("NodeList", "?"))
    return "the controller no longer knows it"


class View:
    """What the progress line needs of a backend: the running points, the queued count."""

    def __init__(self, jobs):
        self.running, self.pending, self.jobs, self.jobs_given = [], [], jobs, True


class Started:
    def __init__(self, point, started):
        self.point, self.started = point, started


class SlurmBackend:
    def __init__(self, root, sweep, sim, todo, reporter, after_each, args, timeout_s):
        self.root, self.sweep, self.sim, self.todo = root, sweep, sim, list(todo)
        self.reporter, self.after_each, self.timeout_s = reporter, after_each, timeout_s
        self.partition, self.extra, self.throttle = args.partition, args.slurm_arg, args.jobs
        self.cpus = args.slurm_cpus
        self.jobs = []  # the array jobs submitted
        self.where = {}  # (job, index) -> point
        self.stop_signal = None
        self.seen_final = set()
        self.first_seen = {}  # point name -> monotonic time its task was first seen running

    # -- submitting ---------------------------------------------------------------------------

    def refuse_twice(self):
        """A point an earlier call submitted and the queue still holds is not submitted again."""
        earlier = {}
        for p in self.todo:
            rec = self.sweep.record(p) or {}
            if rec.get("status") in ("submitted", "running") and rec.get("slurm_job"):
                earlier[rec["slurm_job"].split("_")[0]] = p
        live = queue(sorted(earlier)) if earlier else {}
        for (job, _), (state, _) in (live or {}).items():
            if state in ACTIVE and job in earlier:
                raise SpecError("%s: point %s is still in the Slurm queue (job %s) from an earlier "
                                "call: wait for it, or scancel %s" % (self.sweep.out, earlier[job].name,
                                                                      job, job))

    def sbatch_args(self, count, offset, tasks_file, cpus):
        minutes = int(math.ceil(self.timeout_s / 60.0)) + 2  # the task's own timeout comes first
        array = "0-%d" % (count - 1) + ("%%%d" % self.throttle if self.throttle else "")
        args = ["sbatch", "--parsable", "--array=" + array,
                "--job-name=sweep-" + os.path.basename(self.sweep.out.rstrip("/")),
                "--output=" + self.sweep.path("logs", "slurm-%A_%a.txt"), "--time=%d" % minutes,
                "--cpus-per-task=%d" % cpus]
        if self.partition:
            args.append("--partition=" + self.partition)
        args += list(self.extra or [])
        return args + ["--wrap", " ".join(shell_quote(a) for a in [
            "/usr/bin/python3", os.path.join(self.root, "scripts", "sweep.py"), "--slurm-task",
            self.sweep.out, tasks_file, str(offset)])]

    def submit(self):
        self.refuse_twice()
        self.todo.sort(key=lambda p: p.distributed)  # in-process first: consecutive lines
        os.makedirs(self.sweep.path("slurm"), exist_ok=True)
        stamp = time.strftime("%Y%m%d-%H%M%S") + "-%d" % os.getpid()
        tasks_file = self.sweep.path("slurm", "tasks-%s.jsonl" % stamp)
        lines = []
        for p in self.todo:
            scenario = write_scenario(self.sweep, p)
            cmd = point_command(self.root, self.sim, p, scenario, self.sweep.run_dir(p))
            lines.append(json.dumps({"name": p.name, "command": cmd, "timeout_s": self.timeout_s,
                                     "distributed": p.distributed}) + "\n")
        write_atomic(tasks_file, "".join(lines))
        size = max_array_size()
        # One array for the in-process points (a core each), one for the distributed ones (a
        # team's processes: --slurm-cpus each), each cut at the cluster's MaxArraySize.
        kinds = [[i for i, p in enumerate(self.todo) if p.distributed == d] for d in (False, True)]
        for kind, cpus in zip(kinds, (1, self.cpus)):
            for start in range(0, len(kind), size):
                self.submit_chunk(kind[start:start + size], tasks_file, lines, cpus)
        self.reporter.note("submitted %d point(s) to Slurm as job%s %s" % (
            len(self.todo), "s" if len(self.jobs) > 1 else "", ", ".join(self.jobs)))

    def submit_chunk(self, indices, tasks_file, lines, cpus):
        """Lines indices[0].. of the tasks file (consecutive: the points are grouped by kind
        in the file too) as one array."""
        offset = indices[0]
        chunk = [self.todo[i] for i in indices]
        rc, out, err = slurm(self.sbatch_args(len(chunk), offset, tasks_file, cpus))
        job = out.strip().split(";")[0]
        if rc != 0 or not job.isdigit():
            self.cancel()
            raise SpecError("--backend slurm: sbatch refused the array: %s"
                            % ((err or out).strip() or "exit %d" % rc))
        self.jobs.append(job)
        for i, p in enumerate(chunk):
            self.where[(job, i)] = p
            write_record(self.sweep, p, {"status": "submitted", "slurm_job": "%s_%d" % (job, i),
                                         "command": json.loads(lines[offset + i])["command"],
                                         "submitted": now_text()})

    # -- following ----------------------------------------------------------------------------

    def cancel(self):
        if self.jobs:
            slurm(["scancel"] + self.jobs)

    def on_signal(self, signum, _frame):
        if self.stop_signal is None:
            self.stop_signal = signum

    def collect(self, tasks, view):
        """Reports the points that reached a final record; fills the view from the queue."""
        view.running, view.pending = [], []
        for key, p in self.where.items():
            rec = self.sweep.record(p) or {}
            if rec.get("status") in FINAL and rec.get("identity") == p.identity():
                if p.name not in self.seen_final:
                    self.seen_final.add(p.name)
                    self.reporter.finished(p, rec)
                    self.after_each()
                continue
            state, node = (tasks or {}).get(key, ("", ""))
            if state == "RUNNING":
                if p.name not in self.first_seen:
                    self.first_seen[p.name] = time.monotonic()
                    self.reporter.started(p, node=node)
                view.running.append(Started(p, self.first_seen[p.name]))
            elif state in ACTIVE:
                view.pending.append(p)

    def orphans(self, tasks, absent):
        """Points whose task left the queue without a final record: after GRACE_POLLS polls,
        recorded as failed with what the controller says of the task."""
        for key, p in self.where.items():
            if p.name in self.seen_final or key in tasks:
                absent.pop(p.name, None)
                continue
            absent[p.name] = absent.get(p.name, 0) + 1
            if absent[p.name] > GRACE_POLLS:
                rec = self.sweep.record(p) or {}
                node = rec.get("node", "")
                write_record(self.sweep, p, dict(rec, status="failed", exit_status=None,
                                                 error="the Slurm task %s_%d ended without a result "
                                                 "(%s)%s" % (key[0], key[1], final_state(*key),
                                                             " on node " + node if node else ""),
                                                 finished=now_text()))

    def run(self):
        view = View(self.throttle or len(self.todo))
        absent = {}
        with SignalWakeup(self.on_signal) as wake:
            try:
                self.submit()
                while self.stop_signal is None and len(self.seen_final) < len(self.where):
                    tasks = queue(self.jobs)
                    if tasks is not None:
                        self.collect(tasks, view)
                        self.orphans(tasks, absent)
                        self.collect(tasks, view)
                    self.reporter.tick(view, force=True)
                    if len(self.seen_final) < len(self.where):
                        wake.wait(POLL_S)
                if self.stop_signal is not None:
                    self.stop(view)
            finally:
                self.reporter.close()

    def stop(self, view):
        name = signal_name(self.stop_signal)
        self.reporter.note("%s: cancelling Slurm job%s %s" % (
            name, "s" if len(self.jobs) > 1 else "", ", ".join(self.jobs)))
        self.cancel()
        end = time.monotonic() + CANCEL_WAIT_S
        tasks = queue(self.jobs)
        while (tasks is None or tasks) and time.monotonic() < end:
            time.sleep(1.0)
            tasks = queue(self.jobs)
        self.collect(tasks or {}, view)
        for p in self.where.values():
            if p.name not in self.seen_final:
                rec = self.sweep.record(p) or {}
                if rec.get("status") not in FINAL:
                    write_record(self.sweep, p, dict(rec, status="interrupted", exit_status=None,
                                                     error="cancelled by the sweep's " + name,
                                                     finished=now_text()))
        self.collect({}, view)


def shell_quote(a):
    return "'" + a.replace("'", "'\\''") + "'"


# ---------------------------------------------------------------------------------------------
# The array task (sweep.py --slurm-task DIR TASKS_FILE OFFSET), on a node.


def run_task(out, tasks_file, offset):
    """Runs line OFFSET + SLURM_ARRAY_TASK_ID of TASKS_FILE: the point's command in a process
    group of its own, then its record (status, exit, the tail of its log, the node); exits with
    the point's status. SIGTERM (scancel, a time limit) stops the point and records it."""
    index = int(os.environ.get("SLURM_ARRAY_TASK_ID", "0")) + offset
    with open(tasks_file) as f:
        entry = json.loads(f.read().splitlines()[index])
    from wildfire.sweep.store import SweepDir
    sweep = SweepDir(out)
    name = entry["name"]
    record_path = sweep.path("points", name + ".json")
    rec = read_json(record_path) or {"name": name}
    node = os.environ.get("SLURMD_NODENAME") or socket.gethostname()
    job = "%s_%s" % (os.environ.get("SLURM_ARRAY_JOB_ID", "?"),
                     os.environ.get("SLURM_ARRAY_TASK_ID", "?"))
    run_dir = sweep.path(rec.get("run_dir") or os.path.join("runs", name))
    err_path = sweep.path(rec.get("logs") or os.path.join("logs", name + ".err"))
    if os.path.exists(run_dir):
        subprocess.call(["rm", "-rf", run_dir])  # an earlier failed or interrupted attempt
    rec.update(status="running", node=node, slurm_job=job, started=now_text())
    write_atomic(record_path, json.dumps(rec, indent=2) + "\n")
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(signal.SIGTERM))
    signal.signal(signal.SIGINT, lambda *_: stop.append(signal.SIGINT))
    shm_before = supervisor.shm_files() if entry.get("distributed") else None
    started = time.monotonic()
    timeout_s = entry.get("timeout_s")
    with open(err_path[:-4] + ".out", "w") as out_f, open(err_path, "w") as err_f:
        proc = supervisor.start(entry["command"], stdin=subprocess.DEVNULL, stdout=out_f,
                                stderr=err_f)
        reason = None
        while proc.poll() is None:
            if stop:
                reason = ("interrupted", "cancelled on node %s (%s)" % (node, signal_name(stop[0])))
            elif timeout_s and time.monotonic() - started > timeout_s:
                reason = ("failed", "timed out after %g s on node %s" % (timeout_s, node))
            if reason:
                supervisor.stop_groups([proc], grace_s=15.0)
                break
            time.sleep(0.2)
    rc = proc.wait()
    if stop and not reason:  # scancel signals every process of the job: the point's own too
        reason = ("interrupted", "cancelled on node %s (%s)" % (node, signal_name(stop[0])))
    if shm_before is not None:
        supervisor.clean_shm(shm_before)
    status, error = outcome(rc, run_dir, err_path, reason)
    if status == "failed" and not reason:
        error = "on node %s: %s" % (node, error)
    rec.update(status=status, exit_status=rc, error=error,
               wall_time_s=round(time.monotonic() - started, 3), finished=now_text())
    write_atomic(record_path, json.dumps(rec, indent=2) + "\n")
    return 0 if status == "ok" else 1


def task_main(argv):
    if len(argv) != 3:
        print("usage: sweep.py --slurm-task DIR TASKS_FILE OFFSET", file=sys.stderr)
        return 2
    return run_task(argv[0], argv[1], int(argv[2]))
