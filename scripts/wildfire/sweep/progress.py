"""The sweep's progress: a line on a terminal, one plain line per event otherwise."""
import os
import sys
import time


def format_duration(s):
    s = int(round(s))
    if s < 60:
        return "%ds" % s
    if s < 3600:
        return "%dm%02ds" % (s // 60, s % 60)
    return "%dh%02dm" % (s // 3600, (s % 3600) // 60)


class Reporter:
    """A progress line on a terminal; one plain line per event otherwise."""

    def __init__(self, sweep, points, todo, stream=sys.stderr):
        self.sweep, self.stream = sweep, stream
        self.tty = stream.isatty()
        self.total = len(points)
        self.done = len(points) - len(todo)
        self.failed = 0
        self.drawn = False
        self.last_draw = 0.0
        # Seconds per step by mode, from every finished point of this directory (earlier calls too).
        self.rate = {}
        for p in points:
            rec = sweep.record(p)
            if rec and rec.get("status") == "ok" and rec.get("wall_time_s") and p.steps:
                self.add_rate(p.mode, rec["wall_time_s"], p.steps)
        self.todo = list(todo)

    def add_rate(self, mode, wall, steps):
        w, s = self.rate.get(mode, (0.0, 0))
        self.rate[mode] = (w + wall, s + steps)

    def write(self, line):
        if self.tty and self.drawn:
            self.stream.write("\r\x1b[K")
            self.drawn = False
        self.stream.write(line + "\n")
        self.stream.flush()

    def note(self, line):
        self.write("sweep: " + line)

    def started(self, p, domain=None, node=None):
        if not self.tty:
            self.write("sweep: start %s%s%s" % (p.name, "" if domain is None else " (domain %d)" % domain,
                                                "" if node is None else " on node %s" % node))

    def finished(self, p, rec):
        self.done += 1
        self.todo = [q for q in self.todo if q.name != p.name]
        if rec["status"] == "ok":
            self.add_rate(p.mode, rec["wall_time_s"], p.steps)
            if not self.tty:
                self.write("sweep: [%d/%d] ok %s in %.1f s" % (self.done, self.total, p.name,
                                                              rec["wall_time_s"]))
        else:
            self.failed += 1
            self.write("sweep: [%d/%d] %s %s: %s (logs: %s)" % (
                self.done, self.total, rec["status"].upper(), p.name, rec["error"],
                os.path.join(self.sweep.out, rec["logs"])))

    def time_left(self, runner):
        """Estimated from finished points' wall time per step, per mode, over its parallelism."""
        left, unknown = 0.0, set()
        now = time.monotonic()
        running = {r.point.name: r for r in runner.running}
        by_mode = {}
        for p in self.todo:
            by_mode.setdefault(p.mode, []).append(p)
        for mode, ps in by_mode.items():
            if mode not in self.rate or not self.rate[mode][1]:
                unknown.add(mode)
                continue
            per_step = self.rate[mode][0] / self.rate[mode][1]
            work = 0.0
            for p in ps:
                est = per_step * p.steps
                if p.name in running:
                    est = max(0.0, est - (now - running[p.name].started))
                work += est
            parallel = (min(runner.jobs, 2) if runner.jobs_given else 1) if ps[0].distributed else runner.jobs
            left += work / max(1, parallel)
        text = "~%s left" % format_duration(left)
        if unknown:
            text += " (+ %s: no estimate yet)" % ", ".join(sorted(unknown))
        return text

    def tick(self, runner, force=False):
        if not self.tty:
            return
        now = time.monotonic()
        if not force and now - self.last_draw < 0.25:
            return
        self.last_draw = now
        line = "sweep: %d/%d done, %d pending, %d running, %d failed, %s" % (
            self.done, self.total, len(runner.pending), len(runner.running), self.failed,
            self.time_left(runner))
        self.stream.write("\r\x1b[K" + line)
        self.stream.flush()
        self.drawn = True

    def close(self):
        if self.tty and self.drawn:
            self.stream.write("\n")
            self.stream.flush()
            self.drawn = False

