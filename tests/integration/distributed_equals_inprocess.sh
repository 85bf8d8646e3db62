#!/usr/bin/env bash
# distributed == in-process: 4 agent processes over Fast DDS and wildfire_sim,
# same scenario and seed, give identical uavs.csv and metrics.csv, lossless and lossy.
source "$(dirname "$0")/lib.sh"
# both NAME STEPS "FILES" ARGS...: 4 UAVs for STEPS steps with ARGS, distributed (run_swarm.sh,
# into dds_NAME) and in process (wildfire_sim, into sim_NAME); each of FILES the same bytes.
both() {
  local name=$1 steps=$2 files=$3
  shift 3
  "$ROOT/scripts/run_swarm.sh" --uavs 4 --steps "$steps" "$@" --domain $DOMAIN --out "$WORK/dds_$name" \
    --no-plots --quiet > "$WORK/swarm_$name.log" 2>&1 || { cat "$WORK/swarm_$name.log"; fail "run_swarm.sh failed ($name)"; }
  "$BIN/wildfire_sim" --uavs 4 --steps "$steps" "$@" --out "$WORK/sim_$name" --no-plots --quiet ||
    fail "wildfire_sim failed ($name)"
  local f
  for f in $files; do
    cmp "$WORK/sim_$name/$f" "$WORK/dds_$name/$f" ||
      { diff "$WORK/sim_$name/$f" "$WORK/dds_$name/$f" 2>/dev/null | head -5; fail "$f differs ($name)"; }
  done
}
for loss in 0 0.2; do
  both "$loss" 250 "uavs.csv metrics.csv fire/250.npy" --loss $loss
  [ "$(rows "$WORK/dds_$loss")" -eq 251 ] || fail "distributed run wrote $(rows "$WORK/dds_$loss") rows, expected 251"
  [ "$(wc -l < "$WORK/dds_$loss/processes.txt")" -eq 6 ] || fail "processes.txt should list 6 processes"
  grep -qE '^uav_agent 3 [0-9]+$' "$WORK/dds_$loss/processes.txt" || fail "processes.txt format"
  ok "loss $loss: identical uavs.csv, metrics.csv and fire snapshot"
done
dropped=$(awk -F, 'NR>1{s+=$16} END{print s}' "$WORK/dds_0.2/metrics.csv")
[ "$dropped" -gt 0 ] || fail "the lossy run dropped no message"
# Each baseline controller (control.kind) too: the same messages, the same bytes. 600 steps:
# the team is airborne and the border follower has met the fire.
for kind in lawnmower border; do
  both "$kind" 600 "uavs.csv metrics.csv" --set control.kind=$kind
  # Steps 0-250 of the paper's run (lossless) are in sim_0: the baseline must not fly them alike.
  cmp -s <(head -n 1005 "$WORK/sim_$kind/uavs.csv") "$WORK/sim_0/uavs.csv" && fail "control.kind $kind flew as the paper's controller"
  ok "control.kind $kind: identical uavs.csv and metrics.csv"
done
# A harder fire (docs/model.md 2.5): a second ignition at 10 s, a wind change at 5 s, a
# firebreak; the fire server runs it, the cameras see it: the same bytes.
hard=(--set 'fire.ignitions=[{x_m: 450, y_m: 450}, {x_m: 560, y_m: 560, t_s: 10}]'
      --set 'fire.wind_schedule=[{t_s: 5, speed_mean: 8, dir_mean_rad: 1.57}]'
      --set 'fire.breaks=[{x0_m: 400, y0_m: 480, x1_m: 600, y1_m: 480, width_m: 6}]')
both hard 300 "uavs.csv metrics.csv fire/300.npy" "${hard[@]}"
# What the team saw of it (summary.json, from the station's own view in the distributed run).
/usr/bin/python3 - "$WORK/sim_hard/summary.json" "$WORK/dds_hard/summary.json" <<'PY' || fail "the summaries' fire figures differ (a harder fire)"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
keys = ("fire_cells_ever", "fire_cells_never_covered", "ignitions_seen_s", "all_ignitions_seen_s",
        "msgs_delivered_per_uav_s")
diff = {k: (a.get(k), b.get(k)) for k in keys if a.get(k) != b.get(k)}
assert not diff and a["fire_cells_ever"] > 0 and len(a["ignitions_seen_s"]) == 2, diff or a
PY
ok "a harder fire (two ignitions, a wind change, a firebreak): identical uavs.csv, metrics.csv, fire and the summaries' fire figures"
# The software radio (docs/model.md 6): the distance radio and a partition, applied by the
# lockstep clock as by wildfire_sim: the same bytes, and the radio did drop states.
soft=(--set network.radio.model=distance --set network.loss=0.05 --set network.radio.loss_at_range=0.8
      --set 'network.partitions=[{from_s: 5, until_s: 20, groups: [[0, 1], [2, 3]]}]')
