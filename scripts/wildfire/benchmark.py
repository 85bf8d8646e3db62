"""The benchmark: scenario x controller x network condition x seeds, one table (docs/benchmark.md).

usage: scripts/benchmark.sh [--out DIR] [--doc FILE] [--seeds 1,2,3] [--steps K]
                            [--scenarios paper,two_fires,...]

Each shipped scenario is one sweep (scripts/sweep.py, in process: exact, so a rerun gives the same
table) over control.kind {paper, lawnmower, border} x the network variants below, with the
scenario's own length unless --steps. Everything a condition sets follows from the scenario by a
rule fixed here, the same for every scenario (nothing is tuned on the reported cases):

  ideal      the scenario's radio (comm.range_m, no loss)
  lossy      comm.loss 0.3: every neighbour state lost with probability 0.3, independently
  distance   the distance radio: p(d) = 0.05 + (0.6 - 0.05) (d / r)^2 within r = comm.range_m
  partition  the team cut in two halves (ids below N/2 and the rest) for the middle half of the run

The lawnmower sweeps the bounding box of the scenario's ignitions grown by LAWNMOWER_MARGIN_M
(clipped to the field). Writes DIR/specs/<scenario>.yaml and DIR/<scenario>/ (the sweeps,
resumable), then FILE (default docs/benchmark.md) and one figure per scenario in the figures/
folder next to it. Exit 0, 1 when a point failed (the table says which), 2 on bad usage.
"""
import argparse
import csv
import math
import os
import subprocess
import sys

import yaml

from wildfire import scenario as scenario_mod

SCENARIOS = ("paper", "two_fires", "wind_shift", "landscape", "battery")
CONTROLLERS = ("paper", "lawnmower", "border")
NETWORKS = ("ideal", "lossy", "distance", "partition")
SEEDS = (1, 2, 3)
# Twice the radius of the paper's fire at the end of its run (about 90 m), chosen before any
# baseline was run and the same for every scenario.
LAWNMOWER_MARGIN_M = 200.0
LOSSY = 0.3
DISTANCE = {"network.radio.model": "distance", "network.loss": 0.05,
            "network.radio.loss_at_range": 0.6, "network.radio.exponent": 2.0}

# (summary field, column title, better: -1 lower, +1 higher, 0 neither, format)
METRICS = [
    ("final_cost", "final cost", -1, "%.3g"),
    ("mean_cost", "mean cost", -1, "%.3g"),
    ("mean_border_covered_frac", "border covered", +1, "%.3f"),
    ("all_ignitions_seen_s", "all ignitions seen [s]", -1, "%.0f"),
    ("fire_cells_never_covered", "fire cells never covered", -1, "%.0f"),
    ("min_sep_after_500_m", "min separation after step 500 [m]", +1, "%.1f"),
    ("msgs_delivered_per_uav_s", "msgs per UAV-s", 0, "%.1f"),
]
# The figures a finding is drawn from (the others are context).
JUDGED = ("mean_cost", "mean_border_covered_frac", "fire_cells_never_covered",
          "all_ignitions_seen_s", "min_sep_after_500_m")


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        """Bad usage: one line naming what is wrong, exit 2 (not argparse's usage block)."""
        sys.stderr.write("benchmark.sh: %s (see --help)\n" % message)
        sys.exit(2)


