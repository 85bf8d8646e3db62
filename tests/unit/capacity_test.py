"""scripts/wildfire/capacity.py (pytest): bench_realtime.sh's table is read back, the fit
recovers the costs a synthetic machine was given and leaves out the runs that did not keep up,
and the fastest speed it names is where the prediction meets 0.9 x the cores.
"""
import io

import pytest

from wildfire import capacity

TRUE = (200e-6, 20e-6, 10e-3)  # per loop, per delivery, per agent second


def run(agents, speed, recv, over=0.0, steps=100.0, interest="range"):
    """A bench_realtime.sh row of a machine whose CPU is exactly TRUE's rule."""
    r = {"agents": agents, "speed": speed, "recv_per_step": recv, "steps_pct": steps}
    cpu = capacity.loops_per_s(r) * (TRUE[0] + recv * TRUE[1]) + agents * TRUE[2]
    return "%6d %6g %8s %9.2f%% %7.1f%% %10.1f %6.1f%% %6.4f %7.1f" % (
        agents, speed, interest, over, steps, recv, 95.0, cpu, 30.0)


TABLE = "\n".join([
    "== 2 cores, x86_64, 2026-12-19, 600 steps per run, the paper scenario",
    "agents  speed interest   overruns    steps  recv/step   heard    cpu  wall_s",
    run(10, 10, 9.0), run(10, 10, 1.8, interest="range/b0.5"),
    run(30, 2, 29.0), run(30, 5, 5.8, interest="range/b0.5"),
    run(50, 2, 49.0),
    # Did not keep up: its CPU is what it could get, not what its loops would cost.
    run(30, 10, 28.8, over=9.1, steps=86.0),
])


def test_the_table_is_read_back():
    rows = capacity.parse_realtime(TABLE)
    assert len(rows) == 6
    assert rows[1]["interest"] == "range/b0.5" and rows[1]["recv_per_step"] == 1.8
    assert rows[5]["overruns_pct"] == 9.1 and rows[5]["steps_pct"] == 86.0
    assert not capacity.kept_up(rows[5]) and capacity.kept_up(rows[0])


def test_the_fit_recovers_the_costs_and_skips_runs_that_fell_behind():
    rows = capacity.parse_realtime(TABLE)
    rows[5]["cpu"] = 1.9  # saturated: far below what 3 000 loops would cost
    got = capacity.fit(rows)
    for g, t in zip(got, TRUE):
        assert g == pytest.approx(t, rel=2e-3)


def test_the_fastest_speed_meets_the_margin():
    x = capacity.max_speed(TRUE, 30, 28.8, cores=2)
    assert capacity.predict(TRUE, 30, x, 28.8) == pytest.approx(0.9 * 2)
    assert capacity.max_speed(TRUE, 30, 28.8, cores=4) > x
    assert capacity.max_speed(TRUE, 1000, 10, cores=2) == 0.0  # idle agents alone are over


def test_too_few_or_alike_runs_are_refused():
    rows = capacity.parse_realtime(TABLE)[:2]
    with pytest.raises(ValueError, match="3 or more"):
        capacity.fit(rows)
    same = capacity.parse_realtime("\n".join([run(10, 10, 9.0)] * 4))
    with pytest.raises(ValueError, match="tell the three costs apart"):
        capacity.fit(same)


def test_the_report_names_the_floor_ratio():
    out = io.StringIO()
    capacity.report(capacity.parse_realtime(TABLE), cores=2, floor_us=10.0, out=out)
    text = out.getvalue()
    assert "2.00x Fast DDS's own" in text
    assert "the fastest speed that keeps up on 2 cores" in text
