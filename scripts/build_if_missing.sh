#!/usr/bin/env bash
# Builds the project (scripts/setup.sh, then scripts/build.sh) unless every program named is
# already built: the one rule of every script that runs the programs.
#
#   scripts/build_if_missing.sh PROG...
#
# The programs are looked for in WILDFIRE_BIN when it is set (a sanitized build's bin/, as its
# tests set it: nothing is built then, a missing one is an error) or in build/bin.
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${WILDFIRE_BIN:-$root/build/bin}"
missing=()
for prog in "$@"; do [ -x "$bin/$prog" ] || missing+=("$prog"); done
[ ${#missing[@]} -eq 0 ] && exit 0
if [ -n "${WILDFIRE_BIN:-}" ]; then
  echo "build_if_missing: WILDFIRE_BIN=$WILDFIRE_BIN has no ${missing[*]}" >&2
  exit 1
fi
bash "$root/scripts/setup.sh" && bash "$root/scripts/build.sh"
