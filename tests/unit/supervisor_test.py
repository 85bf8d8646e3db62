"""scripts/wildfire/supervisor.py and scenario.py (pytest): the domain rule skips a bound port
and keeps runs and tests apart; run_swarm.sh passes a program's exit code through and stops its
process groups; a process group is killed, even one that ignores SIGTERM; the shared-memory
clean-up removes only the run's unmapped files; --check --json names the key, value and rule.
"""
import mmap
import os
import re
import shutil
import socket
import stat
import subprocess
import tempfile
import time

import pytest

from conftest import BIN, ROOT, processes_with
from wildfire import scenario, supervisor

SIM = os.path.join(BIN, "wildfire_sim")


def test_exit_names_are_exit_code_h():
    text = open(os.path.join(ROOT, "common", "util", "exit_code.h")).read()
    codes = {int(v) for v in re.findall(r"^\s*k\w+ = (\d+),", text, re.M)}
    assert codes == set(supervisor.EXIT_NAMES), (codes, supervisor.EXIT_NAMES)
    assert supervisor.exit_name(4) == "clock lost"
    assert supervisor.exit_name(137) == "killed by SIGKILL"
    assert supervisor.exit_name(-15) == "killed by SIGTERM"
    assert supervisor.exit_name(130) == "interrupted"


def test_ranges_are_disjoint_and_valid():
    alo, ahi = supervisor.AUTO_DOMAINS
    tlo, thi = supervisor.TEST_DOMAINS
    assert 0 <= alo <= ahi < tlo <= thi <= 232
    for pid in (1, 2, 999, 4194303):
        assert tlo <= supervisor.test_domain(pid) <= thi


def test_domain_choice_skips_a_bound_port():
    seed = os.getpid()
    first = supervisor.choose_domain(seed=seed)
    lo, hi = supervisor.AUTO_DOMAINS
    assert lo <= first <= hi
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", supervisor.discovery_port(first)))
        assert supervisor.discovery_port(first) in supervisor.bound_udp_ports()
        other = supervisor.choose_domain(seed=seed)
        assert other != first and lo <= other <= hi
        with pytest.raises(supervisor.DomainError, match="--domain %d is in use" % first):
            supervisor.check_domain(first)
    assert supervisor.choose_domain(seed=seed, exclude={first}) != first
    with pytest.raises(supervisor.DomainError, match=r"no free DDS domain in \[20, 119\]"):
        supervisor.choose_domain(seed=seed, exclude=set(range(lo, hi + 1)))


def test_a_claimed_domain_is_not_free_until_its_claim_ends():
    """Two launchers that start at once (Slurm tasks on one node) never take one domain: the
    first claims it (an flock, held by another process here), the second skips it."""
    seed = os.getpid() + 1
    first = supervisor.choose_domain(seed=seed)
    holder = subprocess.Popen(
        ["/usr/bin/python3", "-c", "import sys, time; sys.path.insert(0, %r); "
         "from wildfire import supervisor; d, c = supervisor.claim_domain(%d); "
         "print(d, flush=True); time.sleep(60)" % (os.path.join(ROOT, "scripts"), first)],
        stdout=subprocess.PIPE, text=True)
    try:
        assert int(holder.stdout.readline()) == first
        assert supervisor.claimed(first)
        assert supervisor.choose_domain(seed=seed) != first
        with pytest.raises(supervisor.DomainError, match="in use by another run"):
            supervisor.claim_domain(first)
        d, held = supervisor.claim_domain(seed=seed)
        assert d != first
        held.close()
    finally:
        holder.kill()
        holder.wait()
    assert not supervisor.claimed(first)
    d, held = supervisor.claim_domain(first)
    assert d == first
    held.close()


def wait_gone(marker, timeout_s=10.0):
    deadline = time.monotonic() + timeout_s
    while processes_with(marker) and time.monotonic() < deadline:
        time.sleep(0.05)
    return not processes_with(marker)


def test_a_process_group_is_killed(work):
    marker = os.path.join(work, "group_marker")
    # A parent with two children in the background, and one that ignores SIGTERM.
    polite = supervisor.start(["bash", "-c", "sleep 60 & sleep 60 & wait", marker])
    stubborn = supervisor.start(["bash", "-c", "trap '' TERM; bash -c 'sleep 60; :' %s & wait" % marker,
                                 marker])
    deadline = time.monotonic() + 10
    while (len(supervisor.group_members(polite.pid)) < 3 or
           len(supervisor.group_members(stubborn.pid)) < 3) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert os.getpgid(polite.pid) == polite.pid and os.getpgid(stubborn.pid) == stubborn.pid
    t0 = time.monotonic()
    killed = supervisor.stop_groups([polite, stubborn], grace_s=1.0)
    # Bounded: the grace and a kill, far below the children's 60 s of sleep (a busy machine
    # takes longer, never a minute).
    assert time.monotonic() - t0 < 30, "the stop is bounded"
    assert killed == [stubborn.pid]
    assert not supervisor.group_members(polite.pid) and not supervisor.group_members(stubborn.pid)
    assert wait_gone(marker), processes_with(marker)


