"""The soak (scripts/soak.sh): a free-running team over the network lab for an hour or more,
with scheduled partitions and an agent killed and restarted every few minutes, every
process of the run sampled once a second (RSS, open file descriptors, threads).

What it checks at the end, and prints (soak.json has the numbers, soak.png the figure):
  - growth: no process's RSS, descriptors or threads grows by more than 5% once warmed up:
    a minute after it started and a minute after the run's first kill and first cut (what a
    process allocates once, at the first event of a kind, is printed too: growth after its
    first minute, and in the run's second half);
  - nothing lost: the run completed; metrics.csv has every step from 0, each row whole, and
    uavs.csv the steps at which an agent was alive;
  - every killed agent was lost once and rejoined (events.csv), and the summary says all
    losses came back.
Exit 0 only if all three hold.
"""
import argparse
import csv
import json
import os
import signal
import subprocess
import sys
import time

from wildfire import lab, supervisor

DT_S = 0.1  # the paper scenario's step (the soak's scenario keeps it)


FIRE_BOX_M = 150.0  # the soak's fire burns out a box of this side around the ignition


def write_raster(path, box_m=FIRE_BOX_M, ros=3.0):
    """fire.ros_raster: R = ros m/s inside a box around the paper's ignition, 0 (a firebreak)
    outside, so that the fire stops growing in the first minutes and what a process holds of
    it stops growing with it: after that, any growth is the software's, not the fire's."""
    import numpy as np
    r = np.zeros((1000, 1000))
    lo, hi = int(500 - box_m / 2), int(500 + box_m / 2)
    r[lo:hi, lo:hi] = ros
    np.save(path, r)


