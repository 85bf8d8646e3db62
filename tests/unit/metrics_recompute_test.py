"""The metrics of the shipped scenarios equal a recomputation from the run directory alone.

For each scenario (several ignitions, a wind schedule, firebreaks; the paper's and both baseline
controllers), wildfire_sim writes every camera frame (output.fire_every = fire.publish_every) and
every metrics row. From config.yaml, uavs.csv and fire/<step>.npy only, with numpy and the
definitions of docs/model.md sections 3 and 7 (cells by their centres, h_N from the FOVs that
contain a centre), this test recomputes per frame the cost (eq. 10), the covered shares of Q and of
the border, and over the run the fire cells ever burning and never covered, when each ignition
was first seen (its fire followed by continuity, with scipy's labelling), and the messages per UAV-second; and compares them with metrics.csv and
summary.json. Tolerances: the frames are float32 and uavs.csv has 7 decimals, so the cost agrees
to 1e-6 relative; counts and times agree exactly.
"""
import csv
import json
import math
import os
import subprocess

import numpy as np
from scipy import ndimage
import pytest
import yaml

from conftest import BIN, ROOT

# (scenario, controller, steps, extra --set): two_fires' second ignition at 30 s, not 120 s,
# so that a short run sees a later ignition lit and found.
CASES = [
    ("paper", "paper", 500, []),
    ("two_fires", "paper", 900,
     ["fire.ignitions=[{x_m: 400, y_m: 420, t_s: 0, points: 5, radius_m: 5},"
      " {x_m: 460, y_m: 490, t_s: 30, points: 5, radius_m: 5}]"]),
    ("wind_shift", "border", 600, []),
    ("landscape", "lawnmower", 600, []),
    ("battery", "paper", 900, ["battery.capacity_wh=5.6"]),
]


