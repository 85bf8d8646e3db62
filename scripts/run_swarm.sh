#!/usr/bin/env bash
# The main job: 1 fire server, 1 ground station and N UAV agent processes
# talking over Fast DDS, in lockstep. Builds first if needed.
#
#   scripts/run_swarm.sh [--uavs N] [--config FILE] [--out DIR] [--steps K] [--seed S]
#                        [--loss P] [--domain D] [--deadline-ms MS] [--startup-s S]
#                        [--clock-silence-s S] [--station-timeout-s S]
#                        [--realtime [--speed X] [--interest range|none]] [--pace X]
#                        [--transport shm|udp] [--discovery server|simple] [--netns]
#                        [--secure [--keystore DIR]]
#                        [--live PORT [--live-bind ADDR] [--live-hold]]
#                        [--no-plots] [--quiet]
#
# The timing flags (--deadline-ms ... --station-timeout-s) go to every process alike.
# --pace X (lockstep): at most X simulated seconds a wall second (the fire server holds
# each tick until it is due), to watch a run or inject faults by hand at a known speed on
# any machine; the results are the same.
# --discovery simple: standard SPDP/SEDP discovery in place of the fire server's discovery
# server, so any DDS implementation or tool on the host (or in the lab) can watch every topic.
# Writes the run directory (as wildfire_sim does) plus processes.txt ("role id pid")
# and logs/. Exits 0 only if the run completed; else with the failing program's own
# status (common/util/exit_code.h; 128+N for a signal N), 130 on Ctrl-C, 2 for a bad
# argument, 1 for any other failure. On Ctrl-C, or when the fire server or the ground
# station dies, it stops every process it started and says which failed; no process
# and no Fast DDS shared-memory file of the run outlives it.
# --live PORT: the ground station serves a live view of the run (the fire, the UAVs
# and their links, the metrics curves) on http://127.0.0.1:PORT/ (--live-bind ADDR
# for another address; from another machine, an SSH tunnel: ssh -L PORT:127.0.0.1:PORT
# HOST). --live-hold keeps the page up after the run until Ctrl-C. With --netns the
# station is in the lab and a relay in this namespace serves the port (docs/live.md).
# --realtime runs the free-running mode (every process on its own clock, X
# simulated seconds per wall second, default 10) in place of lockstep. There an
# agent is sent only the peers' states it could hear (within comm.range_m plus a
# margin, filtered by the sender); --interest none sends it every state (to
# measure what the filter saves).
# --netns runs every process in a network namespace of its own on an isolated
# bridge (scripts/netlab.sh; lab = the DDS domain, 198.18.D.0/24), Fast DDS over
# UDPv4 only, with the scenario's network: section applied to real packets (loss,
# rate, delay and jitter on the sender's egress, partitions on time); needs root. The lab is
# removed on exit, failure and Ctrl-C. Partitions are logged to partitions.csv.
# Without --domain it takes a free one in [20, 119] (scripts/wildfire/supervisor.py). --secure runs
# every process under DDS Security with the keystore DIR (made in the run
# directory, for the team, when not given). Every process runs with a memory cap
# (prlimit --as; Fast DDS 2.9.1 lacks the 2025 fix of a crafted packet that grows
# a reliable reader without bound): a process that hits it fails, never the machine.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# The programs: build/bin, or WILDFIRE_BIN (a sanitized build's bin/, as its tests set it).
bin="${WILDFIRE_BIN:-$root/build/bin}"
# Domains, process groups, shared-memory clean-up and exit codes: one module for every script.
supervisor=(/usr/bin/python3 "$root/scripts/wildfire/supervisor.py")