both soft 250 "uavs.csv metrics.csv" "${soft[@]}"
# During the cut (steps 50-199) no state crosses it: 0 and 1 hear at most each other.
cut_heard=$(awk -F, 'NR>1 && $1>=51 && $1<=199 && $10>1' "$WORK/sim_soft/uavs.csv" | wc -l)
[ "$cut_heard" -eq 0 ] || fail "$cut_heard UAV rows heard more than their side of the cut"
soft_dropped=$(awk -F, 'NR>1{s+=$16} END{print s}' "$WORK/sim_soft/metrics.csv")
[ "$soft_dropped" -gt 0 ] || fail "the distance radio dropped no state"
ok "the software radio (distance, a partition): identical uavs.csv and metrics.csv, $soft_dropped states dropped"
# Limited flight time: 3 flying, 1 spare, a battery that lasts one sortie, over a lossy link
# (the spare's take-off rule hears the pads through it).
bat=(--loss 0.2 --set battery.enabled=true --set battery.capacity_wh=5.6 --set battery.spares=1)
for kind in paper lawnmower; do
  both "bat_$kind" 1000 "uavs.csv metrics.csv battery.csv" "${bat[@]}" --set control.kind=$kind
  /usr/bin/python3 - "$WORK/sim_bat_$kind/summary.json" "$WORK/dds_bat_$kind/summary.json" <<'PY' ||
import json, sys
a, b = (json.load(open(p))["battery"] for p in sys.argv[1:])
assert a == b, (a, b)
assert a["returns"] >= 3 and any(x["uav_id"] == 3 for x in a["away"]), a
PY
    fail "the summaries' battery figures differ, or no spare flew ($kind)"
done
[ ! -e "$WORK/sim_0/battery.csv" ] || fail "a run without the battery wrote battery.csv"
ok "the battery (3 flying, 1 spare, lossy; paper and lawnmower): identical uavs.csv, metrics.csv, battery.csv and the summaries' battery figures"
# The shared channel in software (docs/model.md 6.1): each state one transmission at a seeded
# offset within its step, 1000 bytes at 0.5 Mbit/s (16 ms: G = 0.64 for 4 UAVs); the clock's
# channel and wildfire_sim's decide alike. CSMA senses only within 20 m, so the UAVs further
# apart are hidden from each other and still collide. Free running refuses the channel (none
# there yet).
for mac in aloha csma; do
  ch=(--set network.radio.channel.mac=$mac --set network.radio.channel.rate_mbps=0.5
      --set network.radio.channel.beacon_bytes=1000 --set network.radio.channel.sense_range_m=20)
  both "$mac" 250 "uavs.csv metrics.csv" "${ch[@]}"
  lost=$(awk -F, 'NR>1{s+=$16} END{print s}' "$WORK/sim_$mac/metrics.csv")
  [ "$lost" -gt 0 ] || fail "the channel ($mac) lost no state"
  eval "lost_$mac=$lost"
done
# A beacon every 0.5 s (comm.beacon_period_s): only every 5th step's states go out, each agent
# flies on its neighbours' newest states heard within comm.max_age_s; lossy, then on the CSMA
# channel. The same bytes, a fifth of the deliveries of every step, and another flight.
both beacon 250 "uavs.csv metrics.csv" --loss 0.2 --set comm.beacon_period_s=0.5
both beacon_csma 250 "uavs.csv metrics.csv" --set network.radio.channel.mac=csma \
  --set network.radio.channel.rate_mbps=0.5 --set network.radio.channel.beacon_bytes=1000 \
  --set comm.beacon_period_s=0.5
sum15() { awk -F, 'NR>1{s+=$15} END{print s}' "$1/metrics.csv"; }
every=$(sum15 "$WORK/sim_0.2") beacon=$(sum15 "$WORK/sim_beacon")
[ $((5 * beacon)) -ge $((every * 8 / 10)) ] && [ $((5 * beacon)) -le $((every * 12 / 10)) ] ||
  fail "a 0.5 s beacon delivered $beacon states, every step $every: not a fifth"
cmp -s "$WORK/sim_0.2/uavs.csv" "$WORK/sim_beacon/uavs.csv" && fail "the beacon period changed no flight"
ok "comm.beacon_period_s 0.5 (lossy; csma): identical uavs.csv and metrics.csv, $beacon states delivered against $every every step"
msg="$("$ROOT/scripts/run_swarm.sh" --realtime --uavs 2 --steps 10 --set network.radio.channel.mac=csma --domain $DOMAIN --out "$WORK/ch_fr" 2>&1)"; rc=$?
[ $rc -eq 2 ] && [ "$(wc -l <<< "$msg")" -eq 1 ] && grep -q "network.radio.channel.mac = csma" <<< "$msg" && [ ! -e "$WORK/ch_fr" ] ||
  fail "free running with the channel: rc $rc: $msg"
ok "the shared channel (aloha, csma): identical uavs.csv and metrics.csv, $lost_aloha and $lost_csma states lost; free running refuses it"
