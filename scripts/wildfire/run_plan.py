"""The plan of a distributed run: which processes, with which flags, in which namespace at which
address, from the user's options and the program's own `--dump-config --json`.

scripts/wildfire/swarm.py (run_swarm.sh) builds one and starts it; nothing here starts anything,
so a plan can be built, printed and tested on its own (tests/unit/run_plan_test.py).

  Options     what the user asked: run_swarm.sh's flags, parsed and checked for form
  Plan(...)   the run: the scenario's flags, the flags common to every process, the processes in
              start order (fire server, ground station, agents), the lab's controller and the
              checks every program makes of its flags before anything starts

A bad combination of flags, or a scenario the flags cannot run, raises PlanError with the one
line the user sees (exit 2).
"""
import dataclasses
import os

from wildfire import lab

# The flags with a value, as run_swarm.sh takes them: flag -> (Options field, kind).
VALUE_FLAGS = {
    "--uavs": ("uavs", "count"), "--config": ("config", "text"), "--out": ("out", "text"),
    "--steps": ("steps", "count"), "--seed": ("seed", "count"), "--loss": ("loss", "text"),
    "--domain": ("domain", "count"), "--deadline-ms": ("deadline_ms", "text"),
    "--startup-s": ("startup_s", "text"), "--clock-silence-s": ("clock_silence_s", "text"),
    "--station-timeout-s": ("station_timeout_s", "text"), "--speed": ("speed", "text"),
    "--pace": ("pace", "text"), "--interest": ("interest", "text"),
    "--peer-multicast": ("peer_multicast", "text"),
    "--transport": ("transport", "text"), "--discovery": ("discovery", "text"),
    "--keystore": ("keystore", "text"), "--live": ("live", "text"),
    "--live-bind": ("live_bind", "text"), "--launcher": ("launcher", "text"),
}
SWITCHES = {"--realtime": "realtime", "--netns": "netns", "--secure": "secure",
            "--live-hold": "live_hold", "--no-plots": "no_plots", "--quiet": "quiet"}
# The timing flags, the same for every process (ProtocolTimeouts).
TIMING = ("deadline_ms", "startup_s", "clock_silence_s", "station_timeout_s")
# The lab medium's resolution (netlab/channel_medium.cc --min-wall-us): a beacon shorter than this in
# wall time, at the run's --speed, is refused before anything starts.
MEDIUM_MIN_WALL_US = 100
# Free running's --speed when none is given (common/config/mode_flags.h).
DEFAULT_SPEED = 10.0
# The network: section that takes effect only in the lab, at its defaults.
NETWORK_OFF = {"loss": 0.0, "rate_kbit": 0.0, "delay_ms": 0.0, "jitter_ms": 0.0,
               "scope": "agents"}


class PlanError(ValueError):
    """A flag or a combination the run cannot have; the message is the user's one line."""