uavs="" config="" out="" steps="" seed="" loss="" domain="" deadline="" startup="" silence="" station_timeout="" plots=1 quiet=0
discovery_mode=server secure=0 keystore="" realtime=0 speed="" interest="" transport="" netns=0 pace=""
live="" live_bind="" live_hold=0
usage() { sed -n '2,45p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
need() { [ $# -ge 2 ] || { echo "run_swarm: $1 needs a value (see --help)" >&2; exit 2; }; }
while [ $# -gt 0 ]; do
  case "$1" in
    --uavs) need "$@"; uavs="$2"; shift 2 ;;
    --config) need "$@"; config="$2"; shift 2 ;;
    --out) need "$@"; out="$2"; shift 2 ;;
    --steps) need "$@"; steps="$2"; shift 2 ;;
    --seed) need "$@"; seed="$2"; shift 2 ;;
    --loss) need "$@"; loss="$2"; shift 2 ;;
    --domain) need "$@"; domain="$2"; shift 2 ;;
    --deadline-ms) need "$@"; deadline="$2"; shift 2 ;;
    --startup-s) need "$@"; startup="$2"; shift 2 ;;
    --clock-silence-s) need "$@"; silence="$2"; shift 2 ;;
    --station-timeout-s) need "$@"; station_timeout="$2"; shift 2 ;;
    --realtime) realtime=1; shift ;;
    --speed) need "$@"; speed="$2"; shift 2 ;;
    --pace) need "$@"; pace="$2"; shift 2 ;;
    --interest) need "$@"; interest="$2"; shift 2 ;;
    --transport) need "$@"; transport="$2"; shift 2 ;;
    --discovery) need "$@"; discovery_mode="$2"; shift 2 ;;
    --netns) netns=1; shift ;;
    --secure) secure=1; shift ;;
    --keystore) need "$@"; keystore="$2"; shift 2 ;;
    --live) need "$@"; live="$2"; shift 2 ;;
    --live-bind) need "$@"; live_bind="$2"; shift 2 ;;
    --live-hold) live_hold=1; shift ;;
    --no-plots) plots=0; shift ;;
    --quiet) quiet=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "run_swarm: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for v in uavs steps seed domain; do
  val="${!v}"
  if [ -n "$val" ] && ! [[ "$val" =~ ^[0-9]+$ ]]; then echo "run_swarm: --$v = $val: must be a non-negative integer" >&2; exit 2; fi
done
if [ -z "${WILDFIRE_BIN:-}" ] && { [ ! -x "$bin/fire_server" ] || [ ! -x "$bin/uav_agent" ] || [ ! -x "$bin/ground_station" ] || [ ! -x "$bin/wildfire_sim" ]; }; then
  bash "$root/scripts/setup.sh" && bash "$root/scripts/build.sh" || exit 1
fi

# A domain whose discovery port (7400 + 250 D + 2, where the fire server listens) is free
# and that has no network lab (the supervisor's one rule; it checks a --domain given too).
domain="$("${supervisor[@]}" domain --prog run_swarm ${domain:+--domain "$domain"})" || exit $?
[ -n "$out" ] || out="$root/runs/swarm-$(date +%Y%m%d-%H%M%S)"

scenario=()
[ -n "$config" ] && scenario+=(--config "$config")
[ -n "$uavs" ] && scenario+=(--uavs "$uavs")
[ -n "$steps" ] && scenario+=(--steps "$steps")
[ -n "$seed" ] && scenario+=(--seed "$seed")
[ -n "$loss" ] && scenario+=(--loss "$loss")
# Validate the scenario once, with the same loader the processes use, and read what the
# script needs of it (N, dt, the network: section) from its JSON dump, once.
if ! resolved="$("$bin/wildfire_sim" "${scenario[@]}" --dump-config --json 2>&1)"; then
  echo "run_swarm: $resolved" >&2; exit 2
