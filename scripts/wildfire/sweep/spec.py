"""The sweep's spec: one table of fields drives loading, validation and the resolved dump.

load_spec(path) reads and checks a spec file (see scripts/sweep.py and README, "Parameter
sweeps"); every error is a SpecError with a one-line message naming the key.
"""
import math
import re
import sys

try:
    import yaml
except ImportError as e:  # another python3 than Debian's, or the package is missing
    sys.exit("sweep.py: %s in %s: install Debian's python3-yaml (scripts/setup.sh) and run it "
             "with /usr/bin/python3" % (e, sys.executable))

MODES = ("inprocess", "lockstep", "realtime", "realtime-netns")
DISTRIBUTED = ("lockstep", "realtime", "realtime-netns")
REALTIME = ("realtime", "realtime-netns")
# The summary.json fields a row reports, in column order (their names are the csv's).
SUMMARY_FIELDS = ("final_cost", "mean_cost", "mean_border_covered_frac_from_1500",
                  "mean_border_covered_frac", "min_sep_m", "min_sep_after_500_m",
                  "all_see_fire_step", "all_ignitions_seen_s", "fire_cells_never_covered",
                  "agents_lost", "msgs_delivered", "msgs_dropped", "msgs_delivered_per_uav_s",
                  "wall_s")
FIGURES = SUMMARY_FIELDS + ("wall_time_s",)
DEFAULT_FIGURES = ["mean_border_covered_frac_from_1500", "min_sep_after_500_m", "mean_cost"]
# Shown for a figure whose runs are all too short to have it.
FIGURE_FALLBACK = {"mean_border_covered_frac_from_1500": "mean_border_covered_frac"}
FIGURE_LABELS = {
    "final_cost": "final coverage cost (eq. 10)",
    "mean_cost": "mean coverage cost (eq. 10)",
    "mean_border_covered_frac_from_1500": "border covered, mean from step 1500",
    "mean_border_covered_frac": "border covered, mean over the run",
    "min_sep_m": "min separation [m]",
    "min_sep_after_500_m": "min separation after step 500 [m]",
    "all_ignitions_seen_s": "time until every ignition is seen [s]",
    "fire_cells_never_covered": "fire cells never covered",
    "msgs_delivered_per_uav_s": "messages delivered per UAV-second",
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


AXIS_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


def _variants(v, source):
    """{axis: {variant name: {scenario key: value}}}: an axis whose values are named sets of
    keys (say network: {ideal: {}, lossy: {comm.loss: 0.3}}); nested maps become dotted keys,
    and a value may be a list (network.partitions)."""
    if not isinstance(v, dict):
        return False, None
    out = {}
    for axis, named in v.items():
        where = "%s: variants.%s" % (source, axis)
        if not isinstance(axis, str) or not AXIS_NAME.match(axis):
            raise SpecError("%s: must be a name of letters, digits and '_' (a column of the table)"
                            % where)
        if not isinstance(named, dict) or not named:
            raise SpecError("%s = %s: must be a non-empty map of variant names to maps of "
                            "scenario keys" % (where, show(named)))
        out[axis] = {}
        for name, keys in named.items():
            if not isinstance(name, str) or not AXIS_NAME.match(name):
                raise SpecError("%s: variant %s: must be a name of letters, digits and '_'"
                                % (where, show(name)))
            if keys is None:
                keys = {}

            def leaf(key, x, name=name):
                if x is None:
                    raise SpecError("%s.%s.%s = null: give a value" % (where, name, key))
                return x
            out[axis][name] = flatten(keys, "", source, "variants.%s.%s" % (axis, name), leaf)
    return True, out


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
    Field("variants", {}, _variants,
          "must be a map of axis names to maps of variant names to maps of scenario keys"),
    Field("seeds", [1], _seeds, "must be a non-empty list of distinct integers in [0, 2^62)"),
    Field("modes", ["inprocess"], lambda v, s: _names(MODES, "mode")(v, s, "modes"),
          "must be a non-empty list of distinct modes from: " + ", ".join(MODES)),
    Field("speed", 10.0, _positive, "must be a number > 0"),
    Field("figures", DEFAULT_FIGURES, lambda v, s: _names(FIGURES, "figure")(v, s, "figures"),
          "must be a non-empty list of distinct figures from: " + ", ".join(FIGURES)),
    Field("timeout_s", 3600.0, _positive, "must be a number > 0"),
    Field("emulate", {}, lambda v, s: _emulate(v, s), "must be a map of scenario keys to scenario keys"),
]


def variant_keys(spec):
    """{scenario key: axis} of the keys the variant axes set."""
    return {k: axis for axis, named in spec["variants"].items()
            for keys in named.values() for k in keys}


def _merge_variants(path, spec):
    """Checks the variant axes against set and axes and joins them to the axes (after them, in
    the spec's order) as lists of names: the table, the names and the plots treat them alike."""
    owner = {}
    for axis, named in spec["variants"].items():
        if axis in spec["axes"]:
            raise SpecError("%s: variants.%s: is also an axis" % (path, axis))
        for name, keys in named.items():
            for key in keys:
                where = "%s: variants.%s.%s.%s" % (path, axis, name, key)
                if key in spec["set"]:
                    raise SpecError(where + ": is also fixed in set")
                if key in spec["axes"]:
                    raise SpecError(where + ": is also an axis")
                if owner.setdefault(key, axis) != axis:
                    raise SpecError(where + ": is also set by variants.%s" % owner[key])
                if key in SWEEP_OWNED:
                    raise SpecError(where + ": " + SWEEP_OWNED[key])
    for axis, named in spec["variants"].items():
        spec["axes"][axis] = list(named)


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
    _merge_variants(path, spec)
    for key, to in spec["emulate"].items():
        if key not in spec["set"] and key not in spec["axes"] and key not in variant_keys(spec):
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

