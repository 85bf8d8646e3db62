#!/usr/bin/python3
"""The resolved scenario as the programs print it: `--dump-config --json` and `--check --json`.

dump(sim, args) runs `wildfire_sim ARGS --dump-config --json` and returns the scenario as
ordered {dotted key: value}; check(sim, args) runs `--check --json` and returns its verdict
({"ok": true} or the error's key, value, rule and message). Nothing here writes a scenario:
a scenario with other values is the program's own `--set KEY=VALUE ... --dump-config`
(scripts/wildfire/sweep/points.py), and the launcher reads the nested JSON dump itself
(scripts/wildfire/swarm.py, run_plan.py).
"""
import json
import subprocess


class ProgramError(Exception):
    """The program failed in a way that is not a verdict on the scenario; the message is its."""


def run(args, timeout_s=60):
    p = subprocess.run(args, stdin=subprocess.DEVNULL, capture_output=True, text=True,
                       timeout=timeout_s)
    return p.returncode, p.stdout, p.stderr


def last_line(text):
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    return lines[-1] if lines else ""


def flatten(node, prefix=""):
    """Nested maps as ordered {dotted key: value} (lists stay values)."""
    flat = {}
    for k, v in node.items():
        if isinstance(v, dict):
            flat.update(flatten(v, prefix + k + "."))
        else:
            flat[prefix + k] = v
    return flat


def dump(sim, args=()):
    """The resolved scenario of `sim ARGS` as ordered {dotted key: value}; raises ProgramError
    with the program's last line when it refuses."""
    rc, out, err = run([sim] + list(args) + ["--dump-config", "--json"])
    if rc != 0:
        raise ProgramError(last_line(err) or "%s exited %d" % (sim, rc))
    return flatten(json.loads(out))


def check(sim, args=()):
    """`sim ARGS --check --json`: {"ok": True} or {"ok": False, "key", "value", "rule",
    "message"}. Raises ProgramError when the program answers no JSON."""
    rc, out, err = run([sim] + list(args) + ["--check", "--json"])
    try:
        verdict = json.loads(out)
    except ValueError:
        raise ProgramError(last_line(err) or "%s exited %d with no verdict" % (sim, rc))
    if verdict.get("ok") != (rc == 0):
        raise ProgramError("%s --check exited %d but says ok: %s" % (sim, rc, verdict.get("ok")))
    return verdict
