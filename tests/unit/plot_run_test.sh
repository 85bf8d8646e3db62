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
