#!/usr/bin/python3
"""The network lab's controller: its radio, its partition schedule and its books, one process
with one nftables session (run_swarm.sh --netns runs it in every lab run).

  lab_control.py RUN_DIR LAB SCENARIO_JSON [--books DIR] [--initial UAVS_CSV]
                 [--bin DIR] [--speed X]

DIR (--bin, else $WILDFIRE_BIN, else build/bin) holds the programs it asks: wildfire_sim (the
radio's p(d)) and channel_medium.

SCENARIO_JSON is the run's scenario as the programs print it (`--dump-config --json`): the team's
size, dt_s and the network: section are read from it, nothing is re-derived. Addresses and the
bridge's statements are the lab's plan (scripts/wildfire/lab.py).

The radio. The lab's bridge sends a packet from agent A to agent B through the chain of the
pair's loss level in its map `radio` (level k drops with probability k / 200; scripts/netlab.sh
up sets every pair to network.loss). With network.radio.model = distance this process keeps a
pair's level at 200 p(d), moved when it is HYSTERESIS levels off (or the pair crosses the
range), where d is the pair's distance in the ground station's latest complete step of
RUN_DIR/uavs.csv (complete when every UAV has its row, or the next step begins; before the
first, the team's start positions, step 0 of UAVS_CSV) and p(d) is the software radio's own
(common/comm/link_model.cc, 1 beyond the range): DIR/wildfire_sim of --bin prints it from the
scenario (`--radio-table`: p at 2001 distances from 0 to the range), and this process
interpolates between them, so the formula is written once, in C++.

Each update is one nftables transaction holding only the pairs whose interval changed, so the
network always has one consistent picture. Every update is a row of RUN_DIR/radio.csv: wall_s,
step (of the positions), lag_steps (how many steps the station had recorded past them once the
update was in place), pairs_changed, apply_ms.

The schedule. network.partitions, on the run's simulated time (the station's last row of
RUN_DIR/metrics.csv times dt_s, polled every 5 ms while one is due): each cut at from_s and
heal at until_s is one statement, written to RUN_DIR/partitions.csv:
step,t_s,action,groups,in_effect_step (the step it was fired at, and the station's row once nft
confirmed it).

The books. Every second of wall time, and once at the end, the bridge's counters (RTPS user-data
packets per ordered pair, before and after its drops) go to RUN_DIR/network.csv:
t_s,src,dst,dist_m,packets,dropped,delay_ms_mean,collided,queue_dropped,out_of_range,airtime_ms,
a row for each pair that carried a packet in the interval (t_s: the run's simulated time at the
sample; dist_m: the pair's mean distance over the steps of the interval; delay_ms_mean: what the
sender's delay stage, whose books are DIR/delay_wf<LAB>-a<i>.csv, held the pair's packets for in
its seconds that ended in the interval, empty without a stage). The last four are the channel's,
empty without one: of the peer states' copies the pair offered the medium, those it dropped
before the bridge (collided; its sender's queue full; beyond the range) and the airtime of the
frames that carried them, in simulated ms, from the medium's live books (DIR/channel_live.csv,
running totals per pair, replaced every 0.25 s); with a channel, packets and dropped are what
passed the medium and what the bridge's p(d) dropped of those.

The channel. With network.radio.channel.mac aloha or csma this process starts the lab's medium
(DIR/channel_medium of --bin, netlab/channel_medium.cc: one process holding an NFQUEUE in every
agent's namespace, the run's --speed its time scale), then puts every agent's UDP packets to
the other agents (198.18.LAB.128/25) into it (iptables-legacy, mangle POSTROUTING, queue 1,
--queue-bypass: were the medium gone, packets would pass), and writes it every complete step's
positions. The medium decides, per beacon, one transmission, its collisions and deferral, and the
range; the distance radio's loss stays the bridge's. At the end it stops the medium, whose books
are RUN_DIR/channel.csv (per agent and second of the medium's simulated time) and
RUN_DIR/channel_pairs.csv (per ordered pair and second), its running totals the channel
columns of network.csv (above), and its log
RUN_DIR/logs/lab/channel_medium.log.

The session is one long-lived `nft -i` (renewed every thousand commands:
scripts/wildfire/nft_session.py); "lab_control: ready" on stdout once the start positions are in
place. Ends when the run ends (its summary is written) or on SIGTERM, after the last books;
bounded by a day.
"""
import argparse
import csv
import json
import math
import os
import re
import resource
import select
import signal
import subprocess
import sys
import time

