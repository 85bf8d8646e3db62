#!/usr/bin/python3
"""The network lab's partition schedule (run_swarm.sh --netns runs it).

  lab_schedule.py RUN_DIR LAB DT_S PLAN

PLAN is "from/until/0,1|2,3;..." (simulated seconds; groups of UAV ids). The clock
is the run's own: the ground station's last row of RUN_DIR/metrics.csv times DT_S,
polled every 5 ms without spawning anything. Every cut and heal is one nftables
statement on the lab's bridge (scripts/netlab.sh cut/heal --print), written to one
`nft -i` started beforehand, so it takes effect within milliseconds of its time.
Writes RUN_DIR/partitions.csv: step,t_s,action,groups,in_effect_step (the step it
was fired at, and the station's row once nft confirmed it). Ends when the run
ends (the summary is written, or it is killed), bounded by the run's steps.
"""
import os
import subprocess
import sys
import time

from wildfire.nft_session import NftSession, NftSessionError


def main():
    run, lab, dt, plan = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4]
    here = os.path.dirname(os.path.abspath(__file__))
    netlab = os.path.join(here, "netlab.sh")
    steps = []
    for part in plan.split(";"):
        start, until, groups = part.split("/")
        spec = groups.replace("|", ";")
        cut = subprocess.run(["bash", netlab, "cut", "--print", lab, spec], check=True,
                             capture_output=True, text=True).stdout.strip()
        heal = subprocess.run(["bash", netlab, "heal", "--print", lab], check=True,
                              capture_output=True, text=True).stdout.strip()
        steps.append((float(start), "cut", spec, cut))
        steps.append((float(until), "heal", spec, heal))
    nft = NftSession("wf%s-br" % lab)
    metrics = os.path.join(run, "metrics.csv")
    out = open(os.path.join(run, "partitions.csv"), "w", buffering=1)
    out.write("step,t_s,action,groups,in_effect_step\n")
    rows, offset, f = -1, 0, None

    def poll():
        nonlocal rows, offset, f
        if f is None:
            try:
                f = open(metrics, "rb")
            except OSError:
                return rows
        f.seek(offset)
        data = f.read()
        offset += len(data)
        rows += data.count(b"\n")
        return rows

    deadline = time.monotonic() + 24 * 3600
    for at, action, spec, stmt in steps:
        while poll() * dt < at:
            if os.path.exists(os.path.join(run, "summary.json")) or time.monotonic() > deadline:
                return
            time.sleep(0.005)
        fired = rows
        # The listing ends with the table's closing brace: the statement before it is in place.
        nft.run(stmt + "\nlist set bridge wildfire cut")
        out.write("%d,%g,%s,%s,%d\n" % (fired, fired * dt, action, spec.replace(",", " "), poll()))
    nft.close()


if __name__ == "__main__":
    try:
        main()
    except NftSessionError as e:
        sys.exit("lab_schedule: %s" % e)
