#!/usr/bin/env bash
# The network lab (run_swarm.sh --netns, scripts/netlab.sh), real packets between
# real namespaces:
#   - netlab.sh refuses a non-root user and a bad lab; up/cut/heal/down plumbing:
#     only 198.18.0.0/15 addresses, no default route, a cut drops real pings;
#   - a rate limit is an htb class on each agent's egress;
#   - free-running, 8 agents, network.loss 0.3 and delay_ms 50 between agents and a scheduled
#     partition {0..3 | 4..7} from 20 s to 40 s: every process in a namespace of
#     its own; the bridge delivers 0.70 +- 0.05 of the states between pairs never cut (its
#     own books, network.csv) and the agents heard what it delivered;
#     heard_components is 2 during the cut and 1 after the heal (each counted from when
#     the network confirmed it), and the cut pairs got less through;
#     partitions.csv has the cut and the heal, never early, in order (how late is the
#     machine's: it is printed); the neighbours' states are at least 50 ms (0.5 s
#     simulated at speed 10) old;
#   - lockstep with 10% loss on ALL the lab's packets (scope all) equals wildfire_sim;
#   - a run whose fire server is killed fails and leaves no namespace behind.
source "$(dirname "$0")/lib.sh"
use_lab

# Refusals.
if command -v setpriv > /dev/null; then
  msg="$(setpriv --reuid 65534 --regid 65534 --clear-groups bash "$ROOT/scripts/netlab.sh" status 2>&1)"; rc=$?
  [ $rc -eq 2 ] && grep -q "must run as root" <<< "$msg" || fail "netlab.sh as nobody: rc $rc: $msg"
fi
msg="$(nl up 300 --agents 2 2>&1)" && fail "lab 300 accepted"
grep -q "LAB = '300'" <<< "$msg" || fail "bad lab message: $msg"

# Plumbing.
nl up $LAB --agents 3 > /dev/null || fail "netlab up"
for ns in $(ip netns list | awk '{print $1}' | grep "^wf$LAB-"); do
  for a in $(ip -n "$ns" -4 -o addr show | awk '{print $4}'); do
    [[ "$a" == 198.18.* || "$a" == 198.19.* || "$a" == 127.0.0.1/8 ]] || fail "address $a in $ns: outside 198.18.0.0/15"
  done
  ip -n "$ns" route show default | grep -q . && fail "$ns has a default route"
done
a1=$(nl addr $LAB agent 1)
nl exec $LAB agent 0 -- ping -c 1 -W 1 "$a1" > /dev/null || fail "agent 0 cannot reach agent 1"
nl cut $LAB '0;1,2'
nl exec $LAB agent 0 -- ping -c 1 -W 1 "$a1" > /dev/null && fail "the cut let a ping through"
nl exec $LAB agent 0 -- ping -c 1 -W 1 "$(nl addr $LAB fs)" > /dev/null || fail "the cut cut the fire server off"
nl heal $LAB
nl exec $LAB agent 0 -- ping -c 1 -W 1 "$a1" > /dev/null || fail "the heal did not heal"
nl down $LAB
[ -z "$(ip netns list | grep "^wf$LAB-")" ] || fail "down left namespaces"
printf 'network:\n  rate_kbit: 500\n' > "$WORK/rate.yaml"
nl up $LAB --agents 2 --config "$WORK/rate.yaml" > /dev/null || fail "netlab up with a rate"
ip netns exec "wf$LAB-a1" tc class show dev eth0 | grep -q "rate 500Kbit" || fail "no 500 kbit class: $(ip netns exec "wf$LAB-a1" tc class show dev eth0)"
nl down $LAB
ok "netlab.sh: refusals, 198.18.0.0/15 only, no default route, cut and heal of real packets, down"

# Free-running over the lab: loss and a partition.
cat > "$WORK/lab.yaml" <<'YAML'
team: {uavs: 8}
network:
  loss: 0.3
  delay_ms: 50
  partitions:
    - {from_s: 20, until_s: 40, groups: [[0, 1, 2, 3], [4, 5, 6, 7]]}
