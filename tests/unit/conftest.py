"""Shared set-up of the Python tests (pytest, run by ctest: tests/CMakeLists.txt).

WILDFIRE_BIN (build/bin) and WILDFIRE_ROOT (the source tree) name what is tested; the tests
import the modules under scripts/ from WILDFIRE_ROOT. Every test works in a scratch directory
of its own that is removed afterwards, and ends every process it started.
"""
import os
import shutil
import signal
import sys
import tempfile
import time

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.environ.get("WILDFIRE_ROOT") or os.path.dirname(os.path.dirname(HERE))
BIN = os.environ.get("WILDFIRE_BIN") or os.path.join(ROOT, "build", "bin")
sys.dont_write_bytecode = True  # nothing written into the source tree
sys.path.insert(0, os.path.join(ROOT, "scripts"))


def processes_with(text):
    """(pid, command line) of every live process whose command line contains `text`."""
    found = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit() or int(entry) == os.getpid():
            continue
        try:
            with open("/proc/%s/cmdline" % entry, "rb") as f:
                cmd = f.read().replace(b"\0", b" ").decode(errors="replace").strip()
            with open("/proc/%s/stat" % entry) as f:
                state = f.read().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if text in cmd and state != "Z":
            found.append((int(entry), cmd))
    return found


def kill_all_with(text, timeout_s=5.0):
    """SIGKILL to what still runs with `text` on its command line; waits (bounded) until gone."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        left = processes_with(text)
        if not left:
            return
        for pid, _ in left:
            try:
                os.kill(pid, signal.SIGKILL)
            except OSError:
                pass
        time.sleep(0.1)


@pytest.fixture(scope="module")
def work():
    """A scratch directory for the module's tests; nothing started in it outlives them."""
    d = tempfile.mkdtemp(prefix="wildfire_pytest.")
    yield d
    kill_all_with(d)
    shutil.rmtree(d, ignore_errors=True)