from wildfire import lab as lab_plan
from wildfire.nft_session import NftSession, NftSessionError

POLL_S = 0.02
SCHEDULE_POLL_S = 0.005  # while a cut or heal is due: it fires within a few ms of its step
LEVELS = 200  # the bridge's loss levels: level k drops k / LEVELS of the packets
HYSTERESIS = 2  # a pair's level moves when the wanted one is this far off: p within 0.01
BOOKS_EVERY_S = 1.0
COUNTER = re.compile(r"(\d+\.\d+\.\d+\.\d+) \. (\d+\.\d+\.\d+\.\d+) counter packets (\d+)")


class Tail:
    """New complete lines of a growing file."""

    def __init__(self, path):
        self.path, self.f, self.rest = path, None, b""

    def lines(self):
        if self.f is None:
            try:
                self.f = open(self.path, "rb")
            except OSError:
                return []
        data = self.rest + self.f.read()
        cut = data.rfind(b"\n") + 1
        self.rest = data[cut:]
        return data[:cut].decode(errors="replace").splitlines()


class Positions:
    """The UAVs' positions of the station's latest complete step (uavs.csv). A UAV missing from
    that step (lost, frozen, not back yet) keeps its last known position: the medium needs every
    node's (it took none short of the whole team, and once an agent was lost kept the start
    positions for the rest of the run: 0 moves at 60 agents with 23 lost)."""

    def __init__(self, path, uavs):
        self.tail, self.uavs = Tail(path), uavs
        self.step, self.pos = -1, {}  # the latest complete step
        self.open_step, self.open = -1, {}
        self.seen = -1  # the latest step with any row
        self.fresh = False  # a step completed since take_fresh()

    def take_fresh(self):
        """True once for each poll that completed a step (or several)."""
        fresh, self.fresh = self.fresh, False
        return fresh

    def poll(self):
        """Reads what the station wrote since; marks a new complete step fresh."""
        new = False
        for line in self.tail.lines():
            f = line.split(",")
            if len(f) < 5 or not f[0].isdigit():
                continue  # the header
            step, uav = int(f[0]), int(f[1])
            if step != self.open_step:
                if self.open:
                    self.step, self.pos, new = self.open_step, {**self.pos, **self.open}, True
                self.open_step, self.open = step, {}
            self.open[uav] = (float(f[2]), float(f[3]), float(f[4]))
            self.seen = step
            if len(self.open) == self.uavs:  # every UAV's row: complete now
                self.step, self.pos, new = step, self.open, True
                self.open = {}
        self.fresh = self.fresh or new

    def close(self):
        if self.open:
            self.step, self.pos, self.open = self.open_step, {**self.pos, **self.open}, {}


class RadioTable:
    """The distance radio's p(d) as the programs print it (--radio-table): range_m, step_m,
    loss[k] = p(k step_m)."""

    def __init__(self, table):
        self.range_m, self.step_m, self.loss = table["range_m"], table["step_m"], table["loss"]
        if not (self.range_m > 0 and self.step_m > 0 and len(self.loss) >= 2):
            raise ValueError("a radio table without a range or distances: %r" % table)

    def p(self, d):
        """p(d), linear between the table's distances; 1 beyond the range."""
        if d > self.range_m:
            return 1.0
        x = max(0.0, d) / self.step_m
        k = min(int(x), len(self.loss) - 2)
        return self.loss[k] + (x - k) * (self.loss[k + 1] - self.loss[k])


def level(d, loss, radio):
    if radio is None:
        return int(loss * LEVELS + 0.5)
    if d > radio.range_m:
        return LEVELS
    return min(LEVELS - 1, max(0, int(radio.p(d) * LEVELS + 0.5)))  # within range never all


def distance_radio(doc, scenario_path, bin_dir):
    """The scenario's distance radio (RadioTable, from DIR/wildfire_sim of bin_dir on the
    scenario's file), None for the fixed one."""
    if doc["network"]["radio"]["model"] != "distance":
        return None
    out = subprocess.run([os.path.join(bin_dir, "wildfire_sim"), "--config", scenario_path,
                          "--radio-table"], capture_output=True, text=True, timeout=60)
    if out.returncode != 0:
        raise ValueError("the radio's table: %s" % (out.stderr.strip() or out.returncode))
    return RadioTable(json.loads(out.stdout))


