#!/usr/bin/python3
"""The main job: 1 fire server, 1 ground station and N UAV agent processes
talking over Fast DDS, in lockstep. Builds first if needed.

  scripts/run_swarm.sh [--uavs N] [--config FILE] [--set KEY=VALUE ...] [--out DIR]
                       [--steps K] [--seed S] [--loss P] [--domain D] [--deadline-ms MS] [--startup-s S]
                       [--clock-silence-s S] [--station-timeout-s S]
                       [--realtime [--speed X] [--interest range|none] [--peer-multicast G]]
                       [--pace X]
                       [--transport shm|udp] [--discovery server|simple] [--netns]
                       [--secure [--keystore DIR]]
                       [--live PORT [--live-bind ADDR] [--live-hold]]
                       [--launcher local|srun] [--no-plots] [--quiet]

--set KEY=VALUE (repeatable): one scenario key over --config, VALUE in YAML (--set seed=3,
--set 'network.radio={model: distance}'); every program takes it alike.
The timing flags (--deadline-ms ... --station-timeout-s) go to every process alike.
--pace X (lockstep): at most X simulated seconds a wall second (the fire server holds
each tick until it is due), to watch a run or inject faults by hand at a known speed on
any machine; the results are the same.
--discovery simple: standard SPDP/SEDP discovery in place of the fire server's discovery
server, so any DDS implementation or tool on the host (or in the lab) can watch every topic.
Writes the run directory (as wildfire_sim does) plus processes.txt ("role id pid")
and logs/. Exits 0 only if the run completed; else with the failing program's own
status (common/util/exit_code.h; 128+N for a signal N), 130 on Ctrl-C, 2 for a bad
argument, 1 for any other failure. On Ctrl-C, or when the fire server or the ground
station dies, it stops every process it started and says which failed; no process
and no Fast DDS shared-memory file of the run outlives it.
--live PORT: the ground station serves a live view of the run (the fire, the UAVs
and their links, the metrics curves) on http://127.0.0.1:PORT/ (--live-bind ADDR
for another address; from another machine, an SSH tunnel: ssh -L PORT:127.0.0.1:PORT
HOST). --live-hold keeps the page up after the run until Ctrl-C. With --netns the
station is in the lab and a relay in this namespace serves the port (docs/live.md).
--realtime runs the free-running mode (every process on its own clock, X
simulated seconds per wall second, default 10) in place of lockstep. There an
agent is sent only the peers' states it could hear (within comm.range_m plus a
margin, filtered by the sender); --interest none sends it every state (to
measure what the filter saves). --peer-multicast GROUP (239.255.0.0/16; UDP on this host's
loopback, not with --netns or srun): the agents' peer-state readers share a multicast group, so
each state is sent once, to the group, not once per reader (the range filter is then the
reader's: Fast DDS does not filter for a multicast reader).
--launcher srun (inside a Slurm allocation: salloc -N K, or an sbatch script) starts each
process as a step of the allocation with srun: the fire server and the ground station on the
first node, the agents over the others in turn (over all, with one node), every process's log
in the run directory (logs/placement.txt: which node, which address). Fast DDS over UDPv4,
each process on its node's address, the fire server's as the discovery server (or simple
discovery); the domain follows from the job id unless --domain, the run directory is
runs/swarm-<job id> unless --out (a file system every node shares). A node lost is a lost
agent, as a killed one is; the fire server's or the station's, a failed run.
--netns runs every process in a network namespace of its own on an isolated
bridge (scripts/netlab.sh; lab = the DDS domain, 198.18.D.0/24), Fast DDS over
UDPv4 only, with the scenario's network: section applied to real packets (loss,
rate, delay and jitter on the sender's egress, partitions on time); needs root. The lab is
removed on exit, failure and Ctrl-C. Partitions are logged to partitions.csv.
Without --domain it takes a free one in [20, 119] (scripts/wildfire/supervisor.py). --secure runs
every process under DDS Security with the keystore DIR (made in the run
directory, for the team, when not given). Every process runs with a memory cap
(prlimit --as; Fast DDS 2.9.1 lacks the 2025 fix of a crafted packet that grows
a reliable reader without bound): a process that hits it fails, never the machine.

The run's plan is scripts/wildfire/run_plan.py; its processes are started, watched and stopped
by scripts/wildfire/supervisor.py, the same rules as every other script's.
"""
import json
import os
import signal
import socket
import subprocess
import sys
import time

