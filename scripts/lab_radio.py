#!/usr/bin/python3
"""The network lab's radio and its books (run_swarm.sh --netns runs it in every lab run).

  lab_radio.py RUN_DIR LAB UAVS DT_S LOSS RADIO [BOOKS_DIR [INITIAL_UAVS_CSV]]

RADIO is "fixed" or "distance/RANGE_M/LOSS_AT_RANGE/EXPONENT" (scenario.py swarm-fields).

The lab's bridge sends a packet from agent A to agent B through the chain of the pair's loss
level in its map `radio` (level k drops with probability k / 200; scripts/netlab.sh up sets
every pair to network.loss). With the distance radio this process keeps a pair's level at
200 p(d), moved when it is HYSTERESIS levels off (or the pair crosses the range), where d is the pair's
distance in the ground station's latest complete step of RUN_DIR/uavs.csv (complete when
every UAV has its row, or the next step begins; before the first, the team's start positions,
step 0 of INITIAL_UAVS_CSV; "lab_radio: ready" on stdout once they are in place) and

    p(d) = loss + (loss_at_range - loss) (d / range_m)^exponent   for d <= range_m, 1 beyond.

Each update is one nftables transaction (one line to a long-lived `nft -i`, renewed every
thousand commands: scripts/wildfire/nft_session.py) holding only the
pairs whose interval changed, so the network always has one consistent picture. Every update
is a row of RUN_DIR/radio.csv: wall_s, step (of the positions), lag_steps (how many steps the
station had recorded past them once the update was in place), pairs_changed, apply_ms.

Every second of wall time, and once at the end, the bridge's counters (RTPS user-data packets
per ordered pair, before and after its drops) go to RUN_DIR/network.csv:
t_s,src,dst,dist_m,packets,dropped,delay_ms_mean, a row for each pair that carried a packet
in the interval (t_s: the run's simulated time at the sample; dist_m: the pair's mean distance
over the steps of the interval; delay_ms_mean: what the sender's delay stage, whose books are
BOOKS_DIR/delay_wf<LAB>-a<i>.csv, held the pair's packets for in its seconds that ended in the
interval, empty without a stage). In every lab run.

Ends when the run ends (its summary is written) or on SIGTERM, after the last books; bounded.
"""
import math
import os
import re
import select
import signal
import sys
import time

from wildfire.nft_session import NftSession, NftSessionError

POLL_S = 0.02
LEVELS = 200  # the bridge's loss levels: level k drops k / LEVELS of the packets
HYSTERESIS = 2  # a pair's level moves when the wanted one is this far off: p within 0.01
BOOKS_EVERY_S = 1.0
COUNTER = re.compile(r"198\.18\.\d+\.(\d+) \. 198\.18\.\d+\.(\d+) counter packets (\d+)")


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
    """The UAVs' positions of the station's latest complete step (uavs.csv)."""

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
                    self.step, self.pos, new = self.open_step, self.open, True
                self.open_step, self.open = step, {}
            self.open[uav] = (float(f[2]), float(f[3]), float(f[4]))
            self.seen = step
            if len(self.open) == self.uavs:  # every UAV's row: complete now
                self.step, self.pos, new = step, self.open, True
                self.open = {}
        self.fresh = self.fresh or new

    def close(self):
        if self.open:
            self.step, self.pos, self.open = self.open_step, self.open, {}


def level(d, loss, radio):
    if radio is None:
        return int(loss * LEVELS + 0.5)
    range_m, at_range, exponent = radio
    if d > range_m:
        return LEVELS
    p = loss + (at_range - loss) * (d / range_m) ** exponent
    return min(LEVELS - 1, max(0, int(p * LEVELS + 0.5)))  # within range never all