class Schedule:
    """The partitions of network.partitions, fired on the run's simulated time."""

    def __init__(self, run, lab, dt, partitions):
        self.dt = dt
        self.events = []  # (at_s, action, "0,1;2,3", statement), in the section's order
        for part in partitions:
            spec = ";".join(",".join(str(i) for i in g) for g in part["groups"])
            self.events.append((part["from_s"], "cut", spec,
                                lab_plan.cut_statement(lab, part["groups"])))
            self.events.append((part["until_s"], "heal", spec, lab_plan.heal_statement()))
        self.metrics = Tail(os.path.join(run, "metrics.csv"))
        self.rows = -1  # the station's rows past the header
        self.out = None
        if self.events:
            self.out = open(os.path.join(run, "partitions.csv"), "w", buffering=1)
            self.out.write("step,t_s,action,groups,in_effect_step\n")

    def pending(self):
        return bool(self.events)

    def poll(self):
        self.rows += len(self.metrics.lines())
        return self.rows

    def fire_due(self, nft):
        """Fires every event whose time the run has reached, each confirmed before the next."""
        while self.events and self.poll() * self.dt >= self.events[0][0]:
            _, action, spec, stmt = self.events.pop(0)
            fired = self.rows
            # The listing ends with the table's closing brace: the statement before it is in place.
            nft.run(stmt + "\nlist set bridge wildfire cut")
            self.out.write("%d,%g,%s,%s,%d\n" % (fired, fired * self.dt, action,
                                                 spec.replace(",", " "), self.poll()))


MEDIUM_QUEUE = 1
MEDIUM_READY_S = 10.0
FOLD_MIN_S = 0.05  # the medium's default fold window (wall time)


def fold_wall_us(dt_s, speed):
    """The medium's fold window (--fold-us): the copies of one sample that come this long after its
    first copy still join its frame. Fast DDS hands its copies over one sendto after another, and
    their spread grows with the readers and the machine's load: 29 copies took up to 20 ms at 30
    agents, 99 copies more than 50 ms at 100 agents at --speed 0.25 on 2 cores (24 493 frames for
    20 000 states, each late copy a frame of its own). So half a step of wall time, at least 50 ms:
    the copies of one state come before the agent's next state (a peer state is best effort:
    no repair can come as a copy), and every run at --speed 2 and above keeps 50 ms."""
    return int(round(max(FOLD_MIN_S, 0.5 * dt_s / speed) * 1e6))


