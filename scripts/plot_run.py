#!/usr/bin/python3
"""Renders a run directory's figures (the paper's Figs. 3 and 8-11, the team metrics, an animation).

usage: scripts/plot_run.py RUN_DIR [--times T1,T2,T3,T4] [--no-animation] [--frames N]

Writes RUN_DIR/figures/, for every run (lockstep, in-process, free-running):
  fire.png        the fire at four times (Fig. 3): forest outside, fire shaded by intensity
  fov.png         every UAV's field of view on the ground over the fire at four times (Fig. 8)
  altitude.png    each UAV's altitude over time, the four times marked (Fig. 9)
  final.png       the last step: positions, FOVs and links (Fig. 10): in lockstep the physical
                  neighbours (every pair within comm.range_m), free running the links that
                  delivered a state younger than comm.max_age_s at that step (heard.csv)
  trajectories.png  3-D trajectories with the final FOVs on the ground (Fig. 11)
  metrics.png     coverage cost (and the no-UAV cost), border coverage, minimum separation vs d
  animation.gif   the whole run: fire, FOVs, links (as final.png)
and, for free-running runs only (a lockstep run's network is the link model):
  network.png     over time: heard_components beside the range-only comm_components, the
                  neighbour age mean and max against comm.max_age_s, cumulative overruns; in the
                  network lab (--netns) the configured loss, and the partitions shaded from cut
                  to heal (partitions.csv); lost and rejoined agents marked
  links.png       receiver x sender: delivery ratio and mean age of the states heard (links.csv)
  channel.png     with the lab's shared channel (channel.csv, channel_pairs.csv): per second of
                  the medium's simulated time, the share of time each agent sensed the air busy,
                  the frames put on the air and the attempts, and the copies delivered, collided
                  and dropped for a full queue
The four times default to fire snapshots spread over the run (1000/3000/4000/6000 for the paper run).
Works on the output of both wildfire_sim and run_swarm.sh. Needs only Debian's numpy and matplotlib.
"""
import argparse
import csv
import math
import os
import sys

try:
    import matplotlib
    import numpy  # noqa: F401
except ImportError as e:  # another python3 than Debian's, or the packages are missing
    sys.exit("plot_run.py: %s in %s: install Debian's python3-matplotlib and python3-numpy "
             "(scripts/setup.sh) and run it with /usr/bin/python3" % (e, sys.executable))

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np
import yaml  # noqa: E402
from matplotlib import animation, colors  # noqa: E402
from matplotlib.patches import Polygon, Rectangle  # noqa: E402


def fail(msg):
    print("plot_run: " + msg, file=sys.stderr)
    sys.exit(1)


def load_config(path):
    """Reads the run's config.yaml as {dotted key: value} (nested mappings flattened)."""
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except yaml.YAMLError as e:
        fail("%s: not YAML: %s" % (path, e))
    if not isinstance(doc, dict):
        fail("%s: not a YAML mapping" % path)
    cfg = {}

    def flatten(prefix, node):
        for key, value in node.items():
            name = prefix + str(key)
            if isinstance(value, dict):
                flatten(name + ".", value)
            else:
                cfg[name] = value
    flatten("", doc)
    return cfg


def load_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    if not rows:
        fail(path + " is empty")
    header, body = rows[0], rows[1:]
    cols = {}
    for i, name in enumerate(header):
        try:
            cols[name] = np.array([float(r[i]) for r in body if len(r) == len(header)])
        except ValueError:
            cols[name] = np.array([r[i] for r in body if len(r) == len(header)])
    return cols


