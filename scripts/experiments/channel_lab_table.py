#!/usr/bin/python3
"""The shared channel over the lab: the table of docs/experiments.md ("The shared channel over
the lab").

usage: scripts/experiments/channel_lab_table.py SWEEP_DIR [BIN_DIR]

Reads SWEEP_DIR/sweep.csv (scripts/sweep.py scripts/experiments/channel_lab.yaml) and, per
point, its run's channel.csv (the medium's books), links.csv (the agents' neighbour ages) and
the medium's last log line; prints one markdown row per point: what the channel carries
(network.radio.channel.carries), the peer state's datagram on the air (the medium's mean
RTPS-data frame: a state carries its links, so its size grows with the team), the beacons'
offered load G = N x airtime / beacon period, the load the medium carried (all its frames'
airtime per second, Fast DDS's heartbeats and acknacks included with carries: all), the share
of the due states delivered, the mean neighbour age (simulated s, over the states heard),
border coverage, the minimum separation, and the delivered share of the software channel on
the same scenario (its beacon period too) with beacon_bytes that datagram (BIN_DIR/wildfire_sim,
default build/bin: lockstep's channel, exact). The airtime's preamble and the step are the
run's (its config.yaml).
"""
import csv
import json
import os
import re
import subprocess
import sys
import tempfile

import yaml


def airtime_s(nbytes, rate_mbps, preamble_us):
    return preamble_us * 1e-6 + nbytes * 8 / (rate_mbps * 1e6)


def carried(run):
    """The medium's frames' airtime per simulated second (all nodes), over its seconds."""
    total, seconds = 0.0, set()
    with open(os.path.join(run, "channel.csv")) as f:
        for r in csv.DictReader(f):
            total += float(r["airtime_ms"]) / 1000
            seconds.add(int(r["t_s"]))
    return total / max(1, len(seconds))


def mean_age(run):
    heard = age = 0.0
    with open(os.path.join(run, "links.csv")) as f:
        for r in csv.DictReader(f):
            h = float(r["heard"])
            heard += h
            age += h * float(r["mean_age_s"] or 0)
    return age / heard if heard else float("nan")


def software_share(bin_dir, r, beacon, steps, period_s):
    with tempfile.TemporaryDirectory() as out:
        argv = [os.path.join(bin_dir, "wildfire_sim"), "--out", out, "--quiet", "--no-plots",
                "--seed", r["seed"]]
        for k, v in (("steps", steps), ("output.fire_every", 0), ("team.uavs", r["team.uavs"]),
                     ("network.radio.channel.mac", r["network.radio.channel.mac"]),
                     ("network.radio.channel.rate_mbps", r["network.radio.channel.rate_mbps"]),
                     ("network.radio.channel.beacon_bytes", beacon),
                     ("comm.beacon_period_s", period_s)):
            argv += ["--set", "%s=%s" % (k, v)]
        subprocess.run(argv, check=True)
        s = json.load(open(os.path.join(out, "summary.json")))
        return s["msgs_delivered"] / max(1, s["msgs_delivered"] + s["msgs_dropped"])


def main(argv):
    if len(argv) not in (2, 3):
        sys.exit("usage: channel_lab_table.py SWEEP_DIR [BIN_DIR]")
    sweep = argv[1]
    bin_dir = argv[2] if len(argv) == 3 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "..", "build", "bin")
    print("| UAVs | Mbit/s | mac | carries | beacon | bytes | G beacons | G carried | delivered | "
          "software | neighbour age (s) | border coverage | min separation (m) | medium CPU/copy |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    with open(os.path.join(sweep, "sweep.csv")) as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        if r["status"] != "ok":
            sys.exit("channel_lab_table.py: point %s did not finish (%s)" % (r["point"], r["status"]))
        run = os.path.join(sweep, r["run_dir"])
        n, rate = int(r["team.uavs"]), float(r["network.radio.channel.rate_mbps"])
        with open(os.path.join(run, "config.yaml")) as f:
            cfg = yaml.safe_load(f)
        dt, channel = cfg["dt_s"], cfg["network"]["radio"]["channel"]
        period = float(r["comm.beacon_period_s"]) or dt
        d, x = float(r["msgs_delivered"]), float(r["msgs_dropped"])
        log = open(os.path.join(run, "logs", "lab", "channel_medium.log")).read()
        cpu = re.search(r"([0-9.]+) us of CPU a copy", log)
        size = re.search(r"of RTPS data, ([0-9]+) bytes on average", log)
        if not size:
            sys.exit("channel_lab_table.py: %s: the medium's log has no frame size" % run)
        beacon = int(size.group(1))
        soft = "%.3f" % software_share(bin_dir, r, beacon, cfg["steps"], r["comm.beacon_period_s"])
        print("| %d | %g | %s | %s | %s | %d | %.2f | %.2f | %.3f | %s | %.3f | %.3f | %.1f | %s us |" % (
            n, rate, r["network.radio.channel.mac"], channel["carries"],
            "every step" if period == dt else "0.5 s", beacon,
            n * airtime_s(beacon, rate, channel["preamble_us"]) / period, carried(run), d / (d + x),
            soft, mean_age(run),
            float(r["mean_border_covered_frac"]), float(r["min_sep_m"]),
            cpu.group(1) if cpu else "?"))


if __name__ == "__main__":
    main(sys.argv)