class Medium:
    """The lab's shared channel (build/bin/channel_medium) for the run's agents."""

    def __init__(self, run, lab, doc, bin_dir, speed, books_dir, initial):
        net, uavs = doc["network"], doc["team"]["uavs"]
        c = net["radio"]["channel"]
        range_m = net["radio"]["range_m"] or doc["comm"]["range_m"]
        self.lab, self.uavs = lab, uavs
        argv = [os.path.join(bin_dir, "channel_medium"), "--mac", c["mac"],
                "--rate-mbps", repr(c["rate_mbps"]), "--preamble-us", repr(c["preamble_us"]),
                "--backoff-us", repr(c["backoff_us"]), "--sense-range-m", repr(c["sense_range_m"]),
                "--queue-packets", str(c["queue_packets"]), "--range-m", repr(range_m),
                "--queue", str(MEDIUM_QUEUE), "--speed", repr(speed), "--seed", str(doc["seed"]),
                "--min-frame-bytes", str(c["beacon_bytes"]),
                "--carries", c["carries"].replace("_", "-"),
                "--fold-us", str(fold_wall_us(doc["dt_s"], speed)),
                "--books-prefix", os.path.join(run, ""), "--positions-stdin"]
        for i in range(uavs):
            p = initial.get(i, (0.0, 0.0, 0.0))
            argv += ["--node", "%s=%s@%r,%r,%r" % (lab_plan.namespace(lab, "agent", i),
                                                   lab_plan.address(lab, "agent", i), *p)]
        self.log_path = os.path.join(books_dir or run, "channel_medium.log")
        self.live_path = os.path.join(books_dir or run, "channel_live.csv")
        argv += ["--live-books", self.live_path]
        self.log = open(self.log_path, "w")
        # Its own session, as the nft session's: stopped by this process after it took the
        # medium's last books (the end of its stdin stops it if this process is killed).
        self.proc = subprocess.Popen(argv, stdin=subprocess.PIPE, stdout=self.log,
                                     stderr=subprocess.STDOUT, text=True, start_new_session=True)
        try:
            self.rules(lab, uavs)
        except (OSError, subprocess.CalledProcessError):
            self.stop()
            raise

    def rules(self, lab, uavs):
        """Waits for the medium to hold every queue, then sends the agents' packets into it."""
        deadline = time.monotonic() + MEDIUM_READY_S
        while "channel_medium: queue" not in self.text():
            if self.proc.poll() is not None or time.monotonic() > deadline:
                raise OSError("the channel medium did not start: " + self.text().strip())
            time.sleep(0.02)
        prefix = "%s.%d.%d/25" % (lab_plan.PREFIX, lab, lab_plan.AGENT_BASE)
        for i in range(uavs):
            subprocess.check_call(
                ["ip", "netns", "exec", lab_plan.namespace(lab, "agent", i), "iptables-legacy",
                 "-t", "mangle", "-A", "POSTROUTING", "-d", prefix, "-p", "udp", "-j", "NFQUEUE",
                 "--queue-num", str(MEDIUM_QUEUE), "--queue-bypass"])

    def text(self):
        with open(self.log_path, errors="replace") as f:
            return f.read()

    def totals(self):
        """(src, dst) -> [copies, collided, queue_dropped, out_of_range, airtime_ms] of the peer
        states so far (the medium's live books: replaced whole every 0.25 s, and at its end)."""
        out = {}
        try:
            with open(self.live_path) as f:
                rows = list(csv.DictReader(f))
        except OSError:
            return out
        for r in rows:
            out[(int(r["src"]), int(r["dst"]))] = [
                int(r["copies"]), int(r["collided"]), int(r["queue_dropped"]),
                int(r["out_of_range"]), float(r["airtime_ms"])]
        return out

    def move(self, pos):
        if len(pos) < self.uavs or self.proc.poll() is not None:
            return
        line = " ".join("%.3f %.3f %.3f" % pos[i] for i in range(self.uavs))
        try:
            self.proc.stdin.write(line + "\n")
            self.proc.stdin.flush()
        except (BrokenPipeError, OSError):
            pass

    def stop(self):
        if self.log.closed:
            return
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.log.close()


