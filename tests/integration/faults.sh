#!/usr/bin/env bash
# Faults as a user makes them, in one run each: agents SIGKILLed and restarted
# by hand (build/bin/uav_agent with the run's config.yaml and the mode's flags),
# and an agent frozen with SIGSTOP for 3 s, then SIGCONT. Every touched agent is
# lost exactly once and rejoins by itself; no other agent is ever lost (a dying
# participant must not stall the healthy ones); the run completes with the whole
# team; the one-line summary and summary.json say every loss came back.
#
#   faults.sh lockstep   kill+restart uav 1, then uav 3, then freeze uav 4 (5 agents)
#   faults.sh realtime   free-running: freeze uav 2, then kill+restart uav 1 (4 agents)
#   faults.sh secure     lockstep under DDS Security: kill+restart uav 2 (10 agents)
source "$(dirname "$0")/lib.sh"
mode="${1:?lockstep, realtime or secure}"
TEST_NAME="faults_$mode"
out="$WORK/run"
flags=(${FAULTS_EXTRA:-})
swarm_flags=()
case "$mode" in
  # Paced (at most 100 simulated s a wall s: 30 s or more): unpaced, a fast machine ran
  # the 20 000 steps this had in 6.7 s and ended before uav 3 could rejoin.
  lockstep) n=5 steps=30000 swarm_flags=(--pace 100) ;;
  # 30 s of wall time (at speed 10): the freeze, a kill and the restarted process's
  # discovery and rejoin all inside it, with room for a slow, busy machine. An agent is
  # lost after comm.max_age_s without a state: the default 1 s is 0.1 s of wall time at
  # speed 10, which a busy machine's scheduler alone can exceed (it did: two untouched
  # agents lost for 11 steps with a CPU hog on one core), so here 15 s (1.5 s of wall
  # time), still half the freeze.
  realtime) n=4 steps=3000 flags=(--realtime --speed 10)
    printf 'comm: {max_age_s: 15}\n' > "$WORK/realtime.yaml"; swarm_flags=(--config "$WORK/realtime.yaml") ;;
  secure)
    n=10 steps=6000 swarm_flags=(--pace 50)  # 12 s or more: a secured restart takes seconds
    bash "$ROOT/scripts/make_keystore.sh" "$WORK/ks" --uavs $n > "$WORK/ks.log" 2>&1 || { cat "$WORK/ks.log"; fail "make_keystore.sh"; }
    flags=(--secure --keystore "$WORK/ks") ;;
  *) fail "unknown mode '$mode'" ;;
esac
"$ROOT/scripts/run_swarm.sh" --uavs $n --steps $steps "${flags[@]}" "${swarm_flags[@]}" --domain $DOMAIN --out "$out" --no-plots --quiet \
  > "$WORK/swarm.log" 2>&1 &
PIDS+=($!); swarm=$!

pid_of() { awk -v i="$1" '$1=="uav_agent" && $2==i {p=$3} END{print p}' "$out/processes.txt"; }
events() {  # kind id: how many such rows events.csv has
  awk -F, -v k="$1" -v i="$2" '$2==k && $3==i {n++} END{print n+0}' "$out/events.csv" 2>/dev/null
}
wait_event() {  # kind id count timeout_s
  local t=0
  until [ "$(events "$1" "$2")" -ge "$3" ]; do
    kill -0 $swarm 2>/dev/null || { cat "$WORK/swarm.log"; fail "the run ended while waiting for $1 of uav $2"; }
    sleep 0.1; t=$((t + 1)); [ $t -gt $(( $4 * 10 )) ] && return 1
  done
  return 0
}
restart() {  # id: as a user would type it, the run's config and the mode's flags
  "$BIN/uav_agent" --config "$out/config.yaml" --domain $DOMAIN --id "$1" "${flags[@]}" > "$WORK/restart_$1.log" 2>&1 &
  PIDS+=($!); RESTARTED+=($!)
}
kill_and_restart() {  # id
  local victim; victim="$(pid_of "$1")"
  [ -n "$victim" ] || fail "no pid for uav $1"
  kill -KILL "$victim"
  wait_event agent_lost "$1" 1 30 || fail "uav $1 was not reported lost after SIGKILL"
  sleep 1
  restart "$1"
  wait_event agent_rejoined "$1" 1 60 || { tail -n 5 "$WORK/restart_$1.log"; fail "restarted uav $1 did not rejoin"; }
}
freeze() {  # id seconds
  local victim; victim="$(pid_of "$1")"
  [ -n "$victim" ] || fail "no pid for uav $1"
  kill -STOP "$victim"
  sleep "$2"
  kill -CONT "$victim"
  wait_event agent_lost "$1" 1 30 || fail "uav $1, frozen $2 s, was not reported lost"
  wait_event agent_rejoined "$1" 1 60 || fail "uav $1 did not rejoin by itself after SIGCONT"
}

RESTARTED=()
wait_rows "$out" 200 90 || { tail -n 3 "$out"/logs/*.log; fail "the run did not reach step 200"; }
case "$mode" in
  lockstep) touched=(1 3 4); kill_and_restart 1; kill_and_restart 3; freeze 4 3 ;;
  realtime) touched=(2 1); freeze 2 3; kill_and_restart 1 ;;
  secure) touched=(2); kill_and_restart 2 ;;
esac
wait $swarm; rc=$?
[ $rc -eq 0 ] || { cat "$WORK/swarm.log"; fail "run_swarm.sh exited $rc"; }
for p in "${RESTARTED[@]}"; do
  wait "$p"; r=$?
  [ $r -eq 0 ] || fail "a restarted agent exited $r: $(tail -n 2 "$WORK"/restart_*.log)"
done
[ "$(rows "$out")" -eq $((steps + 1)) ] || fail "the run did not complete ($(rows "$out") rows)"
/usr/bin/python3 - "$out" "$n" "${touched[@]}" <<'PY' || { grep -v ',agent_joined,' "$out/events.csv" >&2; fail "fault results"; }
import csv, json, sys
out, n, touched = sys.argv[1], int(sys.argv[2]), [int(x) for x in sys.argv[3:]]
ev = list(csv.DictReader(open(out + "/events.csv")))
for i in range(n):
    lost = [int(e["step"]) for e in ev if e["kind"] == "agent_lost" and int(e["uav_id"]) == i]
    back = [int(e["step"]) for e in ev if e["kind"] == "agent_rejoined" and int(e["uav_id"]) == i]
    if i in touched:
        assert len(lost) == 1 and len(back) == 1 and back[0] > lost[0], ("uav %d: lost %s, back %s" % (i, lost, back))
    else:
        assert not lost, "uav %d was never touched and was lost at %s" % (i, lost)
rows = list(csv.DictReader(open(out + "/metrics.csv")))
assert int(rows[-1]["agents_alive"]) == n, "alive at the end: %s of %d" % (rows[-1]["agents_alive"], n)
s = json.load(open(out + "/summary.json"))
assert s["completed"] and (s["losses"], s["losses_not_back"]) == (len(touched), 0), s["agents_lost"]
print("ok: " + "; ".join("uav %s lost at %s, back at %s" % (a["uav_id"], a["step"], a["rejoined_step"])
                         for a in s["agents_lost"]))
PY
grep -qE "lost: ${#touched[@]}, all back \(" "$WORK/swarm.log" || { tail -n 1 "$WORK/swarm.log"; fail "the summary line does not say every loss came back"; }
ok "$mode: ${#touched[@]} faults (uav ${touched[*]}), each lost once and back, no other agent lost, $n of $n alive at the end"