class Run:
    def __init__(self, d):
        self.dir = d
        for f in ("config.yaml", "metrics.csv", "uavs.csv"):
            if not os.path.exists(os.path.join(d, f)):
                fail("%s has no %s: not a run directory" % (d, f))
        self.cfg = load_config(os.path.join(d, "config.yaml"))
        self.m = load_csv(os.path.join(d, "metrics.csv"))
        self.u = load_csv(os.path.join(d, "uavs.csv"))
        ev = os.path.join(d, "events.csv")
        self.events = load_csv(ev) if os.path.exists(ev) and os.path.getsize(ev) > 0 else {}
        self.ids = sorted(set(int(i) for i in self.u["uav_id"]))
        self.steps = int(self.u["step"].max()) if len(self.u["step"]) else 0
        fire_dir = os.path.join(d, "fire")
        self.snapshots = sorted(int(f[:-4]) for f in os.listdir(fire_dir) if f.endswith(".npy")) \
            if os.path.isdir(fire_dir) else []
        c = self.cfg
        self.tan1 = math.tan(math.radians(c["camera.theta1_deg"]))
        self.tan2 = math.tan(math.radians(c["camera.theta2_deg"]))
        self.i_min, self.i_max = c["camera.i_min"], c["camera.i_max"]
        self.size = (c["field.size_x_m"], c["field.size_y_m"])
        self.d, self.r = c["control.safe_distance_m"], c["comm.range_m"]
        self.dt = c["dt_s"]
        self.title = "%d UAVs, seed %d, %d steps (dt %.2g s)" % (len(self.ids), int(c["seed"]), self.steps, self.dt)
        self._by_step = {}
        # Free running: the metrics' extra columns, and the links that delivered at each step.
        self.free_running = "heard_components" in self.m
        self.max_age = c.get("comm.max_age_s", 1.0)
        self.heard = None
        hp = os.path.join(d, "heard.csv")
        if self.free_running and os.path.exists(hp):
            h = load_csv(hp)
            self.heard = {}
            for k, rcv, snd in zip(h.get("step", []), h.get("receiver", []), h.get("sender", [])):
                self.heard.setdefault(int(k), []).append((int(rcv), int(snd)))
            self.heard_steps = sorted(self.heard)

    def fire(self, step):
        """The latest fire snapshot at or before `step`, and its step."""
        avail = [s for s in self.snapshots if s <= step] or self.snapshots[:1]
        if not avail:
            return None, None
        s = avail[-1]
        return np.load(os.path.join(self.dir, "fire", "%d.npy" % s)), s

    def at(self, step):
        """UAV rows at a step: dict id -> (x, y, z)."""
        if not self._by_step:
            for k, i, x, y, z in zip(self.u["step"], self.u["uav_id"], self.u["x_m"], self.u["y_m"], self.u["z_m"]):
                self._by_step.setdefault(int(k), {})[int(i)] = (x, y, z)
        while step > 0 and step not in self._by_step:
            step -= 1
        return self._by_step.get(step, {})

    def heard_at(self, step):
        """Free running: the (receiver, sender) links that delivered at the last recorded step <= step."""
        if not self.heard:
            return []
        import bisect
        i = bisect.bisect_right(self.heard_steps, step) - 1
        return self.heard[self.heard_steps[i]] if i >= 0 else []

    def events_of(self, kind):
        if not self.events or "kind" not in self.events:
            return []
        return [(int(s), int(i)) for s, k, i in zip(self.events["step"], self.events["kind"], self.events["uav_id"])
                if k == kind]

    def lost(self):
        if not self.events or "kind" not in self.events:
            return []
        return [(int(s), int(i)) for s, k, i in zip(self.events["step"], self.events["kind"], self.events["uav_id"])
                if k == "agent_lost"]


def uav_color(i, ids):
    return plt.cm.tab10(ids.index(i) % 10) if len(ids) <= 10 else plt.cm.turbo(ids.index(i) / max(1, len(ids) - 1))


def draw_breaks(ax, run):
    """The firebreaks (fire.breaks: a river, a road, a lake) in blue-grey: strips that never burn."""
    for b in run.cfg.get("fire.breaks") or []:
        dx, dy = b["x1_m"] - b["x0_m"], b["y1_m"] - b["y0_m"]
        n = math.hypot(dx, dy)
        half = 0.5 * b["width_m"]
        # The strip's corners (a square cap of half its width at each end when it has a length).
        ux, uy = (dx / n, dy / n) if n > 0 else (1.0, 0.0)
        px, py = -uy * half, ux * half
        x0, y0 = b["x0_m"] - ux * (half if n == 0 else 0), b["y0_m"] - uy * (half if n == 0 else 0)
        x1, y1 = b["x1_m"] + ux * (half if n == 0 else 0), b["y1_m"] + uy * (half if n == 0 else 0)
        ax.add_patch(Polygon([(x0 + px, y0 + py), (x1 + px, y1 + py), (x1 - px, y1 - py),
                              (x0 - px, y0 - py)], closed=True, color="#6b8fb3", zorder=0.5))