class LabRadio:
    """The radio of one lab run: the nft verdict map from the live positions, and the books."""

    def __init__(self, run, lab, uavs, dt, loss, radio, books_dir):
        self.run_dir, self.lab, self.uavs, self.dt, self.loss, self.radio = (
            run, lab, uavs, dt, loss, radio)
        # Two sessions: an update never waits behind a listing of the books.
        self.updater = NftSession("wf%d-br" % lab)
        self.lister = NftSession("wf%d-br" % lab)
        self.positions = Positions(os.path.join(run, "uavs.csv"), uavs)
        level0 = level(0, loss, None)
        self.current = {(i, j): level0 for i in range(uavs) for j in range(uavs) if i != j}
        self.radio_f = open(os.path.join(run, "radio.csv"), "w", buffering=1)
        self.radio_f.write("wall_s,step,lag_steps,pairs_changed,apply_ms\n")
        self.books = open(os.path.join(run, "network.csv"), "w", buffering=1)
        self.books.write("t_s,src,dst,dist_m,packets,dropped,delay_ms_mean\n")
        self.last_tx, self.last_rx = {}, {}
        self.t0 = time.monotonic()
        self.dist_sum = {}  # by ordered pair: [sum, steps] of its distance over the books' interval
        self.stages = [(i, Tail(os.path.join(books_dir, "delay_wf%d-a%d.csv" % (lab, i))))
                       for i in range(uavs)] if books_dir else []

    def addr(self, i):
        return "198.18.%d.%d" % (self.lab, 128 + i)

    def counters(self, name):
        return {(int(a) - 128, int(b) - 128): int(n) for a, b, n in
                COUNTER.findall(self.lister.run("list set bridge wildfire " + name))}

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
                dst = int(f[1].rsplit(".", 1)[1]) - 128
                if dst < 0:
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
        out = self.updater.run("; ".join(stmts) + "\nlist set bridge wildfire cut")
        for line in out.splitlines():
            if line.startswith("Error"):
                print("lab_radio: nft refused an update: %s" % line.strip(), file=sys.stderr)
        apply_ms = 1000 * (time.monotonic() - started)
        self.positions.poll()  # how far the station got meanwhile (a completed step stays fresh)
        self.radio_f.write("%.3f,%d,%d,%d,%.2f\n" % (
            started - self.t0, applied, max(0, self.positions.seen - applied),
            max(len(old), len(new)), apply_ms))

    def take_books(self):
        tx, rx = self.counters("tx"), self.counters("rx")
        delays = self.stage_delays()
        t_s = max(self.positions.step, 0) * self.dt
        for pair in sorted(tx):
            sent = tx[pair] - self.last_tx.get(pair, 0)
            if sent <= 0:
                continue
            got = rx.get(pair, 0) - self.last_rx.get(pair, 0)
            acc = self.dist_sum.get(pair)
            d = acc[0] / acc[1] if acc and acc[1] else self.dist(*pair)
            held = delays.get(pair)
            self.books.write("%g,%d,%d,%s,%d,%d,%s\n" % (
                t_s, pair[0], pair[1], "" if d is None else "%.2f" % d, sent, max(0, sent - got),
                "%.2f" % (held[1] / held[0]) if held else ""))
        self.last_tx.update(tx)
        self.last_rx.update(rx)
        self.dist_sum.clear()

    def start_from(self, initial):
        """The verdicts of step 0 from the initial team (uavs.csv's form), before any process."""
        with open(initial) as f:
            for line in f:
                v = line.split(",")
                if v[0] == "0":
                    self.positions.pos[int(v[1])] = (float(v[2]), float(v[3]), float(v[4]))
        self.positions.step = 0
        self.update(exact=True)

    def serve(self, stop):
        """Follows the run until it ends (summary.json), `stop` is set, or a day has passed."""
        deadline = self.t0 + 24 * 3600
        next_books = self.t0 + BOOKS_EVERY_S
        while not stop and time.monotonic() < deadline:
            ended = os.path.exists(os.path.join(self.run_dir, "summary.json"))
            self.positions.poll()
            if self.positions.take_fresh():
                self.add_distances()
                if self.radio is not None:
                    self.update()
            now = time.monotonic()
            if now >= next_books:
                self.take_books()
                next_books = now + BOOKS_EVERY_S
            if ended:
                break
            select.select([], [], [], POLL_S)
        self.positions.close()
        self.take_books()
        self.updater.close()
        self.lister.close()


def main():
    run, lab, uavs, dt, loss, radio_arg = sys.argv[1:7]
    books_dir = sys.argv[7] if len(sys.argv) > 7 else None
    initial = sys.argv[8] if len(sys.argv) > 8 else None
    radio = None
    if radio_arg != "fixed":
        _, r, a, e = radio_arg.split("/")
        radio = (float(r), float(a), float(e))
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    lab_radio = LabRadio(run, int(lab), int(uavs), float(dt), float(loss), radio, books_dir)
    if initial and radio is not None:
        lab_radio.start_from(initial)
    print("lab_radio: ready", flush=True)
    lab_radio.serve(stop)


if __name__ == "__main__":
    try:
        main()
    except NftSessionError as e:
        sys.exit("lab_radio: %s" % e)