@dataclasses.dataclass
class Options:
    uavs: str = None
    config: str = None
    out: str = None
    steps: str = None
    seed: str = None
    loss: str = None
    domain: str = None
    deadline_ms: str = None
    startup_s: str = None
    clock_silence_s: str = None
    station_timeout_s: str = None
    speed: str = None
    pace: str = None
    interest: str = None
    peer_multicast: str = None
    transport: str = None
    discovery: str = "server"
    keystore: str = None
    live: str = None
    live_bind: str = None
    launcher: str = "local"
    realtime: bool = False
    netns: bool = False
    secure: bool = False
    live_hold: bool = False
    no_plots: bool = False
    quiet: bool = False
    help: bool = False
    sets: list = dataclasses.field(default_factory=list)  # --set KEY=VALUE, repeatable

    @classmethod
    def parse(cls, argv):
        """run_swarm.sh's command line; PlanError names a flag it cannot take."""
        o, args = cls(), list(argv)
        while args:
            a = args.pop(0)
            if a in ("-h", "--help"):
                o.help = True
                return o
            if a in SWITCHES:
                setattr(o, SWITCHES[a], True)
            elif a == "--set":
                if not args:
                    raise PlanError("--set needs a value (see --help)")
                o.sets.append(args.pop(0))
            elif a in VALUE_FLAGS:
                if not args:
                    raise PlanError("%s needs a value (see --help)" % a)
                field, kind = VALUE_FLAGS[a]
                setattr(o, field, args.pop(0))
            else:
                raise PlanError("unknown argument '%s' (see --help)" % a)
        for flag, (field, kind) in VALUE_FLAGS.items():
            v = getattr(o, field)
            if kind == "count" and v is not None and not (v.isascii() and v.isdigit()):
                raise PlanError("%s = %s: must be a non-negative integer" % (flag, v))
        return o

    def scenario_args(self):
        """The flags that shape the scenario, as wildfire_sim and every program take them."""
        args = []
        for flag in ("--config", "--uavs", "--steps", "--seed", "--loss"):
            v = getattr(self, VALUE_FLAGS[flag][0])
            if v is not None:
                args += [flag, v]
        return args + [a for kv in self.sets for a in ("--set", kv)]

    def check_combinations(self):
        """The flags that mean something only with another, and the words a flag takes."""
        if self.keystore is not None and not self.secure:
            raise PlanError("--keystore takes effect only with --secure")
        if self.speed is not None and not self.realtime:
            raise PlanError("--speed takes effect only with --realtime")
        if self.interest is not None and not self.realtime:
            raise PlanError("--interest takes effect only with --realtime")
        if self.pace is not None and self.realtime:
            raise PlanError("--pace is for lockstep (free running: --speed)")
        if self.interest not in (None, "range", "none"):
            raise PlanError("--interest %s: must be range or none" % self.interest)
        if self.peer_multicast is not None:
            self.check_peer_multicast()
        if self.transport not in (None, "shm", "udp"):
            raise PlanError("--transport %s: must be shm or udp" % self.transport)
        if self.launcher not in ("local", "srun"):
            raise PlanError("--launcher %s: must be local or srun" % self.launcher)
        if self.launcher == "srun":
            for flag, given in (("--netns", self.netns), ("--live", self.live is not None)):
                if given:
                    raise PlanError("--launcher srun: %s is for one machine (the lab and the "
                                    "live view's relay are this host's)" % flag)
            if self.transport not in (None, "udp"):
                raise PlanError("--launcher srun runs Fast DDS over UDPv4 between the nodes "
                                "(no --transport %s)" % self.transport)

    def check_peer_multicast(self):
        """--peer-multicast: free running over UDP on this host's loopback, nowhere else."""
        g = self.peer_multicast
        parts = g.split(".")
        if not (len(parts) == 4 and g.startswith("239.255.") and all(
                p.isdigit() and int(p) <= 255 for p in parts)):
            raise PlanError("--peer-multicast %s: must be an IPv4 address in 239.255.0.0/16" % g)
        if not self.realtime:
            raise PlanError("--peer-multicast takes effect only with --realtime (lockstep's "
                            "states go through the fire server's radio)")
        if self.transport == "shm":
            raise PlanError("--peer-multicast runs over UDPv4 (no --transport shm)")
        # The lab's radio, channel and books decide per unicast copy (a pair's addresses): a
        # group's packets would pass them. Across hosts a group needs routes the lab lacks.
        for flag, given in (("--netns", self.netns), ("--launcher srun", self.launcher == "srun")):
            if given:
                raise PlanError("--peer-multicast is for one host's loopback (not with %s: the "
                                "lab's radio and books decide per unicast copy)" % flag)


@dataclasses.dataclass
class Process:
    """One program of the run: its role, UAV id (0 for the others), command and namespace."""
    role: str
    uav: int
    argv: list
    netns: str = None
    node: str = None  # --launcher srun: the allocation's node it runs on

    @property
    def name(self):
        """Its name in processes.txt and logs/ (role_id)."""
        return "%s_%d" % (self.role, self.uav)


def network_summary(net, radio):
    """The network: section as the one line that says it needs --netns."""
    parts = ";".join("%s/%s/%s" % (p["from_s"], p["until_s"],
                                   "|".join(",".join(str(i) for i in g) for g in p["groups"]))
                     for p in net["partitions"])
    return ("loss %s, rate_kbit %s, delay_ms %s, jitter_ms %s, scope %s, radio %s, partitions %s"
            % (net["loss"], net["rate_kbit"], net["delay_ms"], net["jitter_ms"], net["scope"],
               radio, parts or "-"))