def draw_fire(ax, run, img, downsample=1):
    """Forest green outside Q, fire shaded by intensity (light near the border, dark in the core)."""
    w, h = run.size
    ax.add_patch(Rectangle((0, 0), w, h, color="#5a8f3c", zorder=0))
    draw_breaks(ax, run)
    if img is not None:
        a = img[::downsample, ::downsample]
        fire = np.ma.masked_less(a, run.i_min)
        norm = colors.LogNorm(vmin=run.i_min, vmax=max(run.i_max * 2, float(a.max()) if a.size else 1))
        ax.imshow(fire, origin="lower", extent=(0, w, 0, h), cmap="YlOrRd", norm=norm, zorder=1,
                  interpolation="nearest")
    ax.set_xlim(0, w)
    ax.set_ylim(0, h)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")


def fire_extent(run, imgs, margin=60):
    """A view box around the fire and the team (the field is mostly forest)."""
    xs, ys = [], []
    for img in imgs:
        if img is not None:
            yy, xx = np.nonzero(img >= run.i_min)
            if len(xx):
                cell = run.size[0] / img.shape[1]
                xs += [xx.min() * cell, xx.max() * cell]
                ys += [yy.min() * cell, yy.max() * cell]
    for pose in run.at(run.steps).values():
        xs.append(pose[0])
        ys.append(pose[1])
    if not xs:
        return (0, run.size[0]), (0, run.size[1])
    x0, x1 = max(0, min(xs) - margin), min(run.size[0], max(xs) + margin)
    y0, y1 = max(0, min(ys) - margin), min(run.size[1], max(ys) + margin)
    half = max(x1 - x0, y1 - y0) / 2
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    return (cx - half, cx + half), (cy - half, cy + half)


def draw_links(ax, run, step, poses):
    """Lockstep: every pair within range. Free running: the links that delivered (one way, or both)."""
    if run.heard is None:
        ids = sorted(poses)
        first = True
        for a in range(len(ids)):
            for b in range(a + 1, len(ids)):
                p, q = np.array(poses[ids[a]]), np.array(poses[ids[b]])
                if np.linalg.norm(p - q) <= run.r:
                    ax.plot([p[0], q[0]], [p[1], q[1]], color="#1f4fff", lw=1.2, zorder=3,
                            label="physical neighbours" if first else None)
                    first = False
        return
    links = set(run.heard_at(step))
    first = {"both": True, "one": True}
    for rcv, snd in sorted(links):
        if rcv not in poses or snd not in poses or (snd, rcv) in links and snd < rcv:
            continue  # drawn once for both directions
        both = (snd, rcv) in links
        kind = "both" if both else "one"
        p, q = poses[rcv], poses[snd]
        ax.plot([p[0], q[0]], [p[1], q[1]], color="#1f4fff" if both else "#ff7f0e",
                lw=1.4 if both else 1.0, ls="-" if both else "--", zorder=3,
                label=(("heard both ways" if both else "heard one way") +
                       " (state younger than %g s)" % run.max_age) if first[kind] else None)
        first[kind] = False


def draw_fovs(ax, run, step, labels=True, links=False):
    poses = run.at(step)
    if links:
        draw_links(ax, run, step, poses)
    for i, (x, y, z) in sorted(poses.items()):
        hx, hy = max(z, 0) * run.tan1, max(z, 0) * run.tan2
        c = uav_color(i, run.ids)
        ax.add_patch(Rectangle((x - hx, y - hy), 2 * hx, 2 * hy, fill=False, ec=c, lw=1.5, zorder=4))
        ax.plot(x, y, "o", color=c, ms=4, zorder=5)
        if labels:
            ax.annotate(str(i), (x, y), xytext=(3, 3), textcoords="offset points", fontsize=7, zorder=6)


