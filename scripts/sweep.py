#!/usr/bin/python3
"""Runs a parameter sweep: a grid of scenarios x seeds x modes, each point a normal run directory.

usage: scripts/sweep.py SPEC.yaml --out DIR [--jobs J] [--modes M1,M2] [--dry-run]

The spec (see README, "Parameter sweeps"):
  title: "..."                       optional, shown in sweep.md and on the plots
  base: default                      the embedded scenario, or a scenario file (relative to the spec)
  set: {steps: 3000, ...}            scenario keys fixed for every point
  axes: {comm.loss: [0, 0.1, 0.3]}   scenario keys to vary; the grid is their product (in this order)
  seeds: [1, 2, 3]                   the scenario seed of each replica
  modes: [inprocess, lockstep]       inprocess, lockstep, realtime, realtime-netns
  speed: 10                          realtime modes only: run_swarm.sh --speed
  figures: [mean_border_covered_frac_from_1500, min_sep_after_500_m]   what the plots show
  timeout_s: 3600                    a point running longer is stopped and recorded as failed

Writes DIR/runs/<point>/ (run directories), DIR/points/<point>.yaml (the scenario each point ran)
and .json (its command and result), DIR/logs/<point>.out|.err, DIR/sweep.csv, DIR/sweep.md,
DIR/<figure>.png, DIR/spec.yaml and DIR/sweep.json (the spec and its hash).
Exit status: 0 every point completed, 1 some point failed, 2 the spec or the command line is wrong,
130/143 stopped by SIGINT/SIGTERM. Needs Debian's python3-yaml, numpy and matplotlib.
"""
import argparse
import csv
import datetime
import fcntl
import hashlib
import itertools
import json
import math
import os
import re
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time

try:
    import yaml
except ImportError as e:  # another python3 than Debian's, or the package is missing
    sys.exit("sweep.py: %s in %s: install Debian's python3-yaml (scripts/setup.sh) and run it "
             "with /usr/bin/python3" % (e, sys.executable))

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MODES = ("inprocess", "lockstep", "realtime", "realtime-netns")
DISTRIBUTED = ("lockstep", "realtime", "realtime-netns")
REALTIME = ("realtime", "realtime-netns")
# The summary.json fields a row reports, in column order (their names are the csv's).
SUMMARY_FIELDS = ("mean_cost", "mean_border_covered_frac_from_1500", "mean_border_covered_frac",
                  "min_sep_after_500_m", "all_see_fire_step", "agents_lost", "msgs_delivered",
                  "msgs_dropped", "wall_s")
FIGURES = SUMMARY_FIELDS + ("wall_time_s",)
DEFAULT_FIGURES = ["mean_border_covered_frac_from_1500", "min_sep_after_500_m", "mean_cost"]
# Shown for a figure whose runs are all too short to have it.
FIGURE_FALLBACK = {"mean_border_covered_frac_from_1500": "mean_border_covered_frac"}
FIGURE_LABELS = {
    "mean_cost": "mean coverage cost (eq. 10)",
    "mean_border_covered_frac_from_1500": "border covered, mean from step 1500",
    "mean_border_covered_frac": "border covered, mean over the run",
    "min_sep_after_500_m": "min separation after step 500 [m]",
    "all_see_fire_step": "first step all UAVs see fire",
    "agents_lost": "agents lost",
    "msgs_delivered": "messages delivered",
    "msgs_dropped": "messages dropped",
    "wall_s": "wall time (summary.json) [s]",
    "wall_time_s": "wall time of the point [s]",
}
# Scenario keys the sweep sets itself in every point.
SWEEP_OWNED = {
    "seed": "the sweep sets the seed: list seeds in 'seeds'",
    "output.plots": "a sweep renders no per-run figures (run scripts/plot_run.py on a run directory)",
    "output.progress": "a sweep draws its own progress line, not the runs'",
}
STOP_GRACE_S = 15.0
DOMAIN_LO, DOMAIN_HI = 30, 230
EXIT_FAILED_POINTS, EXIT_USAGE = 1, 2


class SpecError(Exception):
    """A spec, command line or output directory that cannot be used; the message is one line."""


def show(value):
    """A value as the spec would spell it (YAML flow style)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, (int, float, str)):
        return str(value)
    return yaml.safe_dump(value, default_flow_style=True, width=1000).strip()


# ---------------------------------------------------------------------------------------------
# The spec: one table of fields drives loading, validation and the resolved dump.


class SpecLoader(yaml.SafeLoader):
    """YAML as the scenario loader reads it: '1e-3' is a number, and a repeated key is an error."""


SpecLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$"),
    list("-+0123456789."))


def _construct_mapping(loader, node, deep=False):
    seen = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in seen:
            raise yaml.constructor.ConstructorError(
                None, None, "repeated key '%s'" % key, key_node.start_mark)
        seen.add(key)
    return yaml.SafeLoader.construct_mapping(loader, node, deep)


SpecLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def is_scalar(v):
    return isinstance(v, (bool, int, float, str))


def flatten(node, prefix, source, where, leaf):
    """Flattens nested maps into dotted keys; leaf(key, value) checks and returns each leaf."""
    if not isinstance(node, dict):
        raise SpecError("%s: %s = %s: must be a map of scenario keys" % (source, where, show(node)))
    flat = {}
    for k, v in node.items():
        key = prefix + str(k)
        if isinstance(v, dict):
            flat.update(flatten(v, key + ".", source, where, leaf))
        else:
            flat[key] = leaf(key, v)
    return flat


class Field:
    def __init__(self, key, default, check, rule):
        self.key, self.default, self.check, self.rule = key, default, check, rule

    def load(self, raw, source):
        if self.key not in raw:
            return self.default
        value = raw[self.key]
        try:
            ok, out = self.check(value, source)
        except SpecError:
            raise
        except (TypeError, ValueError):
            ok, out = False, None
        if not ok:
            raise SpecError("%s: %s = %s: %s" % (source, self.key, show(value), self.rule))
        return out


def _str(v, _):
    return isinstance(v, str), v


def _positive(v, _):
    return (isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
            and v > 0), v


def _set(v, source):
    def leaf(key, x):
        if not is_scalar(x):
            raise SpecError("%s: set.%s = %s: must be a scalar" % (source, key, show(x)))
        return x
    return True, flatten(v, "", source, "set", leaf)


def _axes(v, source):
    def leaf(key, xs):
        where = "%s: axes.%s = %s: " % (source, key, show(xs))
        if not isinstance(xs, list) or not xs:
            raise SpecError(where + "must be a non-empty list of values")
        for x in xs:
            if not is_scalar(x):
                raise SpecError(where + "every value must be a scalar (%s is not)" % show(x))
        # 0 and 0.0 are one value; true and 1 are not.
        same = [(type(x) is bool, type(x) is str, x if type(x) in (bool, str) else float(x)) for x in xs]
        if len(set(same)) != len(same):
            raise SpecError(where + "values must be distinct")
        return xs
    return True, flatten(v, "", source, "axes", leaf)


def _seeds(v, _):
    ok = (isinstance(v, list) and v and len(set(map(str, v))) == len(v) and
          all(isinstance(s, int) and not isinstance(s, bool) and 0 <= s < 2 ** 62 for s in v))
    return ok, v


def _names(allowed, what):
    """A check for a non-empty list of distinct names from allowed, naming the one that is not."""
    def check(v, source, key):
        if not (isinstance(v, list) and v and len(set(map(str, v))) == len(v)):
            return False, v
        for x in v:
            if not isinstance(x, str) or x not in allowed:
                raise SpecError("%s: %s = %s: %s is not a %s (known: %s)"
                                % (source, key, show(v), show(x), what, ", ".join(allowed)))
        return True, v
    return check


def _emulate(v, _):
    """realtime-netns points take key K's value as key E instead (the emulated network)."""
    if not isinstance(v, dict) or not all(isinstance(k, str) and isinstance(e, str) for k, e in v.items()):
        return False, None
    return True, dict(v)


