#!/usr/bin/env bash
# Renders a small run directory with scripts/plot_run.py and checks that every
# figure exists and decodes (PNGs as images, the GIF as an animation of several frames).
set -uo pipefail
BIN="${WILDFIRE_BIN:?}"; ROOT="${WILDFIRE_ROOT:?}"
work="$(mktemp -d /tmp/wildfire_plot.XXXXXX)"; trap 'rm -rf "$work"' EXIT
printf "output:\n  fire_every: 100\n" > "$work/s.yaml"
"$BIN/wildfire_sim" --config "$work/s.yaml" --uavs 4 --steps 400 --out "$work/run" --no-plots --quiet || exit 1
echo "250,agent_lost,2,test marker" >> "$work/run/events.csv"
/usr/bin/python3 "$ROOT/scripts/plot_run.py" "$work/run" --times 100,200,300,400 --frames 12 || { echo "FAIL: plot_run.py failed"; exit 1; }
/usr/bin/python3 - "$work/run/figures" <<'PY' || exit 1
import os, sys
import matplotlib.image as mpimg
from PIL import Image
d = sys.argv[1]
for name in ["fire", "fov", "altitude", "final", "trajectories", "metrics"]:
    img = mpimg.imread(os.path.join(d, name + ".png"))
    assert img.ndim == 3 and img.shape[0] > 200 and img.shape[1] > 200, (name, img.shape)
    assert img[..., :3].std() > 0.01, name + " is blank"
gif = Image.open(os.path.join(d, "animation.gif"))
assert gif.n_frames >= 10, gif.n_frames
assert os.path.getsize(os.path.join(d, "animation.gif")) < 10e6
print("ok: 6 figures and a %d-frame animation decode" % gif.n_frames)
PY
# Bad input: a directory that is not a run gets one clear line and a non-zero exit.
if /usr/bin/python3 "$ROOT/scripts/plot_run.py" "$work" 2> "$work/err"; then echo "FAIL: accepted a non-run dir"; exit 1; fi
grep -q "not a run directory" "$work/err" || { cat "$work/err"; exit 1; }
if /usr/bin/python3 "$ROOT/scripts/plot_run.py" "$work/run" --times 1,2 2> "$work/err"; then echo "FAIL: accepted 2 times"; exit 1; fi
grep -q "must be four" "$work/err" || { cat "$work/err"; exit 1; }
# Another python3 first on PATH (a virtualenv, pyenv, conda: no numpy, no matplotlib):
# the main job's plotting still uses Debian's interpreter and makes the figures.
mkdir -p "$work/badpy"
printf '#!/bin/sh\necho "ModuleNotFoundError: No module named numpy (the wrong python3)" >&2\nexit 1\n' > "$work/badpy/python3"
chmod +x "$work/badpy/python3"
PATH="$work/badpy:$PATH" python3 -c 'pass' 2> /dev/null && { echo "FAIL: the stand-in python3 is not first on PATH"; exit 1; }
out="$work/swarm"
PATH="$work/badpy:$PATH" bash "$ROOT/scripts/run_swarm.sh" --uavs 3 --steps 60 --domain "$(/usr/bin/python3 "$ROOT/scripts/wildfire/supervisor.py" test-domain $$)" --out "$out" --quiet \
  > "$work/swarm.log" 2>&1 || { cat "$work/swarm.log"; echo "FAIL: run_swarm.sh with another python3 first on PATH"; exit 1; }
grep -q "plotting failed" "$work/swarm.log" && { cat "$out/logs/plots.log"; echo "FAIL: plotting used the wrong python3"; exit 1; }
for f in fire fov altitude final trajectories metrics; do
  [ -s "$out/figures/$f.png" ] || { echo "FAIL: no $f.png with another python3 first on PATH"; exit 1; }
done
for f in network links; do  # a lockstep run's network is the link model: not drawn
  [ -e "$out/figures/$f.png" ] && { echo "FAIL: a lockstep run has $f.png"; exit 1; }
done
PATH="$work/badpy:$PATH" "$ROOT/scripts/plot_run.py" "$out" --no-animation > /dev/null || { echo "FAIL: plot_run.py by its shebang"; exit 1; }
# A free-running run: its network in pictures (network.png, links.png), and final.png's
# links are those that delivered a state younger than comm.max_age_s (heard.csv).
rt="$work/rt"
bash "$ROOT/scripts/run_swarm.sh" --realtime --uavs 3 --steps 120 --domain "$(/usr/bin/python3 "$ROOT/scripts/wildfire/supervisor.py" test-domain $$)" \
  --out "$rt" --no-plots --quiet > "$work/rt.log" 2>&1 || { cat "$work/rt.log"; echo "FAIL: the free-running run"; exit 1; }
/usr/bin/python3 "$ROOT/scripts/plot_run.py" "$rt" --frames 6 > /dev/null || { echo "FAIL: plot_run.py on a free-running run"; exit 1; }
/usr/bin/python3 - "$rt" "$ROOT/scripts" <<'PY' || exit 1
import csv, os, sys
import matplotlib.image as mpimg
run, scripts = sys.argv[1], sys.argv[2]
for name in ["network", "links", "final"]:
    img = mpimg.imread(os.path.join(run, "figures", name + ".png"))
    assert img.ndim == 3 and img.shape[0] > 200 and img[..., :3].std() > 0.01, name
rows = list(csv.DictReader(open(os.path.join(run, "heard.csv"))))
assert rows, "heard.csv is empty"
max_age = 1.0  # comm.max_age_s, the default
assert all(0 <= float(r["age_s"]) <= max_age for r in rows), "a link older than max_age in heard.csv"
assert all(r["receiver"] != r["sender"] for r in rows)
sys.dont_write_bytecode = True  # nothing written into the source tree
sys.path.insert(0, scripts)
import plot_run
r = plot_run.Run(run)
assert r.free_running and r.heard is not None
last = r.heard_at(r.steps)
assert last and set(last) == {(int(x["receiver"]), int(x["sender"])) for x in rows if int(x["step"]) == max(r.heard_steps)}
print("ok: a free-running run draws network.png, links.png and the %d links that delivered at its last step" % len(last))
PY
# An interpreter without the packages gets a message naming the Debian packages.
msg="$(/usr/bin/python3 -S -I "$ROOT/scripts/plot_run.py" "$out" 2>&1)" && { echo "FAIL: plot_run.py ran without site-packages"; exit 1; }
grep -q "python3-matplotlib" <<< "$msg" || { echo "FAIL: the message does not name the package: $msg"; exit 1; }
echo "ok: figures made with another python3 first on PATH; a missing module names its Debian package"
# Limited flight time: battery.png, only for a run with battery.csv.
"$BIN/wildfire_sim" --uavs 4 --steps 1000 --set battery.enabled=true --set battery.capacity_wh=5.6 \
  --set battery.spares=1 --set output.fire_every=500 --out "$work/battery" --no-plots --quiet || exit 1
/usr/bin/python3 "$ROOT/scripts/plot_run.py" "$work/battery" --no-animation > /dev/null || { echo "FAIL: plot_run.py on a battery run"; exit 1; }
[ -s "$work/battery/figures/battery.png" ] || { echo "FAIL: no battery.png"; exit 1; }
[ ! -e "$work/run/figures/battery.png" ] || { echo "FAIL: battery.png for a run without the battery"; exit 1; }
echo "ok: a battery run draws battery.png, a run without it does not"
