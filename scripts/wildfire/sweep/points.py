"""Scenarios and points: the base as the real loader resolves it, one complete file per point.

The base scenario comes from `wildfire_sim --dump-config --json`; each point's scenario is what
`wildfire_sim [--config BASE] --set KEY=VALUE ... --dump-config` writes (the program's own YAML:
nothing here rebuilds it), and is checked with `wildfire_sim --config POINT --check --json`,
whose verdict names the offending key.
"""
import hashlib
import itertools
import json
import os
import re
import subprocess

from wildfire import scenario
from wildfire.sweep.spec import DISTRIBUTED, SpecError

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


def suggest(key, known):
    parent = key[:key.rfind(".") + 1]
    siblings = [k[len(parent):] for k in known if k.startswith(parent) and "." not in k[len(parent):]]
    if not siblings:
        return " (not a scenario key)"
    under = " under '%s'" % parent[:-1] if parent else ""
    return " (known keys%s: %s)" % (under, ", ".join(siblings))



class Scenarios:
    """Resolves the base with wildfire_sim and validates every point's scenario with it."""

    def __init__(self, sim, spec, spec_path):
        self.sim, self.spec, self.spec_path = sim, spec, spec_path
        base = spec["base"]
        args = []
        self.base_path = None
        if base != "default":
            self.base_path = os.path.normpath(os.path.join(os.path.dirname(spec_path), base))
            if not os.path.isfile(self.base_path):
                raise SpecError("%s: base = %s: no such scenario file (%s)"
                                % (spec_path, base, self.base_path))
            args = ["--config", self.base_path]
        try:
            self.base = scenario.dump(sim, args)
        except scenario.ProgramError as e:
            raise SpecError("%s: base = %s: %s" % (spec_path, base, e))
        for where in ("set", "axes"):
            for key in spec[where]:
                if where == "axes" and key in spec["variants"]:
                    continue  # a named variant: its keys are checked below
                if key not in self.base:
                    raise SpecError("%s: %s.%s: unknown scenario key%s"
                                    % (spec_path, where, key, suggest(key, self.base)))
        for axis, named in spec["variants"].items():
            for name, keys in named.items():
                for key in keys:
                    if key not in self.base:
                        raise SpecError("%s: variants.%s.%s.%s: unknown scenario key%s"
                                        % (spec_path, axis, name, key, suggest(key, self.base)))
        for key, to in spec["emulate"].items():
            if to not in self.base:
                raise SpecError("%s: emulate.%s = %s: unknown scenario key%s"
                                % (spec_path, key, to, suggest(to, self.base)))
        self.base_args = args
        self._checked = {}
        self._dumps = {}

    def values(self, params, seed, mode="inprocess"):
        """The point's scenario keys over the base, as YAML texts, in order: (texts, steps)."""
        texts = {}
        steps = self.base.get("steps")
        for key, value in list(self.spec["set"].items()) + self.expand(params):
            # Over the emulated network, the value goes to the network's key (say
            # network.loss for comm.loss: real packets lost, not the link model's).
            if mode == "realtime-netns" and key in self.spec["emulate"]:
                key = self.spec["emulate"][key]
            texts[key] = scenario_text(value)
            if key == "steps":
                steps = value
        texts["seed"] = str(seed)
        # A sweep renders no per-run figures and draws no progress line.
        texts["output.plots"] = "false"
        texts["output.progress"] = "false"
        steps = steps if isinstance(steps, int) and not isinstance(steps, bool) else 0
        return texts, steps

    def expand(self, params):
        """The point's (key, value) pairs: an axis's value, or the keys of a named variant."""
        pairs = []
        for key, value in params.items():
            if key in self.spec["variants"]:
                pairs += list(self.spec["variants"][key][value].items())
            else:
                pairs.append((key, value))
        return pairs

    def set_args(self, params, seed, mode="inprocess"):
        """The program's flags for the point's scenario: the base, then --set KEY=VALUE."""
        texts, _ = self.values(params, seed, mode)
        return self.base_args + [a for k, v in texts.items() for a in ("--set", "%s=%s" % (k, v))]

    def point(self, params, seed, mode="inprocess"):
        """The point's complete scenario as the program writes it: (YAML text, steps). The text
        is None when the program refuses the point's values (validate() says why)."""
        _, steps = self.values(params, seed, mode)
        args = tuple(self.set_args(params, seed, mode))
        if args not in self._dumps:
            rc, out, _ = scenario.run([self.sim] + list(args) + ["--dump-config"])
            self._dumps[args] = out if rc == 0 else None
        return self._dumps[args], steps

    def resolve(self, path):
        """The program's dump of a scenario file, or None when it refuses it."""
        rc, out, _ = scenario.run([self.sim, "--config", path, "--dump-config"])
        return out if rc == 0 else None

    def validate(self, point, tmpdir):
        """Loads the point's scenario with the real loader; raises a SpecError naming the spec key."""
        if point.scenario is not None and point.scenario in self._checked:
            return
        args = self.set_args(point.params, point.seed, point.mode)
        if point.scenario is not None:
            args = ["--config", os.path.join(tmpdir, "point.yaml")]
            with open(args[1], "w") as f:
                f.write(point.scenario)
        checker = self.sim
        if point.mode.startswith("realtime"):
            # Free running's own rules (a beacon period, say): the agent checks them.
            checker = os.path.join(os.path.dirname(self.sim), "uav_agent")
            args = args + ["--realtime", "--id", "0", "--domain", "0"]
        try:
            verdict = scenario.check(checker, args)
        except (scenario.ProgramError, subprocess.TimeoutExpired) as e:
            raise SpecError("%s: point %s: %s" % (self.spec_path, point.name, e))
        if not verdict["ok"]:
            key, value, rule = verdict.get("key"), verdict.get("value"), verdict.get("rule")
            if key not in self.base or value is None or rule is None:  # not one scenario key's value
                raise SpecError("%s: point %s: wildfire_sim: %s"
                                % (self.spec_path, point.name, verdict.get("message")))
            in_variant = [(a, point.params[a]) for a in self.spec["variants"]
                          if key in self.spec["variants"][a][point.params[a]]]
            if in_variant:
                where = "variants.%s.%s.%s" % (in_variant[0][0], in_variant[0][1], key)
            elif key in point.params:
                where = "axes." + key
            elif key in self.spec["set"]:
                where = "set." + key
            else:  # a rule across keys, on a key the spec leaves to the base
                where = key
                value += ", from the base scenario"
            raise SpecError("%s: %s = %s (point %s): %s"
                            % (self.spec_path, where, value, point.name, rule))
        if point.scenario is None:  # the dump refused what the check passes: say so, never guess
            raise SpecError("%s: point %s: wildfire_sim --dump-config refused its scenario (%s)"
                            % (self.spec_path, point.name, " ".join(args)))
        self._checked[point.scenario] = True


