#!/usr/bin/env bash
# The main job: 1 fire server, 1 ground station and N UAV agent processes talking over
# Fast DDS, in lockstep (or free running, or in the network lab). Builds first if needed.
#
#   scripts/run_swarm.sh [--uavs N] [--config FILE] [--out DIR] [--steps K] ... (--help)
#
# The launcher is scripts/wildfire/swarm.py (its flags, exit codes and rules: --help); the
# plan of the run, scripts/wildfire/run_plan.py. This entry point only makes sure the
# interpreter that setup provides is there.
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
[ -x /usr/bin/python3 ] || bash "$root/scripts/setup.sh" || exit 1
exec /usr/bin/python3 "$root/scripts/wildfire/swarm.py" "$@"
