#!/usr/bin/env bash
# The soak: a free-running team over the network lab (8 agents, lossy links, the team
# cut in two every few minutes) for an hour, an agent killed and restarted every few
# minutes, every process's RSS, open descriptors and threads sampled once a second.
# Checks that after its first minute no process grows by more than 5%, that every
# completed row is kept and that every killed agent rejoins; writes soak.json, the
# samples (samples.csv) and the figure soak.png into OUT. Needs root (the lab).
#
#   scripts/soak.sh [--minutes M] [--uavs N] [--speed X] [--kill-every-min K]
#                   [--cut-every-min C] [--cut-s S] [--out DIR]
#   (defaults: 60 min, 8 agents, speed 2, a kill every 5 min, a 60 s cut every 7 min)
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
case "${1:-}" in -h|--help) sed -n '2,12p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;; esac
bash "$root/scripts/build_if_missing.sh" uav_agent || exit 1
cd "$root/scripts" && exec /usr/bin/python3 -c 'import sys; from wildfire import soak; sys.exit(soak.main(sys.argv[1:]))' \
  --root "$root" "$@"