SPEC_FIELDS = [
    Field("title", "", _str, "must be a string"),
    Field("base", "default", _str, "must be 'default' or a scenario file path"),
    Field("set", {}, _set, "must be a map of scenario keys to values"),
    Field("axes", {}, _axes, "must be a map of scenario keys to lists of values"),
    Field("seeds", [1], _seeds, "must be a non-empty list of distinct integers in [0, 2^62)"),
    Field("modes", ["inprocess"], lambda v, s: _names(MODES, "mode")(v, s, "modes"),
          "must be a non-empty list of distinct modes from: " + ", ".join(MODES)),
    Field("speed", 10.0, _positive, "must be a number > 0"),
    Field("figures", DEFAULT_FIGURES, lambda v, s: _names(FIGURES, "figure")(v, s, "figures"),
          "must be a non-empty list of distinct figures from: " + ", ".join(FIGURES)),
    Field("timeout_s", 3600.0, _positive, "must be a number > 0"),
    Field("emulate", {}, lambda v, s: _emulate(v, s), "must be a map of scenario keys to scenario keys"),
]


def load_spec(path):
    """Reads and checks a spec file; returns (resolved spec dict, verbatim text)."""
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        raise SpecError("%s: cannot read spec: %s" % (path, e.strerror))
    try:
        raw = yaml.load(text, Loader=SpecLoader)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = " at line %d, column %d" % (mark.line + 1, mark.column + 1) if mark else ""
        problem = getattr(e, "problem", None) or " ".join(str(e).split())
        raise SpecError("%s: not valid YAML%s: %s" % (path, where, problem))
    if raw is None:
        raw = {}
    if not isinstance(raw, dict):
        raise SpecError("%s: the top level must be a map of spec keys" % path)
    known = [f.key for f in SPEC_FIELDS]
    for key in raw:
        if key not in known:
            raise SpecError("%s: unknown key '%s' (known keys: %s)" % (path, key, ", ".join(known)))
    spec = {f.key: f.load(raw, path) for f in SPEC_FIELDS}
    for key in spec["axes"]:
        if key in spec["set"]:
            raise SpecError("%s: axes.%s: is also fixed in set" % (path, key))
    for where in ("set", "axes"):
        for key, why in SWEEP_OWNED.items():
            if key in spec[where]:
                raise SpecError("%s: %s.%s = %s: %s" % (path, where, key, show(spec[where][key]), why))
    for key, to in spec["emulate"].items():
        if key not in spec["set"] and key not in spec["axes"]:
            raise SpecError("%s: emulate.%s: the key is neither in set nor in axes" % (path, key))
        if "realtime-netns" not in spec["modes"]:
            raise SpecError("%s: emulate.%s: only realtime-netns points use it (modes: %s)"
                            % (path, key, ", ".join(spec["modes"])))
        if to in spec["set"] or to in spec["axes"]:
            raise SpecError("%s: emulate.%s = %s: %s is also set by the spec" % (path, key, to, to))
    if "speed" in raw and not any(m in REALTIME for m in spec["modes"]):
        raise SpecError("%s: speed = %s: only realtime modes use it (modes: %s)"
                        % (path, show(raw["speed"]), ", ".join(spec["modes"])))
    return spec, text


# ---------------------------------------------------------------------------------------------
# Scenarios: the base as the real loader resolves it, and one complete file per point.


def scenario_text(value):
    """A spec value as YAML text for the scenario file (floats round-trip exactly)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value)
    return json.dumps(value)


def name_text(value):
    """A value as it appears in a point's name and in the csv (2.0 stays apart from 2)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value) if isinstance(value, float) else str(value)


def parse_dump(text):
    """The nested 'key: value' text that --dump-config prints, as ordered {dotted key: value text}."""
    flat, stack = {}, []
    for line in text.splitlines():
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        indent = (len(line) - len(line.lstrip(" "))) // 2
        key, _, value = line.strip().partition(":")
        stack = stack[:indent] + [key]
        if value.strip():
            flat[".".join(stack)] = value.strip()
    return flat


def emit_yaml(flat):
    """Writes ordered {dotted key: value text} as nested YAML (the dump's own form)."""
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
        out.append("  " * (len(parts) - 1) + parts[-1] + ": " + value)
    return "\n".join(out) + "\n"