def run_case(work, name, kind, steps, extra):
    out = os.path.join(work, "%s_%s" % (name, kind))
    args = [os.path.join(BIN, "wildfire_sim"), "--config",
            os.path.join(ROOT, "scripts", "scenarios", name + ".yaml"), "--steps", str(steps),
            "--quiet", "--no-plots", "--out", out, "--set", "control.kind=" + kind,
            "--set", "output.metrics_every=10", "--set", "output.fire_every=10",
            "--set", "fire.publish_every=10"]
    for s in extra:
        args += ["--set", s]
    p = subprocess.run(args, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, "%s: wildfire_sim failed: %s" % (name, p.stderr)
    return out


def positions(path):
    """{step: [(x, y, z), ...]} and the number of UAV rows (UAV-steps in the roster)."""
    by, rows = {}, 0
    with open(path) as f:
        for r in csv.DictReader(f):
            by.setdefault(int(r["step"]), []).append((float(r["x_m"]), float(r["y_m"]), float(r["z_m"])))
            rows += 1
    return by, rows


def recompute(run):
    cfg = yaml.safe_load(open(os.path.join(run, "config.yaml")))
    cam, c, dt = cfg["camera"], cfg["field"]["cell_m"], cfg["dt_s"]
    a = cam["pixel_area_s1"] / cam["focal_b"] ** 2
    t1, t2 = math.tan(math.radians(cam["theta1_deg"])), math.tan(math.radians(cam["theta2_deg"]))
    igs = cfg["fire"]["ignitions"] or [dict(cfg["fire"]["ignition"], t_s=0.0)]
    pos, uav_rows = positions(os.path.join(run, "uavs.csv"))
    metrics = {int(r["step"]): r for r in csv.DictReader(open(os.path.join(run, "metrics.csv")))}
    period = cfg["fire"]["publish_every"]
    frames = sorted(int(n[:-4]) for n in os.listdir(os.path.join(run, "fire")) if n.endswith(".npy"))
    ever = seen = fires = None
    seen_s, joined = [None] * len(igs), [False] * len(igs)
    checked = []
    for k in frames:
        I = np.load(os.path.join(run, "fire", "%d.npy" % k)).astype(np.float64)
        ny, nx = I.shape
        cx, cy = (np.arange(nx) + 0.5) * c, (np.arange(ny) + 0.5) * c
        covered = np.zeros(I.shape, bool)
        inv_f = np.zeros(I.shape)
        for x, y, z in pos[k]:
            if z <= 0:
                continue
            mx = (cx >= x - z * t1) & (cx <= x + z * t1)
            my = (cy >= y - z * t2) & (cy <= y + z * t2)
            box = np.outer(my, mx)
            covered |= box
            inv_f[box] += 1.0 / (a * (cam["focal_b"] - z) ** 2)
        Q = I >= cam["i_min"]
        border = Q & (I < cam["i_max"])
        phi = np.where(Q, cam["kappa"] * (cam["i_max"] - np.minimum(I, cam["i_max"])), 0.0)
        h = np.where(covered, 1.0 / (inv_f + 1.0 / cam["w"]), cam["w"])
        m = metrics[k]
        cost = float((h * phi).sum() * c * c)
        assert abs(cost - float(m["cost"])) <= 1e-6 * max(cost, 1e-12), (run, k, cost, m["cost"])
        assert int(m["fire_cells"]) == int(Q.sum()) and int(m["border_cells"]) == int(border.sum()), \
            (run, k, m["fire_cells"], Q.sum())
        if Q.any():
            assert abs(float(m["fire_covered_frac"]) - (Q & covered).sum() / Q.sum()) <= 5.1e-7, (run, k)  # 6 decimals
        if border.any():
            assert abs(float(m["border_covered_frac"]) - (border & covered).sum() / border.sum()) <= 5.1e-7, (run, k)  # 6 decimals
        checked.append(k)
        if k % period:
            continue  # the last step's frame: not a new revision (FireWatch reads each revision once)
        ever = Q if ever is None else ever | Q
        seen = Q & covered if seen is None else seen | (Q & covered)
        # Each fire by continuity: Q's 8-connected pieces (scipy) carry the fires of the last
        # frame's burning cells they hold, and an ignition's own cell once it burns.
        t = k * dt
        pieces, _ = ndimage.label(Q, structure=np.ones((3, 3), int))
        fires = np.zeros((len(igs),) + I.shape, bool) if fires is None else fires
        for i, g in enumerate(igs):
            held = set(np.unique(pieces[fires[i] & Q]).tolist())
            cell = (min(int(g["y_m"] // c), ny - 1), min(int(g["x_m"] // c), nx - 1))
            if not joined[i] and g["t_s"] <= t + 1e-9 and Q[cell]:
                held.add(int(pieces[cell]))
                joined[i] = True
            fires[i] = np.isin(pieces, list(held)) & Q
            if seen_s[i] is None and (fires[i] & covered).any():
                seen_s[i] = t
    return {"checked": checked, "ever": int(ever.sum()), "never": int((ever & ~seen).sum()),
            "seen_s": seen_s, "uav_rows": uav_rows, "dt": dt}


@pytest.mark.parametrize("name,kind,steps,extra", CASES, ids=[c[0] for c in CASES])
def test_metrics_equal_a_recomputation(work, name, kind, steps, extra):
    run = run_case(work, name, kind, steps, extra)
    try:
        r = recompute(run)
        s = json.load(open(os.path.join(run, "summary.json")))
        assert len(r["checked"]) >= steps // 10, "only %d frames checked" % len(r["checked"])
        assert r["ever"] > 0, "no fire"
        assert s["fire_cells_ever"] == r["ever"], (s["fire_cells_ever"], r["ever"])
        assert s["fire_cells_never_covered"] == r["never"], (s["fire_cells_never_covered"], r["never"])
        assert s["ignitions_seen_s"] == r["seen_s"], (s["ignitions_seen_s"], r["seen_s"])
        want_all = None if None in r["seen_s"] else max(r["seen_s"])
        assert s["all_ignitions_seen_s"] == want_all, (s["all_ignitions_seen_s"], want_all)
        rate = s["msgs_delivered"] / (r["uav_rows"] * r["dt"])
        assert abs(s["msgs_delivered_per_uav_s"] - rate) <= 1e-12 * rate, (s["msgs_delivered_per_uav_s"], rate)
        if name == "two_fires":  # the later ignition was lit, and found after it was lit
            assert r["seen_s"][1] is not None and r["seen_s"][1] >= 30, r["seen_s"]
    finally:
        subprocess.run(["rm", "-rf", run])  # 4 MB a frame


def test_the_battery_books_equal_a_recomputation(work):
    """battery.csv against uavs.csv (each flying or returning step draws P(v) dt, P from the
    config's coefficients and the step's velocity; charging adds charge_w dt), and the summary's
    battery block against battery.csv and metrics.csv (returns, when each UAV was away, the time
    the team was short of UAVs flying and its border coverage then and otherwise)."""
    out = os.path.join(work, "battery_books")
    args = [os.path.join(BIN, "wildfire_sim"), "--config",
            os.path.join(ROOT, "scripts", "scenarios", "battery.yaml"), "--steps", "1500",
            "--quiet", "--no-plots", "--out", out, "--set", "output.fire_every=0",
            "--set", "battery.capacity_wh=5.6"]
    p = subprocess.run(args, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    cfg = yaml.safe_load(open(os.path.join(out, "config.yaml")))
    b, dt = cfg["battery"], cfg["dt_s"]
    vel = {}
    with open(os.path.join(out, "uavs.csv")) as f:
        for r in csv.DictReader(f):
            vel[(int(r["step"]), int(r["uav_id"]))] = (float(r["vx_mps"]), float(r["vy_mps"]), float(r["vz_mps"]))
    rows = {}
    with open(os.path.join(out, "battery.csv")) as f:
        for r in csv.DictReader(f):
            rows[(int(r["step"]), int(r["uav_id"]))] = (r["phase"], float(r["energy_wh"]))
    steps = sorted({k for k, _ in rows})
    ids = sorted({i for _, i in rows})
    checked = 0
    for k in steps[1:]:
        for i in ids:
            ph, e = rows[(k, i)]
            was, e0 = rows[(k - 1, i)]
            if was in ("flying", "returning"):
                vx, vy, vz = vel[(k, i)]
                draw = b["hover_w"] + b["speed_w_per_mps2"] * (vx * vx + vy * vy) + b["climb_w_per_mps"] * max(vz, 0.0)
                assert abs((e0 - e) - draw * dt / 3600) <= 3e-7, (k, i, e0 - e, draw)  # 8 digits each
                checked += 1
            elif was == "charging":
                assert abs(e - min(b["capacity_wh"], e0 + b["charge_w"] * dt / 3600)) <= 3e-7, (k, i, e0, e)
            else:
                assert e == e0, (k, i, was, e0, e)
    assert checked > 1000, checked
    # The away intervals, the time short and the coverage then.
    away, open_ = [], {}
    for k in steps:
        for i in ids:
            ph = rows[(k, i)][0]
            was = rows[(k - 1, i)][0] if k > steps[0] else ph
            if was == "flying" and ph == "returning":
                open_[i] = len(away)
                away.append({"uav_id": i, "from_s": k * dt, "landed_s": None, "back_s": None})
            if i in open_:
                a = away[open_[i]]
                if a["landed_s"] is None and ph == "charging":
                    a["landed_s"] = k * dt
                if ph == "flying":
                    a["back_s"] = k * dt
                    del open_[i]
    border = {}
    with open(os.path.join(out, "metrics.csv")) as f:
        for r in csv.DictReader(f):
            border[int(r["step"])] = float(r["border_covered_frac"])
    need = cfg["team"]["uavs"] - b["spares"]
    flying = {k: sum(rows[(k, i)][0] == "flying" for i in ids) for k in steps}
    short = [border[k] for k in steps if flying[k] < need]
    full = [border[k] for k in steps if flying[k] >= need]
    s = json.load(open(os.path.join(out, "summary.json")))["battery"]
    assert s["returns"] == len(away) >= 7, (s["returns"], len(away))
    for got, want in zip(s["away"], away):
        assert got["uav_id"] == want["uav_id"], (got, want)
        for key in ("from_s", "landed_s", "back_s"):
            assert (got[key] is None) == (want[key] is None) and (got[key] is None or abs(got[key] - want[key]) < 1e-9), (key, got, want)
    assert s["min_flying"] == min(flying.values()), (s["min_flying"], min(flying.values()))
    assert abs(s["short_s"] - len(short) * dt) < 1e-9, (s["short_s"], len(short) * dt)
    assert short and abs(s["mean_border_covered_frac_short"] - sum(short) / len(short)) < 1e-6
    assert full and abs(s["mean_border_covered_frac_full"] - sum(full) / len(full)) < 1e-6
    assert abs(s["min_energy_wh"] - min(e for _, e in rows.values())) < 1e-6
    assert any(a["uav_id"] >= need for a in away), "no spare flew a sortie"
    subprocess.run(["rm", "-rf", out])