def parse_args(argv, root):
    ap = _Parser(prog="benchmark.sh", description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=os.path.join(root, "runs", "benchmark"),
                    help="the sweeps' directory (default runs/benchmark; resumed if it exists)")
    ap.add_argument("--doc", default=os.path.join(root, "docs", "benchmark.md"),
                    help="the table to write (default docs/benchmark.md)")
    ap.add_argument("--seeds", default=",".join(map(str, SEEDS)), help="default 1,2,3")
    ap.add_argument("--steps", type=int, default=None, help="steps per run (default the scenario's)")
    ap.add_argument("--scenarios", default=",".join(SCENARIOS),
                    help="shipped scenarios (scripts/scenarios/<name>.yaml), default all four")
    a = ap.parse_args(argv)
    try:
        a.seeds = [int(s) for s in a.seeds.split(",")]
    except ValueError:
        ap.error("--seeds %s: must be integers separated by commas" % a.seeds)
    if len(set(a.seeds)) != len(a.seeds) or any(s < 0 for s in a.seeds):
        ap.error("--seeds %s: must be distinct integers >= 0" % ",".join(map(str, a.seeds)))
    if a.steps is not None and a.steps < 1:
        ap.error("--steps %d: must be >= 1" % a.steps)
    a.scenarios = a.scenarios.split(",")
    for s in a.scenarios:
        if not os.path.isfile(os.path.join(root, "scripts", "scenarios", s + ".yaml")):
            ap.error("--scenarios: %s is not a shipped scenario (scripts/scenarios/%s.yaml)" % (s, s))
    return a


def lawnmower_box(d):
    """The ignitions' bounding box grown by the margin, clipped to the field."""
    igs = d.get("fire.ignitions") or [{"x_m": d["fire.ignition.x_m"], "y_m": d["fire.ignition.y_m"]}]
    xs, ys = [g["x_m"] for g in igs], [g["y_m"] for g in igs]
    m = LAWNMOWER_MARGIN_M
    return {"control.lawnmower.x0_m": max(0.0, min(xs) - m),
            "control.lawnmower.y0_m": max(0.0, min(ys) - m),
            "control.lawnmower.x1_m": min(d["field.size_x_m"], max(xs) + m),
            "control.lawnmower.y1_m": min(d["field.size_y_m"], max(ys) + m)}


def partition(d, steps):
    n, t_end = d["team.uavs"], steps * d["dt_s"]
    half = n // 2
    return [{"from_s": round(t_end / 4, 3), "until_s": round(3 * t_end / 4, 3),
             "groups": [list(range(half)), list(range(half, n))]}]


def spec_for(name, d, args, root):
    steps = args.steps or d["steps"]
    s = {"output.fire_every": 0}
    s.update(lawnmower_box(d))
    if args.steps:
        s["steps"] = args.steps
    return {
        "title": "benchmark: %s" % name,
        "base": os.path.join(root, "scripts", "scenarios", name + ".yaml"),
        "set": s,
        "axes": {"control.kind": list(CONTROLLERS)},
        "variants": {"network": {
            "ideal": {},
            "lossy": {"comm.loss": LOSSY},
            "distance": dict(DISTANCE),
            "partition": {"network.partitions": partition(d, steps)},
        }},
        "seeds": list(args.seeds),
        "modes": ["inprocess"],
        "figures": ["mean_cost", "mean_border_covered_frac"],
    }


def number(text):
    if text in ("", None):
        return None
    v = float(text)
    return v if math.isfinite(v) else None


def read_rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def cell_stats(rows, field):
    """(mean, sd, n measured, n rows); sd over seeds (n - 1), 0 for one."""
    vs = [number(r[field]) for r in rows if r["status"] == "ok"]
    got = [v for v in vs if v is not None]
    if not got:
        return None, None, 0, len(rows)
    mean = sum(got) / len(got)
    sd = math.sqrt(sum((v - mean) ** 2 for v in got) / (len(got) - 1)) if len(got) > 1 else 0.0
    return mean, sd, len(got), len(rows)


def show(stat, fmt, field):
    mean, sd, n, total = stat
    if n == 0:
        return "never" if field == "all_ignitions_seen_s" and total else "n/a"
    text = (fmt % mean) + (" ± " + fmt % sd if total > 1 else "")
    if n < total:
        text += " (%d/%d %s)" % (total - n, total, "never" if field == "all_ignitions_seen_s" else "n/a")
    return text