def choose_times(run, wanted):
    if wanted:
        return wanted
    avail = [s for s in run.snapshots if s > 0] or run.snapshots or [run.steps]
    idx = np.round(np.linspace(0, len(avail) - 1, 4)).astype(int)
    return [avail[i] for i in idx]


def fig_fire(run, times, out):
    fig, axes = plt.subplots(1, 4, figsize=(16, 4.6))
    for ax, t in zip(axes, times):
        img, s = run.fire(t)
        draw_fire(ax, run, img)
        ax.set_title("t = %d (%.0f s)" % (s if s is not None else t, (s or t) * run.dt))
    fig.suptitle("Fire spread: forest (green), fire shaded by intensity -- " + run.title)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def fig_fov(run, times, out):
    imgs = [run.fire(t)[0] for t in times]
    xl, yl = fire_extent(run, imgs)
    fig, axes = plt.subplots(1, 4, figsize=(16, 4.6))
    for ax, t, img in zip(axes, times, imgs):
        draw_fire(ax, run, img)
        draw_fovs(ax, run, t)
        ax.set_xlim(*xl)
        ax.set_ylim(*yl)
        ax.set_title("t = %d" % t)
    fig.suptitle("Fields of view on the ground over the fire -- " + run.title)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def fig_altitude(run, times, out):
    fig, ax = plt.subplots(figsize=(10, 4.5))
    for i in run.ids:
        sel = run.u["uav_id"] == i
        ax.plot(run.u["step"][sel], run.u["z_m"][sel], color=uav_color(i, run.ids), lw=1, label="UAV %d" % i)
    for t in times:
        ax.axvline(t, color="k", ls=":", lw=1)
        ax.annotate("t=%d" % t, (t, ax.get_ylim()[1]), xytext=(2, -12), textcoords="offset points", fontsize=8)
    ax.set_xlabel("step")
    ax.set_ylabel("altitude z [m]")
    ax.set_title("Altitude of each UAV -- " + run.title)
    ax.legend(ncol=5, fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def fig_final(run, out):
    img, s = run.fire(run.steps)
    fig, ax = plt.subplots(figsize=(8, 8))
    draw_fire(ax, run, img)
    draw_fovs(ax, run, run.steps, links=True)
    xl, yl = fire_extent(run, [img])
    ax.set_xlim(*xl)
    ax.set_ylim(*yl)
    ax.legend(loc="upper left", fontsize=8)
    what = ("links that delivered within comm.max_age_s = %g s" % run.max_age if run.heard is not None
            else "physical neighbours (|p_i - p_j| <= %g m)" % run.r)
    ax.set_title("Step %d: UAV positions, FOVs, %s\n%s" % (run.steps, what, run.title), fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def fig_trajectories(run, out):
    fig = plt.figure(figsize=(10, 8))
    ax = fig.add_subplot(projection="3d")
    img, _ = run.fire(run.steps)
    if img is not None:
        yy, xx = np.nonzero(img[::4, ::4] >= run.i_min)
        cell = 4 * run.size[0] / img.shape[1]
        ax.scatter(xx * cell, yy * cell, 0, s=1, c="#d62728", alpha=0.15, label="fire (I >= I_min)")
    final = run.at(run.steps)
    for i in run.ids:
        sel = run.u["uav_id"] == i
        c = uav_color(i, run.ids)
        ax.plot(run.u["x_m"][sel], run.u["y_m"][sel], run.u["z_m"][sel], color=c, lw=1, label="UAV %d" % i)
        if i in final:
            x, y, z = final[i]
            hx, hy = z * run.tan1, z * run.tan2
            ax.plot([x - hx, x + hx, x + hx, x - hx, x - hx], [y - hy, y - hy, y + hy, y + hy, y - hy], 0, color=c, lw=1)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title("3-D trajectories and final FOVs -- " + run.title)
    ax.legend(ncol=2, fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def fig_metrics(run, out):
    m = run.m
    fig, axes = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
    axes[0].plot(m["step"], m["cost"], label="coverage cost O")
    axes[0].plot(m["step"], m["cost_uncovered"], ls="--", label="cost with no UAV (w everywhere)")
    axes[0].set_yscale("log")
    axes[0].set_ylabel("cost")
    axes[1].plot(m["step"], 100 * m["border_covered_frac"], label="border cells in some FOV")
    axes[1].plot(m["step"], 100 * m["fire_covered_frac"], lw=0.8, label="fire cells in some FOV")
    axes[1].set_ylabel("covered [%]")
    axes[1].set_ylim(0, 105)
    axes[2].plot(m["step"], m["min_sep_m"], label="minimum pairwise distance")
    axes[2].axhline(run.d, color="r", ls="--", label="d = %g m" % run.d)
    axes[2].axhline(0.8 * run.d, color="r", ls=":", label="0.8 d")
    axes[2].set_ylabel("distance [m]")
    axes[2].set_xlabel("step")
    for k, (step, i) in enumerate(run.lost()):
        for ax in axes:
            ax.axvline(step, color="k", lw=1, alpha=0.6, label="agent lost" if k == 0 and ax is axes[0] else None)
        axes[0].annotate("UAV %d lost" % i, (step, axes[0].get_ylim()[0]), xytext=(3, 5),
                         textcoords="offset points", fontsize=8)
    for ax in axes:
        ax.legend(fontsize=8, loc="best")
        ax.grid(alpha=0.3)
    fig.suptitle("Team metrics -- " + run.title)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


PHASE_COLORS = {"flying": "tab:green", "returning": "tab:orange", "charging": "tab:red", "ready": "tab:gray"}


def fig_battery(run, out):
    """Limited flight time: each UAV's phases over the run (a bar per UAV), its energy, and the
    border coverage with the steps the team was short of UAVs in the air shaded."""
    b = load_csv(os.path.join(run.dir, "battery.csv"))
    steps, ids, phases, energy = b["step"], b["uav_id"].astype(int), b["phase"], b["energy_wh"]
    need = len(run.ids) - int(run.cfg.get("battery.spares", 0))
    fig, axes = plt.subplots(3, 1, figsize=(10, 10), sharex=True,
                             gridspec_kw={"height_ratios": [max(2, len(run.ids) / 3), 2, 2]})
    t = steps * run.dt
    for i in run.ids:
        sel = ids == i
        ts, ph = t[sel], phases[sel]
        start = 0
        for k in range(1, len(ts) + 1):
            if k == len(ts) or ph[k] != ph[start]:
                end = ts[k] if k < len(ts) else ts[-1] + run.dt
                axes[0].barh(i, end - ts[start], left=ts[start], color=PHASE_COLORS.get(ph[start], "k"),
                             height=0.8, lw=0)
                start = k
        axes[1].plot(ts, energy[sel], lw=0.8, color=uav_color(i, run.ids))
    axes[0].set_yticks(run.ids)
    axes[0].set_ylabel("UAV")
    axes[0].invert_yaxis()
    axes[0].legend(handles=[plt.Rectangle((0, 0), 1, 1, color=c) for c in PHASE_COLORS.values()],
                   labels=list(PHASE_COLORS), fontsize=8, loc="upper right", ncol=4)
    axes[1].axhline(run.cfg.get("battery.reserve_wh", 0), color="r", ls=":", label="reserve")
    axes[1].set_ylabel("energy [Wh]")
    axes[1].legend(fontsize=8)
    flying = {}
    for k, ph in zip(steps.astype(int), phases):
        flying[k] = flying.get(k, 0) + (ph == "flying")
    ks = np.array(sorted(flying))
    short = np.array([flying[k] < need for k in ks])
    m = run.m
    axes[2].plot(m["step"] * run.dt, 100 * m["border_covered_frac"], label="border cells in some FOV")
    axes[2].fill_between(ks * run.dt, 0, 105, where=short, color="tab:red", alpha=0.15, step="post",
                         label="fewer than %d flying" % need)
    axes[2].set_ylim(0, 105)
    axes[2].set_ylabel("covered [%]")
    axes[2].set_xlabel("t [s]")
    axes[2].legend(fontsize=8, loc="lower right")
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.suptitle("Limited flight time -- " + run.title)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def animate(run, out, frames):
    steps = np.unique(np.linspace(0, run.steps, frames).astype(int))
    imgs = {s: run.fire(s)[0] for s in run.snapshots}
    xl, yl = fire_extent(run, list(imgs.values()))
    fig, ax = plt.subplots(figsize=(6, 6))

    def frame(step):
        ax.clear()
        img, _ = run.fire(step)
        draw_fire(ax, run, img, downsample=2)
        draw_fovs(ax, run, int(step), labels=True, links=True)
        ax.set_xlim(*xl)
        ax.set_ylim(*yl)
        ax.set_title("step %d (%.0f s) -- %s" % (step, step * run.dt, run.title), fontsize=8)
        return []

    anim = animation.FuncAnimation(fig, frame, frames=steps, blit=False)
    anim.save(out, writer=animation.PillowWriter(fps=10), dpi=80)
    plt.close(fig)


def load_partitions(run):
    """The lab's cuts and heals as (cut_step, heal_step or None, groups), from partitions.csv."""
    path = os.path.join(run.dir, "partitions.csv")
    if not os.path.exists(path):
        return []
    spans, open_cut = [], None
    with open(path) as f:
        for r in csv.DictReader(f):
            step = int(float(r["in_effect_step"] or r["step"])) if r.get("in_effect_step") else int(float(r["step"]))
            if r["action"] == "cut":
                open_cut = (step, r["groups"])
            elif r["action"] == "heal" and open_cut:
                spans.append((open_cut[0], step, open_cut[1]))
                open_cut = None
    if open_cut:
        spans.append((open_cut[0], None, open_cut[1]))
    return spans


def fig_network(run, out):
    """Free running: what the network delivered, over time (and, over the lab with a shared
    channel, what became of the peer states' copies: network.csv's channel columns)."""
    m = run.m
    books = channel_books(run)
    fig, axes = plt.subplots(4 if books else 3, 1, figsize=(10, 12 if books else 9), sharex=True)
    axes[0].step(m["step"], m["comm_components"], where="post", label="range-only components (|p_i - p_j| <= %g m)" % run.r)
    axes[0].step(m["step"], m["heard_components"], where="post",
                 label="components of the links that delivered (state younger than %g s)" % run.max_age)
    axes[0].set_ylabel("components")
    axes[0].set_ylim(0, max(2, float(np.nanmax(m["heard_components"])) + 1) if len(m["step"]) else 2)
    axes[1].plot(m["step"], m["neighbor_age_mean_s"], label="neighbour state age, mean")
    axes[1].plot(m["step"], m["neighbor_age_max_s"], lw=0.8, label="neighbour state age, max")
    axes[1].axhline(run.max_age, color="r", ls="--", label="comm.max_age_s = %g s" % run.max_age)
    axes[1].set_ylabel("age [simulated s]")
    axes[2].plot(m["step"], m["overruns"], label="agent loops that missed their period (cumulative)")
    axes[2].set_ylabel("overruns")
    if books:
        steps, fates, airtime = books
        # Each row closes its interval: its counts are of the steps before it.
        for name, counts in fates.items():
            axes[3].step(steps, counts, where="pre", label=name)
        axes[3].set_ylabel("peer-state copies per interval")
        top = max(1.0, max(float(np.max(c)) for c in fates.values()))
        axes[3].set_ylim(-0.4 * top, 1.05 * top)  # room below for the legend
        twin = axes[3].twinx()
        twin.step(steps, airtime, where="pre", color="0.4", lw=0.8, ls="--",
                  label="airtime that carried them")
        twin.set_ylabel("airtime [simulated ms]")
        twin.set_ylim(bottom=0)
    axes[-1].set_xlabel("step")
    loss = run.cfg.get("network.loss", 0.0)
    lab = os.path.exists(os.path.join(run.dir, "network.csv")) or \
        os.path.exists(os.path.join(run.dir, "partitions.csv")) or loss
    for k, (cut, heal, groups) in enumerate(load_partitions(run)):
        end = heal if heal is not None else run.steps
        for ax in axes:
            ax.axvspan(cut, end, color="#9467bd", alpha=0.15,
                       label=("partition {%s} (cut to heal)" % groups.replace(";", "} | {"))
                       if k == 0 and ax is axes[0] else None)
    for kind, style, name in (("agent_lost", ":", "agent lost"), ("agent_rejoined", "-.", "agent rejoined")):
        for k, (step, i) in enumerate(run.events_of(kind)):
            for ax in axes:
                ax.axvline(step, color="k", ls=style, lw=1, alpha=0.6, label=name if k == 0 and ax is axes[0] else None)
    for ax in axes:
        ax.legend(fontsize=8, loc="best")
        ax.grid(alpha=0.3)
    if books:  # one legend for both of the channel panel's axes
        (h0, l0), (h1, l1) = axes[3].get_legend_handles_labels(), twin.get_legend_handles_labels()
        axes[3].legend(h0 + h1, l0 + l1, fontsize=8, loc="lower left", ncol=3)
    mac = run.cfg.get("network.radio.channel.mac", "none")
    where = ("network lab: packet loss %g%s%s" % (
        loss, ", a partition" if load_partitions(run) else "",
        ", a shared %s channel" % mac if mac != "none" else "")) if lab \
        else "loopback (comm.loss %g, the seeded model)" % run.cfg.get("comm.loss", 0.0)
    fig.suptitle("The network -- %s -- %s" % (where, run.title))
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def channel_books(run):
    """network.csv's channel columns summed over the pairs per books interval: (steps, {fate:
    copies}, airtime ms), or None (no lab, or no channel)."""
    path = os.path.join(run.dir, "network.csv")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        rows = [r for r in csv.DictReader(f) if r.get("collided")]
    if not rows:
        return None
    times = sorted({float(r["t_s"]) for r in rows})
    at = {t: k for k, t in enumerate(times)}
    fates = {"passed the channel (to the bridge)": "packets", "lost on the bridge (p(d))": "dropped",
             "collided": "collided", "sender's queue full": "queue_dropped", "beyond the range": "out_of_range"}
    counts = {name: np.zeros(len(times)) for name in fates}
    airtime = np.zeros(len(times))
    for r in rows:
        k = at[float(r["t_s"])]
        for name, col in fates.items():
            counts[name][k] += float(r[col])
        airtime[k] += float(r["airtime_ms"])
    return np.array(times) / run.dt, counts, airtime


def fig_channel(run, out):
    """The lab's shared channel, per second of the medium's simulated time."""
    nodes = load_csv(os.path.join(run.dir, "channel.csv"))
    pairs = load_csv(os.path.join(run.dir, "channel_pairs.csv"))
    fig, axes = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
    for i in sorted(set(nodes["node"].astype(int))):
        sel = nodes["node"] == i
        axes[0].plot(nodes["t_s"][sel], nodes["busy_share"][sel], lw=0.8, alpha=0.7)
    axes[0].set_ylabel("busy share, as each agent senses")
    secs = np.unique(nodes["t_s"])
    per = lambda table, col: np.array([table[col][table["t_s"] == t].sum() for t in secs])
    axes[1].plot(secs, per(nodes, "transmissions"), label="frames on the air")
    axes[1].plot(secs, per(nodes, "attempts"), label="attempts (CSMA: sensings)")
    axes[1].set_ylabel("per second")
    for col in ("delivered", "collided", "out_of_range", "queue_dropped"):
        axes[2].plot(secs, [pairs[col][pairs["t_s"] == t].sum() for t in secs], label=col.replace("_", " "))
    axes[2].set_ylabel("copies per second")
    axes[2].set_xlabel("simulated s (the medium's clock, from the lab's start)")
    for ax in axes:
        ax.grid(alpha=0.3)
        if ax is not axes[0]:
            ax.legend(fontsize=8, loc="best")
    fig.suptitle("The shared channel (%s) -- %s" % (run.cfg.get("network.radio.channel.mac", "?"), run.title))
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def fig_links(run, out):
    """Free running: receiver x sender delivery ratio and mean age (links.csv)."""
    path = os.path.join(run.dir, "links.csv")
    if not os.path.exists(path):
        return False
    lk = load_csv(path)
    ids = run.ids
    n = len(ids)
    index = {i: k for k, i in enumerate(ids)}
    ratio = np.full((n, n), np.nan)
    age = np.full((n, n), np.nan)
    for r, s_, sent, heard, mean_age in zip(lk["receiver"], lk["sender"], lk["sent_in_range"], lk["heard"], lk["mean_age_s"]):
        r, s_ = int(r), int(s_)
        if r in index and s_ in index and sent > 0:
            ratio[index[r], index[s_]] = min(1.0, heard / sent)
            age[index[r], index[s_]] = mean_age if heard > 0 else np.nan
    fig, axes = plt.subplots(1, 2, figsize=(12, 5.5))
    for ax, data, title, cmap, lim in ((axes[0], ratio, "delivery ratio (heard / sent while in range)", "viridis", (0, 1)),
                                       (axes[1], age, "mean age of the states heard [simulated s]", "magma_r", (0, None))):
        im = ax.imshow(data, cmap=cmap, vmin=lim[0], vmax=lim[1], origin="upper")
        ax.set_xticks(range(n))
        ax.set_yticks(range(n))
        ax.set_xticklabels(ids, fontsize=7)
        ax.set_yticklabels(ids, fontsize=7)
        ax.set_xlabel("sender")
        ax.set_ylabel("receiver")
        ax.set_title(title, fontsize=10)
        fig.colorbar(im, ax=ax, fraction=0.046)
    fig.suptitle("Links over the whole run (blank: never in range) -- " + run.title)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n", 1)[0] + "\n\n" + __doc__.split("\n\n", 2)[2],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("--times", help="four steps for the fire/FOV panels, e.g. 1000,3000,4000,6000")
    ap.add_argument("--no-animation", action="store_true")
    ap.add_argument("--frames", type=int, default=120, help="animation frames (default 120)")
    a = ap.parse_args()
    if not os.path.isdir(a.run_dir):
        fail(a.run_dir + ": no such directory")
    run = Run(a.run_dir)
    times = None
    if a.times:
        try:
            times = [int(t) for t in a.times.split(",")]
        except ValueError:
            fail("--times = %s: must be four comma-separated steps" % a.times)
        if len(times) != 4 or any(t < 0 or t > run.steps for t in times):
            fail("--times = %s: must be four steps in [0, %d]" % (a.times, run.steps))
    times = choose_times(run, times)
    out = os.path.join(a.run_dir, "figures")
    os.makedirs(out, exist_ok=True)
    fig_fire(run, times, os.path.join(out, "fire.png"))
    fig_fov(run, times, os.path.join(out, "fov.png"))
    fig_altitude(run, times, os.path.join(out, "altitude.png"))
    fig_final(run, os.path.join(out, "final.png"))
    fig_trajectories(run, os.path.join(out, "trajectories.png"))
    fig_metrics(run, os.path.join(out, "metrics.png"))
    if os.path.exists(os.path.join(a.run_dir, "battery.csv")):
        fig_battery(run, os.path.join(out, "battery.png"))
    if run.free_running:
        fig_network(run, os.path.join(out, "network.png"))
        fig_links(run, os.path.join(out, "links.png"))
    if os.path.exists(os.path.join(a.run_dir, "channel.csv")):
        fig_channel(run, os.path.join(out, "channel.png"))
    if not a.no_animation:
        animate(run, os.path.join(out, "animation.gif"), a.frames)
    print("figures in " + out)


if __name__ == "__main__":
    main()
