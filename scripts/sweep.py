#!/usr/bin/python3
"""Runs a parameter sweep: a grid of scenarios x seeds x modes, each point a normal run directory.

usage: scripts/sweep.py SPEC.yaml --out DIR [--jobs J] [--modes M1,M2] [--dry-run]

The entry point of scripts/wildfire/sweep/ (spec.py the spec, points.py the scenarios and
points, store.py the sweep directory, runner.py the runs, progress.py the progress line,
report.py the tables and plots, cli.py the command line and what it writes: see its --help).
"""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))

from wildfire.sweep import cli  # noqa: E402  (after the path it is found on)

if __name__ == "__main__":
    sys.exit(cli.run(sys.argv[1:], ROOT))
