#!/usr/bin/env bash
# Runs the in-process world (wildfire_sim) after installing and building as needed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ ! -x "$root/build/bin/wildfire_sim" ]; then
  bash "$root/scripts/setup.sh"
  bash "$root/scripts/build.sh"
fi
cd "$root"
exec "$root/build/bin/wildfire_sim" "$@"
