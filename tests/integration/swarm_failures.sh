#!/usr/bin/env bash
# run_swarm.sh when things go wrong: Ctrl-C (SIGINT) stops every process it started;
# a dead fire server makes it stop the rest, say which process failed and exit non-zero.
# Either way no process of the run and no Fast DDS shared-memory file outlives it.
source "$(dirname "$0")/lib.sh"
no_leftovers() {  # out
  local pid
  while read -r _ _ pid; do kill -0 "$pid" 2>/dev/null && fail "process $pid outlived run_swarm.sh"; done < "$1/processes.txt"
  in_use="$(cat /proc/[0-9]*/maps 2>/dev/null | grep -o '/dev/shm/[^ ]*' | sort -u)"
  left=$(comm -13 <(printf '%s\n' "$SHM_BEFORE") <(ls /dev/shm | sort) | grep -E 'fastrtps' | while read -r f; do
    printf '%s\n' "$in_use" | grep -qF "/dev/shm/${f#sem.}" || echo "$f"; done | wc -l)
  [ "$left" -eq 0 ] || fail "$left shared-memory files of the run were left in /dev/shm"
}

# 1. Ctrl-C in the middle of a run. A background job of a script starts with SIGINT
# ignored (and bash cannot trap a signal ignored on entry), so reset it as a terminal would.
out="$WORK/int"
/usr/bin/python3 -c 'import os, signal, sys; signal.signal(signal.SIGINT, signal.SIG_DFL); os.execv(sys.argv[1], sys.argv[1:])' \
  "$ROOT/scripts/run_swarm.sh" --uavs 3 --steps 20000 --domain $DOMAIN --out "$out" --no-plots > "$WORK/int.log" 2>&1 &
PIDS+=($!); swarm=$!
wait_rows "$out" 100 60 || { tail -n 3 "$out"/logs/*.log; fail "run did not start ($(rows "$out") rows)"; }
kill -INT $swarm
wait $swarm; rc=$?
[ $rc -ne 0 ] || fail "run_swarm.sh exited 0 after Ctrl-C"
grep -q "interrupted" "$WORK/int.log" || { cat "$WORK/int.log"; fail "run_swarm.sh did not say it was interrupted"; }
no_leftovers "$out"
rows_kept=$(rows "$out")
[ "$rows_kept" -ge 100 ] || fail "the interrupted run lost its rows ($rows_kept)"
grep -q '"completed": false' "$out/summary.json" || fail "summary.json of the interrupted run does not say completed: false"
ok "Ctrl-C: stopped everything, kept $rows_kept rows, exit $rc"

# 2. The fire server dies.
out="$WORK/dead"
"$ROOT/scripts/run_swarm.sh" --uavs 3 --steps 20000 --domain $DOMAIN --out "$out" --no-plots > "$WORK/dead.log" 2>&1 &
PIDS+=($!); swarm=$!
wait_rows "$out" 100 60 || { tail -n 3 "$out"/logs/*.log; fail "run did not start ($(rows "$out") rows)"; }
server=$(awk '$1=="fire_server" {print $3}' "$out/processes.txt")
kill -KILL "$server"
wait $swarm; rc=$?
[ $rc -ne 0 ] || fail "run_swarm.sh exited 0 after the fire server died"
grep -q "FAILED: fire_server (pid $server)" "$WORK/dead.log" || { cat "$WORK/dead.log"; fail "run_swarm.sh did not name the fire server"; }
no_leftovers "$out"
# Every step recorded before the death is kept, whole: consecutive rows, each
# complete, the same steps in uavs.csv (3 UAVs a step), a summary that says so.
/usr/bin/python3 - "$out" <<'PY' || fail "the dead fire server's run lost or broke rows"
import csv, json, sys
out = sys.argv[1]
raw = open(out + "/metrics.csv").read()
assert raw.endswith("\n"), "metrics.csv ends in a partial row"
rows = list(csv.DictReader(open(out + "/metrics.csv")))
steps = [int(r["step"]) for r in rows]
assert len(steps) >= 100 and steps == list(range(len(steps))), "rows are not consecutive from 0"
assert all(None not in r.values() and "" not in r.values() for r in rows), "an incomplete row"
u = list(csv.DictReader(open(out + "/uavs.csv")))
assert sorted({int(r["step"]) for r in u}) == steps, "uavs.csv and metrics.csv disagree"
assert all(sum(1 for r in u if int(r["step"]) == k) == 3 for k in steps[-5:]), "a step without its 3 UAVs"
s = json.load(open(out + "/summary.json"))
assert s["completed"] is False and s["steps"] == steps[-1], (s["completed"], s["steps"], steps[-1])
print("ok: %d rows kept, 0..%d" % (len(steps), steps[-1]))
PY
ok "dead fire server: named, everything stopped, every completed row kept, exit $rc"

# 3. Bad values are refused up front, by the programs' own checks (--check), with their
# message and exit 2, before any process, keystore or lab exists.
refuse() {  # expected-text -- run_swarm args...
  local want="$1"; shift 2
  local d="$WORK/refused"; rm -rf "$d"
  msg="$("$ROOT/scripts/run_swarm.sh" "$@" --domain $DOMAIN --out "$d" --no-plots --quiet 2>&1)"; local rc=$?
  [ $rc -eq 2 ] || fail "run_swarm.sh $* exited $rc, expected 2: $msg"
  grep -qF -- "$want" <<< "$msg" || fail "run_swarm.sh $*: '$msg' does not say '$want'"
  [ "$(grep -c . <<< "$msg")" -eq 1 ] || fail "run_swarm.sh $*: not one line: $msg"
  [ ! -e "$d/processes.txt" ] || fail "run_swarm.sh $* started processes"
  pgrep -f -- "--domain $DOMAIN( |$)" > /dev/null && fail "run_swarm.sh $* left a process"
  return 0
}
refuse "--speed = -1: must be in [0.01, 1000]" -- --realtime --speed -1
refuse "--speed = fast: must be a number" -- --realtime --speed fast
refuse "--deadline-ms = 0: must be in [1, 1e+07]" -- --deadline-ms 0
refuse "--startup-s = -3" -- --startup-s -3
refuse "--uavs = 0: must be an integer in [1, 1000]" -- --uavs 0
refuse "--loss = 1.5: must be in [0, 1]" -- --loss 1.5
refuse "--interest sideways: must be range or none" -- --realtime --interest sideways
refuse "--speed takes effect only with --realtime" -- --speed 5
refuse "--clock-silence-s = 0: must be in [1, 100000]" -- --clock-silence-s 0
refuse "--station-timeout-s = x: must be a number" -- --station-timeout-s x
ok "bad values refused up front: one line, exit 2, nothing started"

# 4. A domain whose ports cannot hold the team: every process says so and exits, rather
# than run deaf (participant ports past 65535: uavs 61-99 of 100 were never heard on 232).
for prog in "fire_server --steps 1" "uav_agent --id 70"; do
  msg="$(timeout 30 "$BIN"/$prog --uavs 100 --domain 232 2>&1)"; rc=$?
  [ $rc -ne 0 ] && [ $rc -ne 124 ] || fail "$prog on domain 232 with 100 agents exited $rc: $msg"
  grep -q "domain 232 has no UDP ports for a team of 100.*use a domain <= 231" <<< "$msg" ||
    fail "$prog did not name the port problem: $msg"
done
ok "a domain too high for the team's ports: named, exit non-zero"
