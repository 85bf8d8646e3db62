"""The capacity rule of the free-running mode, fitted on this machine.

A team of N agents at speed X runs L = 10 N X agent loops a wall second (the paper's 0.1 s step);
each loop receives r peer states (bench_realtime.sh's recv/step, which the range filter and the
beacon period already reduce). Its CPU, in cores, is modelled as

    cpu = L * loop_s + L * r * delivery_s + N * agent_s

loop_s: an agent's step, its telemetry and the station's receipt of it; delivery_s: one peer
state, sent and received; agent_s: what an agent costs per wall second whatever it does (timers,
heartbeats). The three are fitted by least squares over the runs that kept up (under 1% of
their loops overran, 99% of the loops due ran): a run that did not keep up ran fewer loops than
L, so it says nothing of what L costs. A team keeps up when its predicted CPU is at most
`margin` (0.9) of the machine's cores. Dividing delivery_s by Fast DDS's own CPU per delivery on
the same machine (dds_floor --mode exchange) says how far above the floor a delivery is.

    python3 -m wildfire.capacity [--cores C] [--floor-us U] FILE...

FILE: the output of scripts/bench_realtime.sh (any number of calls). scripts/bench_capacity.sh
runs the measurements and then this.
"""
import argparse
import os
import re
import sys

import numpy as np

STEP_S = 0.1  # the paper scenario's step: 10 agent loops a wall second at speed 1

# A row of bench_realtime.sh's table: agents speed interest overruns steps recv/step heard cpu wall_s
ROW = re.compile(
    r"^\s*(\d+)\s+([\d.]+)\s+(\S+)\s+([\d.]+)%\s+([\d.]+)%\s+([\d.]+)\s+([\d.]+)%\s+([\d.]+)\s+([\d.]+)\s*$")


def parse_realtime(text):
    """The runs of one or more bench_realtime.sh outputs, as dicts; other lines are skipped."""
    rows = []
    for line in text.splitlines():
        m = ROW.match(line)
        if not m:
            continue
        n, x, interest, over, steps, recv, heard, cpu, wall = m.groups()
        rows.append({
            "agents": int(n), "speed": float(x), "interest": interest,
            "overruns_pct": float(over), "steps_pct": float(steps),
            "recv_per_step": float(recv), "heard_pct": float(heard),
            "cpu": float(cpu), "wall_s": float(wall),
        })
    return rows


def loops_per_s(row):
    """Agent loops a wall second that the team ran (not the due ones: an overrun skips ahead)."""
    return row["agents"] * row["speed"] / STEP_S * row["steps_pct"] / 100.0


def kept_up(row, max_overruns_pct=1.0, min_steps_pct=99.0):
    return row["overruns_pct"] < max_overruns_pct and row["steps_pct"] >= min_steps_pct


def design(row):
    L = loops_per_s(row)
    return [L, L * row["recv_per_step"], float(row["agents"])]


def fit(rows):
    """(loop_s, delivery_s, agent_s) by least squares over the runs that kept up."""
    used = [r for r in rows if kept_up(r)]
    if len(used) < 3:
        raise ValueError("the fit needs 3 or more runs that kept up, got %d" % len(used))
    a = np.array([design(r) for r in used])
    b = np.array([r["cpu"] for r in used])
    if np.linalg.matrix_rank(a) < 3:
        raise ValueError("the runs that kept up do not tell the three costs apart "
                         "(vary team size, speed and beacon)")
    coef, *_ = np.linalg.lstsq(a, b, rcond=None)
    return tuple(float(c) for c in coef)


def predict(consts, agents, speed, recv_per_step):
    """Predicted CPU in cores of a team of `agents` at `speed`, each loop receiving that many."""
    loop_s, delivery_s, agent_s = consts
    L = agents * speed / STEP_S
    return L * loop_s + L * recv_per_step * delivery_s + agents * agent_s


def max_speed(consts, agents, recv_per_step, cores, margin=0.9):
    """The highest speed whose predicted CPU is margin * cores (0 if even the idle team is over)."""
    loop_s, delivery_s, agent_s = consts
    spare = margin * cores - agents * agent_s
    per_speed = agents / STEP_S * (loop_s + recv_per_step * delivery_s)
    if spare <= 0 or per_speed <= 0:
        return 0.0
    return spare / per_speed


def report(rows, cores, floor_us=None, out=sys.stdout):
    consts = fit(rows)
    loop_s, delivery_s, agent_s = consts
    w = out.write
    w("fit over %d of %d runs (those under 1%% overruns with 99%% of their loops run):\n"
      % (sum(kept_up(r) for r in rows), len(rows)))
    w("  %.1f us per agent loop, %.1f us per peer delivery, %.2f ms per agent per second\n"
      % (1e6 * loop_s, 1e6 * delivery_s, 1e3 * agent_s))
    if floor_us:
        w("  a delivery costs %.2fx Fast DDS's own (%.1f us per delivery in the bare exchange)\n"
          % (1e6 * delivery_s / floor_us, floor_us))
    w("\n%6s %6s %12s %8s %9s %10s %10s  %s\n"
      % ("agents", "speed", "interest", "recv", "cpu", "predicted", "overruns", "kept up"))
    for r in rows:
        p = predict(consts, r["agents"], r["speed"], r["recv_per_step"])
        w("%6d %6g %12s %8.1f %9.2f %10.2f %9.2f%%  %s\n"
          % (r["agents"], r["speed"], r["interest"], r["recv_per_step"], r["cpu"], p,
             r["overruns_pct"], "yes" if kept_up(r) else "no"))
    w("\nthe fastest speed that keeps up on %g cores (predicted CPU <= 0.9 x cores), with each"
      " run's deliveries a loop:\n" % cores)
    seen = set()
    for r in rows:
        key = (r["agents"], r["interest"])
        if key in seen:
            continue
        seen.add(key)
        x = max_speed(consts, r["agents"], r["recv_per_step"], cores)
        w("  %4d agents, %-12s %5.1f states a loop: speed %.1f\n"
          % (r["agents"], r["interest"], r["recv_per_step"], x))
    return consts


def main(argv=None):
    p = argparse.ArgumentParser(
        prog="capacity", description="Fits the free-running capacity rule to bench_realtime.sh's runs.")
    p.add_argument("files", nargs="+", help="bench_realtime.sh outputs")
    p.add_argument("--cores", type=float, default=os.cpu_count(), help="cores to predict for "
                   "(default: this machine's)")
    p.add_argument("--floor-us", type=float, default=None,
                   help="Fast DDS's CPU per delivery here (dds_floor --mode exchange), in us")
    a = p.parse_args(argv)
    if a.cores <= 0:
        p.error("--cores must be > 0")
    rows = []
    for f in a.files:
        try:
            with open(f) as fh:
                rows += parse_realtime(fh.read())
        except OSError as e:
            p.error("%s: %s" % (f, e.strerror))
    if not rows:
        p.error("no bench_realtime.sh rows in %s" % ", ".join(a.files))
    try:
        report(rows, a.cores, a.floor_us)
    except ValueError as e:
        print("capacity: %s" % e, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
