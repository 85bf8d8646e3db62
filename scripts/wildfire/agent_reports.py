"""The free-running agents' closing lines, summed over one run directory.

Each free-running agent's log ends with its report (FreeRunningAgent::Report):

    uav_agent 3: 300 steps, 2 overruns; heard 5100 of 6400 peer states received (21.3 a step);
    4 loops due not run; ...

The loops due are what each agent's own schedule called for, from its first step to its last:
the loops it ran and those an overrun skipped (an agent flies from its first tick until it
hears the clock's last, so this is not agents x steps). An agent that reported nothing ran none
of the run's steps: it counts `steps` due and none run.

    python3 -m wildfire.agent_reports RUN_DIR UAVS STEPS

prints `ran overruns heard received skipped due reported` on one line, for the bench scripts.
"""
import glob
import os
import re
import sys

REPORT = re.compile(r"(\d+) steps, (\d+) overruns; heard (\d+) of (\d+) peer states received"
                    r".*?; (\d+) loops due not run")
FIELDS = ("ran", "overruns", "heard", "received", "skipped", "due", "reported")


def totals(run_dir, uavs, steps):
    """The sums of FIELDS over the agents' logs of `run_dir` (a run of `uavs` agents, `steps`)."""
    t = dict.fromkeys(FIELDS, 0)
    for path in sorted(glob.glob(os.path.join(run_dir, "logs", "uav_agent_*.log"))):
        with open(path, errors="replace") as f:
            for line in f:
                m = REPORT.search(line)
                if m:
                    for k, v in zip(("ran", "overruns", "heard", "received", "skipped"), m.groups()):
                        t[k] += int(v)
                    t["reported"] += 1
    t["due"] = t["ran"] + t["skipped"] + max(0, uavs - t["reported"]) * steps
    return t


def main(argv):
    if len(argv) != 3:
        print("usage: python3 -m wildfire.agent_reports RUN_DIR UAVS STEPS", file=sys.stderr)
        return 2
    run_dir, uavs, steps = argv[0], int(argv[1]), int(argv[2])
    if not os.path.isdir(os.path.join(run_dir, "logs")):
        print("agent_reports: %s has no logs/ directory" % run_dir, file=sys.stderr)
        return 1
    t = totals(run_dir, uavs, steps)
    print(" ".join(str(t[k]) for k in FIELDS))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