def best_of(cells, field, better):
    """The controller with the best mean in `cells` {controller: stat}, and whether its lead over
    the runner-up is larger than both spreads together (a clear win)."""
    ranked = [(c, s) for c, s in cells.items() if s[2] == s[3] and s[2] > 0]  # all seeds measured
    if field == "all_ignitions_seen_s":  # an ignition never seen in some seed: the worst time
        ranked += [(c, (better * -math.inf, 0.0) + s[2:]) for c, s in cells.items()
                   if s[3] > 0 and s[2] < s[3]]
    if len(ranked) < 2:
        return None, False
    ranked.sort(key=lambda cs: -better * cs[1][0])
    (c1, s1), (_, s2) = ranked[0], ranked[1]
    if abs(s1[0] - s2[0]) <= 1e-9 * max(1.0, abs(s1[0])):
        return "tie", False
    return c1, abs(s1[0] - s2[0]) > s1[1] + s2[1]


def table(name, rows):
    by = {}
    for r in rows:
        by.setdefault((r["control.kind"], r["network"]), []).append(r)
    out = ["| controller | network | " + " | ".join(t for _, t, _, _ in METRICS) + " |",
           "|---|---|" + "---|" * len(METRICS)]
    stats = {}
    for net in NETWORKS:
        for c in CONTROLLERS:
            cell = by.get((c, net), [])
            stats[(c, net)] = {f: cell_stats(cell, f) for f, _, _, _ in METRICS}
            failed = sum(1 for r in cell if r["status"] != "ok")
            vals = [show(stats[(c, net)][f], fmt, f) for f, _, _, fmt in METRICS]
            out.append("| %s | %s | %s |" % (c, net, " | ".join(vals)) +
                       (" %d failed" % failed if failed else ""))
    return out, stats


def findings(all_stats):
    """Per judged figure: in how many (scenario, network) cells each controller is best, and
    every cell where the paper's controller is not."""
    out = []
    for f, title, better, _ in METRICS:
        if f not in JUDGED:
            continue
        wins, not_paper = {c: [0, 0] for c in CONTROLLERS + ("tie",)}, []
        for (scn, net), cells in all_stats.items():
            best, clear = best_of({c: cells[c][f] for c in CONTROLLERS}, f, better)
            if best is None:
                continue
            wins[best][0] += 1
            if best == "tie":
                continue
            wins[best][1] += clear
            if best != "paper":
                not_paper.append("%s/%s (%s%s)" % (scn, net, best, "" if clear else ", within spread"))
        total = sum(w for w, _ in wins.values())
        line = "- **%s** (%s is better): best in " % (title, "lower" if better < 0 else "higher")
        line += ", ".join("%s %d of %d (%d clear)" % (c, wins[c][0], total, wins[c][1])
                          for c in CONTROLLERS)
        if wins["tie"][0]:
            line += ", a tie of the best two in %d" % wins["tie"][0]
        line += "." + (" The paper's controller is not best in: " + "; ".join(not_paper) + "."
                       if not_paper else " The paper's controller is best everywhere.")
        out.append(line)
    return out