def suggest(key, known):
    parent = key[:key.rfind(".") + 1]
    siblings = [k[len(parent):] for k in known if k.startswith(parent) and "." not in k[len(parent):]]
    if not siblings:
        return " (not a scenario key)"
    under = " under '%s'" % parent[:-1] if parent else ""
    return " (known keys%s: %s)" % (under, ", ".join(siblings))


LOADER_LINE = re.compile(r"^wildfire_sim: (?:.*?): ([A-Za-z0-9_.]+) = (.*?): (.*)$")


class Scenarios:
    """Resolves the base with wildfire_sim and validates every point's scenario with it."""

    def __init__(self, sim, spec, spec_path):
        self.sim, self.spec, self.spec_path = sim, spec, spec_path
        base = spec["base"]
        args = [sim, "--dump-config"]
        self.base_path = None
        if base != "default":
            self.base_path = os.path.normpath(os.path.join(os.path.dirname(spec_path), base))
            if not os.path.isfile(self.base_path):
                raise SpecError("%s: base = %s: no such scenario file (%s)"
                                % (spec_path, base, self.base_path))
            args = [sim, "--config", self.base_path, "--dump-config"]
        rc, out, err = run_quick(args)
        if rc != 0:
            raise SpecError("%s: base = %s: %s" % (spec_path, base, last_line(err)))
        self.base = parse_dump(out)
        for where in ("set", "axes"):
            for key in spec[where]:
                if key not in self.base:
                    raise SpecError("%s: %s.%s: unknown scenario key%s"
                                    % (spec_path, where, key, suggest(key, self.base)))
        for key, to in spec["emulate"].items():
            if to not in self.base:
                raise SpecError("%s: emulate.%s = %s: unknown scenario key%s"
                                % (spec_path, key, to, suggest(to, self.base)))
        self._checked = {}

    def point_text(self, params, seed, mode="inprocess"):
        flat = dict(self.base)
        for key, value in list(self.spec["set"].items()) + list(params.items()):
            # Over the emulated network, the value goes to the network's key (say
            # network.loss for comm.loss: real packets lost, not the link model's).
            if mode == "realtime-netns" and key in self.spec["emulate"]:
                key = self.spec["emulate"][key]
            flat[key] = scenario_text(value)
        flat["seed"] = str(seed)
        # A sweep renders no per-run figures and draws no progress line.
        flat["output.plots"] = "false"
        flat["output.progress"] = "false"
        return emit_yaml(flat)

    def validate(self, point, tmpdir):
        """Loads the point's scenario with the real loader; raises a SpecError naming the spec key."""
        if point.scenario in self._checked:
            return
        path = os.path.join(tmpdir, "point.yaml")
        with open(path, "w") as f:
            f.write(point.scenario)
        rc, _, err = run_quick([self.sim, "--config", path, "--dump-config"])
        if rc != 0:
            line = last_line(err)
            m = LOADER_LINE.match(line)
            if not m:
                raise SpecError("%s: point %s: %s" % (self.spec_path, point.name, line))
            key, value, rule = m.groups()
            if key in point.params:
                where = "axes." + key
            elif key in self.spec["set"]:
                where = "set." + key
            else:  # a rule across keys, on a key the spec leaves to the base
                where = key
                value += ", from the base scenario"
            raise SpecError("%s: %s = %s (point %s): %s"
                            % (self.spec_path, where, value, point.name, rule))
        self._checked[point.scenario] = True


def run_quick(args):
    p = subprocess.run(args, stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=60)
    return p.returncode, p.stdout, p.stderr


def last_line(text):
    lines = [l.strip() for l in text.splitlines() if l.strip()]
    return lines[-1] if lines else ""


# ---------------------------------------------------------------------------------------------
# Points and modes.


class Point:
    def __init__(self, mode, params, seed, scenario, speed):
        self.mode, self.params, self.seed, self.scenario = mode, params, seed, scenario
        self.speed = speed
        parts = [mode] + ["%s=%s" % (k, name_text(v)) for k, v in params.items()]
        parts.append("seed=%d" % seed)
        self.name = safe_name("__".join(parts))
        self.distributed = mode in DISTRIBUTED
        self.steps = int(parse_dump(scenario).get("steps", "0"))

    def mode_args(self):
        """Flags after the common ones (domain excluded: it is not part of what a point is)."""
        if self.mode == "realtime":
            return ["--realtime", "--speed", name_text(self.speed)]
        if self.mode == "realtime-netns":
            return ["--realtime", "--netns", "--speed", name_text(self.speed)]
        return []

    def identity(self):
        h = hashlib.sha256()
        h.update(("%s\n%s\n" % (self.mode, " ".join(self.mode_args()))).encode())
        h.update(self.scenario.encode())
        return h.hexdigest()


def safe_name(name):
    clean = re.sub(r"[^A-Za-z0-9._=+-]", "_", name)
    if clean != name or len(clean) > 180:
        # Keep distinct names distinct after cleaning (and short).
        clean = clean[:170] + "~" + hashlib.sha256(name.encode()).hexdigest()[:8]
    return clean


def make_points(spec, scenarios, modes):
    axes = spec["axes"]
    keys = list(axes)
    points = []
    for mode in modes:
        for combo in itertools.product(*(axes[k] for k in keys)):
            params = dict(zip(keys, combo))
            for seed in spec["seeds"]:
                points.append(Point(mode, params, seed, scenarios.point_text(params, seed, mode),
                                    spec["speed"]))
    return points


def check_modes(spec_path, modes, sim):
    """Refuses modes this checkout cannot run, before anything runs."""
    if not (os.path.isfile(sim) and os.access(sim, os.X_OK)):
        raise SpecError("%s not found: build it first (cmake --build build --target wildfire_sim)"
                        % sim)
    distributed = [m for m in modes if m in DISTRIBUTED]
    if not distributed:
        return
    rc, out, err = run_quick(["bash", os.path.join(ROOT, "scripts", "run_swarm.sh"), "--help"])
    help_text = out + err

    def has(flag):
        return re.search(r"(?<![\w-])%s(?![\w-])" % re.escape(flag), help_text) is not None

    need = {"realtime": ["--realtime", "--speed"], "realtime-netns": ["--realtime", "--netns", "--speed"]}
    for mode in distributed:
        missing = [f for f in need.get(mode, []) if not has(f)]
        if missing:
            raise SpecError("%s: modes: %s is not supported by this checkout (scripts/run_swarm.sh "
                            "--help does not list %s)" % (spec_path, mode, " ".join(missing)))
    bin_dir = os.path.join(ROOT, "build", "bin")
    absent = [b for b in ("fire_server", "uav_agent", "ground_station")
              if not os.access(os.path.join(bin_dir, b), os.X_OK)]
    if absent:
        raise SpecError("%s: modes: %s needs %s in %s: build them first (scripts/build.sh)"
                        % (spec_path, distributed[0], ", ".join(absent), bin_dir))


