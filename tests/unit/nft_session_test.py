"""scripts/wildfire/nft_session.py (pytest): a session answers each command up to its closing
brace, is replaced after `recycle_every` commands (nft's history grows by every line it is
given), says so when its nft ends, and does all of it with a real `nft -i` in a namespace of
its own.
"""
import os
import subprocess
import sys

import pytest

import conftest  # noqa: F401 (scripts/ on the path)
from wildfire import nft_session, supervisor

# A stand-in for `nft -i`: as nft, it says nothing to a statement that works, a line for one
# that fails ("bad ..."), and answers a listing ("list ...") with its pid and a closing brace;
# the line "die" ends it without an answer.
FAKE = r'''
import os, sys
for line in sys.stdin:
    line = line.strip()
    if line == "die":
        sys.exit(3)
    if line.startswith("bad"):
        print("Error: syntax error, %s" % line, flush=True)
    if line.startswith("list"):
        print("pid %d listed %s" % (os.getpid(), line))
        print("}", flush=True)
'''


def fake(recycle_every):
    return nft_session.NftSession(cmd=[sys.executable, "-c", FAKE], recycle_every=recycle_every)


def test_answers_up_to_the_brace_and_counts_lines():
    s = fake(10)
    out = s.run("add element x\nlist cut")
    assert out == "pid %d listed list cut\n}\n" % s.pid()
    # What nft says of a statement comes before the listing's brace, in the same answer.
    out = s.run("bad element y\nlist cut\n")
    assert out.splitlines() == ["Error: syntax error, bad element y", "pid %d listed list cut" % s.pid(), "}"]
    assert s.commands == 4
    s.close()
    assert s.pid() is None


def test_replaced_after_recycle_every_commands():
    s = fake(3)
    pids = []
    for i in range(7):
        out = s.run("list %d" % i)
        assert out.endswith("listed list %d\n}\n" % i), out
        pids.append(s.pid())
    assert pids[:3] == [pids[0]] * 3
    assert pids[3:6] == [pids[3]] * 3 and pids[3] != pids[0]
    assert pids[6] not in (pids[0], pids[3])
    assert s.started == 3
    # The replaced sessions have exited (and were reaped: no zombie left).
    assert not os.path.exists("/proc/%d" % pids[0]) and not os.path.exists("/proc/%d" % pids[3])
    s.close()


def test_a_session_that_ends_says_so():
    s = fake(10)
    s.run("list one")
    with pytest.raises(nft_session.NftSessionError, match=r"nft session ended \(exit 3\)"):
        s.run("die")


@pytest.mark.skipif(os.geteuid() != 0 or not os.path.exists("/usr/sbin/nft"),
                    reason="needs root and nft")
def test_a_real_nft_session_in_a_namespace_of_its_own():
    ns = "wf%d-nftsession" % supervisor.test_domain(os.getpid())
    subprocess.run(["ip", "netns", "add", ns], check=True)
    try:
        subprocess.run(["ip", "netns", "exec", ns, "nft", "-f", "-"], check=True, text=True,
                       input="table bridge wildfire {\n  set cut { type ipv4_addr . ipv4_addr; }\n}\n")
        s = nft_session.NftSession(ns, recycle_every=4)
        s.run("list set bridge wildfire cut")
        # nft's history goes nowhere: its HOME is no directory.
        environ = open("/proc/%d/environ" % s.pid(), "rb").read().split(b"\0")
        assert b"HOME=/nonexistent" in environ and not os.path.exists("/nonexistent")
        s.close()
        s = nft_session.NftSession(ns, recycle_every=4)
        for i in range(10):
            out = s.run("add element bridge wildfire cut { 198.18.0.%d . 198.18.0.1 }\n"
                        "list set bridge wildfire cut" % (i + 2))
            assert "198.18.0.%d . 198.18.0.1" % (i + 2) in out, out
        # 20 commands, 4 a session (two runs of two lines each).
        assert s.started == 5 and s.commands == 4
        s.close()
        listed = subprocess.run(["ip", "netns", "exec", ns, "nft", "list", "set", "bridge", "wildfire", "cut"],
                                check=True, capture_output=True, text=True).stdout
        assert listed.count("198.18.0.") == 20  # ten pairs, two addresses each
    finally:
        subprocess.run(["ip", "netns", "del", ns])