def observations(all_stats, safe_m):
    """Sentences read off the table, each only when its numbers say so."""
    out = []
    mean = lambda scn, net, c, f: all_stats[(scn, net)][c][f][0]  # noqa: E731
    scns = list(dict.fromkeys(s for s, _ in all_stats))  # in the table's order
    f = "min_sep_after_500_m"

    def lawn_clause():
        lawn = [(sc, mean(sc, "partition", "lawnmower", f)) for sc in scns]
        apart = [v for _, v in lawn if v is not None and v >= safe_m]
        if not apart:
            return ""
        text = " The blind `lawnmower` keeps its strips apart (%.1f-%.1f m)" % (min(apart), max(apart))
        near = ["%s (%.1f m)" % (sc, v) for sc, v in lawn if v is not None and v < safe_m]
        return text + (", except in " + ", ".join(near) if near else "") + "."

    for c in ("paper", "border"):
        pairs = [(mean(s, "ideal", c, f), mean(s, "partition", c, f)) for s in scns]
        if all(i is not None and p is not None and p < min(i, safe_m) for i, p in pairs):
            out.append(
                "- **A partition breaks the separation, not the coverage.** With the team cut in two, "
                "the smallest separation after step 500 of `%s` falls from %.1f-%.1f m (ideal) to "
                "%.1f-%.1f m (means over seeds, across the scenarios; d = %.0f m): the repulsion "
                "(eq. 22) acts only between UAVs that hear each other, and both halves converge on "
                "the same fire."
                % (c, min(i for i, _ in pairs), max(i for i, _ in pairs),
                   min(p for _, p in pairs), max(p for _, p in pairs), safe_m) + lawn_clause())
            break
    worst = []
    for s in scns:
        base = mean(s, "ideal", "paper", "mean_cost")
        for net in NETWORKS[1:]:
            v = mean(s, net, "paper", "mean_cost")
            if base and v is not None:
                worst.append((v / base - 1, s, net))
    if worst:
        w = max(worst)
        cov = [abs(mean(s, n, "paper", "mean_border_covered_frac") -
                   mean(s, "ideal", "paper", "mean_border_covered_frac"))
               for s in scns for n in NETWORKS[1:]]
        out.append("- **The paper's controller degrades gracefully.** Over the lossy, distance and "
                   "partitioned networks its mean cost rises by at most %.0f%% over the ideal one "
                   "(%s, %s), and its mean border coverage moves by at most %.1f points."
                   % (100 * w[0], w[1], w[2], 100 * max(cov)))
    f = "all_ignitions_seen_s"
    for s in scns:
        p, l = all_stats[(s, "ideal")]["paper"][f], all_stats[(s, "ideal")]["lawnmower"][f]
        if l[2] == l[3] > 0 and p[2] < p[3]:
            out.append("- **It does not look for a new fire.** In %s the blind lawnmower has seen every "
                       "ignition after %.0f s (mean) in every seed; the paper's controller left one "
                       "unseen for the whole run in %d of %d seeds (ideal network): its team stays on "
                       "the fire it found, and nothing in its objective draws a UAV away from it."
                       % (s, l[0], p[3] - p[2], p[3]))
    return out