if __package__ in (None, ""):  # run as a script (run_swarm.sh does): its package is beside it
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wildfire import supervisor  # noqa: E402 (the scripts' package, wherever this is run from)
from wildfire.run_plan import Options, Plan, PlanError  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PROGRAMS = ("fire_server", "uav_agent", "ground_station", "wildfire_sim")
WATCH_S = 0.1  # the watch loop's period
SUMMARY_TEARDOWN_S = 15  # the station wrote its summary: this long to exit on its own
SETTLE_S = 5.0  # a completed run: this long for the others to exit on their own
LAB_READY_S = 10.0  # the lab's controller: this long to put the start positions in place
WAVE, WAVE_PAUSE_S = 10, 0.2  # a big team (over 30) starts in waves
CLAIMS = []  # this run's claim on its DDS domain (supervisor.claim_domain)


class Failure(Exception):
    """The run cannot go on: the message (after "run_swarm: ") and the exit status."""

    def __init__(self, message, code=supervisor.EXIT_FAILURE):
        super().__init__(message)
        self.code = code


def say(text):
    print("run_swarm: " + text, file=sys.stderr, flush=True)


def status(rc):
    """A Popen return code as the shell says it (128 + N for a signal N)."""
    return 128 - rc if rc < 0 else rc


def last_line(path):
    try:
        with open(path, errors="replace") as f:
            lines = f.read().splitlines()
        return lines[-1] if lines else ""
    except OSError:
        return ""


def ensure_built():
    """Builds the programs when one is missing (scripts/build_if_missing.sh: the one rule)."""
    if subprocess.call(["bash", os.path.join(ROOT, "scripts", "build_if_missing.sh")]
                       + list(PROGRAMS), stdin=subprocess.DEVNULL) != 0:
        raise Failure("the programs are not built, and building them failed")


def resolve(opts, bin_dir):
    """The scenario as the programs resolve it (--dump-config --json), checked once with the
    loader every process uses."""
    p = subprocess.run([os.path.join(bin_dir, "wildfire_sim")] + opts.scenario_args()
                       + ["--dump-config", "--json"], stdin=subprocess.DEVNULL,
                       capture_output=True, text=True)
    if p.returncode != 0:
        raise Failure((p.stdout + p.stderr).strip(), supervisor.EXIT_BAD_INPUT)
    return json.loads(p.stdout)


def allocation():
    """--launcher srun: the allocation's nodes [(name, IPv4 address)] and its job id."""
    job = os.environ.get("SLURM_JOB_ID")
    nodelist = os.environ.get("SLURM_JOB_NODELIST") or os.environ.get("SLURM_NODELIST")
    if not job or not nodelist:
        raise PlanError("--launcher srun runs inside a Slurm allocation (salloc -N K "
                        "scripts/run_swarm.sh --launcher srun ..., or an sbatch script): no "
                        "SLURM_JOB_ID here")

    def scontrol(*args):
        try:
            p = subprocess.run(["scontrol"] + list(args), stdin=subprocess.DEVNULL,
                               capture_output=True, text=True, timeout=30)
        except (OSError, subprocess.TimeoutExpired) as e:
            raise Failure("--launcher srun: scontrol: %s" % e)
        if p.returncode != 0:
            raise Failure("--launcher srun: scontrol %s: %s" % (" ".join(args), p.stderr.strip()))
        return p.stdout
    nodes = []
    for name in scontrol("show", "hostnames", nodelist).split():
        fields = dict(kv.split("=", 1) for kv in scontrol("-o", "show", "node", name).split()
                      if "=" in kv)
        host = fields.get("NodeAddr") or name
        try:
            nodes.append((name, socket.gethostbyname(host)))
        except OSError as e:
            raise Failure("--launcher srun: node %s: cannot resolve %s: %s" % (name, host, e))
    return nodes, job


