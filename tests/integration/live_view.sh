#!/usr/bin/env bash
# The live view in a real browser: a free-running run with --live, its page
# loaded in headless Chromium (Debian's chromium), whose DOM must show the step
# advancing and as many UAVs drawn as the team has, updated more than once (the
# rate is scripts/bench_live.sh's); a screenshot is saved into the run directory.
# Also: the page's routes take no input; a port in use stops the station (and
# run_swarm.sh before anything starts) with one line and exit 2; a lockstep run watched live still
# equals wildfire_sim byte for byte; --live-hold keeps the page up after the
# run until SIGTERM, then exits 0; in the network lab the page is reached
# through the relay on this host's loopback.
source "$(dirname "$0")/lib.sh"
command -v chromium > /dev/null || fail "chromium is missing (scripts/setup.sh installs it)"
command -v curl > /dev/null || fail "curl is missing (scripts/setup.sh installs it)"
free_port() { /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
# Headless Chromium on loopback only: every host name but 127.0.0.1 unresolvable,
# no background traffic; its profile in the scratch directory (the clean-up kills it).
browser() {  # seconds args...: runs chromium headless for at most `seconds`
  local secs="$1"; shift
  timeout -k 5 "$secs" chromium --headless --no-sandbox --disable-gpu --user-data-dir="$WORK/chrome" \
    --host-resolver-rules="MAP * ~NOTFOUND, EXCLUDE 127.0.0.1" --disable-background-networking \
    --disable-component-update --disable-sync --no-first-run --no-pings --disable-domain-reliability \
    --disable-client-side-phishing-detection --disable-default-apps "$@" 2> "$WORK/chrome.log"
}
attr() { sed -n "s/.*<body[^>]* $1=\"\([^\"]*\)\".*/\1/p" "$2" | head -1; }

# Free-running, watched in the browser.
port=$(free_port)
rt="$WORK/rt"
"$ROOT/scripts/run_swarm.sh" --realtime --speed 5 --uavs 6 --steps 1200 --domain $DOMAIN --out "$rt" \
  --live "$port" --no-plots --quiet > "$WORK/rt.log" 2>&1 & PIDS+=($!); swarm=$!
wait_rows "$rt" 20 60 || { cat "$WORK/rt.log"; fail "the run did not start"; }
browser 40 --virtual-time-budget=5000 --dump-dom "http://127.0.0.1:$port/?for_s=4" > "$WORK/dom.html" ||
  fail "chromium could not load the page: $(tail -3 "$WORK/chrome.log")"
first=$(attr data-first-step "$WORK/dom.html"); last=$(attr data-step "$WORK/dom.html")
drawn=$(attr data-uavs-drawn "$WORK/dom.html"); frames=$(attr data-frames "$WORK/dom.html")
[ -n "$first" ] && [ -n "$last" ] || fail "the page's DOM has no step: $(head -c 400 "$WORK/dom.html")"
[ "$first" -ge 0 ] && [ "$last" -gt "$first" ] || fail "the step shown did not advance (first $first, last $last)"
[ "$drawn" = 6 ] || fail "the page drew $drawn UAVs, not 6"
# Live: it updated more than once (the rate, 3 a second, is scripts/bench_live.sh's to print).
[ "$frames" -ge 2 ] || fail "the page had $frames updates in 4 s: it is not live"
ok "Chromium's DOM: step $first -> $last, 6 UAVs drawn, $frames updates in 4 s"
browser 40 --virtual-time-budget=3000 --window-size=1140,700 --screenshot="$rt/live.png" \
  "http://127.0.0.1:$port/?for_s=2" > /dev/null || fail "chromium could not take a screenshot"
[ "$(head -c 4 "$rt/live.png" | od -An -c | tr -d ' ')" = '211PNG' ] && [ "$(stat -c %s "$rt/live.png")" -gt 10000 ] ||
  fail "the screenshot $rt/live.png is not a picture of the page"
ok "a screenshot of the live page is in the run directory ($(stat -c %s "$rt/live.png") bytes)"
# Read-only: the page's routes take no input; the stream's own parameter is checked.
code=$(curl -s -o /dev/null -w '%{http_code}' -X POST --data x "http://127.0.0.1:$port/")
[ "${code:0:1}" = 4 ] || fail "POST / answered $code (no route may take input)"
code=$(curl -s -o /dev/null -w '%{http_code}' "http://127.0.0.1:$port/events?for_s=nan")
[ "$code" = 400 ] || fail "/events?for_s=nan answered $code, not 400"
/usr/bin/python3 -c 'import json, sys; j = json.load(sys.stdin); assert j["team"] == 6 and j["mode"] == "free-running", j' \
  < <(curl -s "http://127.0.0.1:$port/state") || fail "/state is not the run's frame"
# A second station on the same port: one line naming it, exit 2, nothing written.
"$BIN/ground_station" --domain $DOMAIN --realtime --out "$WORK/second" --live "$port" > "$WORK/second.log" 2>&1
rc=$?
[ $rc -eq 2 ] || fail "a second station on port $port exited $rc, not 2: $(cat "$WORK/second.log")"
[ "$(wc -l < "$WORK/second.log")" -eq 1 ] && grep -q -- "--live $port: cannot listen on 127.0.0.1:$port" "$WORK/second.log" ||
  fail "a port in use is not said in one line: $(cat "$WORK/second.log")"
[ ! -e "$WORK/second" ] || fail "the refused station created its run directory"
ok "a port in use: '$(cat "$WORK/second.log")', exit 2"
wait $swarm || { cat "$WORK/rt.log"; fail "the watched free-running run failed"; }
ok "the watched free-running run completed"

# run_swarm.sh with a port in use: exit 2 before anything starts.
port=$(free_port)
/usr/bin/python3 -c 'import socket, sys, time; s = socket.socket(); s.bind(("127.0.0.1", int(sys.argv[1]))); s.listen(); time.sleep(20)' \
  "$port" & PIDS+=($!); holder=$!
sleep 0.3
"$ROOT/scripts/run_swarm.sh" --uavs 3 --steps 50 --domain $DOMAIN --out "$WORK/busy" --live "$port" --quiet > "$WORK/busy.log" 2>&1
rc=$?
[ $rc -eq 2 ] || fail "run_swarm.sh with port $port in use exited $rc, not 2: $(cat "$WORK/busy.log")"
grep -q "cannot listen on 127.0.0.1:$port" "$WORK/busy.log" || fail "run_swarm.sh did not say the port: $(cat "$WORK/busy.log")"
[ ! -e "$WORK/busy" ] && ! pgrep -f -- "--domain $DOMAIN( |$)" > /dev/null || fail "run_swarm.sh started something"
kill $holder 2>/dev/null
ok "run_swarm.sh, port in use: exit 2, nothing started"

# Lockstep, watched by a client of the stream, with --live-hold: still wildfire_sim's
# results; the page stays up after the run until SIGTERM, and the exit is 0.
port=$(free_port)
ls="$WORK/ls"
# Paced (3 s or more): unpaced, a fast machine runs it in about 0.6 s, two frames of the stream.
"$ROOT/scripts/run_swarm.sh" --uavs 4 --steps 1500 --pace 50 --domain $DOMAIN --out "$ls" --live "$port" --live-hold \
  --no-plots --quiet > "$WORK/ls.log" 2>&1 & PIDS+=($!); swarm=$!
wait_rows "$ls" 5 60 || { cat "$WORK/ls.log"; fail "the lockstep run did not start"; }
timeout 60 curl -sN "http://127.0.0.1:$port/events" > "$WORK/ls.events" 2> /dev/null &
for _ in $(seq 1 600); do [ -f "$ls/summary.json" ] && break; sleep 0.1; done
[ -f "$ls/summary.json" ] || fail "the lockstep run wrote no summary in 60 s"
sleep 1
kill -0 $swarm 2>/dev/null || fail "--live-hold: run_swarm.sh exited after the run"
state=$(curl -s "http://127.0.0.1:$port/state" | /usr/bin/python3 -c 'import json, sys; print(json.load(sys.stdin)["state"])')
[ "$state" = done ] || fail "--live-hold: the page says '$state' after the run, not done"
grep -q '^event: end' "$WORK/ls.events" || fail "the event stream did not end with the run"
[ "$(grep -c '^event: frame' "$WORK/ls.events")" -ge 2 ] || fail "the stream sent fewer than 2 frames"
kill -TERM $swarm
wait $swarm; rc=$?
[ $rc -eq 0 ] || { cat "$WORK/ls.log"; fail "--live-hold: run_swarm.sh exited $rc after SIGTERM, not 0"; }
"$BIN/wildfire_sim" --uavs 4 --steps 1500 --out "$WORK/sim" --no-plots --quiet || fail "wildfire_sim failed"
for f in uavs.csv metrics.csv events.csv; do
  cmp -s "$ls/$f" "$WORK/sim/$f" || fail "$f of the watched lockstep run differs from wildfire_sim"
done
ok "lockstep watched live (--live-hold): held until SIGTERM, exit 0; the run equals wildfire_sim"

# In the network lab: the station is in its namespace; the page is on this host's loopback.
if [ "$(id -u)" -eq 0 ]; then
  # A failure kills run_swarm.sh before it can take its lab down: the trap does (lib.sh).
  trap lab_cleanup EXIT
  port=$(free_port)
  lab="$WORK/lab"
  "$ROOT/scripts/run_swarm.sh" --netns --realtime --uavs 4 --steps 600 --domain $DOMAIN --out "$lab" \
    --live "$port" --no-plots --quiet > "$WORK/lab.log" 2>&1 & PIDS+=($!); swarm=$!
  wait_rows "$lab" 20 60 || { cat "$WORK/lab.log"; fail "the lab run did not start"; }
  team=$(curl -s --max-time 5 "http://127.0.0.1:$port/state" | /usr/bin/python3 -c 'import json, sys; j = json.load(sys.stdin); print(j["team"], j["mode"])')
  [ "$team" = "4 free-running" ] || fail "the lab run's page, through the relay, said '$team'"
  wait $swarm || { cat "$WORK/lab.log"; fail "the lab run failed"; }
  ! pgrep -f "live_relay.py --listen 127.0.0.1 --port $port" > /dev/null || fail "the relay outlived the run"
  [ -z "$(ip netns list | grep "^wf$DOMAIN-")" ] || fail "the lab run left its lab behind"
  ok "in the network lab: the page served through the relay on 127.0.0.1:$port"
else
  echo "skipped the lab case: needs root"
fi