class LabController:
    """One lab run's controller: the nft verdict map from the live positions, the partition
    schedule and the books, through one nftables session."""

    def __init__(self, run, lab, doc, books_dir, radio):
        self.medium = None
        net = doc["network"]
        uavs, dt, loss = doc["team"]["uavs"], doc["dt_s"], net["loss"]
        self.run_dir, self.lab, self.uavs, self.dt, self.loss = run, lab, uavs, dt, loss
        self.radio = radio
        self.nft = NftSession(lab_plan.bridge(lab))
        self.schedule = Schedule(run, lab, dt, net["partitions"])
        self.positions = Positions(os.path.join(run, "uavs.csv"), uavs)
        level0 = level(0, loss, None)
        self.current = {(i, j): level0 for i in range(uavs) for j in range(uavs) if i != j}
        self.radio_f = open(os.path.join(run, "radio.csv"), "w", buffering=1)
        self.radio_f.write("wall_s,step,lag_steps,pairs_changed,apply_ms\n")
        self.books = open(os.path.join(run, "network.csv"), "w", buffering=1)
        self.books.write("t_s,src,dst,dist_m,packets,dropped,delay_ms_mean,"
                         "collided,queue_dropped,out_of_range,airtime_ms\n")
        self.last_tx, self.last_rx, self.last_channel = {}, {}, {}
        self.moves = 0  # fresh positions taken (complete steps; several at once count once)
        self.t0 = time.monotonic()
        self.dist_sum = {}  # by ordered pair: [sum, steps] of its distance over the books' interval
        self.stages = [(i, Tail(os.path.join(books_dir, "delay_%s.csv"
                                             % lab_plan.namespace(lab, "agent", i))))
                       for i in range(uavs)] if books_dir else []

    def addr(self, i):
        return lab_plan.address(self.lab, "agent", i)

    def counters(self, name):
        out = {}
        for a, b, n in COUNTER.findall(self.nft.run("list set bridge wildfire " + name)):
            pair = (lab_plan.agent_of(a), lab_plan.agent_of(b))
            if None not in pair:
                out[pair] = int(n)
        return out

    def dist(self, i, j):
        a, b = self.positions.pos.get(i), self.positions.pos.get(j)
        return math.dist(a, b) if a and b else None

    def add_distances(self):
        pos = self.positions.pos
        for i in pos:
            for j in pos:
                if i < j:
                    d = self.dist(i, j)
                    for pair in ((i, j), (j, i)):
                        acc = self.dist_sum.setdefault(pair, [0.0, 0])
                        acc[0] += d
                        acc[1] += 1

    def stage_delays(self):
        """(src, dst) -> [packets, delay sum in ms] of the stages' seconds written so far."""
        out = {}
        for src, tail in self.stages:
            for line in tail.lines():
                f = line.split(",")
                if len(f) != 4 or f[0] == "monotonic_s":
                    continue
                dst = lab_plan.agent_of(f[1])
                if dst is None:
                    continue  # to the fire server or the station (scope all)
                acc = out.setdefault((src, dst), [0, 0.0])
                acc[0] += int(f[2])
                acc[1] += int(f[2]) * float(f[3])
        return out

    def key(self, pair):
        return "%s . %s" % (self.addr(pair[0]), self.addr(pair[1]))

    def element(self, pair, k):
        return "%s : %s" % (self.key(pair), "drop" if k >= LEVELS else "jump l%d" % k)

    def changes(self, exact):
        """The verdicts that move (past the hysteresis, or `exact`): (old keys, new elements)."""
        old, new = [], []
        for pair, k in self.current.items():
            d = self.dist(*pair)
            if d is None:
                continue
            want = level(d, self.loss, self.radio)
            if want != k and (exact or abs(want - k) >= HYSTERESIS or want in (0, LEVELS)
                              or k == LEVELS):
                if k > 0:
                    old.append(self.key(pair))
                if want > 0:
                    new.append(self.element(pair, want))
                self.current[pair] = want
        return old, new

    def update(self, exact=False):
        old, new = self.changes(exact)
        if not old and not new:
            return
        started, applied = time.monotonic(), self.positions.step
        stmts = []
        if old:
            stmts.append("delete element bridge wildfire radio { %s }" % ", ".join(old))
        if new:
            stmts.append("add element bridge wildfire radio { %s }" % ", ".join(new))
        # One line, one transaction; the echo after it says the transaction is done.
        out = self.nft.run("; ".join(stmts) + "\nlist set bridge wildfire cut")
        for line in out.splitlines():
            if line.startswith("Error"):
                print("lab_control: nft refused an update: %s" % line.strip(), file=sys.stderr)
        apply_ms = 1000 * (time.monotonic() - started)
        self.positions.poll()  # how far the station got meanwhile (a completed step stays fresh)
        self.radio_f.write("%.3f,%d,%d,%d,%.2f\n" % (
            started - self.t0, applied, max(0, self.positions.seen - applied),
            max(len(old), len(new)), apply_ms))

    def channel_books(self):
        """(src, dst) -> the channel's columns of network.csv over the interval (the peer states'
        copies it dropped, by cause, and the airtime that carried them), for each pair that
        offered it a copy; {} without a channel."""
        if self.medium is None:
            return {}
        out = {}
        totals = self.medium.totals()
        for pair, now in totals.items():
            last = self.last_channel.get(pair, [0, 0, 0, 0, 0.0])
            if now != last:
                out[pair] = "%d,%d,%d,%.3f" % (now[1] - last[1], now[2] - last[2],
                                               now[3] - last[3], now[4] - last[4])
        self.last_channel.update(totals)
        return out

    def take_books(self):
        tx, rx = self.counters("tx"), self.counters("rx")
        delays = self.stage_delays()
        channel = self.channel_books()
        none = ",,," if self.medium is None else "0,0,0,0.000"  # no channel; nothing dropped
        t_s = max(self.positions.step, 0) * self.dt
        for pair in sorted(set(tx) | set(channel)):
            sent = tx.get(pair, 0) - self.last_tx.get(pair, 0)
            if sent <= 0 and pair not in channel:
                continue
            got = rx.get(pair, 0) - self.last_rx.get(pair, 0)
            acc = self.dist_sum.get(pair)
            d = acc[0] / acc[1] if acc and acc[1] else self.dist(*pair)
            held = delays.get(pair)
            self.books.write("%g,%d,%d,%s,%d,%d,%s,%s\n" % (
                t_s, pair[0], pair[1], "" if d is None else "%.2f" % d, max(0, sent),
                max(0, sent - got), "%.2f" % (held[1] / held[0]) if held else "",
                channel.get(pair, none)))
        self.last_tx.update(tx)
        self.last_rx.update(rx)
        self.dist_sum.clear()

    def start_from(self, initial):
        """The verdicts of step 0 from the initial team (uavs.csv's form), before any process."""
        self.positions.pos.update(start_positions(initial))
        self.positions.step = 0
        self.update(exact=True)

    def serve(self, stop):
        """Follows the run until it ends (summary.json), `stop` is set, or a day has passed."""
        deadline = self.t0 + 24 * 3600
        next_books = self.t0 + BOOKS_EVERY_S
        while not stop and time.monotonic() < deadline:
            ended = os.path.exists(os.path.join(self.run_dir, "summary.json"))
            self.schedule.fire_due(self.nft)
            self.positions.poll()
            if self.positions.take_fresh():
                self.moves += 1
                self.add_distances()
                if self.medium is not None:
                    self.medium.move(self.positions.pos)
                if self.radio is not None:
                    self.update()
            now = time.monotonic()
            if now >= next_books:
                self.take_books()
                next_books = now + BOOKS_EVERY_S
            if ended:
                break
            select.select([], [], [], SCHEDULE_POLL_S if self.schedule.pending() else POLL_S)
        self.positions.close()
        if self.medium is not None:
            self.medium.stop()
        self.take_books()
        self.nft.close()
        cpu = resource.getrusage(resource.RUSAGE_SELF)
        print("lab_control: %d fresh positions (to step %d), %.1f s of CPU in %.1f s" % (
            self.moves, self.positions.step, cpu.ru_utime + cpu.ru_stime,
            time.monotonic() - self.t0), flush=True)


