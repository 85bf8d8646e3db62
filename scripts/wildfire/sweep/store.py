"""The sweep directory: what is recorded, what is finished, what may be resumed."""
import datetime
import fcntl
import hashlib
import json
import os

from wildfire.sweep.spec import SpecError

# The first line of a point's scenario file (points/NAME.yaml); the scenario follows it.
SCENARIO_HEADER = "# the scenario of sweep point "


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

    def same_point(self, p, rec, resolve):
        """A point an older sweep finished, whose scenario file was written in another text form
        (before the program wrote the points' files: an int 0 where the dump writes 0.0): the same
        point when its file is the one that ran (the record's identity) and the program resolves
        it to this point's scenario exactly. Its record then takes the new identity."""
        path = self.path("points", p.name + ".yaml")
        try:
            with open(path) as f:
                header, _, body = f.read().partition("\n")
        except OSError:
            return False
        if not header.startswith(SCENARIO_HEADER) or p.identity_of(body) != rec.get("identity"):
            return False
        if resolve is None or resolve(path) != p.scenario:
            return False
        rec["identity"] = p.identity()
        write_atomic(self.record_path(p), json.dumps(rec, indent=2) + "\n")
        return True

    def check(self, points, spec_path, resolve=None):
        """Refuses an output directory that this spec cannot resume; returns the points to run.
        resolve(path): the program's dump of a scenario file (None when it refuses it)."""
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
            if (rec and rec.get("status") == "ok" and rec.get("identity") != p.identity()
                    and not self.same_point(p, rec, resolve)):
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