def test_shm_clean_up_removes_only_the_runs_files():
    d = tempfile.mkdtemp(prefix="wildfire_shm.")
    try:
        def make(name):
            with open(os.path.join(d, name), "wb") as f:
                f.write(b"\0" * 4096)
        make("fastrtps_before")
        make("sem.fastrtps_before_mutex")
        before = supervisor.shm_files(d)
        assert before == {"fastrtps_before", "sem.fastrtps_before_mutex"}
        for n in ("fastrtps_new", "sem.fastrtps_new_mutex", "fastdds_seg", "fast_datasharing_x",
                  "fastrtps_mapped", "sem.fastrtps_mapped", "someone_else", "sem.other"):
            make(n)
        with open(os.path.join(d, "fastrtps_mapped"), "r+b") as f:
            m = mmap.mmap(f.fileno(), 4096)  # a live process (this one) maps it
            try:
                removed = supervisor.clean_shm(before, shm_dir=d)
            finally:
                m.close()
        assert sorted(removed) == ["fast_datasharing_x", "fastdds_seg", "fastrtps_new",
                                   "sem.fastrtps_new_mutex"]
        assert sorted(os.listdir(d)) == ["fastrtps_before", "fastrtps_mapped", "sem.fastrtps_before_mutex",
                                         "sem.fastrtps_mapped", "sem.other", "someone_else"]
    finally:
        shutil.rmtree(d)


# ---------------------------------------------------------------------------------------------
# run_swarm.sh: exit codes passed through, process groups stopped (stand-in programs, no DDS).

FAKE = """#!/usr/bin/env bash
# A stand-in DDS program: passes --check; else runs a child that outlives nothing.
case " $* " in *" --check "*) exit 0 ;; esac
bash -c 'sleep 60; :' "{marker}" < /dev/null > /dev/null 2>&1 &
{body}
"""


def swarm_tree(work, name, server_body, station_body):
    t = os.path.join(work, name)
    os.makedirs(os.path.join(t, "build", "bin"))
    shutil.copytree(os.path.join(ROOT, "scripts"), os.path.join(t, "scripts"),
                    ignore=shutil.ignore_patterns("__pycache__"))
    os.symlink(SIM, os.path.join(t, "build", "bin", "wildfire_sim"))
    marker = os.path.join(t, "marker")
    for prog, body in (("fire_server", server_body), ("ground_station", station_body),
                       ("uav_agent", "wait")):
        path = os.path.join(t, "build", "bin", prog)
        with open(path, "w") as f:
            f.write(FAKE.replace("{marker}", marker).replace("{body}", body))
        os.chmod(path, os.stat(path).st_mode | stat.S_IXUSR)
    return t, marker


@pytest.mark.parametrize("who,server,station,code", [
    ("fire_server", "sleep 0.5; exit 4", "wait", 4),
    ("ground_station", "wait", "sleep 0.5; exit 5", 5),
    ("fire_server", "sleep 0.5; kill -KILL $$", "wait", 137),
])
def test_run_swarm_passes_the_exit_code_through(work, who, server, station, code):
    t, marker = swarm_tree(work, "swarm_%s_%d" % (who, code), server, station)
    out = os.path.join(t, "run")
    # The fake tree's own build/bin (WILDFIRE_BIN, which names the real programs, would win).
    env = {k: v for k, v in os.environ.items() if k != "WILDFIRE_BIN"}
    p = subprocess.run(["bash", os.path.join(t, "scripts", "run_swarm.sh"), "--uavs", "2",
                        "--steps", "10", "--out", out, "--no-plots", "--quiet"],
                       stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=60,
                       env=env)
    assert p.returncode == code, (p.returncode, p.stderr)
    assert re.search(r"run_swarm: FAILED: %s \(pid \d+\) exited with status %d \(%s\)"
                     % (who, code, re.escape(supervisor.exit_name(code))), p.stderr), p.stderr
    assert wait_gone(marker, 5), "a program's child outlived run_swarm.sh: %s" % processes_with(marker)
    pids = [int(line.split()[2]) for line in open(os.path.join(out, "processes.txt"))]
    assert len(pids) == 4
    for pid in pids:
        assert not os.path.exists("/proc/%d" % pid) or open("/proc/%d/stat" % pid).read().split()[2] == "Z"


# ---------------------------------------------------------------------------------------------
# scenario.py: the program's verdict on a scenario.


def test_check_verdicts():
    assert scenario.check(SIM, []) == {"ok": True}
    v = scenario.check(SIM, ["--loss", "2"])
    assert v["ok"] is False and v["key"] == "--loss" and v["value"] == "2"
    assert v["rule"] == "must be in [0, 1]"
    p = subprocess.run([SIM, "--json"], capture_output=True, text=True)
    assert p.returncode == 2 and "--json takes effect only with --dump-config or --check" in p.stderr
