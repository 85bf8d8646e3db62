#!/usr/bin/python3
"""The one supervisor of the scripts' processes: DDS domains, process groups, stops, clean-up.

Every script that starts the programs goes through here (scripts/run_swarm.sh,
scripts/sweep.py, tests/integration/lib.sh), so that there is one rule for each of:

DDS domains. A domain is free when its discovery port (7400 + 250 D + 2, where the fire
server listens) is bound by no UDP socket of this network namespace and no network lab of
that number exists (namespaces wf<D>-*: scripts/wildfire/lab.py). The domains are split in two
disjoint ranges:
  AUTO_DOMAINS  [20, 119]   what run_swarm.sh (without --domain) and sweep.py pick themselves:
                            the first free one walking the range from an offset derived from
                            the caller's pid;
  TEST_DOMAINS  [120, 231]  the tests' own, one per test derived from its pid (a domain's
                            participant ports are 7400 + 250 D + 10 + 2 id: on 232 they run
                            past 65535 from the 62nd participant, and swarm_100 met it).
So a test never collides with a run or a sweep that someone starts beside it. A launcher
also claims its domain for its lifetime (an flock on /tmp/wildfire-domains/<D>.lock: claim()),
so that two runs that start at the same moment on one machine (two Slurm tasks on one node)
never take the same one, though neither has bound its port yet.

Process groups. Every program is started in a process group of its own, so that stopping it
signals all it started: SIGTERM, then SIGKILL after a bounded grace. The programs of a run stay
in the launcher's session (start(session=False)): a session of its own (setsid) would put each in
a scheduler autogroup of its own (sched_autogroup_enabled), and the fire server, one group among
a dozen, would get a twelfth of the cores (measured on the paper run: 1.2x slower stepping). A
whole run that sweep.py starts gets a session of its own (it is one group there).

Shared memory. Fast DDS leaves files in /dev/shm (fastrtps_*, fastdds_*, fast_datasharing_*,
sem.*) when a process dies; a run removes the ones that appeared since it started and that no
live process still maps.

Exit codes. The programs' codes (common/util/exit_code.h) are passed through, with a name.

Command line (for the shell scripts):
  supervisor.py domain [--domain D] [--prog NAME]   print a free automatic domain, or check D
  supervisor.py test-domain PID                     print the test domain of PID
  supervisor.py shm-list                            print the Fast DDS files in /dev/shm
  supervisor.py shm-clean [--prog NAME] < BEFORE    remove new unmapped ones (BEFORE: shm-list)
  supervisor.py exit-name CODE                      print what an exit code means
"""
import argparse
import fcntl
import os
import signal
import subprocess
import sys
import time

if __package__ in (None, ""):  # run as a script (the shell scripts do): its package is beside it
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wildfire import lab  # noqa: E402

AUTO_DOMAINS = (20, 119)
TEST_DOMAINS = (120, 231)
SHM_DIR = "/dev/shm"
SHM_PREFIXES = ("fastrtps", "fastdds", "fast_datasharing")
NETNS_DIR = "/run/netns"
STOP_GRACE_S = 3.0

# common/util/exit_code.h, by value (tests/unit/test_supervisor.py checks they agree).
EXIT_NAMES = {
    0: "ok",
    1: "failure",
    2: "bad input",
    3: "dropped",
    4: "clock lost",
    5: "incomplete",
    6: "refused",
    130: "interrupted",
}
EXIT_OK, EXIT_FAILURE, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130


class DomainError(Exception):
    """No free domain, or the domain asked for is in use; the message says which."""


# ---------------------------------------------------------------------------------------------
# DDS domains.


def discovery_port(domain):
    """The UDP port the fire server (the discovery server) listens on in `domain`."""
    return 7400 + 250 * domain + 2


def bound_udp_ports():
    """Every local UDP port bound in this network namespace (as `ss -lun` lists them)."""
    ports = set()
    for name in ("/proc/net/udp", "/proc/net/udp6"):
        try:
            with open(name) as f:
                next(f, None)
                for line in f:
                    fields = line.split()
                    if len(fields) > 1 and ":" in fields[1]:
                        ports.add(int(fields[1].rsplit(":", 1)[1], 16))
        except OSError:
            continue
    return ports


