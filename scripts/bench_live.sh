#!/usr/bin/env bash
# What watching costs. The paper run (lockstep, 10 agents, 6000 steps; extra
# arguments go to run_swarm.sh alike) three ways, alternated --rounds times
# (default 3) in one call:
#   none     no live view, no browser;
#   browser  no live view, a headless Chromium open on an idle page;
#   live     --live, the same browser open on the live page, drawing every update.
# The browser starts 3 s before the run (its own start-up is not the view's
# cost) and, for live, waits on a local page until the station answers, then
# opens the view. Prints each run's stepping rate (summary.json) and the ratios
# of the medians: live / browser is what the live view itself costs; browser /
# none what a browser costs on this machine whatever it shows.
#
#   scripts/bench_live.sh [--rounds K] [run_swarm.sh args...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
rounds=3
if [ "${1:-}" = --rounds ]; then rounds="$2"; shift 2; fi
command -v chromium > /dev/null || { echo "bench_live: chromium is missing (scripts/setup.sh installs it)" >&2; exit 2; }
bash "$root/scripts/build_if_missing.sh" ground_station || exit 1
work="$(mktemp -d /tmp/wildfire_bench_live.XXXXXX)"
trap 'pkill -KILL -f -- "$work/" 2>/dev/null; rm -rf "$work"' EXIT
port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
echo '<html><body>idle</body></html>' > "$work/idle.html"
cat > "$work/wait.html" <<HTML
<html><body>waiting<script>
function tryOpen() {
  fetch("http://127.0.0.1:$port/state", {mode: "no-cors"})
    .then(() => { location.href = "http://127.0.0.1:$port/"; })
    .catch(() => setTimeout(tryOpen, 100));
}
tryOpen();
</script></body></html>
HTML
browser() {  # page: a headless Chromium kept open on it (killed by the caller)
  chromium --headless --no-sandbox --disable-gpu --user-data-dir="$work/chrome" --remote-debugging-port=0 \
    --host-resolver-rules="MAP * ~NOTFOUND, EXCLUDE 127.0.0.1" --disable-background-networking \
    --disable-component-update --no-first-run "file://$work/$1" > /dev/null 2>&1 &
  echo $!
}
run() {  # round variant: prints the stepping rate
  local out="$work/$2-$1" b="" live=()
  case "$2" in
    browser) b=$(browser idle.html) ;;
    live) b=$(browser wait.html); live=(--live "$port") ;;
  esac
  [ -n "$b" ] && sleep 3
  "$root/scripts/run_swarm.sh" --no-plots --quiet --out "$out" "${live[@]}" "${@:3}" > "$out.log" 2>&1 ||
    { echo "bench_live: the $2 run failed (last lines of $out.log):" >&2; tail -3 "$out.log" >&2; exit 1; }
  if [ -n "$b" ]; then
    # The browser's CPU over its life (every process of its profile), before it goes.
    local cpu; cpu=$(for p in $(pgrep -f -- "$work/chrome"); do cut -d' ' -f14,15 "/proc/$p/stat" 2>/dev/null; done |
      awk -v hz="$(getconf CLK_TCK)" '{ s += $1 + $2 } END { printf "%.2f", s / hz }')
    echo "  ($2: the browser used $cpu s of CPU)" >&2
    kill "$b" 2>/dev/null; wait "$b" 2>/dev/null || true; pkill -KILL -f -- "$work/chrome" 2>/dev/null || true; fi
  [ "$2" = live ] && sed -n 's/^ground_station: live view: \(.*\)/  (live: \1)/p' "$out/logs/ground_station_0.log" >&2
  /usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1] + "/summary.json"))["steps_per_s"])' "$out"
}
echo "== machine: $(nproc) cores, $(uname -m), $(date -u +%F); run_swarm.sh $*"
none=() brow=() live=()
for k in $(seq 1 "$rounds"); do
  a=$(run "$k" none "$@"); b=$(run "$k" browser "$@"); c=$(run "$k" live "$@")
  echo "round $k: none $a, browser $b, live $c steps/s"
  none+=("$a"); brow+=("$b"); live+=("$c")
done
/usr/bin/python3 - "${none[*]}" "${brow[*]}" "${live[*]}" <<'PY'
import statistics, sys
n, b, l = (statistics.median(float(x) for x in a.split()) for a in sys.argv[1:4])
print("median steps/s: none %.1f, browser %.1f, live %.1f" % (n, b, l))
print("live / browser %.3f (the live view's own cost); browser / none %.3f (a browser on this machine); live / none %.3f"
      % (l / b, b / n, l / n))
PY
