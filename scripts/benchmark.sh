#!/usr/bin/env bash
# The benchmark: every shipped scenario x controller (paper, lawnmower, border) x network
# (ideal, lossy, distance, partition) x seeds, in process, as one sweep per scenario; writes
# docs/benchmark.md and docs/figures/benchmark_<scenario>.png. Installs and builds as needed.
#
#   bash scripts/benchmark.sh [--out DIR] [--doc FILE] [--seeds 1,2,3] [--steps K]
#                             [--scenarios paper,two_fires,wind_shift,landscape]
#
# (scripts/wildfire/benchmark.py says what each condition sets; about 3 minutes on 2 cores.)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build_if_missing.sh" wildfire_sim
cd "$root"
exec /usr/bin/python3 - "$root" "$@" <<'PY'
import sys
root = sys.argv[1]
sys.path.insert(0, root + "/scripts")
from wildfire import benchmark
sys.exit(benchmark.run(sys.argv[2:], root))
PY