def lab_exists(domain):
    """True when a network lab of that number exists (a namespace wf<domain>-*)."""
    try:
        names = os.listdir(NETNS_DIR)
    except OSError:
        return False
    prefix = lab.prefix(domain)
    return any(n.startswith(prefix) for n in names)


CLAIM_DIR = "/tmp/wildfire-domains"


def claim(domain):
    """Claims `domain` for as long as the returned file stays open (this process's life, at
    most), or returns None when another process holds it."""
    try:
        os.makedirs(CLAIM_DIR, mode=0o1777, exist_ok=True)
        f = open(os.path.join(CLAIM_DIR, "%d.lock" % domain), "a")
    except OSError:
        return _Unclaimed()  # nowhere to claim: the port rule alone, as before claims
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        f.close()
        return None
    return f


class _Unclaimed:
    def close(self):
        pass


def claimed(domain):
    """True while some process holds a claim on `domain`."""
    f = claim(domain)
    if f is None:
        return True
    f.close()
    return False


def domain_free(domain, bound=None):
    bound = bound_udp_ports() if bound is None else bound
    return discovery_port(domain) not in bound and not lab_exists(domain) and not claimed(domain)


def choose_domain(seed=None, exclude=(), span=AUTO_DOMAINS):
    """The first free domain of `span`, walking it from an offset derived from `seed` (the pid
    by default) and skipping `exclude` (domains the caller has handed out already)."""
    lo, hi = span
    n = hi - lo + 1
    seed = os.getpid() if seed is None else seed
    bound = bound_udp_ports()
    for i in range(n):
        d = lo + (seed + i) % n
        if d not in exclude and domain_free(d, bound):
            return d
    raise DomainError("no free DDS domain in [%d, %d]" % (lo, hi))


def check_domain(domain):
    """Raises DomainError when `domain` (asked for by the user) is in use."""
    if discovery_port(domain) in bound_udp_ports():
        raise DomainError("--domain %d is in use (UDP port %d is bound); choose another"
                          % (domain, discovery_port(domain)))


def claim_domain(domain=None, seed=None):
    """A launcher's domain: `domain` checked, or the first free automatic one, claimed.
    Returns (domain, claim): keep the claim open for the run's life."""
    if domain is not None:
        check_domain(domain)
        held = claim(domain)
        if held is None:
            raise DomainError("--domain %d is in use by another run on this machine; choose "
                              "another" % domain)
        return domain, held
    tried = set()
    for _ in range(AUTO_DOMAINS[1] - AUTO_DOMAINS[0] + 1):
        d = choose_domain(seed=seed, exclude=tried)
        held = claim(d)
        if held is not None:
            return d, held
        tried.add(d)  # taken between the check and the claim: the next one
    raise DomainError("no free DDS domain in [%d, %d]" % AUTO_DOMAINS)


def test_domain(pid):
    """The domain of the test whose process id is `pid` (tests/integration/lib.sh)."""
    lo, hi = TEST_DOMAINS
    return lo + pid % (hi - lo + 1)


# ---------------------------------------------------------------------------------------------
# Process groups.


def start(cmd, session=True, **kwargs):
    """Starts `cmd` in a process group of its own (its pid is the group's id), and in a session
    of its own unless `session` is False (see the module's doc)."""
    if session:
        return subprocess.Popen(cmd, start_new_session=True, **kwargs)
    return subprocess.Popen(cmd, process_group=0, **kwargs)


def group_members(pgid):
    """The live (not zombie) processes of process group `pgid`."""
    pids = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open("/proc/%s/stat" % entry) as f:
                stat = f.read()
        except OSError:
            continue
        fields = stat[stat.rfind(")") + 2:].split()
        if len(fields) > 2 and int(fields[2]) == pgid and fields[0] != "Z":
            pids.append(int(entry))
    return pids


def signal_group(pgid, sig):
    try:
        os.killpg(pgid, sig)
    except (ProcessLookupError, PermissionError):
        pass