def check_programs(plan):
    """Every value passed on, checked by the programs themselves before anything starts."""
    for role, argv in plan.checks():
        p = subprocess.run(argv, stdin=subprocess.DEVNULL, capture_output=True, text=True)
        if p.returncode != 0:
            msg = (p.stdout + p.stderr).strip()
            raise Failure(msg[len(role) + 2:] if msg.startswith(role + ": ") else msg,
                          supervisor.EXIT_BAD_INPUT)


def make_keystore(plan, opts):
    """--secure: the keystore given, or one made for the team in the run directory."""
    keystore = opts.keystore
    if keystore is None:
        keystore = os.path.join(plan.out, "keystore")
        log = os.path.join(plan.out, "logs", "make_keystore.log")
        with open(log, "w") as f:
            rc = subprocess.call(["bash", os.path.join(ROOT, "scripts", "make_keystore.sh"),
                                  keystore, "--uavs", str(plan.uavs)], stdin=subprocess.DEVNULL,
                                 stdout=f, stderr=subprocess.STDOUT)
        if rc != 0:
            sys.stderr.write(open(log, errors="replace").read())
            raise Failure("cannot make a keystore in %s" % keystore)
    if not os.path.isdir(keystore):
        raise Failure("--keystore %s: no such directory" % keystore, supervisor.EXIT_BAD_INPUT)
    plan.keystore = os.path.abspath(keystore)