def start_positions(path):
    """The team's positions at step 0 (uavs.csv's form)."""
    out = {}
    with open(path) as f:
        for line in f:
            v = line.split(",")
            if v[0] == "0":
                out[int(v[1])] = (float(v[2]), float(v[3]), float(v[4]))
    return out


def main(argv):
    ap = argparse.ArgumentParser(prog="lab_control.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("lab", type=int)
    ap.add_argument("scenario", help="the run's scenario: --dump-config --json")
    ap.add_argument("--books", help="the lab's books (the delay stages' CSVs)")
    ap.add_argument("--initial", help="the team's start positions (uavs.csv's form, step 0)")
    ap.add_argument("--bin", help="the programs' directory (wildfire_sim, channel_medium)")
    ap.add_argument("--speed", type=float, default=10.0,
                    help="the run's --speed (free running's default: 10)")
    a = ap.parse_args(argv)
    with open(a.scenario) as f:
        doc = json.load(f)
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    bin_dir = a.bin or os.environ.get("WILDFIRE_BIN") or os.path.join(
        os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "build", "bin")
    control = LabController(a.run_dir, a.lab, doc, a.books,
                            distance_radio(doc, a.scenario, bin_dir))
    if a.initial and control.radio is not None:
        control.start_from(a.initial)
    if doc["network"]["radio"]["channel"]["mac"] != "none":
        initial = start_positions(a.initial) if a.initial else {}
        control.medium = Medium(a.run_dir, a.lab, doc, bin_dir, a.speed, a.books, initial)
    print("lab_control: ready", flush=True)
    try:
        control.serve(stop)
    finally:
        if control.medium is not None:
            control.medium.stop()


if __name__ == "__main__":
    try:
        main(sys.argv[1:])
    except (NftSessionError, OSError, ValueError, KeyError, subprocess.CalledProcessError) as e:
        sys.exit("lab_control: %s: %s" % (type(e).__name__, e))