fi
fields="$(/usr/bin/python3 "$root/scripts/wildfire/scenario.py" swarm-fields <<< "$resolved")" || exit 1
read -r n dt net_loss net_rate net_delay net_jitter net_scope net_radio net_parts <<< "$fields"
common=("${scenario[@]}" --domain "$domain")
[ -n "$keystore" ] && [ $secure -eq 0 ] && { echo "run_swarm: --keystore takes effect only with --secure" >&2; exit 2; }
[ -n "$speed" ] && [ $realtime -eq 0 ] && { echo "run_swarm: --speed takes effect only with --realtime" >&2; exit 2; }
[ -n "$interest" ] && [ $realtime -eq 0 ] && { echo "run_swarm: --interest takes effect only with --realtime" >&2; exit 2; }
[ -n "$pace" ] && [ $realtime -eq 1 ] && { echo "run_swarm: --pace is for lockstep (free running: --speed)" >&2; exit 2; }
fire_pace=(); [ -n "$pace" ] && fire_pace=(--pace "$pace")
case "$interest" in ""|range|none) ;; *) echo "run_swarm: --interest $interest: must be range or none" >&2; exit 2 ;; esac
case "$transport" in ""|shm|udp) ;; *) echo "run_swarm: --transport $transport: must be shm or udp" >&2; exit 2 ;; esac
# The network: section (the lab's impairments): only with --netns.
if [ $netns -eq 1 ]; then
  [ -z "$transport" ] || [ "$transport" = udp ] ||
    { echo "run_swarm: --netns runs Fast DDS over UDPv4 only (no --transport $transport)" >&2; exit 2; }
  transport=udp
  [ "$n" -le 127 ] || { echo "run_swarm: --netns: team.uavs = $n: the lab holds at most 127 agents" >&2; exit 2; }
  # Lockstep runs its radio in software (comm.range_m, comm.loss) and needs every state
  # delivered; the distance radio drops what the range cuts, for ever.
  [ "$net_radio" = fixed ] || [ $realtime -eq 1 ] ||
    { echo "run_swarm: network.radio.model = distance needs --realtime (lockstep applies its own radio and waits for every state)" >&2; exit 2; }
elif [ "$net_loss $net_rate $net_delay $net_jitter $net_scope $net_radio $net_parts" != "0.0 0.0 0.0 0.0 agents fixed -" ]; then
  echo "run_swarm: the scenario's network: section (loss $net_loss, rate_kbit $net_rate, delay_ms $net_delay, jitter_ms $net_jitter," \
    "scope $net_scope, radio ${net_radio%%/*}, partitions $net_parts) takes effect only with --netns" >&2
  exit 2
fi
[ -n "$transport" ] && common+=(--transport "$transport")
case "$discovery_mode" in
  server) ;;
  simple) common+=(--discovery simple) ;;
  *) echo "run_swarm: --discovery = $discovery_mode: must be server or simple" >&2; exit 2 ;;
esac
if [ $realtime -eq 1 ]; then
  common+=(--realtime)
  [ -n "$speed" ] && common+=(--speed "$speed")
fi

# The timing flags, the same for every process (ProtocolTimeouts).
[ -n "$deadline" ] && common+=(--deadline-ms "$deadline")
[ -n "$startup" ] && common+=(--startup-s "$startup")
[ -n "$silence" ] && common+=(--clock-silence-s "$silence")
[ -n "$station_timeout" ] && common+=(--station-timeout-s "$station_timeout")

# The live view: the station's flags (it checks the port is free, here, before anything
# starts). In the lab the station listens on its own namespace's loopback and a relay
# here serves --live-bind:PORT (scripts/wildfire/live_relay.py).
station_live=()
if [ -n "$live" ]; then
  station_live=(--live "$live")
  [ $netns -eq 0 ] && [ -n "$live_bind" ] && station_live+=(--live-bind "$live_bind")
  [ $live_hold -eq 1 ] && station_live+=(--live-hold)
else
  [ -n "$live_bind" ] && { echo "run_swarm: --live-bind needs --live PORT" >&2; exit 2; }
  [ $live_hold -eq 1 ] && { echo "run_swarm: --live-hold needs --live PORT" >&2; exit 2; }
fi
check_live=("${station_live[@]}")
[ $netns -eq 1 ] && [ -n "$live_bind" ] && check_live+=(--live-bind "$live_bind")