YAML
out="$WORK/rt"
"$ROOT/scripts/run_swarm.sh" --netns --realtime --config "$WORK/lab.yaml" --steps 700 --domain $DOMAIN --out "$out" \
  --no-plots --quiet > "$WORK/rt.log" 2>&1 &
PIDS+=($!); swarm=$!
wait_rows "$out" 50 60 || fail "the lab run did not start"
netns_of() { readlink "/proc/$1/ns/net"; }
mine="$(netns_of $$)"
seen=()
while read -r role id pid; do
  ns="$(netns_of "$pid")" || fail "$role $id (pid $pid) is gone"
  [ "$ns" != "$mine" ] || fail "$role $id runs in the host's network namespace"
  seen+=("$ns")
done < "$out/processes.txt"
[ "$(printf '%s\n' "${seen[@]}" | sort -u | wc -l)" -eq 10 ] || fail "10 processes, not 10 namespaces: ${seen[*]}"
wait $swarm || { cat "$WORK/rt.log"; fail "the lab run failed"; }
[ -z "$(ip netns list | grep "^wf$DOMAIN-")" ] || fail "the run left its lab behind"
/usr/bin/python3 - "$out" <<'PY' || fail "lab results"
import csv, sys
run = sys.argv[1]
rows = list(csv.DictReader(open(run + "/metrics.csv")))
hc = lambda k: int(rows[k]["heard_components"])
p = list(csv.DictReader(open(run + "/partitions.csv")))
assert [x["action"] for x in p] == ["cut", "heal"], p
# Never early, and in order: in effect at or after 20 s and 40 s (simulated), the cut before
# the heal fired. How late (the scheduler's latency on this machine) is printed, not bounded.
dt = 0.1
assert all(int(x["in_effect_step"]) * dt >= t - 1e-9 for x, t in zip(p, (20, 40))), p
cut, heal = int(p[0]["in_effect_step"]), int(p[1]["in_effect_step"])
heal_fired = int(p[1]["step"])
assert cut < heal_fired <= heal, p
print("ok: the cut in effect %.2f s late, the heal %.2f s late (simulated)" % (cut * dt - 20, heal * dt - 40))
# Apart from max_age_s (1 s, 10 steps) after the cut until the heal; one again after the
# heal (the first states across arrive at once). Counted from the station's row when nft
# confirmed, which lags the agents' clocks by what the machine makes it: a margin of 40
# steps (0.4 s of wall time at speed 10) beyond max_age_s for that.
assert all(hc(k) == 1 for k in range(50, 195)), "apart before the cut"
assert cut + 40 < heal_fired, ("the cut took effect too late to be seen", cut, heal_fired)
assert all(hc(k) == 2 for k in range(cut + 40, heal_fired)), [(k, hc(k)) for k in range(cut, heal, 5)]
assert all(hc(k) == 1 for k in range(heal + 40, 700)), [(k, hc(k)) for k in range(heal, 700, 5)]
group = lambda i: int(i) // 4
# Delivery as the network's own books count it (network.csv, the bridge's counters of peer
# states per pair): the lab's loss, whatever the machine's load does to the station's sample of
# what was sent (links.csv's sent_in_range).
net = list(csv.DictReader(open(run + "/network.csv")))
same = [r for r in net if group(r["src"]) == group(r["dst"])]
cross = [r for r in net if group(r["src"]) != group(r["dst"])]
ratio = lambda rs: 1 - sum(int(r["dropped"]) for r in rs) / max(1, sum(int(r["packets"]) for r in rs))
assert sum(int(r["packets"]) for r in same) > 3000, "too few states"
assert abs(ratio(same) - 0.70) <= 0.05, ("delivery at loss 0.3", ratio(same))
assert ratio(cross) < ratio(same) - 0.1, ("the cut pairs heard as much", ratio(cross), ratio(same))
# What the agents heard is what the network delivered (within 3%: states in flight at the end).
delivered = sum(int(r["packets"]) - int(r["dropped"]) for r in net)
heard_all = sum(int(r["heard"]) for r in csv.DictReader(open(run + "/links.csv")))
assert abs(heard_all - delivered) <= 0.03 * delivered, ("heard against delivered", heard_all, delivered)
# One meaning for the message counts in every mode: of the states due within range, heard or
# not; the network's loss and the cut are in msgs_dropped (as the seeded model's are in lockstep).
import json
s = json.load(open(run + "/summary.json"))
links = list(csv.DictReader(open(run + "/links.csv")))
dropped_frac = s["msgs_dropped"] / max(1, s["msgs_delivered"] + s["msgs_dropped"])
linked = sum(int(r["heard"]) for r in links) / max(1, sum(int(r["sent_in_range"]) for r in links))
assert abs(dropped_frac - (1 - linked)) <= 0.03, ("msgs_dropped against links.csv", dropped_frac, linked)
assert dropped_frac >= 0.3 - 0.05, ("the network's losses are not in msgs_dropped", dropped_frac)
print("ok: msgs_dropped %.3f of the states due within range (links.csv: %.3f)" % (dropped_frac, 1 - linked))
ages = [float(rows[k]["neighbor_age_mean_s"]) for k in list(range(60, 190)) + list(range(heal + 40, 700))]
mean_age = sum(ages) / len(ages)
# At least the delay (the network holds each packet 50 ms: 0.5 s simulated); how much more
# is the machine's latency, and states older than max_age_s are not neighbours at all.
assert 0.5 <= mean_age <= 1.0, ("the 50 ms delay is 0.5 s simulated", mean_age)
print("ok: mean neighbour age %.3f s (simulated)" % mean_age)
print("ok: delivery %.3f within groups, %.3f across (the bridge's books); agents heard %d of %d delivered; cut at %s s, healed at %s s" %
      (ratio(same), ratio(cross), heard_all, delivered, p[0]["t_s"], p[1]["t_s"]))