class Run:
    """One run of a plan: its processes, the lab's, and what is left to stop."""

    def __init__(self, plan, opts):
        self.plan, self.opts, self.out = plan, opts, plan.out
        self.logs = os.path.join(plan.out, "logs")
        self.procs = []  # (Process, Popen) of the programs, in start order
        self.helpers = []  # (name, Popen): the lab's controller, the live relay
        self.lab_up = False
        self.interrupted = False
        self.shm_before = supervisor.shm_files()
        self.env = dict(os.environ, MALLOC_ARENA_MAX="2")  # glibc's arenas: 2, not 600 MB
        # A sanitized build (its bin/sanitizers) reserves terabytes for its shadow memory: no cap.
        self.cap = [] if os.path.exists(os.path.join(plan.bin, "sanitizers")) else [
            "prlimit", "--as=%d" % (plan.memory_cap_mib() << 20), "--"]

    def start(self, proc):
        wrap = ["ip", "netns", "exec", proc.netns] if proc.netns else []
        if proc.node:  # a step of the allocation on its node; its output comes back here
            wrap = ["srun", "--overlap", "--nodes=1", "--ntasks=1", "--nodelist=" + proc.node,
                    "--kill-on-bad-exit=0", "--quiet", "--job-name=" + proc.name]
        with open(os.path.join(self.logs, proc.name + ".log"), "w") as log:
            p = supervisor.start(wrap + self.cap + proc.argv, session=False, env=self.env,
                                 stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT)
        self.procs.append((proc, p))
        with open(os.path.join(self.out, "processes.txt"), "a") as f:
            f.write("%s %d %d\n" % (proc.role, proc.uav, p.pid))
        if proc.node:
            with open(os.path.join(self.logs, "placement.txt"), "a") as f:
                f.write("%s %d %s %s\n" % (proc.role, proc.uav, proc.node,
                                          self.plan.address_of(proc.role, proc.uav)))
        return p

    def helper(self, name, argv, log):
        with open(os.path.join(self.logs, log), "w") as f:
            p = supervisor.start(argv, session=False, stdin=subprocess.DEVNULL, stdout=f,
                                 stderr=subprocess.STDOUT)
        self.helpers.append((name, p))
        return p

    def start_lab(self):
        plan, log = self.plan, os.path.join(self.logs, "netlab.log")
        os.makedirs(os.path.dirname(plan.scenario_json()), exist_ok=True)
        with open(plan.scenario_json(), "w") as f:
            json.dump(plan.doc, f, indent=1)
        with open(log, "w") as f:
            rc = subprocess.call(plan.lab_up(ROOT), stdin=subprocess.DEVNULL, stdout=f,
                                 stderr=subprocess.STDOUT)
        text = open(log, errors="replace").read()
        if rc != 0:
            sys.stderr.write(text)
            raise Failure("cannot make the network lab")
        self.lab_up = True
        if not self.opts.quiet:
            sys.stderr.write(text)
        initial = None
        if plan.needs_start_positions():
            start = os.path.join(self.logs, "lab", "start")
            if subprocess.call(plan.start_positions_run(start), stdin=subprocess.DEVNULL,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) == 0:
                initial = os.path.join(start, "uavs.csv")
                subprocess.call(["rm", "-rf", os.path.join(start, "fire")])
        self.wait_ready(self.helper("lab_control", plan.lab_control(ROOT, initial),
                                    "lab_control.log"))

    def wait_ready(self, p):
        log = os.path.join(self.logs, "lab_control.log")
        deadline = time.monotonic() + LAB_READY_S
        while time.monotonic() < deadline and p.poll() is None:
            if "lab_control: ready" in open(log, errors="replace").read():
                return
            time.sleep(0.05)
        if "lab_control: ready" not in open(log, errors="replace").read():
            sys.stderr.write(open(log, errors="replace").read())
            raise Failure("the lab's controller did not start")

    def start_all(self):
        plan, o = self.plan, self.opts
        if o.netns:
            self.start_lab()
        for i, proc in enumerate(plan.processes()):
            self.start(proc)
            if i == 1 and o.live is not None and o.netns:
                self.helper("live_relay", plan.live_relay(ROOT), "live_relay.log")
            agents = i - 1
            if plan.uavs > 30 and agents > 0 and agents % WAVE == 0:
                time.sleep(WAVE_PAUSE_S)  # a flooded discovery server answers late
        if o.live is not None and not o.quiet:
            say("live view at http://%s:%s/" % (o.live_bind or "127.0.0.1", o.live))
        if not o.quiet:
            say("%d agents, fire server and ground station on DDS domain %d; results in %s"
                % (plan.uavs, plan.domain, self.out))

    def watch(self):
        """Until the station is done, or the fire server or the station fails, or Ctrl-C.
        Returns None or the failure (message, status)."""
        server, station = self.procs[0][1], self.procs[1][1]
        summary = os.path.join(self.out, "summary.json")
        summary_seen, last_report = None, 0
        tty = not self.opts.quiet and sys.stderr.isatty()
        while True:
            if self.interrupted:
                if self.opts.live_hold and summary_seen is not None:
                    return None  # --live-hold: Ctrl-C after the summary ends the hold
                return "interrupted (Ctrl-C)", supervisor.EXIT_INTERRUPTED
            if summary_seen is None and os.path.exists(summary):
                summary_seen = time.monotonic()
                if self.opts.live_hold and not self.opts.quiet:
                    say("the run is over; the live view stays up at http://%s:%s/ until Ctrl-C"
                        % (self.opts.live_bind or "127.0.0.1", self.opts.live))
            if (not self.opts.live_hold and summary_seen is not None and station.poll() is None
                    and time.monotonic() - summary_seen > SUMMARY_TEARDOWN_S):
                say("the ground station wrote its summary but did not exit; stopping it")
                return None
            for p, always in ((station, True), (server, False)):
                if p.poll() is not None and (always or p.returncode != 0):
                    rc = status(p.returncode)
                    if rc == 0:
                        return None
                    proc = self.procs[0 if p is server else 1][0]
                    return ("%s (pid %d) exited with status %d (%s): %s" % (
                        proc.role, p.pid, rc, supervisor.exit_name(rc),
                        last_line(os.path.join(self.logs, proc.name + ".log"))), rc)
            if tty and int(time.monotonic()) != last_report:
                last_report = int(time.monotonic())
                rows = max(0, sum(1 for _ in open_or_empty(os.path.join(self.out, "metrics.csv"))) - 1)
                sys.stderr.write("\rrun_swarm: step %d " % rows)
                sys.stderr.flush()
            time.sleep(WATCH_S)

    def settle(self):
        """A completed run: the others exit on their own, or are stopped after SETTLE_S."""
        end = time.monotonic() + SETTLE_S
        while time.monotonic() < end and any(p.poll() is None for _, p in self.procs):
            time.sleep(WATCH_S)

    def report_agents(self):
        """Which agents ended badly (a killed agent is not a failure of the run)."""
        for proc, p in self.procs:
            rc = p.poll()
            if rc is None or proc.role == "ground_station" or status(rc) in (0, 127):
                continue
            if not self.opts.quiet:
                say("%s %d (pid %d) exited with status %d: %s" % (
                    proc.role, proc.uav, p.pid, status(rc),
                    last_line(os.path.join(self.logs, proc.name + ".log"))))

    def stop(self):
        """Everything this run started, gone: the controller after its last books (SIGTERM),
        the programs' process groups, their shared memory, the lab."""
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)  # a second Ctrl-C: still clean
        try:
            if self.helpers:
                supervisor.stop_groups([p for _, p in self.helpers], grace_s=5.0)
            if self.procs:
                supervisor.stop_groups([p for _, p in self.procs])
            supervisor.clean_shm(self.shm_before)
            if self.lab_up:
                subprocess.call(self.plan.lab_down(ROOT), stdin=subprocess.DEVNULL,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                self.lab_up = False
        finally:
            signal.signal(signal.SIGINT, previous)


def open_or_empty(path):
    try:
        return open(path, "rb")
    except OSError:
        return iter(())


def summary_line(summary, wall):
    """The run's one line from its summary.json, e.g. "lost: 1, all back (uav 2 at step 191,
    back at 200)" for the losses."""
    s = summary
    losses = s["agents_lost"]

    def loss(a):
        back = a.get("rejoined_step")
        return "uav %d at step %d, %s" % (a["uav_id"], a["step"],
                                          "back at %d" % back if back is not None else "not back")
    gone = sum(1 for a in losses if a.get("rejoined_step") is None)
    lost = "none" if not losses else "%d, %s (%s)" % (
        len(losses), "all back" if not gone else "%d not back" % gone,
        "; ".join(loss(a) for a in losses))
    b = s.get("mean_border_covered_frac_from_1500")
    b = "%.1f%%" % (100 * b) if b is not None else "n/a"
    sep = s.get("min_sep_m")
    return ("%d steps in %.1f s (%.0f steps/s), %d UAVs, final cost %.4g, border covered %s "
            "(from 1500), min separation %s, lost: %s, dropped samples: %s" % (
                s["steps"], wall, s["steps"] / wall if wall else 0, s["uavs"], s["final_cost"], b,
                "%.1f m" % sep if sep is not None else "n/a", lost,
                sum(s.get("dropped_samples", {}).values())))


def finish(run, opts, wall):
    """The run ended well: its summary, the station's table, the figures."""
    path = os.path.join(run.out, "summary.json")
    if not os.path.exists(path):
        raise Failure("FAILED: no summary.json written")
    with open(path) as f:
        s = json.load(f)
    line = summary_line(s, wall)
    if not opts.quiet:
        sys.stderr.flush()
        sys.stdout.write(open(os.path.join(run.logs, "ground_station_0.log"),
                              errors="replace").read())
        sys.stdout.flush()
    if not s.get("completed"):
        raise Failure("FAILED: the run did not complete (%s)" % run.out)
    plot = os.path.join(ROOT, "scripts", "plot_run.py")
    if not opts.no_plots and os.path.exists(plot):
        with open(os.path.join(run.logs, "plots.log"), "w") as f:
            rc = subprocess.call(["/usr/bin/python3", plot, run.out], stdin=subprocess.DEVNULL,
                                 stdout=f, stderr=subprocess.STDOUT)
        if rc == 0:
            if not opts.quiet:
                print("run_swarm: figures in %s" % os.path.join(run.out, "figures"), flush=True)
        else:
            say("plotting failed (see %s)" % os.path.join(run.logs, "plots.log"))
    print("run_swarm: results in %s" % run.out)
    print("run_swarm: %s" % line, flush=True)


def prepare(argv):
    """The options, the plan, every check passed: nothing started yet."""
    opts = Options.parse(argv)
    if opts.help:
        return opts, None
    bin_dir = os.environ.get("WILDFIRE_BIN") or os.path.join(ROOT, "build", "bin")
    ensure_built()
    nodes, job = [], None
    if opts.launcher == "srun":
        nodes, job = allocation()
        # The domain follows from the allocation (the machine's port rule says nothing of the
        # other nodes): one per job id, in the automatic range.
        lo, hi = supervisor.AUTO_DOMAINS
        domain = int(opts.domain) if opts.domain is not None else lo + int(job) % (hi - lo + 1)
    else:
        # A domain whose discovery port is free and that has no network lab (the supervisor's
        # rule; it checks a --domain given too), claimed for this process's life.
        try:
            domain, held = supervisor.claim_domain(
                None if opts.domain is None else int(opts.domain))
            CLAIMS.append(held)
        except supervisor.DomainError as e:
            raise Failure(str(e), supervisor.EXIT_BAD_INPUT if opts.domain is not None
                          else supervisor.EXIT_FAILURE)
    name = "swarm-" + (job or time.strftime("%Y%m%d-%H%M%S"))
    out = opts.out or os.path.join(ROOT, "runs", name)
    plan = Plan(opts, resolve(opts, bin_dir), domain, bin_dir, out, nodes)
    check_programs(plan)
    return opts, plan


def execute(opts, plan):
    try:
        os.makedirs(os.path.join(plan.out, "logs"), exist_ok=True)
    except OSError:
        raise Failure("cannot create %s" % plan.out)
    if opts.secure:
        make_keystore(plan, opts)
    for stale in ("summary.json",):  # a reused directory: only this run's summary counts
        try:
            os.unlink(os.path.join(plan.out, stale))
        except FileNotFoundError:
            pass
    open(os.path.join(plan.out, "processes.txt"), "w").close()
    run = Run(plan, opts)

    def interrupt(*_):
        run.interrupted = True
    signal.signal(signal.SIGINT, interrupt)
    signal.signal(signal.SIGTERM, interrupt)
    t0 = time.monotonic()
    try:
        run.start_all()
        failed = run.watch()
        if not opts.quiet and sys.stderr.isatty():
            sys.stderr.write("\n")
        wall = time.monotonic() - t0
        if failed is None:
            run.settle()
        run.report_agents()
    finally:
        run.stop()
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if failed is not None:
        raise Failure("FAILED: " + failed[0], failed[1])
    finish(run, opts, wall)


def main(argv):
    try:
        opts, plan = prepare(argv)
        if plan is None:
            print(__doc__.rstrip())
            return 0
        execute(opts, plan)
    except PlanError as e:
        say(str(e))
        return supervisor.EXIT_BAD_INPUT
    except Failure as e:
        say(str(e))
        return e.code
    except OSError as e:  # a file of the run: what and why, never a traceback
        say("FAILED: %s" % e)
        return supervisor.EXIT_FAILURE
    except KeyboardInterrupt:  # before anything started
        say("interrupted (Ctrl-C)")
        return supervisor.EXIT_INTERRUPTED
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