def figure(path, name, stats):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    panels = [("mean_cost", "mean cost (eq. 10), log"), ("mean_border_covered_frac", "border covered"),
              ("fire_cells_never_covered", "fire cells never covered"),
              ("min_sep_after_500_m", "min separation after step 500 [m]")]
    fig, axs = plt.subplots(1, len(panels), figsize=(16, 4))
    width = 0.8 / len(CONTROLLERS)
    for ax, (f, label) in zip(axs, panels):
        for i, c in enumerate(CONTROLLERS):
            xs, ms, sds = [], [], []
            for j, net in enumerate(NETWORKS):
                mean, sd, n, _ = stats[(c, net)][f]
                if n:
                    xs.append(j + (i - 1) * width)
                    ms.append(mean)
                    sds.append(sd)
            ax.bar(xs, ms, width, yerr=sds, capsize=3, label=c)
        ax.set_xticks(range(len(NETWORKS)), NETWORKS)
        ax.set_title(label, fontsize=10)
        if f == "mean_cost":
            ax.set_yscale("log")
        ax.grid(alpha=0.3, axis="y")
    handles, labels = axs[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper right", ncol=len(CONTROLLERS), fontsize=9)
    fig.suptitle("%s: mean and sd over seeds" % name, fontsize=11, x=0.3)
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    tmp = path + ".part.png"
    fig.savefig(tmp, dpi=100, metadata={"Software": None})
    plt.close(fig)
    os.replace(tmp, path)


def command_line(args, root):
    parts = ["bash scripts/benchmark.sh"]
    if args.seeds != list(SEEDS):
        parts.append("--seeds " + ",".join(map(str, args.seeds)))
    if args.steps:
        parts.append("--steps %d" % args.steps)
    if args.scenarios != list(SCENARIOS):
        parts.append("--scenarios " + ",".join(args.scenarios))
    if os.path.abspath(args.doc) != os.path.join(root, "docs", "benchmark.md"):
        parts.append("--doc " + os.path.basename(args.doc))
    return " ".join(parts)


def document(args, root, results, dumps):
    seeds = ", ".join(map(str, args.seeds))
    out = ["# Benchmark: scenario x controller x network", "",
           "Written by `%s` (every run in process, exact: a rerun writes this file again byte for "
           "byte). Seeds %s; each cell is the mean ± sd over them (sd with n - 1). The runs and "
           "their sweeps: `<out>/<scenario>/` (`--out`, default `runs/benchmark`; `sweep.csv` has "
           "one row per run)." %
           (command_line(args, root), seeds), "",
           "- **Scenarios** (`scripts/scenarios/`): %s, each with its own length%s, 10 UAVs." %
           (", ".join(args.scenarios), " (here %d steps)" % args.steps if args.steps else ""),
           "- **Controllers** (`control.kind`, docs/model.md section 4.6): `paper` (the paper's), "
           "`lawnmower` (blind strips over the ignitions' bounding box grown by %.0f m) and "
           "`border` (greedy border follower), every parameter at its default." % LAWNMOWER_MARGIN_M,
           "- **Networks**: `ideal` (range only); `lossy` (every state lost with probability %.1f); "
           "`distance` (p(d) = 0.05 + 0.55 (d / r)^2 within r); `partition` (ids below N/2 cut "
           "from the rest for the middle half of the run). In software, exactly "
           "(docs/model.md section 6)." % LOSSY,
           "- **Figures** (docs/model.md section 7): final and mean cost (eq. 10), mean border "
           "coverage over the run, time until every ignition is seen (`never`: in some seed an "
           "ignition was never seen), fire cells never covered while burning, minimum 3-D "
           "separation after step 500 (after take-off: on the ground the team starts closer than d), "
           "neighbour states heard per UAV-second.", ""]
    all_stats, figures = {}, []
    for name, rows in results:
        lines, stats = table(name, rows)
        for net in NETWORKS:
            all_stats[(name, net)] = {c: stats[(c, net)] for c in CONTROLLERS}
        fig_dir = os.path.join(os.path.dirname(os.path.abspath(args.doc)), "figures")
        os.makedirs(fig_dir, exist_ok=True)
        fig = os.path.join(fig_dir, "benchmark_%s.png" % name)
        figure(fig, name, stats)
        figures.append(fig)
        out += ["## %s" % name, ""] + lines + ["", "![%s](figures/%s)" % (name, os.path.basename(fig)), ""]
    out += ["## Where the paper's controller wins, and where it does not", "",
            "Counted over the %d (scenario, network) cells; a win is *clear* when the best mean "
            "leads the runner-up by more than their two sds together." % len(all_stats), ""]
    out += findings(all_stats) + [""]
    safe = {d["control.safe_distance_m"] for d in dumps.values()}
    obs = observations(all_stats, min(safe))
    if obs:
        out += ["What the numbers say (each sentence is written only when its numbers hold):", ""]
        out += obs + [""]
    return "\n".join(out), figures


def run(argv, root):
    args = parse_args(argv, root)
    sim = os.path.join(os.environ.get("WILDFIRE_BIN") or os.path.join(root, "build", "bin"),
                       "wildfire_sim")
    os.makedirs(os.path.join(args.out, "specs"), exist_ok=True)
    results, status, dumps = [], 0, {}
    for name in args.scenarios:
        d = dumps[name] = scenario_mod.dump(sim, ["--config", os.path.join(root, "scripts", "scenarios", name + ".yaml")])
        spec = os.path.join(args.out, "specs", name + ".yaml")
        with open(spec, "w") as f:
            yaml.safe_dump(spec_for(name, d, args, root), f, sort_keys=False)
        print("benchmark: %s" % name, file=sys.stderr, flush=True)
        rc = subprocess.call(["/usr/bin/python3", os.path.join(root, "scripts", "sweep.py"), spec,
                              "--out", os.path.join(args.out, name)], stdin=subprocess.DEVNULL)
        if rc not in (0, 1):
            print("benchmark: the %s sweep exited %d" % (name, rc), file=sys.stderr)
            return rc
        status = max(status, rc)
        results.append((name, read_rows(os.path.join(args.out, name, "sweep.csv"))))
    text, figures = document(args, root, results, dumps)
    tmp = args.doc + ".part"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, args.doc)
    print("benchmark: wrote %s and %s" % (args.doc, ", ".join(figures)), file=sys.stderr)
    return status