def scenario(uavs, steps, speed, cut_every_min, cut_s, fire_every, raster):
    """The soak's scenario: the paper's team over a contained fire, lossy links, a cut every
    few minutes."""
    sim_per_min = 60.0 * speed
    total_s = steps * DT_S
    parts = []
    t = cut_every_min * sim_per_min
    half = list(range(uavs // 2)), list(range(uavs // 2, uavs))
    while t + cut_s < total_s - 30:
        parts.append("    - {from_s: %g, until_s: %g, groups: [%s, %s]}" % (
            t, t + cut_s, half[0], half[1]))
        t += cut_every_min * sim_per_min
    return "\n".join([
        "# The soak's scenario (scripts/soak.sh): written by scripts/wildfire/soak.py.",
        "team: {uavs: %d}" % uavs,
        "steps: %d" % steps,
        "output: {fire_every: %d, plots: false}" % fire_every,
        "fire: {ros_raster: %s}" % raster,
        "network:",
        "  loss: 0.05",
        "  partitions:" + ("" if parts else " []"),
    ] + parts) + "\n"


def read_status(pid):
    """(rss_kb, threads, fds) of a live process, or None."""
    try:
        rss = threads = None
        with open("/proc/%d/status" % pid) as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    rss = int(line.split()[1])
                elif line.startswith("Threads:"):
                    threads = int(line.split()[1])
        fds = len(os.listdir("/proc/%d/fd" % pid))
        return (rss or 0, threads or 0, fds)
    except OSError:
        return None


def cmdline(pid):
    try:
        with open("/proc/%d/cmdline" % pid, "rb") as f:
            return [a.decode(errors="replace") for a in f.read().split(b"\0") if a]
    except OSError:
        return []


def netns_inode(path):
    try:
        return os.stat(path).st_ino
    except OSError:
        return None


def role_of(cmd):
    """A process's name in the samples: fire_server, ground_station, uav_agent_<id>, lab helpers."""
    if not cmd:
        return None
    exe = os.path.basename(cmd[0])
    if exe in ("fire_server", "ground_station"):
        return exe
    if exe == "uav_agent" and "--id" in cmd:
        return "uav_agent_" + cmd[cmd.index("--id") + 1]
    if exe == "delay_stage":
        return "delay_stage"
    for a in cmd[1:3]:
        for helper in ("lab_control.py",):
            if a.endswith(helper):
                return helper[:-3]
    if exe == "nft":
        return "nft"
    return None


class Run:
    """The processes of one run: found by domain, run directory and lab namespaces."""

    def __init__(self, domain, run_dir):
        self.domain, self.run_dir = domain, run_dir
        self.names = {}  # pid -> role

    def scan(self):
        lab = set()
        if os.path.isdir(supervisor.NETNS_DIR):
            for n in os.listdir(supervisor.NETNS_DIR):
                if n.startswith(lab.prefix(self.domain)):
                    ino = netns_inode(os.path.join(supervisor.NETNS_DIR, n))
                    if ino:
                        lab.add(ino)
        found = {}
        me = os.getpid()
        for e in os.listdir("/proc"):
            if not e.isdigit() or int(e) == me:
                continue
            pid = int(e)
            cmd = cmdline(pid)
            text = " ".join(cmd)
            mine = ("--domain %d" % self.domain) in text or self.run_dir in text
            if not mine:
                try:
                    ino = os.stat("/proc/%d/ns/net" % pid).st_ino
                except OSError:
                    continue
                mine = ino in lab
            role = role_of(cmd) if mine else None
            if role:
                found[pid] = role
        self.names = found
        return found


def growth(samples, warm_s, life_s=60.0):
    """Per process (role, pid), for rss_kb, fds and threads: [value once warm, the largest after,
    their ratio - 1], warm being `life_s` into its life and at least `warm_s` into the run; and
    the same from its first minute ("first_minute") and over the run's second half ("half")."""
    by = {}
    for s in samples:
        by.setdefault((s["role"], s["pid"]), []).append(s)
    end = max(s["t_s"] for s in samples) if samples else 0
    out = []

    def grew(rows, k):
        base, top = rows[0][k], max(r[k] for r in rows)
        return [base, top, (top - base) / base if base else 0.0]

    for (role, pid), rows in sorted(by.items()):
        t0 = rows[0]["t_s"]
        minute = [r for r in rows if r["t_s"] - t0 >= life_s]
        warm = [r for r in minute if r["t_s"] >= warm_s]
        half = [r for r in minute if r["t_s"] >= end / 2]
        if len(warm) < 10:
            continue  # too short a life to say (a killed agent's last minute)
        rec = {"role": role, "pid": pid, "from_s": warm[0]["t_s"], "until_s": warm[-1]["t_s"]}
        for k in ("rss_kb", "fds", "threads"):
            rec[k] = grew(warm, k)
            rec["first_minute_" + k] = grew(minute, k)
            if len(half) >= 10:
                rec["half_" + k] = grew(half, k)
        out.append(rec)
    return out


def check_rows(run_dir):
    """Every step from 0 in metrics.csv, each row whole, and the same steps in uavs.csv."""
    with open(os.path.join(run_dir, "metrics.csv")) as f:
        raw = f.read()
    rows = list(csv.DictReader(raw.splitlines()))
    problems = []
    if not raw.endswith("\n"):
        problems.append("metrics.csv ends in a partial row")
    steps = [int(r["step"]) for r in rows]
    if steps != list(range(len(steps))):
        problems.append("metrics.csv steps are not 0..%d in order" % (len(steps) - 1))
    if any(None in r.values() or "" in (r.get("step"), r.get("cost")) for r in rows):
        problems.append("an incomplete row in metrics.csv")
    seen = set()
    with open(os.path.join(run_dir, "uavs.csv")) as f:
        for r in csv.DictReader(f):
            seen.add(int(r["step"]))
    alive = {int(r["step"]) for r in rows if int(r["agents_alive"]) > 0}
    if seen != alive:
        problems.append("uavs.csv has %d steps, metrics.csv %d with an agent alive" % (
            len(seen), len(alive)))
    return len(steps), problems


def plot(samples, faults, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
    by = {}
    for s in samples:
        by.setdefault((s["role"], s["pid"]), []).append(s)
    colours = {"fire_server": "tab:red", "ground_station": "tab:blue", "lab_control": "tab:green",
               "delay_stage": "tab:brown", "nft": "tab:gray"}
    labelled = set()
    for (role, pid), rows in sorted(by.items()):
        kind = "uav_agent" if role.startswith("uav_agent") else role
        colour = colours.get(kind, "tab:purple")
        label = kind if kind not in labelled else None
        labelled.add(kind)
        t = [r["t_s"] / 60 for r in rows]
        axes[0].plot(t, [r["rss_kb"] / 1024 for r in rows], color=colour, lw=0.8, label=label)
        axes[1].plot(t, [r["fds"] for r in rows], color=colour, lw=0.8)
        axes[2].plot(t, [r["threads"] for r in rows], color=colour, lw=0.8)
    for f in faults:
        for ax in axes:
            ax.axvline(f["killed_s"] / 60, color="k", ls=":", lw=0.6)
    axes[0].set_ylabel("RSS [MB]")
    axes[1].set_ylabel("open descriptors")
    axes[2].set_ylabel("threads")
    axes[2].set_xlabel("wall time [min] (dotted: an agent killed and restarted)")
    axes[0].legend(fontsize=8, ncol=4, loc="upper left")
    axes[0].set_title("soak: every process of a free-running team over the lab, sampled each second")
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def count_events(run_dir, kind, uav):
    try:
        with open(os.path.join(run_dir, "events.csv")) as f:
            return sum(1 for r in csv.DictReader(f) if r["kind"] == kind and r["uav_id"] == str(uav))
    except OSError:
        return 0


def main(argv):
    p = argparse.ArgumentParser(prog="soak.sh", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--minutes", type=float, default=60.0, help="wall minutes of the run (default 60)")
    p.add_argument("--uavs", type=int, default=8, help="team size (default 8)")
    p.add_argument("--speed", type=float, default=2.0,
                   help="simulated seconds a wall second (default 2)")
    p.add_argument("--kill-every-min", type=float, default=5.0,
                   help="an agent killed and restarted every so many wall minutes (default 5)")
    p.add_argument("--cut-every-min", type=float, default=7.0,
                   help="the team cut in two halves every so many wall minutes (default 7)")
    p.add_argument("--cut-s", type=float, default=60.0, help="each cut's simulated seconds (default 60)")
    p.add_argument("--out", help="output folder (default runs/soak-<time>)")
    p.add_argument("--root", required=True, help=argparse.SUPPRESS)
    a = p.parse_args(argv)
    for name, v, lo in (("--minutes", a.minutes, 1), ("--uavs", a.uavs, 2), ("--speed", a.speed, 0.1),
                        ("--kill-every-min", a.kill_every_min, 0.5), ("--cut-every-min", a.cut_every_min, 0.5),
                        ("--cut-s", a.cut_s, 1)):
        if not v >= lo:
            print("soak: %s = %s: must be >= %s" % (name, v, lo), file=sys.stderr)
            return 2
    if os.geteuid() != 0:
        print("soak: the network lab needs root", file=sys.stderr)
        return 2
    out = a.out or os.path.join(a.root, "runs", time.strftime("soak-%Y%m%d-%H%M%S"))
    os.makedirs(out, exist_ok=True)
    run_dir = os.path.join(out, "run")
    steps = int(round(a.minutes * 60 * a.speed / DT_S))
    cfg = os.path.join(out, "soak.yaml")
    raster = os.path.join(out, "soak_ros.npy")
    write_raster(raster)
    with open(cfg, "w") as f:
        f.write(scenario(a.uavs, steps, a.speed, a.cut_every_min, a.cut_s, max(1000, steps // 24),
                         raster))
    domain = supervisor.choose_domain(os.getpid())
    log = open(os.path.join(out, "run_swarm.log"), "w")
    swarm = supervisor.start(["bash", os.path.join(a.root, "scripts", "run_swarm.sh"), "--netns",
                              "--realtime", "--speed", str(a.speed), "--config", cfg, "--out", run_dir,
                              "--domain", str(domain), "--no-plots", "--quiet"],
                             stdout=log, stderr=subprocess.STDOUT)
    print("soak: %d agents, %d steps at speed %g (%.0f wall min), an agent killed every %g min, "
          "domain %d; in %s" % (a.uavs, steps, a.speed, a.minutes, a.kill_every_min, domain, out))
    sys.stdout.flush()
    procs = Run(domain, run_dir)
    samples, faults, restarted = [], [], []
    sample_file = open(os.path.join(out, "samples.csv"), "w", buffering=1)
    sample_file.write("t_s,role,pid,rss_kb,fds,threads\n")
    t0 = time.monotonic()
    next_kill = a.kill_every_min * 60
    victim = 1
    deadline = t0 + a.minutes * 60 * 1.5 + 300  # bounded, whatever the run does
    stopping = []
    signal.signal(signal.SIGINT, lambda *_: stopping.append(1))
    signal.signal(signal.SIGTERM, lambda *_: stopping.append(1))
    try:
        while swarm.poll() is None and time.monotonic() < deadline and not stopping:
            now = time.monotonic() - t0
            for pid, role in procs.scan().items():
                st = read_status(pid)
                if st:
                    rec = {"t_s": round(now, 1), "role": role, "pid": pid, "rss_kb": st[0],
                           "threads": st[1], "fds": st[2]}
                    samples.append(rec)
                    sample_file.write("%(t_s)s,%(role)s,%(pid)d,%(rss_kb)d,%(fds)d,%(threads)d\n" % rec)
            if now >= next_kill and now < a.minutes * 60 - 90:
                next_kill += a.kill_every_min * 60
                pid = next((q for q, r in procs.names.items() if r == "uav_agent_%d" % victim), None)
                if pid:
                    faults.append(kill_and_restart(pid, victim, run_dir, out, t0, restarted))
                victim = victim % (a.uavs - 1) + 1  # every agent but uav 0, in turn
            time.sleep(max(0.0, 1.0 - (time.monotonic() - t0 - now)))
    finally:
        if swarm.poll() is None:
            supervisor.stop_groups([swarm])
        rc = swarm.wait()
        for r in restarted:
            if r.poll() is None:
                supervisor.stop_groups([r])
        sample_file.close()
    return report(a, out, run_dir, rc, samples, faults, stopping)


def kill_and_restart(pid, uav, run_dir, out, t0, restarted):
    """SIGKILL to an agent, then the same command in the same namespace, as a user would."""
    cmd = cmdline(pid)
    ns = subprocess.run(["ip", "netns", "identify", str(pid)], capture_output=True,
                        text=True).stdout.strip()
    lost_before = count_events(run_dir, "agent_lost", uav)
    back_before = count_events(run_dir, "agent_rejoined", uav)
    killed = time.monotonic() - t0
    os.kill(pid, signal.SIGKILL)
    give_up = time.monotonic() + 60
    while count_events(run_dir, "agent_lost", uav) <= lost_before and time.monotonic() < give_up:
        time.sleep(0.2)
    time.sleep(1.0)
    log = open(os.path.join(out, "restart_uav%d_%d.log" % (uav, len(restarted))), "w")
    wrap = ["ip", "netns", "exec", ns] if ns else []
    restarted.append(supervisor.start(wrap + cmd, stdout=log, stderr=subprocess.STDOUT))
    print("soak: %5.1f min: killed uav %d (pid %d), restarted as pid %d" % (
        killed / 60, uav, pid, restarted[-1].pid))
    sys.stdout.flush()
    return {"uav": uav, "killed_s": round(killed, 1), "old_pid": pid, "new_pid": restarted[-1].pid,
            "lost_before": lost_before, "back_before": back_before}


def report(a, out, run_dir, rc, samples, faults, stopping):
    verdict = {"exit_status": rc, "interrupted": bool(stopping), "faults": faults}
    problems = []
    if rc != 0:
        problems.append("run_swarm.sh exited %d (run_swarm.log)" % rc)
    try:
        s = json.load(open(os.path.join(run_dir, "summary.json")))
        verdict["completed"] = s.get("completed")
        verdict["losses"], verdict["losses_not_back"] = s.get("losses"), s.get("losses_not_back")
        if not s.get("completed"):
            problems.append("the run did not complete")
        if s.get("losses_not_back"):
            problems.append("%s losses did not come back" % s.get("losses_not_back"))
    except (OSError, ValueError):
        problems.append("no summary.json")
    try:
        verdict["rows"], row_problems = check_rows(run_dir)
        problems += row_problems
    except (OSError, ValueError, KeyError) as e:
        problems.append("rows: %s" % e)
    for f in faults:
        f["lost"] = count_events(run_dir, "agent_lost", f["uav"]) > f["lost_before"]
        f["rejoined"] = count_events(run_dir, "agent_rejoined", f["uav"]) > f["back_before"]
        if not (f["lost"] and f["rejoined"]):
            problems.append("uav %d killed at %.1f min: lost %s, rejoined %s" % (
                f["uav"], f["killed_s"] / 60, f["lost"], f["rejoined"]))
    # Warm once a minute has passed since the first kill and the first cut (and since the start).
    first_kill = min((f["killed_s"] for f in faults), default=0.0)
    first_cut = a.cut_every_min * 60  # the first cut, in wall seconds
    warm_s = max(60.0, first_kill + 60, first_cut + 60)
    verdict["warm_from_s"] = warm_s
    g = growth(samples, warm_s)
    verdict["growth"] = g
    grew = [(r["role"], r["pid"], k, r[k]) for r in g for k in ("rss_kb", "fds", "threads")
            if r[k][2] > 0.05]
    verdict["grew_over_5pct"] = [{"role": x[0], "pid": x[1], "what": x[2], "first": x[3][0],
                                  "max": x[3][1], "growth": round(x[3][2], 4)} for x in grew]
    for role, pid, k, (base, top, frac) in grew:
        problems.append("%s (pid %d): %s from %d to %d (+%.1f%%) once warm" % (
            role, pid, k, base, top, 100 * frac))
    verdict["problems"] = problems
    with open(os.path.join(out, "soak.json"), "w") as f:
        json.dump(verdict, f, indent=1)
    if samples:
        try:
            plot(samples, faults, os.path.join(out, "soak.png"))
        except Exception as e:  # a figure is a convenience; the verdict stands without it
            print("soak: no figure: %s" % e, file=sys.stderr)
    print("soak: %d samples of %d processes; %d agents killed and restarted" % (
        len(samples), len({(s["role"], s["pid"]) for s in samples}), len(faults)))
    print("growth once warm (from %.0f s), after a process's first minute, and over the second half:"
          % warm_s)
    print("%-16s %7s %8s %9s %7s %8s %7s %5s %5s %5s %5s" % (
        "process", "pid", "rss_MB", "rssmax_MB", "rss+%", "1min+%", "half+%", "fd0", "fdmax",
        "thr0", "thrmax"))
    for r in g:
        print("%-16s %7d %8.1f %9.1f %7.2f %8.2f %7s %5d %5d %5d %5d" % (
            r["role"], r["pid"], r["rss_kb"][0] / 1024, r["rss_kb"][1] / 1024, 100 * r["rss_kb"][2],
            100 * r["first_minute_rss_kb"][2],
            "%.2f" % (100 * r["half_rss_kb"][2]) if "half_rss_kb" in r else "-",
            r["fds"][0], r["fds"][1], r["threads"][0], r["threads"][1]))
    print("soak: rows kept: %s; losses %s, not back %s" % (
        verdict.get("rows"), verdict.get("losses"), verdict.get("losses_not_back")))
    if problems:
        print("soak: FAILED:\n  " + "\n  ".join(problems))
        return 1
    print("soak: ok (soak.json, soak.png in %s)" % out)
    return 0