# ---------------------------------------------------------------------------------------------
# The sweep directory: what is recorded, what is finished, what may be resumed.


def write_atomic(path, text):
    tmp = path + ".part"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def pid_runs_point(pid, run_dir):
    """True when pid is alive and its command line names the point's run directory."""
    try:
        with open("/proc/%d/cmdline" % pid, "rb") as f:
            return run_dir.encode() in f.read()
    except (OSError, TypeError):
        return False


class SweepDir:
    def __init__(self, out):
        self.out = os.path.abspath(out)

    def path(self, *parts):
        return os.path.join(self.out, *parts)

    def run_dir(self, p):
        return self.path("runs", p.name)

    def record_path(self, p):
        return self.path("points", p.name + ".json")

    def record(self, p):
        return read_json(self.record_path(p))

    def finished(self, p):
        rec = self.record(p)
        return (rec is not None and rec.get("identity") == p.identity() and rec.get("status") == "ok"
                and os.path.isfile(os.path.join(self.run_dir(p), "summary.json")))

    def check(self, points, spec_path):
        """Refuses an output directory that this spec cannot resume; returns the points to run."""
        if os.path.exists(self.out) and not os.path.isdir(self.out):
            raise SpecError("--out %s: exists and is not a directory" % self.out)
        if os.path.isdir(self.out) and os.listdir(self.out) and not os.path.exists(self.path("sweep.json")):
            raise SpecError("--out %s: exists, is not empty and holds no sweep (no sweep.json)"
                            % self.out)
        todo = []
        for p in points:
            rec = self.record(p)
            if rec and rec.get("status") == "running" and pid_runs_point(rec.get("pid"), self.run_dir(p)):
                raise SpecError("%s: point %s is still running (pid %d) from another sweep"
                                % (self.out, p.name, rec["pid"]))
            if rec and rec.get("status") == "ok" and rec.get("identity") != p.identity():
                raise SpecError(
                    "%s: the spec changes point %s, which already finished with another scenario "
                    "or mode (see %s): use another --out, or delete that point's files to rerun it"
                    % (spec_path, p.name, self.path("points", p.name + ".yaml")))
            if not self.finished(p):
                todo.append(p)
        return todo

    def prepare(self, spec_path, spec, spec_text, points):
        for d in ("runs", "points", "logs", "specs"):
            os.makedirs(self.path(d), exist_ok=True)
        sha = hashlib.sha256(spec_text.encode()).hexdigest()
        previous = read_json(self.path("sweep.json")) or {}
        write_atomic(self.path("spec.yaml"), spec_text)
        write_atomic(self.path("specs", sha[:16] + ".yaml"), spec_text)
        history = previous.get("history", [])
        history.append({"time": now_text(), "spec_sha256": sha})
        info = {
            "spec_file": os.path.abspath(spec_path), "spec_sha256": sha, "spec": spec,
            "points": [p.name for p in points], "history": history,
        }
        write_atomic(self.path("sweep.json"), json.dumps(info, indent=2) + "\n")
        return previous.get("spec_sha256"), sha

    def lock(self):
        self.lock_file = open(self.path(".lock"), "w")
        try:
            fcntl.flock(self.lock_file, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            raise SpecError("--out %s: another sweep is writing to it" % self.out)


def now_text():
    return datetime.datetime.now().isoformat(timespec="seconds")


# ---------------------------------------------------------------------------------------------
# Running points: process groups, distinct DDS domains, bounded parallelism, clean stops.


class Running:
    def __init__(self, point, proc, domain, started, deadline, out_f, err_f):
        self.point, self.proc, self.domain, self.started = point, proc, domain, started
        self.deadline, self.out_f, self.err_f = deadline, out_f, err_f
        self.pgid = proc.pid
        self.stop_reason = None


def signal_name(n):
    try:
        return signal.Signals(n).name
    except ValueError:
        return "signal %d" % n


def group_members(pgid):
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
        # A zombie is already dead (its parent has not reaped it yet): nothing to kill.
        if len(fields) > 2 and int(fields[2]) == pgid and fields[0] != "Z":
            pids.append(int(entry))
    return pids


class Runner:
    def __init__(self, sweep, sim, todo, jobs, jobs_given, reporter, after_each):
        self.sweep, self.sim, self.jobs, self.jobs_given = sweep, sim, jobs, jobs_given
        self.after_each = after_each
        self.pending = list(todo)
        self.running = []
        self.reporter = reporter
        self.stop_signal = None
        self.first_domain = DOMAIN_LO + (os.getpid() * 7) % (DOMAIN_HI - DOMAIN_LO + 1)

    def can_start(self, p):
        n = len(self.running)
        n_dist = sum(r.point.distributed for r in self.running)
        if self.jobs_given:
            return n < self.jobs and (not p.distributed or n_dist < min(self.jobs, 2))
        # By default a distributed point has the machine to itself (its processes fill both
        # cores); in-process points run two at a time.
        if p.distributed:
            return n == 0
        return n < self.jobs and n_dist == 0

    def free_domain(self):
        used = {r.domain for r in self.running}
        span = DOMAIN_HI - DOMAIN_LO + 1
        for i in range(span):
            d = DOMAIN_LO + (self.first_domain - DOMAIN_LO + i) % span
            if d not in used:
                return d
        raise RuntimeError("no free DDS domain")

    def start(self, p, timeout_s):
        sweep = self.sweep
        run_dir = sweep.run_dir(p)
        if os.path.exists(run_dir):
            shutil.rmtree(run_dir)  # an earlier failed or interrupted attempt
        scenario_path = sweep.path("points", p.name + ".yaml")
        write_atomic(scenario_path, "# the scenario of sweep point %s (scripts/sweep.py)\n%s"
                     % (p.name, p.scenario))
        domain = None
        if p.distributed:
            domain = self.free_domain()
            cmd = ["bash", os.path.join(ROOT, "scripts", "run_swarm.sh"), "--config", scenario_path,
                   "--out", run_dir, "--domain", str(domain), "--no-plots", "--quiet"] + p.mode_args()
        else:
            cmd = [self.sim, "--config", scenario_path, "--out", run_dir, "--no-plots", "--quiet"]
        out_f = open(sweep.path("logs", p.name + ".out"), "w")
        err_f = open(sweep.path("logs", p.name + ".err"), "w")
        try:
            proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=out_f, stderr=err_f,
                                    start_new_session=True)
        except OSError as e:  # a point that cannot start is a failed point, not a lost sweep
            out_f.close()
            err_f.close()
            rec = self.write_record(p, {"status": "failed", "exit_status": None, "command": cmd,
                                        "error": "cannot start %s: %s" % (cmd[0], e.strerror),
                                        "wall_time_s": 0.0, "finished": now_text()})
            self.reporter.finished(p, rec)
            self.after_each()
            return
        started = time.monotonic()
        r = Running(p, proc, domain, started, started + timeout_s, out_f, err_f)
        self.running.append(r)
        self.write_record(p, {"status": "running", "pid": proc.pid, "domain": domain,
                              "command": cmd, "started": now_text()})
        self.reporter.started(p, domain)

    def write_record(self, p, fields):
        rec = {"name": p.name, "mode": p.mode, "params": p.params, "seed": p.seed,
               "identity": p.identity(), "steps": p.steps,
               "run_dir": os.path.relpath(self.sweep.run_dir(p), self.sweep.out),
               "logs": os.path.relpath(self.sweep.path("logs", p.name + ".err"), self.sweep.out)}
        rec.update(fields)
        write_atomic(self.sweep.record_path(p), json.dumps(rec, indent=2) + "\n")
        return rec

    def finish(self, r):
        p, rc = r.point, r.proc.returncode
        wall = time.monotonic() - r.started
        r.out_f.close()
        r.err_f.close()
        self.running.remove(r)
        leftovers = group_members(r.pgid)
        if leftovers:  # nothing of a point outlives it
            self.kill_group(r.pgid, signal.SIGTERM)
            deadline = time.monotonic() + 2.0
            while group_members(r.pgid) and time.monotonic() < deadline:
                time.sleep(0.05)
            self.kill_group(r.pgid, signal.SIGKILL)
        with open(self.sweep.path("logs", p.name + ".err")) as f:
            err = last_line(f.read())
        summary = read_json(os.path.join(self.sweep.run_dir(p), "summary.json"))
        status, error = "ok", ""
        if r.stop_reason:
            status, error = r.stop_reason
        elif rc != 0:
            status = "failed"
            error = ("exit %d" % rc) if rc > 0 else ("killed by %s" % signal_name(-rc))
        elif summary is None:
            status, error = "failed", "exit 0 but no summary.json"
        elif summary.get("completed") is False:
            status, error = "failed", "exit 0 but summary.json says completed: false"
        if status != "ok" and err:
            error += ": " + err
        if leftovers:
            error = (error + "; " if error else "") + "%d leftover processes killed" % len(leftovers)
        rec = self.write_record(p, {"status": status, "exit_status": rc, "error": error,
                                    "wall_time_s": round(wall, 3), "domain": r.domain,
                                    "finished": now_text()})
        self.reporter.finished(p, rec)
        self.after_each()

    @staticmethod
    def kill_group(pgid, sig):
        try:
            os.killpg(pgid, sig)
        except (ProcessLookupError, PermissionError):
            pass

    def stop(self, runs, reason):
        """SIGTERM to every process group, up to STOP_GRACE_S to exit, then SIGKILL."""
        for r in runs:
            r.stop_reason = r.stop_reason or reason(r)
            self.kill_group(r.pgid, signal.SIGTERM)
        deadline = time.monotonic() + STOP_GRACE_S
        while time.monotonic() < deadline:
            if all(r.proc.poll() is not None and not group_members(r.pgid) for r in runs):
                break
            time.sleep(0.05)
        for r in runs:
            if r.proc.poll() is None or group_members(r.pgid):
                self.kill_group(r.pgid, signal.SIGKILL)
            r.proc.wait()
        for r in list(runs):
            self.finish(r)

    def on_signal(self, signum, _frame):
        if self.stop_signal is None:
            self.stop_signal = signum

    def run(self, timeout_s):
        wake_r, wake_w = os.pipe()
        os.set_blocking(wake_w, False)
        os.set_blocking(wake_r, False)
        old = {s: signal.signal(s, self.on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
        old[signal.SIGCHLD] = signal.signal(signal.SIGCHLD, lambda *_: None)
        old_fd = signal.set_wakeup_fd(wake_w, warn_on_full_buffer=False)
        try:
            while (self.pending or self.running) and self.stop_signal is None:
                for r in list(self.running):
                    if r.proc.poll() is not None:
                        self.finish(r)
                while self.pending and self.can_start(self.pending[0]) and self.stop_signal is None:
                    self.start(self.pending.pop(0), timeout_s)
                late = [r for r in self.running if time.monotonic() > r.deadline]
                if late:
                    self.stop(late, lambda r: ("failed", "timed out after %g s" % timeout_s))
                self.reporter.tick(self)
                if self.running and not any(r.proc.poll() is not None for r in self.running):
                    select.select([wake_r], [], [], 0.5)
                    try:
                        while os.read(wake_r, 512):
                            pass
                    except BlockingIOError:
                        pass
            if self.stop_signal is not None and self.running:
                name = signal_name(self.stop_signal)
                self.reporter.note("%s: stopping %d running point(s)" % (name, len(self.running)))
                self.stop(self.running, lambda r: ("interrupted", "stopped by the sweep's " + name))
        finally:
            signal.set_wakeup_fd(old_fd)
            for s, h in old.items():
                signal.signal(s, h)
            os.close(wake_r)
            os.close(wake_w)
            self.reporter.close()


def format_duration(s):
    s = int(round(s))
    if s < 60:
        return "%ds" % s
    if s < 3600:
        return "%dm%02ds" % (s // 60, s % 60)
    return "%dh%02dm" % (s // 3600, (s % 3600) // 60)


class Reporter:
    """A progress line on a terminal; one plain line per event otherwise."""

    def __init__(self, sweep, points, todo, stream=sys.stderr):
        self.sweep, self.stream = sweep, stream
        self.tty = stream.isatty()
        self.total = len(points)
        self.done = len(points) - len(todo)
        self.failed = 0
        self.drawn = False
        self.last_draw = 0.0
        # Seconds per step by mode, from every finished point of this directory (earlier calls too).
        self.rate = {}
        for p in points:
            rec = sweep.record(p)
            if rec and rec.get("status") == "ok" and rec.get("wall_time_s") and p.steps:
                self.add_rate(p.mode, rec["wall_time_s"], p.steps)
        self.todo = list(todo)

    def add_rate(self, mode, wall, steps):
        w, s = self.rate.get(mode, (0.0, 0))
        self.rate[mode] = (w + wall, s + steps)

    def write(self, line):
        if self.tty and self.drawn:
            self.stream.write("\r\x1b[K")
            self.drawn = False
        self.stream.write(line + "\n")
        self.stream.flush()

    def note(self, line):
        self.write("sweep: " + line)

    def started(self, p, domain):
        if not self.tty:
            self.write("sweep: start %s%s" % (p.name, "" if domain is None else " (domain %d)" % domain))

    def finished(self, p, rec):
        self.done += 1
        self.todo = [q for q in self.todo if q.name != p.name]
        if rec["status"] == "ok":
            self.add_rate(p.mode, rec["wall_time_s"], p.steps)
            if not self.tty:
                self.write("sweep: [%d/%d] ok %s in %.1f s" % (self.done, self.total, p.name,
                                                              rec["wall_time_s"]))
        else:
            self.failed += 1
            self.write("sweep: [%d/%d] %s %s: %s (logs: %s)" % (
                self.done, self.total, rec["status"].upper(), p.name, rec["error"],
                os.path.join(self.sweep.out, rec["logs"])))

    def time_left(self, runner):
        """Estimated from finished points' wall time per step, per mode, over its parallelism."""
        left, unknown = 0.0, set()
        now = time.monotonic()
        running = {r.point.name: r for r in runner.running}
        by_mode = {}
        for p in self.todo:
            by_mode.setdefault(p.mode, []).append(p)
        for mode, ps in by_mode.items():
            if mode not in self.rate or not self.rate[mode][1]:
                unknown.add(mode)
                continue
            per_step = self.rate[mode][0] / self.rate[mode][1]
            work = 0.0
            for p in ps:
                est = per_step * p.steps
                if p.name in running:
                    est = max(0.0, est - (now - running[p.name].started))
                work += est
            parallel = (min(runner.jobs, 2) if runner.jobs_given else 1) if ps[0].distributed else runner.jobs
            left += work / max(1, parallel)
        text = "~%s left" % format_duration(left)
        if unknown:
            text += " (+ %s: no estimate yet)" % ", ".join(sorted(unknown))
        return text

    def tick(self, runner, force=False):
        if not self.tty:
            return
        now = time.monotonic()
        if not force and now - self.last_draw < 0.25:
            return
        self.last_draw = now
        line = "sweep: %d/%d done, %d running, %d failed, %s" % (
            self.done, self.total, len(runner.running), self.failed, self.time_left(runner))
        self.stream.write("\r\x1b[K" + line)
        self.stream.flush()
        self.drawn = True

    def close(self):
        if self.tty and self.drawn:
            self.stream.write("\n")
            self.stream.flush()
            self.drawn = False


# ---------------------------------------------------------------------------------------------
# Results: sweep.csv, sweep.md and the plots.


def rows_for(sweep, spec, points):
    """One row per point that has a result; summary fields absent or not applicable are None."""
    rows = []
    for p in points:
        rec = sweep.record(p)
        if rec is None or rec.get("status") == "running" or rec.get("identity") != p.identity():
            continue
        summary = read_json(os.path.join(sweep.run_dir(p), "summary.json")) or {}
        row = {"point": p.name, "mode": p.mode}
        for k in spec["axes"]:
            row[k] = p.params[k]
        row.update({"seed": p.seed, "status": rec.get("status"), "exit_status": rec.get("exit_status"),
                    "error": rec.get("error", ""), "wall_time_s": rec.get("wall_time_s")})
        for f in SUMMARY_FIELDS:
            v = summary.get(f)
            if f == "agents_lost":
                v = len(v) if isinstance(v, list) else None
            # summary.json writes -1 for "not reached" / "not measured" (a run that is too short,
            # a team that never all saw fire): no number to average.
            if f in ("min_sep_after_500_m", "all_see_fire_step") and isinstance(v, (int, float)) and v < 0:
                v = None
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                v = None
            row[f] = v
        row["run_dir"] = rec.get("run_dir")
        row["logs"] = rec.get("logs")
        rows.append(row)
    return rows


def write_csv(sweep, spec, rows):
    cols = (["point", "mode"] + list(spec["axes"]) + ["seed", "status", "exit_status", "error",
            "wall_time_s"] + list(SUMMARY_FIELDS) + ["run_dir", "logs"])
    tmp = sweep.path("sweep.csv.part")
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for row in rows:
            w.writerow(["" if row.get(c) is None else
                        name_text(row[c]) if c in spec["axes"] else row[c] for c in cols])
    os.replace(tmp, sweep.path("sweep.csv"))


def group_rows(spec, rows):
    """{(mode, axis values...): [rows over seeds]} in the spec's order."""
    groups = {}
    for row in rows:
        key = (row["mode"],) + tuple(name_text(row[k]) for k in spec["axes"])
        groups.setdefault(key, []).append(row)
    return groups


def values(rows, figure):
    return [r[figure] for r in rows if r["status"] == "ok" and r.get(figure) is not None]


def fmt(v):
    if v is None:
        return ""
    if isinstance(v, int) or abs(v) >= 1000:
        return "%.0f" % v
    return "%.4g" % v


def write_markdown(sweep, spec, spec_sha, rows, n_points):
    figures = ["wall_time_s"] + list(SUMMARY_FIELDS)
    out = ["# Sweep%s" % (": " + spec["title"] if spec["title"] else ""), "",
           "Spec `%s` (sha256 %s), %d points, %d with results, %d failed; written %s." % (
               os.path.basename(sweep.path("spec.yaml")), spec_sha[:12], n_points, len(rows),
               sum(r["status"] != "ok" for r in rows), now_text()), "",
           "Each cell: mean over the seeds that completed, and in brackets the spread over those "
           "seeds as min-max. `ok` counts completed seeds. An empty cell: no completed seed has "
           "the figure (e.g. border coverage from step 1500 in a shorter run).", ""]
    head = ["mode"] + list(spec["axes"]) + ["ok"] + figures
    out.append("| " + " | ".join(head) + " |")
    out.append("|" + "---|" * len(head))
    for key, group in group_rows(spec, rows).items():
        cells = list(key) + ["%d/%d" % (sum(r["status"] == "ok" for r in group), len(group))]
        for f in figures:
            vs = values(group, f)
            if not vs:
                cells.append("")
            elif len(vs) == 1 or min(vs) == max(vs):
                cells.append(fmt(sum(vs) / len(vs)))
            else:
                cells.append("%s (%s-%s)" % (fmt(sum(vs) / len(vs)), fmt(min(vs)), fmt(max(vs))))
        out.append("| " + " | ".join(cells) + " |")
    failed = [r for r in rows if r["status"] != "ok"]
    if failed:
        out += ["", "## Failed points", ""]
        for r in failed:
            out.append("- `%s`: %s, exit status %s: %s (logs `%s`, run `%s`)" % (
                r["point"], r["status"], r["exit_status"], r["error"], r["logs"], r["run_dir"]))
    write_atomic(sweep.path("sweep.md"), "\n".join(out) + "\n")


def axis_positions(vals):
    """Numeric axes plot at their values; any other axis at evenly spaced positions."""
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals):
        return [float(v) for v in vals], None
    return list(range(len(vals))), [name_text(v) for v in vals]


def write_plots(sweep, spec, rows):
    """DIR/<figure>.png: line plots (one axis), heat maps (two axes), points per mode (none)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    written = []
    axes = list(spec["axes"])
    modes = [m for m in spec["modes"] if any(r["mode"] == m for r in rows)]
    groups = group_rows(spec, rows)
    for figure in spec["figures"]:
        shown = figure
        if not any(values(g, figure) for g in groups.values()) and figure in FIGURE_FALLBACK:
            shown = FIGURE_FALLBACK[figure]  # every run is too short for this figure
        if not any(values(g, shown) for g in groups.values()):
            print("sweep: no completed point has %s: %s.png not drawn" % (figure, figure),
                  file=sys.stderr)
            continue
        label = FIGURE_LABELS[shown]
        title = (spec["title"] + "\n" if spec["title"] else "") + shown
        if shown != figure:
            title += "\n(every run is too short for %s)" % figure
        if len(axes) == 2:
            fig = heat_maps(plt, spec, groups, modes, shown, label, title)
        else:
            fig = line_plot(plt, spec, groups, modes, shown, label, title)
        path = sweep.path(figure + ".png")
        fig.savefig(path + ".part.png", dpi=110)
        os.replace(path + ".part.png", path)
        plt.close(fig)
        written.append(path)
    return written


def stats(group, figure):
    vs = values(group, figure)
    if not vs:
        return None
    return sum(vs) / len(vs), min(vs), max(vs), len(vs)


def line_plot(plt, spec, groups, modes, figure, label, title):
    axes = list(spec["axes"])
    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    if not axes:  # seeds only: one point per mode
        for i, mode in enumerate(modes):
            s = stats(groups.get((mode,), []), figure)
            if s:
                ax.errorbar([i], [s[0]], yerr=[[s[0] - s[1]], [s[2] - s[0]]], fmt="o", capsize=6,
                            label="%s (n=%d)" % (mode, s[3]))
        ax.set_xticks(range(len(modes)), modes)
        ax.set_xlabel("mode")
    else:
        x_key, rest = axes[0], axes[1:]
        xs_raw = spec["axes"][x_key]
        xs, ticks = axis_positions(xs_raw)
        for mode in modes:
            for other in itertools.product(*(spec["axes"][k] for k in rest)):
                mean, lo, hi, px = [], [], [], []
                for x, xv in zip(xs, xs_raw):
                    key = (mode, name_text(xv)) + tuple(name_text(v) for v in other)
                    s = stats(groups.get(key, []), figure)
                    if s:
                        px.append(x), mean.append(s[0]), lo.append(s[1]), hi.append(s[2])
                if not px:
                    continue
                name = mode + "".join(", %s=%s" % (k, name_text(v)) for k, v in zip(rest, other))
                line, = ax.plot(px, mean, "o-", label=name)
                ax.fill_between(px, lo, hi, color=line.get_color(), alpha=0.2, linewidth=0)
        if ticks:
            ax.set_xticks(xs, ticks)
        ax.set_xlabel(x_key)
    ax.set_ylabel(label)
    ax.set_title(title + "\nline: mean over seeds; band: min-max over seeds", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def heat_maps(plt, spec, groups, modes, figure, label, title):
    import numpy as np
    x_key, y_key = list(spec["axes"])
    xs, ys = spec["axes"][x_key], spec["axes"][y_key]
    grids, texts = [], []
    for mode in modes:
        grid = np.full((len(ys), len(xs)), np.nan)
        text = [["" for _ in xs] for _ in ys]
        for i, yv in enumerate(ys):
            for j, xv in enumerate(xs):
                s = stats(groups.get((mode, name_text(xv), name_text(yv)), []), figure)
                if s:
                    grid[i, j] = s[0]
                    text[i][j] = "%s\n%s-%s" % (fmt(s[0]), fmt(s[1]), fmt(s[2])) if s[3] > 1 else fmt(s[0])
        grids.append(grid)
        texts.append(text)
    finite = np.concatenate([g[np.isfinite(g)] for g in grids])
    vmin, vmax = float(finite.min()), float(finite.max())
    fig, axs = plt.subplots(1, len(modes), figsize=(1.2 + 5.2 * len(modes), 4.8), squeeze=False)
    for ax, mode, grid, text in zip(axs[0], modes, grids, texts):
        im = ax.imshow(grid, origin="lower", cmap="viridis", vmin=vmin, vmax=vmax, aspect="auto")
        for i in range(len(ys)):
            for j in range(len(xs)):
                if text[i][j]:
                    dark = (grid[i, j] - vmin) / ((vmax - vmin) or 1) < 0.6
                    ax.text(j, i, text[i][j], ha="center", va="center", fontsize=7,
                            color="white" if dark else "black")
        ax.set_xticks(range(len(xs)), [name_text(v) for v in xs])
        ax.set_yticks(range(len(ys)), [name_text(v) for v in ys])
        ax.set_xlabel(x_key)
        ax.set_ylabel(y_key)
        ax.set_title(mode, fontsize=10)
        fig.colorbar(im, ax=ax, fraction=0.046, label=label)
    fig.suptitle(title + "\ncolour: mean over seeds; text: mean and min-max over seeds", fontsize=10)
    fig.tight_layout()
    return fig


# ---------------------------------------------------------------------------------------------


def parse_args(argv):
    ap = argparse.ArgumentParser(prog="sweep.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("spec", help="the sweep spec (YAML)")
    ap.add_argument("--out", required=True, help="sweep directory (created; resumed if it exists)")
    ap.add_argument("--jobs", type=int, default=None,
                    help="points at once (default 2 in-process, distributed ones alone; "
                         "never more than 2 distributed)")
    ap.add_argument("--modes", default=None,
                    help="run only these of the spec's modes (comma-separated)")
    ap.add_argument("--dry-run", action="store_true",
                    help="check the spec and every point, list what would run, and stop")
    a = ap.parse_args(argv)
    if a.jobs is not None and a.jobs < 1:
        raise SpecError("--jobs = %d: must be >= 1" % a.jobs)
    return a


def main(argv):
    args = parse_args(argv)
    sim = os.path.join(os.environ.get("WILDFIRE_BIN") or os.path.join(ROOT, "build", "bin"),
                       "wildfire_sim")
    spec, spec_text = load_spec(args.spec)
    modes = spec["modes"]
    if args.modes is not None:
        modes = [m for m in args.modes.split(",") if m]
        for m in modes:
            if m not in spec["modes"]:
                raise SpecError("--modes: %s is not one of the spec's modes (%s)"
                                % (m, ", ".join(spec["modes"])))
    check_modes(args.spec, modes, sim)
    scenarios = Scenarios(sim, spec, args.spec)
    points = make_points(spec, scenarios, spec["modes"])
    with tempfile.TemporaryDirectory(prefix="sweep_check.") as tmp:
        for p in points:
            scenarios.validate(p, tmp)
    names = [p.name for p in points]
    if len(set(names)) != len(names):
        raise SpecError("%s: two points have the same name" % args.spec)
    selected = [p for p in points if p.mode in modes]
    sweep = SweepDir(args.out)
    todo = sweep.check(selected, args.spec)
    if args.dry_run:
        for p in selected:
            print("%s %s" % ("run " if p in todo else "done", p.name))
        print("sweep: %d points, %d to run (dry run: nothing started)" % (len(selected), len(todo)))
        return 0
    os.makedirs(sweep.out, exist_ok=True)
    sweep.lock()
    before, sha = sweep.prepare(args.spec, spec, spec_text, points)
    if before and before != sha:
        print("sweep: the spec changed since the last call in %s (sha256 %s -> %s): finished points "
              "with the same scenario are kept, the others run" % (sweep.out, before[:12], sha[:12]),
              file=sys.stderr)
    print("sweep: %d points, %d finished before, %d to run; results in %s"
          % (len(selected), len(selected) - len(todo), len(todo), sweep.out), file=sys.stderr)
    jobs = args.jobs if args.jobs is not None else 2

    def write_tables():
        rows = rows_for(sweep, spec, points)
        write_csv(sweep, spec, rows)
        write_markdown(sweep, spec, sha, rows, len(points))
        return rows

    # The tables are rewritten after every point, so even a sweep killed by SIGKILL leaves them.
    reporter = Reporter(sweep, selected, todo)
    runner = Runner(sweep, sim, todo, jobs, args.jobs is not None, reporter, write_tables)
    runner.run(spec["timeout_s"])
    rows = write_tables()
    failed = [r for r in rows if r["status"] != "ok" and r["mode"] in modes]
    if runner.stop_signal is not None:
        print("sweep: stopped by %s; %s and sweep.md hold the %d finished points (plots skipped); "
              "the same command resumes" % (signal_name(runner.stop_signal), sweep.path("sweep.csv"),
                                            sum(r["status"] == "ok" for r in rows)), file=sys.stderr)
        return 128 + runner.stop_signal
    plots_ok = True
    try:
        for path in write_plots(sweep, spec, rows):
            print("sweep: wrote %s" % path, file=sys.stderr)
    except Exception as e:  # the tables stand without the plots
        print("sweep: plotting failed: %s: %s" % (type(e).__name__, e), file=sys.stderr)
        plots_ok = False
    mine = [r for r in rows if r["mode"] in modes]
    print("sweep: %d/%d points completed, %d failed%s; %s" % (
        sum(r["status"] == "ok" for r in mine), len(selected), len(failed),
        "" if len(selected) == len(points) else " (--modes %s: %d of the spec's points)"
        % (",".join(modes), len(selected)), sweep.path("sweep.csv")), file=sys.stderr)
    return EXIT_FAILED_POINTS if failed or not plots_ok else 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except SpecError as e:
        print("sweep: %s" % e, file=sys.stderr)
        sys.exit(EXIT_USAGE)
    except KeyboardInterrupt:  # outside the runs (checking the spec, drawing the plots)
        print("sweep: interrupted", file=sys.stderr)
        sys.exit(130)