# Every value passed on is checked once, up front, by the programs themselves
# (--check: the same message and exit 2 as a real start), before anything starts.
for check in "fire_server ${common[*]@Q} ${fire_pace[*]@Q}" "ground_station ${common[*]@Q} --out ${out@Q} ${check_live[*]@Q}" \
             "uav_agent ${common[*]@Q}${interest:+ --interest $interest} --id 0"; do
  eval "set -- $check"
  prog="$1"; shift
  if ! msg="$("$bin/$prog" "$@" --check 2>&1)"; then
    echo "run_swarm: ${msg#$prog: }" >&2; exit 2
  fi
done
set --

mkdir -p "$out/logs" || { echo "run_swarm: cannot create $out" >&2; exit 1; }
if [ $secure -eq 1 ]; then
  if [ -z "$keystore" ]; then
    keystore="$out/keystore"
    bash "$root/scripts/make_keystore.sh" "$keystore" --uavs "$n" > "$out/logs/make_keystore.log" 2>&1 ||
      { cat "$out/logs/make_keystore.log" >&2; echo "run_swarm: cannot make a keystore in $keystore" >&2; exit 1; }
  fi
  [ -d "$keystore" ] || { echo "run_swarm: --keystore $keystore: no such directory" >&2; exit 2; }
  common+=(--secure --keystore "$(cd "$keystore" && pwd)")
fi
# The memory cap of every process (address space: shared-memory segments of every
# peer are mapped, so it grows with the team), with glibc's per-thread arenas cut
# to two, without which a participant reserves about 600 MB it never uses.
cap_mib=$(( 768 + 4 * n ))
export MALLOC_ARENA_MAX=2
# A sanitized build (its bin/sanitizers) reserves terabytes of address space for its shadow
# memory: no cap there (the sanitizers bound nothing, and report every overrun).
cap=(prlimit --as=$(( cap_mib << 20 )) --)
[ -f "$bin/sanitizers" ] && cap=()
rm -f "$out/summary.json"  # a reused directory: only this run's summary counts
: > "$out/processes.txt"
shm_before="$("${supervisor[@]}" shm-list)"
pids=()
declare -A role_of
wrap_for() {  # role id: the command prefix that puts a process in its namespace
  [ $netns -eq 1 ] || return 0
  case "$1" in
    fire_server) echo "ip netns exec wf$domain-fs" ;;
    ground_station) echo "ip netns exec wf$domain-gs" ;;
    *) echo "ip netns exec wf$domain-a$2" ;;
  esac
}
# Each process in a process group of its own (pgid = pid), so stopping it stops
# all it started, but in this session: a session of its own (setsid) would put it
# in a scheduler autogroup of its own (sched_autogroup_enabled), and the fire
# server, one group among a dozen, would get a twelfth of the cores. Measured
# on the paper run: 1.2x slower stepping under setsid. (perl is Essential in Debian.)
own_group=(/usr/bin/perl -e 'setpgrp(0, 0) or die "setpgrp: $!\n"; exec { $ARGV[0] } @ARGV or die "$ARGV[0]: $!\n"' --)
start() {  # role id command...
  local role="$1" id="$2"; shift 2
  local wrap; read -r -a wrap <<< "$(wrap_for "$role" "$id")"
  "${own_group[@]}" "${wrap[@]}" "${cap[@]}" "$@" > "$out/logs/${role}_${id}.log" 2>&1 &
  local pid=$!
  pids+=("$pid"); role_of[$pid]="$role $id"
  echo "$role $id $pid" >> "$out/processes.txt"
}

# Removes the run's Fast DDS shared-memory files once none of its processes maps them.
clean_shm() { printf '%s\n' "$shm_before" | "${supervisor[@]}" shm-clean --prog run_swarm; }