def stop_groups(procs, grace_s=STOP_GRACE_S, poll_s=0.05):
    """SIGTERM to the group of every Popen in `procs`, up to grace_s for all of them to be gone,
    then SIGKILL to what is left; reaps them. Returns the pgids that had to be killed."""
    for p in procs:
        signal_group(p.pid, signal.SIGTERM)
    deadline = time.monotonic() + grace_s
    while time.monotonic() < deadline:
        if all(p.poll() is not None and not group_members(p.pid) for p in procs):
            break
        time.sleep(poll_s)
    killed = []
    for p in procs:
        if p.poll() is None or group_members(p.pid):
            signal_group(p.pid, signal.SIGKILL)
            killed.append(p.pid)
    for p in procs:
        p.wait()
    end = time.monotonic() + 2.0  # the killed members are reaped by init, not by us
    while any(group_members(g) for g in killed) and time.monotonic() < end:
        time.sleep(poll_s)
    return killed


def exit_name(rc):
    """What an exit status means: the programs' codes, or the signal that ended a process."""
    if rc is None:
        return "still running"
    if rc < 0 or rc > 128 and rc != EXIT_INTERRUPTED:
        n = -rc if rc < 0 else rc - 128
        try:
            return "killed by " + signal.Signals(n).name
        except ValueError:
            return "killed by signal %d" % n
    return EXIT_NAMES.get(rc, "exit %d" % rc)


# ---------------------------------------------------------------------------------------------
# Fast DDS shared memory.


def is_fastdds_file(name):
    base = name[4:] if name.startswith("sem.") else name
    return base.startswith(SHM_PREFIXES)


def shm_files(shm_dir=SHM_DIR):
    """The Fast DDS files in shm_dir now."""
    try:
        return {n for n in os.listdir(shm_dir) if is_fastdds_file(n)}
    except OSError:
        return set()


def mapped_shm(shm_dir=SHM_DIR):
    """Names of the files of shm_dir that some live process maps."""
    used = set()
    prefix = shm_dir.rstrip("/") + "/"
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open("/proc/%s/maps" % entry) as f:
                for line in f:
                    i = line.find(prefix)
                    if i >= 0:
                        used.add(line[i + len(prefix):].split()[0])
        except OSError:
            continue
    return used


def clean_shm(before, shm_dir=SHM_DIR):
    """Removes the Fast DDS files that appeared since `before` (a shm_files() snapshot) and that
    no live process maps (a semaphore sem.X counts as mapped when X is). Returns what it removed."""
    used = mapped_shm(shm_dir)
    removed = []
    for name in sorted(shm_files(shm_dir) - set(before)):
        base = name[4:] if name.startswith("sem.") else name
        if name in used or base in used:
            continue
        try:
            os.unlink(os.path.join(shm_dir, name))
            removed.append(name)
        except FileNotFoundError:
            pass
        except OSError as e:
            print("supervisor: cannot remove %s: %s" % (os.path.join(shm_dir, name), e.strerror),
                  file=sys.stderr)
    return removed


# ---------------------------------------------------------------------------------------------


def main(argv):
    ap = argparse.ArgumentParser(prog="supervisor.py", description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    d = sub.add_parser("domain", help="print a free automatic domain, or check --domain D")
    d.add_argument("--domain", type=int, default=None)
    d.add_argument("--prog", default="supervisor")
    t = sub.add_parser("test-domain", help="print the test domain of a pid")
    t.add_argument("pid", type=int)
    sub.add_parser("shm-list", help="print the Fast DDS files in /dev/shm, one a line")
    c = sub.add_parser("shm-clean", help="remove the new unmapped Fast DDS files (stdin: shm-list)")
    c.add_argument("--prog", default="supervisor")
    e = sub.add_parser("exit-name", help="print what an exit status means")
    e.add_argument("code", type=int)
    a = ap.parse_args(argv)
    if a.cmd == "domain":
        try:
            if a.domain is None:
                print(choose_domain())
            else:
                check_domain(a.domain)
                print(a.domain)
        except DomainError as err:
            print("%s: %s" % (a.prog, err), file=sys.stderr)
            return EXIT_BAD_INPUT if a.domain is not None else EXIT_FAILURE
    elif a.cmd == "test-domain":
        print(test_domain(a.pid))
    elif a.cmd == "shm-list":
        for name in sorted(shm_files()):
            print(name)
    elif a.cmd == "shm-clean":
        # A second Ctrl-C while a script cleans up must not leave the files behind.
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        clean_shm({line.strip() for line in sys.stdin if line.strip()})
    elif a.cmd == "exit-name":
        print(exit_name(a.code))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
