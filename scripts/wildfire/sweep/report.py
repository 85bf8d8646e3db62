"""Results: sweep.csv, sweep.md and the plots, from the points' records and summaries."""
import csv
import itertools
import os
import sys

from wildfire.sweep.points import name_text
from wildfire.sweep.spec import FIGURE_FALLBACK, FIGURE_LABELS, SUMMARY_FIELDS
from wildfire.sweep.store import now_text, read_json, write_atomic


def rows_for(sweep, spec, points):
    """One row per point that has a result; summary fields absent or not applicable are None."""
    rows = []
    for p in points:
        rec = sweep.record(p)
        if rec is None or rec.get("status") == "running" or rec.get("identity") != p.identity():
            continue
        summary = read_json(os.path.join(sweep.run_dir(p), "summary.json")) or {}
        row = {"point": p.name, "mode": p.mode}
        for k in spec["axes"]:
            row[k] = p.params[k]
        row.update({"seed": p.seed, "status": rec.get("status"), "exit_status": rec.get("exit_status"),
                    "error": rec.get("error", ""), "wall_time_s": rec.get("wall_time_s")})
        for f in SUMMARY_FIELDS:
            v = summary.get(f)
            if f == "agents_lost":
                v = len(v) if isinstance(v, list) else None
            # summary.json writes -1 for "not reached" / "not measured" (a run that is too short,
            # a team that never all saw fire): no number to average.
            if f in ("min_sep_after_500_m", "all_see_fire_step") and isinstance(v, (int, float)) and v < 0:
                v = None
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                v = None
            row[f] = v
        row["run_dir"] = rec.get("run_dir")
        row["logs"] = rec.get("logs")
        rows.append(row)
    return rows


def write_csv(sweep, spec, rows):
    cols = (["point", "mode"] + list(spec["axes"]) + ["seed", "status", "exit_status", "error",
            "wall_time_s"] + list(SUMMARY_FIELDS) + ["run_dir", "logs"])
    tmp = sweep.path("sweep.csv.part")
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for row in rows:
            w.writerow(["" if row.get(c) is None else
                        name_text(row[c]) if c in spec["axes"] else row[c] for c in cols])
    os.replace(tmp, sweep.path("sweep.csv"))


def group_rows(spec, rows):
    """{(mode, axis values...): [rows over seeds]} in the spec's order."""
    groups = {}
    for row in rows:
        key = (row["mode"],) + tuple(name_text(row[k]) for k in spec["axes"])
        groups.setdefault(key, []).append(row)
    return groups


def values(rows, figure):
    return [r[figure] for r in rows if r["status"] == "ok" and r.get(figure) is not None]


def fmt(v):
    if v is None:
        return ""
    if isinstance(v, int) or abs(v) >= 1000:
        return "%.0f" % v
    return "%.4g" % v


def write_markdown(sweep, spec, spec_sha, rows, n_points):
    figures = ["wall_time_s"] + list(SUMMARY_FIELDS)
    out = ["# Sweep%s" % (": " + spec["title"] if spec["title"] else ""), "",
           "Spec `%s` (sha256 %s), %d points, %d with results, %d failed; written %s." % (
               os.path.basename(sweep.path("spec.yaml")), spec_sha[:12], n_points, len(rows),
               sum(r["status"] != "ok" for r in rows), now_text()), "",
           "Each cell: mean over the seeds that completed, and in brackets the spread over those "
           "seeds as min-max. `ok` counts completed seeds. An empty cell: no completed seed has "
           "the figure (e.g. border coverage from step 1500 in a shorter run).", ""]
    head = ["mode"] + list(spec["axes"]) + ["ok"] + figures
    out.append("| " + " | ".join(head) + " |")
    out.append("|" + "---|" * len(head))
    for key, group in group_rows(spec, rows).items():
        cells = list(key) + ["%d/%d" % (sum(r["status"] == "ok" for r in group), len(group))]
        for f in figures:
            vs = values(group, f)
            if not vs:
                cells.append("")
            elif len(vs) == 1 or min(vs) == max(vs):
                cells.append(fmt(sum(vs) / len(vs)))
            else:
                cells.append("%s (%s-%s)" % (fmt(sum(vs) / len(vs)), fmt(min(vs)), fmt(max(vs))))
        out.append("| " + " | ".join(cells) + " |")
    failed = [r for r in rows if r["status"] != "ok"]
    if failed:
        out += ["", "## Failed points", ""]
        for r in failed:
            out.append("- `%s`: %s, exit status %s: %s (logs `%s`, run `%s`)" % (
                r["point"], r["status"], r["exit_status"], r["error"], r["logs"], r["run_dir"]))
    write_atomic(sweep.path("sweep.md"), "\n".join(out) + "\n")


def axis_positions(vals):
    """Numeric axes plot at their values; any other axis at evenly spaced positions."""
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals):
        return [float(v) for v in vals], None
    return list(range(len(vals))), [name_text(v) for v in vals]