# ---------------------------------------------------------------------------------------------
# Points and modes.


class Point:
    def __init__(self, mode, params, seed, scenario, speed, steps):
        self.mode, self.params, self.seed, self.scenario = mode, params, seed, scenario
        self.speed = speed
        parts = [mode] + ["%s=%s" % (k, name_text(v)) for k, v in params.items()]
        parts.append("seed=%d" % seed)
        self.name = safe_name("__".join(parts))
        self.distributed = mode in DISTRIBUTED
        self.steps = steps

    def mode_args(self):
        """Flags after the common ones (domain excluded: it is not part of what a point is)."""
        if self.mode == "realtime":
            return ["--realtime", "--speed", name_text(self.speed)]
        if self.mode == "realtime-netns":
            return ["--realtime", "--netns", "--speed", name_text(self.speed)]
        return []

    def identity(self):
        return self.identity_of(self.scenario)

    def identity_of(self, scenario_text):
        """What the point is: its mode, its flags and its scenario's text."""
        h = hashlib.sha256()
        h.update(("%s\n%s\n" % (self.mode, " ".join(self.mode_args()))).encode())
        h.update(scenario_text.encode())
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
                text, steps = scenarios.point(params, seed, mode)
                points.append(Point(mode, params, seed, text, spec["speed"], steps))
    return points


def check_modes(root, spec_path, modes, sim):
    """Refuses modes this checkout cannot run, before anything runs."""
    if not (os.path.isfile(sim) and os.access(sim, os.X_OK)):
        raise SpecError("%s not found: build it first (cmake --build build --target wildfire_sim)"
                        % sim)
    distributed = [m for m in modes if m in DISTRIBUTED]
    if not distributed:
        return
    rc, out, err = scenario.run(["bash", os.path.join(root, "scripts", "run_swarm.sh"), "--help"])
    help_text = out + err

    def has(flag):
        return re.search(r"(?<![\w-])%s(?![\w-])" % re.escape(flag), help_text) is not None

    need = {"realtime": ["--realtime", "--speed"], "realtime-netns": ["--realtime", "--netns", "--speed"]}
    for mode in distributed:
        missing = [f for f in need.get(mode, []) if not has(f)]
        if missing:
            raise SpecError("%s: modes: %s is not supported by this checkout (scripts/run_swarm.sh "
                            "--help does not list %s)" % (spec_path, mode, " ".join(missing)))
    bin_dir = os.path.join(root, "build", "bin")
    absent = [b for b in ("fire_server", "uav_agent", "ground_station")
              if not os.access(os.path.join(bin_dir, b), os.X_OK)]
    if absent:
        raise SpecError("%s: modes: %s needs %s in %s: build them first (scripts/build.sh)"
                        % (spec_path, distributed[0], ", ".join(absent), bin_dir))