PY
ok "free-running over the lab: own namespaces, loss 0.3 -> 0.70 delivered, the partition cut and healed on time"

# Lockstep with 10% loss on every packet of the lab equals the in-process world.
printf 'network:\n  loss: 0.1\n  scope: all\n' > "$WORK/all.yaml"
"$ROOT/scripts/run_swarm.sh" --netns --config "$WORK/all.yaml" --uavs 4 --steps 300 --domain $DOMAIN --out "$WORK/ls" \
  --no-plots --quiet > "$WORK/ls.log" 2>&1 || { cat "$WORK/ls.log"; fail "lockstep over the lab failed"; }
"$BIN/wildfire_sim" --config "$WORK/all.yaml" --uavs 4 --steps 300 --out "$WORK/sim" --quiet > /dev/null 2>&1 ||
  fail "wildfire_sim failed"
for f in uavs.csv metrics.csv events.csv fire/300.npy; do
  cmp "$WORK/ls/$f" "$WORK/sim/$f" || fail "$f over the lab (10% loss, scope all) differs from wildfire_sim"
done
ok "lockstep over the lab with 10% loss on all packets equals wildfire_sim"

# A failed run leaves nothing behind.
"$ROOT/scripts/run_swarm.sh" --netns --uavs 3 --steps 100000 --domain $DOMAIN --out "$WORK/kill" --no-plots --quiet \
  > "$WORK/kill.log" 2>&1 &
PIDS+=($!); swarm=$!
wait_rows "$WORK/kill" 20 60 || fail "the run to kill did not start"
kill -KILL "$(awk '$1 == "fire_server" {print $3}' "$WORK/kill/processes.txt")"
wait $swarm && fail "run_swarm.sh succeeded without its fire server"
[ -z "$(ip netns list | grep "^wf$DOMAIN-")" ] || fail "a failed run left namespaces: $(ip netns list | grep "^wf$DOMAIN-")"
ok "a run whose fire server died removed its lab"