group_alive() { kill -0 -- "-$1" 2>/dev/null; }
groups_gone_within() {  # tenths: waits (bounded) until no process group of the run is alive
  local pid alive
  for _ in $(seq 1 "$1"); do
    alive=0
    for pid in "${pids[@]}"; do group_alive "$pid" && alive=1; done
    [ $alive -eq 0 ] && return 0
    sleep 0.1
  done
  return 1
}
stop_all() {  # SIGTERM to every process group, up to 3 s for them to go, then SIGKILL
  local pid
  for pid in "${pids[@]}"; do kill -TERM -- "-$pid" 2>/dev/null; done
  groups_gone_within 30
  for pid in "${pids[@]}"; do kill -KILL -- "-$pid" 2>/dev/null; done
  wait 2>/dev/null
  # A killed group's last members are reaped by init: give them a moment before the clean-up.
  groups_gone_within 20
  clean_shm
}

interrupted=0
trap 'interrupted=1' INT TERM

lab_down() { [ $netns -eq 1 ] && bash "$root/scripts/netlab.sh" down "$domain" > /dev/null 2>&1; return 0; }
if [ $netns -eq 1 ]; then
  trap 'lab_down' EXIT
  bash "$root/scripts/netlab.sh" up "$domain" --agents "$n" ${config:+--config "$config"} --books "$out/logs/lab" > "$out/logs/netlab.log" 2>&1 ||
    { cat "$out/logs/netlab.log" >&2; echo "run_swarm: cannot make the network lab" >&2; exit 1; }
  [ $quiet -eq 1 ] || cat "$out/logs/netlab.log" >&2
  fs_ip=198.18.$domain.1
fi
# The network's radio (the distance model) and its books (network.csv, radio.csv),
# from the station's uavs.csv (scripts/lab_radio.py); in every lab run.
radio_pid=""
if [ $netns -eq 1 ]; then
  initial=""
  if [ "$net_radio" != fixed ]; then
    # The team's start positions (step 0 of a one-step in-process run): the radio is in
    # place for them before any agent sends.
    "$bin/wildfire_sim" "${scenario[@]}" --steps 1 --out "$out/logs/lab/start" --no-plots --quiet > /dev/null 2>&1 &&
      initial="$out/logs/lab/start/uavs.csv" && rm -rf "$out/logs/lab/start/fire"
  fi
  /usr/bin/python3 "$root/scripts/lab_radio.py" "$out" "$domain" "$n" "$dt" "$net_loss" "$net_radio" "$out/logs/lab" $initial > "$out/logs/radio.log" 2>&1 &
  radio_pid=$!
  for _ in $(seq 1 200); do grep -q '^lab_radio: ready' "$out/logs/radio.log" 2>/dev/null && break; kill -0 $radio_pid 2>/dev/null || break; sleep 0.05; done
  grep -q '^lab_radio: ready' "$out/logs/radio.log" ||
    { cat "$out/logs/radio.log" >&2; echo "run_swarm: the lab's radio did not start" >&2; stop_all; exit 1; }
fi
server_at=1; [ "$discovery_mode" = simple ] && server_at=""
net_args() {  # role id: where the process's Fast DDS listens (the lab only)
  [ $netns -eq 1 ] || return 0
  case "$1" in
    fire_server) echo "${server_at:+--discovery $fs_ip} --interface $fs_ip" ;;
    ground_station) echo "${server_at:+--discovery $fs_ip} --interface 198.18.$domain.2" ;;
    *) echo "${server_at:+--discovery $fs_ip} --interface 198.18.$domain.$((128 + $2))" ;;
  esac
}

# The fire server first: it runs discovery (clients retry until it is up).
start fire_server 0 "$bin/fire_server" "${common[@]}" "${fire_pace[@]}" $(net_args fire_server 0)
server_pid=${pids[0]}
start ground_station 0 "$bin/ground_station" "${common[@]}" $(net_args ground_station 0) --out "$out" "${station_live[@]}"
gs_pid=${pids[1]}
relay_pid=""
if [ -n "$live" ] && [ $netns -eq 1 ]; then
  /usr/bin/python3 "$root/scripts/wildfire/live_relay.py" --listen "${live_bind:-127.0.0.1}" --port "$live" \
    --netns "wf$domain-gs" > "$out/logs/live_relay.log" 2>&1 &
  relay_pid=$!
