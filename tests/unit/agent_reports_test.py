"""scripts/wildfire/agent_reports.py (pytest): the free-running agents' closing lines are summed,
the loops due are each agent's own schedule (run plus skipped), an agent that reported nothing
counts a whole run due, and lines that are not a report are left out.
"""
import os

from wildfire import agent_reports


def line(i, ran, over, heard, recv, skipped):
    return ("uav_agent %d: %d steps, %d overruns; heard %d of %d peer states received (%f a step); "
            "%d loops due not run; range filter moved 2 times; 0 failed writes\n"
            % (i, ran, over, heard, recv, recv / ran, skipped))


def write_run(d, lines_by_agent):
    os.makedirs(os.path.join(d, "logs"), exist_ok=True)
    for i, lines in lines_by_agent.items():
        with open(os.path.join(d, "logs", "uav_agent_%d.log" % i), "w") as f:
            f.writelines(lines)


def test_sums_the_reports_and_counts_each_agents_own_schedule(work):
    d = os.path.join(work, "run1")
    write_run(d, {
        0: ["uav_agent 0: joined at step 0\n", line(0, 302, 1, 500, 600, 3)],
        1: [line(1, 298, 0, 400, 590, 0)],
        2: ["uav_agent 2: heard no fire server for a while\n"],  # no report: ran none
    })
    t = agent_reports.totals(d, 3, 300)
    assert (t["ran"], t["overruns"], t["heard"], t["received"], t["skipped"]) == (600, 1, 900, 1190, 3)
    assert t["reported"] == 2
    assert t["due"] == 302 + 3 + 298 + 300, "the silent agent counts a whole run due"


def test_the_command_prints_the_fields_and_refuses_a_directory_without_logs(work, capsys):
    d = os.path.join(work, "run2")
    write_run(d, {0: [line(0, 10, 0, 9, 9, 0)]})
    assert agent_reports.main([d, "1", "10"]) == 0
    assert capsys.readouterr().out.split() == ["10", "0", "9", "9", "0", "10", "1"]
    assert agent_reports.main([os.path.join(work, "nothing"), "1", "10"]) == 1
    assert agent_reports.main([d]) == 2
