#!/usr/bin/python3
"""The shared-channel experiment's table and figure (docs/experiments.md, "The shared channel").

usage: scripts/experiments/channel_figure.py SWEEP_DIR [FIGURE]

Reads SWEEP_DIR/sweep.csv (scripts/sweep.py scripts/experiments/channel.yaml), prints the
markdown table (means over the seeds) against the offered load G = N x airtime / beacon period
(dt when comm.beacon_period_s is 0 or absent), and draws the delivered fraction (with pure
ALOHA's per-receiver e^-2G) and the minimum separation after step 500 against G into FIGURE
(default docs/experiments/channel.png): solid every step, dashed every 0.5 s.
"""
import csv
import math
import os
import sys

import yaml


def main(argv):
    if len(argv) not in (2, 3):
        sys.exit("usage: channel_figure.py SWEEP_DIR [FIGURE]")
    sweep = argv[1]
    fig_path = argv[2] if len(argv) == 3 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "..", "docs", "experiments", "channel.png")
    try:
        rows = list(csv.DictReader(open(os.path.join(sweep, "sweep.csv"))))
        spec = yaml.safe_load(open(os.path.join(sweep, "spec.yaml")))
    except OSError as e:
        sys.exit("channel_figure.py: %s" % e)
    beacon = spec["set"]["network.radio.channel.beacon_bytes"]
    dt = 0.1
    cells = {}
    for r in rows:
        if r["status"] != "ok":
            sys.exit("channel_figure.py: point %s did not finish (%s)" % (r["point"], r["status"]))
        period = float(r.get("comm.beacon_period_s") or 0) or dt
        key = (int(r["team.uavs"]), float(r["network.radio.channel.rate_mbps"]), period,
               r["network.radio.channel.mac"])
        d, x = float(r["msgs_delivered"]), float(r["msgs_dropped"])
        cells.setdefault(key, []).append((d / (d + x), float(r["mean_border_covered_frac_from_1500"]),
                                          float(r["min_sep_after_500_m"]), float(r["mean_cost"])))
    load = lambda n, rate, period: n * (beacon * 8 / (rate * 1e6) + 20e-6) / period  # noqa: E731
    mean = {k: [sum(c) / len(c) for c in zip(*v)] for k, v in cells.items()}
    periods = sorted({k[2] for k in mean})
    beacon_col = len(periods) > 1
    print("| UAVs | rate [Mbit/s] | %sG | delivered: aloha / csma | min sep after 500 [m]: none / aloha / csma "
          "| border from 1500: aloha / csma | mean cost: none / aloha / csma |" % ("beacon | " if beacon_col else ""))
    print("|---|---|---|---|---|---|---|" + ("---|" if beacon_col else ""))
    for n, rate, period in sorted({k[:3] for k in mean}, key=lambda c: (load(*c), c[2])):
        m = {mac: mean[(n, rate, period, mac)] for mac in ("none", "aloha", "csma")}
        print("| %d | %g | %s%.3g | %.3f / %.3f | %.1f / %.1f / %.1f | %.4f / %.4f | %.3f / %.3f / %.3f |"
              % (n, rate, ("every step | " if period == dt else "%g s | " % period) if beacon_col else "",
                 load(n, rate, period), m["aloha"][0], m["csma"][0], m["none"][2], m["aloha"][2],
                 m["csma"][2], m["aloha"][1], m["csma"][1], m["none"][3], m["aloha"][3], m["csma"][3]))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for mac, style in (("none", "k:"), ("aloha", "o-"), ("csma", "s-")):
        for period in periods:
            pts = sorted((load(n, rate, p), v) for (n, rate, p, mc), v in mean.items()
                         if mc == mac and p == period)
            st = style if period == dt else style.replace("-", "--").replace(":", "-.")
            label = mac if period == dt else "%s, beacon %g s" % (mac, period)
            fill = {} if period == dt else {"markerfacecolor": "none"}
            axes[0].plot([g for g, _ in pts], [v[0] for _, v in pts], st, label=label, **fill)
            axes[1].plot([g for g, _ in pts], [v[2] for _, v in pts], st, label=label, **fill)
    g0 = min(load(n, rate, p) for n, rate, p, _ in mean)
    gs = [g0 * 1.1 ** i for i in range(int(math.log(10 / g0) / math.log(1.1)) + 1)]
    axes[0].plot(gs, [math.exp(-2 * g) for g in gs], "--", color="gray", label="e^-2G (pure ALOHA)")
    axes[0].set_ylabel("states delivered / due in range")
    axes[1].axhline(spec.get("safe_distance_m", 30), color="r", ls="--", lw=0.8, label="d = 30 m")
    axes[1].set_ylabel("min separation after step 500 [m]")
    for ax in axes:
        ax.set_xscale("log")
        ax.set_xlabel("offered load G (UAVs x airtime / beacon period)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    teams = sorted({k[0] for k in mean})
    rates = sorted({k[1] for k in mean})
    every = " or ".join("every step" if p == dt else "every %g s" % p for p in periods)
    fig.suptitle("A shared channel in software: %d-byte beacons %s, %d-%d UAVs, %s Mbit/s"
                 % (beacon, every, teams[0], teams[-1], ", ".join("%g" % r for r in rates)))
    fig.tight_layout()
    fig.savefig(fig_path, dpi=110)
    print("figure: " + os.path.relpath(fig_path))


if __name__ == "__main__":
    main(sys.argv)
