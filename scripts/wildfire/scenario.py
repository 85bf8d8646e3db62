#!/usr/bin/python3
"""The resolved scenario as the programs print it: `--dump-config --json` and `--check --json`.

dump(sim, args) runs `wildfire_sim ARGS --dump-config --json` and returns the scenario as
ordered {dotted key: value}; check(sim, args) runs `--check --json` and returns its verdict
({"ok": true} or the error's key, value, rule and message). to_yaml(flat) writes the flat
scenario back as the YAML that `--dump-config` prints, byte for byte (same order, the same
number and string forms: tests/unit/supervisor_test.py compares them).

Command line (for scripts/run_swarm.sh):
  scenario.py swarm-fields < DUMP.json
prints one line "uavs dt_s loss rate_kbit delay_ms jitter_ms scope radio partitions": what
run_swarm.sh needs of the scenario (radio: fixed, or distance/range_m/loss_at_range/exponent with
the range resolved; partitions as from/until/ids|ids;..., or '-' when there are none).
"""
import json
import math
import subprocess
import sys

# Keys the loader reads as one of a few words (config/load_scenario.cc, v.Choice): the YAML dump
# writes them plain, every other string quoted.
CHOICE_KEYS = ("network.scope", "network.radio.model")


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


def yaml_number(v):
    """A float as the C++ dump writes it: the shortest %g text that reads back as v, with at
    least the integer part's digits, and a '.0' when it would read as an int."""
    digits = math.floor(math.log10(abs(v))) + 1 if math.isfinite(v) and abs(v) >= 1 else 1
    for precision in range(min(17, digits), 18):
        text = "%.*g" % (precision, v)
        if v != v or float(text) == v:
            break
    if not any(c in text for c in ".eEn"):
        text += ".0"
    return text


def yaml_value(key, v):
    """A dump value as the YAML dump's text."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return yaml_number(v)
    if isinstance(v, str):
        if key in CHOICE_KEYS:
            return v
        esc = v.replace("\\", "\\\\").replace('"', '\\"')
        # Control characters as \xHH, as the C++ dump writes them (load_scenario.cc, Quote).
        esc = "".join("\\x%02x" % ord(c) if ord(c) < 0x20 or ord(c) == 0x7f else c for c in esc)
        return '"' + esc + '"'
    if isinstance(v, list):  # network.partitions
        return "[" + ", ".join(
            "{from_s: %s, until_s: %s, groups: [%s]}" % (
                yaml_number(p["from_s"]), yaml_number(p["until_s"]),
                ", ".join("[" + ", ".join(str(i) for i in g) + "]" for g in p["groups"]))
            for p in v) + "]"
    raise TypeError("%s: no YAML form for %r" % (key, v))


def to_yaml(flat, texts=None):
    """Ordered {dotted key: value} as nested YAML in the dump's form. texts: {key: text} written
    verbatim in place of a value's own form."""
    texts = texts or {}
    out, open_ = [], []
    for key, value in flat.items():
        parts = key.split(".")
        common = 0
        while common < len(open_) and common + 1 < len(parts) and open_[common] == parts[common]:
            common += 1
        open_ = open_[:common]
        for i in range(common, len(parts) - 1):
            out.append("  " * i + parts[i] + ":")
            open_.append(parts[i])
        text = texts[key] if key in texts else yaml_value(key, value)
        out.append("  " * (len(parts) - 1) + parts[-1] + ": " + text)
    return "\n".join(out) + "\n"


def swarm_fields(doc):
    """What run_swarm.sh reads of the scenario, one line (see the module's doc)."""
    n = doc["network"]
    parts = ";".join("%s/%s/%s" % (p["from_s"], p["until_s"],
                                   "|".join(",".join(str(i) for i in g) for g in p["groups"]))
                     for p in n["partitions"])
    r = n["radio"]
    radio = r["model"]
    if radio == "distance":
        radio = "distance/%s/%s/%s" % (r["range_m"] or doc["comm"]["range_m"], r["loss_at_range"],
                                       r["exponent"])
    return " ".join(str(x) for x in (doc["team"]["uavs"], doc["dt_s"], n["loss"], n["rate_kbit"],
                                     n["delay_ms"], n["jitter_ms"], n["scope"], radio,
                                     parts or "-"))


def main(argv):
    if argv != ["swarm-fields"]:
        print("usage: scenario.py swarm-fields < DUMP.json", file=sys.stderr)
        return 2
    try:
        print(swarm_fields(json.load(sys.stdin)))
    except (ValueError, KeyError, TypeError) as e:
        print("scenario.py: the JSON dump on stdin is not a scenario: %s: %s"
              % (type(e).__name__, e), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