fi
[ -n "$live" ] && [ $quiet -eq 0 ] && echo "run_swarm: live view at http://${live_bind:-127.0.0.1}:$live/" >&2
# A big team is started in waves: a discovery server flooded by a hundred new
# clients at once answers them late (the start-up rule waits for them anyway).
for ((i = 0; i < n; i++)); do
  start uav_agent "$i" "$bin/uav_agent" "${common[@]}" ${interest:+--interest "$interest"} $(net_args uav_agent "$i") --id "$i"
  if [ "$n" -gt 30 ] && [ $(( (i + 1) % 10 )) -eq 0 ]; then sleep 0.2; fi
done
[ $quiet -eq 1 ] || echo "run_swarm: $n agents, fire server and ground station on DDS domain $domain; results in $out" >&2
# Scheduled partitions, on the run's simulated time (the station's last row):
# cut at from_s, healed at until_s, logged to partitions.csv (scripts/lab_schedule.py).
scheduler_pid=""
if [ $netns -eq 1 ] && [ "$net_parts" != "-" ]; then
  /usr/bin/python3 "$root/scripts/lab_schedule.py" "$out" "$domain" "$dt" "$net_parts" > "$out/logs/partitions.log" 2>&1 &
  scheduler_pid=$!
fi

failed="" failed_rc=1
t0=$(date +%s.%N)
last_report=0
while :; do
  if [ $interrupted -eq 1 ]; then
    # --live-hold: Ctrl-C after the summary ends the hold, not the run.
    [ $live_hold -eq 1 ] && [ -n "${summary_seen:-}" ] && break
    failed="interrupted (Ctrl-C)"; failed_rc=130; break
  fi
  # The ground station writes summary.json last; do not wait on its teardown for ever.
  if [ -f "$out/summary.json" ] && [ -z "${summary_seen:-}" ]; then
    summary_seen=$(date +%s)
    [ $live_hold -eq 1 ] && [ $quiet -eq 0 ] &&
      echo "run_swarm: the run is over; the live view stays up at http://${live_bind:-127.0.0.1}:$live/ until Ctrl-C" >&2
  fi
  if [ $live_hold -eq 0 ] && [ -n "${summary_seen:-}" ] && [ $(( $(date +%s) - summary_seen )) -gt 15 ] && kill -0 "$gs_pid" 2>/dev/null; then
    echo "run_swarm: the ground station wrote its summary but did not exit; stopping it" >&2
    break
  fi
  if ! kill -0 "$gs_pid" 2>/dev/null; then
    wait "$gs_pid"; rc=$?
    [ $rc -eq 0 ] || { failed="ground_station (pid $gs_pid) exited with status $rc ($("${supervisor[@]}" exit-name $rc)): $(tail -n 1 "$out/logs/ground_station_0.log")"; failed_rc=$rc; }
    break
  fi
  if ! kill -0 "$server_pid" 2>/dev/null; then
    wait "$server_pid"; rc=$?
    if [ $rc -ne 0 ]; then
      failed="fire_server (pid $server_pid) exited with status $rc ($("${supervisor[@]}" exit-name $rc)): $(tail -n 1 "$out/logs/fire_server_0.log")"
      failed_rc=$rc; break
    fi
  fi
  if [ $quiet -eq 0 ] && [ -t 2 ]; then
    rows=$(( $(wc -l < "$out/metrics.csv" 2>/dev/null || echo 1) - 1 ))
    now=$(date +%s)
    if [ "$now" != "$last_report" ]; then printf '\rrun_swarm: step %s ' "$rows" >&2; last_report=$now; fi
  fi
  sleep 0.1