class Plan:
    """The run of `opts` on the scenario `doc` (the programs' --dump-config --json), in DDS
    domain `domain`, with the programs of `bin_dir`, writing `out`."""

    def __init__(self, opts, doc, domain, bin_dir, out, nodes=None):
        """nodes: --launcher srun, the allocation's [(name, address)], the first for the fire
        server and the station, the agents spread over the others (or all, with one)."""
        self.opts, self.doc, self.domain, self.bin, self.out = opts, doc, domain, bin_dir, out
        self.nodes = nodes or []
        self.uavs, self.dt = doc["team"]["uavs"], doc["dt_s"]
        self.net = doc["network"]
        self.keystore = None
        opts.check_combinations()
        self.transport = opts.transport
        if opts.launcher == "srun":
            if not self.nodes:
                raise PlanError("--launcher srun: no nodes (run it inside an allocation: salloc "
                                "-N K, or an sbatch script)")
            self.transport = "udp"
        self._check_network()
        self._check_live()

    # -- checks -----------------------------------------------------------------------------

    def _check_network(self):
        net, o = self.net, self.opts
        radio = net["radio"]["model"]
        mac = net["radio"]["channel"]["mac"]
        if mac != "none" and o.realtime and not o.netns:
            raise PlanError("network.radio.channel.mac = %s: free running has the shared channel "
                            "in the network lab only (--netns; in software: lockstep, "
                            "wildfire_sim)" % mac)
        if mac != "none" and o.realtime:
            c, speed = net["radio"]["channel"], float(o.speed or DEFAULT_SPEED)
            wall_us = (c["preamble_us"] + c["beacon_bytes"] * 8 / c["rate_mbps"]) / speed
            if wall_us < MEDIUM_MIN_WALL_US:
                raise PlanError("--speed %g: a beacon (network.radio.channel.beacon_bytes = %d) at "
                                "rate_mbps = %g would be on the air %.1f us of wall time, below "
                                "the lab medium's resolution of %d us: lower the speed or the rate"
                                % (speed, c["beacon_bytes"], c["rate_mbps"], wall_us,
                                   MEDIUM_MIN_WALL_US))
        if mac != "none" and o.realtime and (net["delay_ms"] > 0 or net["scope"] != "agents"):
            raise PlanError("network.radio.channel.mac = %s: the lab's medium holds the agents' "
                            "packets itself; it does not run with network.delay_ms or "
                            "network.scope: all" % mac)
        if o.netns:
            if self.transport not in (None, "udp"):
                raise PlanError("--netns runs Fast DDS over UDPv4 only (no --transport %s)"
                                % self.transport)
            self.transport = "udp"
            if self.uavs > lab.MAX_AGENTS:
                raise PlanError("--netns: team.uavs = %d: the lab holds at most %d agents"
                                % (self.uavs, lab.MAX_AGENTS))
            # Lockstep runs its radio in software (comm.range_m, comm.loss) and needs every
            # state delivered; the distance radio drops what the range cuts, for ever.
            if radio != "fixed" and not o.realtime:
                raise PlanError("network.radio.model = distance needs --realtime over --netns "
                                "(lockstep waits for every state: without --netns it runs the "
                                "distance radio in software)")
            return
        # Lockstep runs the distance radio and the partitions in its software radio (the
        # clock's, as wildfire_sim does; network.loss is then the radio's loss at 0 m); the
        # rest of the section is real packets', and free running has no software copy of it.
        lab_only = [k for k, v in NETWORK_OFF.items() if net[k] != v
                    and not (k == "loss" and radio != "fixed" and not o.realtime)]
        if lab_only or (o.realtime and (radio != "fixed" or net["partitions"])):
            raise PlanError("the scenario's network: section (%s) takes effect only with --netns%s"
                            % (network_summary(net, radio), "" if o.realtime else
                               " (lockstep runs network.radio and network.partitions alone "
                               "in software)"))

    def _check_live(self):
        o = self.opts
        if o.live is None:
            if o.live_bind is not None:
                raise PlanError("--live-bind needs --live PORT")
            if o.live_hold:
                raise PlanError("--live-hold needs --live PORT")
        if o.discovery not in ("server", "simple"):
            raise PlanError("--discovery = %s: must be server or simple" % o.discovery)

    # -- flags --------------------------------------------------------------------------------

    def common(self):
        """The flags every process takes alike."""
        o = self.opts
        args = o.scenario_args() + ["--domain", str(self.domain)]
        if self.transport is not None:
            args += ["--transport", self.transport]
        if o.discovery == "simple":
            args += ["--discovery", "simple"]
        if o.realtime:
            args.append("--realtime")
            if o.speed is not None:
                args += ["--speed", o.speed]
        for field in TIMING:
            v = getattr(o, field)
            if v is not None:
                args += ["--" + field.replace("_", "-"), v]
        if self.keystore is not None:
            args += ["--secure", "--keystore", self.keystore]
        return args

    def station_live(self, for_check=False):
        """The station's live-view flags. In the lab it listens on its own namespace's loopback
        and a relay here serves --live-bind:PORT; its check still tests the address asked."""
        o = self.opts
        if o.live is None:
            return []
        args = ["--live", o.live]
        if o.live_bind is not None and (not o.netns or for_check):
            args += ["--live-bind", o.live_bind]
        if o.live_hold:
            args.append("--live-hold")
        return args

    def role_args(self, role, uav=0):
        """A program's own flags beside the common ones (not where it listens)."""
        o = self.opts
        if role == "fire_server":
            return ["--pace", o.pace] if o.pace is not None else []
        if role == "ground_station":
            return ["--out", self.out]
        return (["--interest", o.interest] if o.interest is not None else []) + \
            (["--peer-multicast", o.peer_multicast] if o.peer_multicast is not None else [])

    def tail_args(self, role, uav=0, for_check=False):
        """The flags a program takes last: an agent's id, the station's live view."""
        if role == "uav_agent":
            return ["--id", str(uav)]
        return self.station_live(for_check) if role == "ground_station" else []

    def node_of(self, role, uav=0):
        """--launcher srun: (name, address) of the node a process runs on. The fire server and
        the station share the first; the agents take the others in turn (all, with one)."""
        if role != "uav_agent":
            return self.nodes[0]
        rest = self.nodes[1:] or self.nodes
        return rest[uav % len(rest)]

    def address_of(self, role, uav=0):
        """Where a process's Fast DDS listens: its lab address, or its node's; None on one
        machine's loopback."""
        if self.opts.netns:
            return lab.address(self.domain, role, uav)
        if self.nodes:
            return self.node_of(role, uav)[1]
        return None

    def net_args(self, role, uav=0):
        """Where a process's Fast DDS listens (in the lab, or on its node): its address, and
        the fire server's as the discovery server unless discovery is simple."""
        here = self.address_of(role, uav)
        if here is None:
            return []
        server = [] if self.opts.discovery == "simple" else [
            "--discovery", self.address_of("fire_server")]
        return server + ["--interface", here]

    def checks(self):
        """(program, argv): every value passed on, checked by the programs themselves
        (--check: the same message and exit 2 as a real start), before anything starts."""
        out = []
        for role in ("fire_server", "ground_station", "uav_agent"):
            argv = ([os.path.join(self.bin, role)] + self.common() + self.role_args(role)
                    + self.tail_args(role, for_check=True) + ["--check"])
            out.append((role, argv))
        return out

    # -- processes ------------------------------------------------------------------------------

    def process(self, role, uav=0):
        argv = ([os.path.join(self.bin, role)] + self.common() + self.role_args(role, uav)
                + self.net_args(role, uav) + self.tail_args(role, uav))
        netns = lab.namespace(self.domain, role, uav) if self.opts.netns else None
        node = self.node_of(role, uav)[0] if self.nodes else None
        return Process(role, uav, argv, netns, node)

    def processes(self):
        """In start order: the fire server first (it runs discovery; the clients retry until
        it is up), the station, the agents."""
        return ([self.process("fire_server"), self.process("ground_station")]
                + [self.process("uav_agent", i) for i in range(self.uavs)])

    def memory_cap_mib(self):
        """Every process's address-space cap: the shared-memory segments of every peer are
        mapped, so it grows with the team."""
        return 768 + 4 * self.uavs

    def scenario_json(self):
        """Where the run's resolved scenario is written for the lab (netlab.sh, the controller)."""
        return os.path.join(self.out, "logs", "lab", "scenario.json")

    def lab_up(self, root):
        """scripts/netlab.sh up for this run, on the scenario the programs resolved."""
        return ["bash", os.path.join(root, "scripts", "netlab.sh"), "up", str(self.domain),
                "--agents", str(self.uavs), "--scenario", self.scenario_json(),
                "--books", os.path.join(self.out, "logs", "lab")]

    def lab_down(self, root):
        return ["bash", os.path.join(root, "scripts", "netlab.sh"), "down", str(self.domain)]

    def needs_start_positions(self):
        """The distance radio is in place for the team's start positions before any agent
        sends: a one-step in-process run gives them."""
        return self.opts.netns and (self.net["radio"]["model"] != "fixed"
                                    or self.net["radio"]["channel"]["mac"] != "none")

    def start_positions_run(self, out):
        return ([os.path.join(self.bin, "wildfire_sim")] + self.opts.scenario_args()
                + ["--steps", "1", "--out", out, "--no-plots", "--quiet"])

    def lab_control(self, root, initial=None):
        """The lab's controller (radio, schedule, books): scripts/lab_control.py."""
        argv = ["/usr/bin/python3", os.path.join(root, "scripts", "lab_control.py"), self.out,
                str(self.domain), self.scenario_json(), "--books",
                os.path.join(self.out, "logs", "lab"), "--bin", self.bin]
        argv += ["--speed", str(self.opts.speed or DEFAULT_SPEED)]
        return argv + (["--initial", initial] if initial else [])

    def live_relay(self, root):
        """In the lab the station's live view is served here by a relay into its namespace."""
        return ["/usr/bin/python3", os.path.join(root, "scripts", "wildfire", "live_relay.py"),
                "--listen", self.opts.live_bind or "127.0.0.1", "--port", self.opts.live,
                "--netns", lab.namespace(self.domain, "ground_station")]