def write_plots(sweep, spec, rows):
    """DIR/<figure>.png: line plots (one axis), heat maps (two axes), points per mode (none)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    written = []
    axes = list(spec["axes"])
    modes = [m for m in spec["modes"] if any(r["mode"] == m for r in rows)]
    groups = group_rows(spec, rows)
    for figure in spec["figures"]:
        shown = figure
        if not any(values(g, figure) for g in groups.values()) and figure in FIGURE_FALLBACK:
            shown = FIGURE_FALLBACK[figure]  # every run is too short for this figure
        if not any(values(g, shown) for g in groups.values()):
            print("sweep: no completed point has %s: %s.png not drawn" % (figure, figure),
                  file=sys.stderr)
            continue
        label = FIGURE_LABELS[shown]
        title = (spec["title"] + "\n" if spec["title"] else "") + shown
        if shown != figure:
            title += "\n(every run is too short for %s)" % figure
        if len(axes) == 2:
            fig = heat_maps(plt, spec, groups, modes, shown, label, title)
        else:
            fig = line_plot(plt, spec, groups, modes, shown, label, title)
        path = sweep.path(figure + ".png")
        fig.savefig(path + ".part.png", dpi=110)
        os.replace(path + ".part.png", path)
        plt.close(fig)
        written.append(path)
    return written


def stats(group, figure):
    vs = values(group, figure)
    if not vs:
        return None
    return sum(vs) / len(vs), min(vs), max(vs), len(vs)


def line_plot(plt, spec, groups, modes, figure, label, title):
    axes = list(spec["axes"])
    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    if not axes:  # seeds only: one point per mode
        for i, mode in enumerate(modes):
            s = stats(groups.get((mode,), []), figure)
            if s:
                ax.errorbar([i], [s[0]], yerr=[[s[0] - s[1]], [s[2] - s[0]]], fmt="o", capsize=6,
                            label="%s (n=%d)" % (mode, s[3]))
        ax.set_xticks(range(len(modes)), modes)
        ax.set_xlabel("mode")
    else:
        x_key, rest = axes[0], axes[1:]
        xs_raw = spec["axes"][x_key]
        xs, ticks = axis_positions(xs_raw)
        for mode in modes:
            for other in itertools.product(*(spec["axes"][k] for k in rest)):
                mean, lo, hi, px = [], [], [], []
                for x, xv in zip(xs, xs_raw):
                    key = (mode, name_text(xv)) + tuple(name_text(v) for v in other)
                    s = stats(groups.get(key, []), figure)
                    if s:
                        px.append(x), mean.append(s[0]), lo.append(s[1]), hi.append(s[2])
                if not px:
                    continue
                name = mode + "".join(", %s=%s" % (k, name_text(v)) for k, v in zip(rest, other))
                line, = ax.plot(px, mean, "o-", label=name)
                ax.fill_between(px, lo, hi, color=line.get_color(), alpha=0.2, linewidth=0)
        if ticks:
            ax.set_xticks(xs, ticks)
        ax.set_xlabel(x_key)
    ax.set_ylabel(label)
    ax.set_title(title + "\nline: mean over seeds; band: min-max over seeds", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def heat_maps(plt, spec, groups, modes, figure, label, title):
    import numpy as np
    x_key, y_key = list(spec["axes"])
    xs, ys = spec["axes"][x_key], spec["axes"][y_key]
    grids, texts = [], []
    for mode in modes:
        grid = np.full((len(ys), len(xs)), np.nan)
        text = [["" for _ in xs] for _ in ys]
        for i, yv in enumerate(ys):
            for j, xv in enumerate(xs):
                s = stats(groups.get((mode, name_text(xv), name_text(yv)), []), figure)
                if s:
                    grid[i, j] = s[0]
                    text[i][j] = "%s\n%s-%s" % (fmt(s[0]), fmt(s[1]), fmt(s[2])) if s[3] > 1 else fmt(s[0])
        grids.append(grid)
        texts.append(text)
    finite = np.concatenate([g[np.isfinite(g)] for g in grids])
    vmin, vmax = float(finite.min()), float(finite.max())
    fig, axs = plt.subplots(1, len(modes), figsize=(1.2 + 5.2 * len(modes), 4.8), squeeze=False)
    for ax, mode, grid, text in zip(axs[0], modes, grids, texts):
        im = ax.imshow(grid, origin="lower", cmap="viridis", vmin=vmin, vmax=vmax, aspect="auto")
        for i in range(len(ys)):
            for j in range(len(xs)):
                if text[i][j]:
                    dark = (grid[i, j] - vmin) / ((vmax - vmin) or 1) < 0.6
                    ax.text(j, i, text[i][j], ha="center", va="center", fontsize=7,
                            color="white" if dark else "black")
        ax.set_xticks(range(len(xs)), [name_text(v) for v in xs])
        ax.set_yticks(range(len(ys)), [name_text(v) for v in ys])
        ax.set_xlabel(x_key)
        ax.set_ylabel(y_key)
        ax.set_title(mode, fontsize=10)
        fig.colorbar(im, ax=ax, fraction=0.046, label=label)
    fig.suptitle(title + "\ncolour: mean over seeds; text: mean and min-max over seeds", fontsize=10)
    fig.tight_layout()
    return fig

