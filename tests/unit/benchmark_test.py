"""scripts/benchmark.sh end to end on a small grid (2 scenarios x 3 controllers x 4 networks x 2
seeds, 200 steps): the table has every cell, a rerun into another directory writes the same file
byte for byte, each network condition sets what it says, and bad usage is one line and exit 2.
"""
import csv
import os
import subprocess

import pytest
import yaml

from conftest import ROOT

SCRIPT = os.path.join(ROOT, "scripts", "benchmark.sh")
SMALL = ["--steps", "200", "--seeds", "1,2", "--scenarios", "paper,two_fires"]


def bench(work, tag, *extra):
    out, doc = os.path.join(work, tag), os.path.join(work, tag + "_doc", "benchmark.md")
    p = subprocess.run(["bash", SCRIPT, "--out", out, "--doc", doc] + SMALL + list(extra),
                       stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, "benchmark failed: %s%s" % (p.stdout, p.stderr[-3000:])
    return out, doc


@pytest.fixture(scope="module")
def small(work):
    return bench(work, "a")


def test_table_has_every_cell(small):
    _, doc = small
    text = open(doc).read()
    for scn in ("paper", "two_fires"):
        section = text.split("## %s\n" % scn)[1].split("\n## ")[0]
        rows = [l for l in section.splitlines() if l.startswith("| ") and "---" not in l][1:]
        cells = {tuple(c.strip() for c in r.split("|")[1:3]) for r in rows}
        assert cells == {(c, n) for c in ("paper", "lawnmower", "border")
                         for n in ("ideal", "lossy", "distance", "partition")}, (scn, cells)
        for r in rows:
            assert r.count("±") >= 5 and "failed" not in r, r
        assert os.path.getsize(os.path.join(os.path.dirname(doc), "figures",
                                            "benchmark_%s.png" % scn)) > 10000, scn
    assert "Seeds 1, 2" in text and "bash scripts/benchmark.sh --seeds 1,2 --steps 200" in text
    assert "## Where the paper's controller wins, and where it does not" in text


def test_rerun_writes_the_same_table(work, small):
    _, doc = small
    _, doc2 = bench(work, "b")
    assert open(doc).read() == open(doc2).read(), "a rerun changed the table"


def test_conditions_set_what_they_say(small):
    out, _ = small
    spec = yaml.safe_load(open(os.path.join(out, "specs", "paper.yaml")))
    v = spec["variants"]["network"]
    assert v["ideal"] == {} and v["lossy"] == {"comm.loss": 0.3}, v
    assert v["distance"]["network.radio.model"] == "distance", v
    cut = v["partition"]["network.partitions"][0]
    assert (cut["from_s"], cut["until_s"]) == (5.0, 15.0), cut  # the middle half of 20 s
    assert cut["groups"] == [[0, 1, 2, 3, 4], [5, 6, 7, 8, 9]], cut
    rows = list(csv.DictReader(open(os.path.join(out, "paper", "sweep.csv"))))
    assert len(rows) == 24, len(rows)
    for r in rows:
        dropped = int(r["msgs_dropped"])
        assert (dropped == 0) == (r["network"] == "ideal"), (r["point"], dropped)


@pytest.mark.parametrize("args,expected", [
    (["--scenarios", "paper,nope"], "nope is not a shipped scenario"),
    (["--seeds", "1,x"], "--seeds 1,x: must be integers"),
    (["--steps", "0"], "--steps 0: must be >= 1"),
    (["--sedes", "1"], "unrecognized arguments: --sedes 1"),
])
def test_bad_usage(work, args, expected):
    p = subprocess.run(["bash", SCRIPT, "--out", os.path.join(work, "bad")] + args,
                       stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=60)
    assert p.returncode == 2 and expected in p.stderr, (p.returncode, p.stderr)
    assert p.stderr.count("\n") == 1, "not one line: %s" % p.stderr
    assert not os.path.exists(os.path.join(work, "bad")), "bad usage created its directory"