done
[ $quiet -eq 0 ] && [ -t 2 ] && printf '\n' >&2
wall=$(echo "$(date +%s.%N) - $t0" | bc)
if [ -z "$failed" ]; then
  # The run is complete: give the others a moment to exit on their own.
  for _ in $(seq 1 50); do
    alive=0
    for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [ $alive -eq 0 ] && break
    sleep 0.1
  done
fi
# Which agents ended badly (a killed agent is not a failure of the run).
for pid in "${pids[@]}"; do
  if ! kill -0 "$pid" 2>/dev/null; then
    wait "$pid" 2>/dev/null; rc=$?
    role="${role_of[$pid]}"
    [ $rc -ne 0 ] && [ $rc -ne 127 ] && [ "$role" != "ground_station 0" ] && [ $quiet -eq 0 ] &&
      echo "run_swarm: $role (pid $pid) exited with status $rc: $(tail -n 1 "$out/logs/${role// /_}.log")" >&2
  fi
done
[ -n "$scheduler_pid" ] && { kill "$scheduler_pid" 2>/dev/null; wait "$scheduler_pid" 2>/dev/null; }
# The radio ends with the run's summary, after its last books; SIGTERM does the same.
if [ -n "$radio_pid" ]; then
  kill -TERM "$radio_pid" 2>/dev/null
  for _ in $(seq 1 100); do kill -0 "$radio_pid" 2>/dev/null || break; sleep 0.05; done
  kill -KILL "$radio_pid" 2>/dev/null; wait "$radio_pid" 2>/dev/null
fi
[ -n "$relay_pid" ] && { kill "$relay_pid" 2>/dev/null; wait "$relay_pid" 2>/dev/null; }
stop_all
lab_down
trap - INT TERM
if [ -n "$failed" ]; then
  echo "run_swarm: FAILED: $failed" >&2
  exit "$failed_rc"
fi
summary="$out/summary.json"
if [ ! -f "$summary" ]; then echo "run_swarm: FAILED: no summary.json written" >&2; exit 1; fi
line=$(/usr/bin/python3 - "$summary" "$wall" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); wall = float(sys.argv[2])
# Every loss, and whether the agent came back: "lost: 1, all back (uav 2 at step 191, back at 200)".
losses = s["agents_lost"]
def loss(a):
    back = a.get("rejoined_step")
    return "uav %d at step %d, %s" % (a["uav_id"], a["step"], "back at %d" % back if back is not None else "not back")
gone = sum(1 for a in losses if a.get("rejoined_step") is None)
lost = "none" if not losses else "%d, %s (%s)" % (
    len(losses), "all back" if not gone else "%d not back" % gone, "; ".join(loss(a) for a in losses))
b = s.get("mean_border_covered_frac_from_1500")
b = "%.1f%%" % (100 * b) if b is not None else "n/a"
sep = s.get("min_sep_m")
print("%d steps in %.1f s (%.0f steps/s), %d UAVs, final cost %.4g, border covered %s (from 1500), "
      "min separation %s, lost: %s, dropped samples: %s" % (
      s["steps"], wall, s["steps"] / wall if wall else 0, s["uavs"], s["final_cost"], b,
      "%.1f m" % sep if sep is not None else "n/a", lost, sum(s.get("dropped_samples", {}).values())))
print("completed" if s.get("completed") else "incomplete")
PY
)
[ $quiet -eq 0 ] && cat "$out/logs/ground_station_0.log"
if [ "$(printf '%s\n' "$line" | tail -1)" != "completed" ]; then
  echo "run_swarm: FAILED: the run did not complete ($out)" >&2; exit 1
fi
if [ $plots -eq 1 ] && [ -f "$root/scripts/plot_run.py" ]; then
  /usr/bin/python3 "$root/scripts/plot_run.py" "$out" > "$out/logs/plots.log" 2>&1 &&
    { [ $quiet -eq 1 ] || echo "run_swarm: figures in $out/figures"; } ||
    echo "run_swarm: plotting failed (see $out/logs/plots.log)" >&2
fi
echo "run_swarm: results in $out"
echo "run_swarm: $(printf '%s\n' "$line" | head -1)"
