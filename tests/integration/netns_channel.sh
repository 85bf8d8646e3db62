#!/usr/bin/env bash
# The lab's shared channel checked against the textbook, without DDS: real packets from real
# namespaces through the lab's medium (build/bin/channel_medium, one process holding every
# node's NFQUEUE), sent by the lab's probe (build/bin/channel_probe) at Poisson times.
#   - 30 senders and one sink in one clique, 600-byte frames at 1 Mbit/s plus a 200 us
#     preamble (airtime T = 5 ms), a 500 us latency (the lab's a = 0.1), offered loads
#     G = 0.1, 0.25, 0.5, 1, 2 frames per airtime:
#       aloha delivers S within 0.03 of G e^(-2G) (pure ALOHA), at the rate G of the frames it
#       put on the air (the offered load as drawn);
#       csma delivers S within 0.05 of non-persistent CSMA (Kleinrock and Tobagi, 1975),
#       S = G e^(-aG) / (G (1 + 2a) + e^(-aG)), at the rate G of its attempts (each sensing
#       of the channel, rescheduled ones included, as the theory counts them);
#     Both from the medium's books over the steady seconds; every packet the sink received is one
#     the medium delivered (or let go when it stopped), to the packet;
#   - two senders out of each other's sensing range and a sink between them collide at the
#     sink under csma too (hidden terminals); in each other's range they do not;
#   - a free-running team over the lab with the channel (run_swarm.sh --netns --realtime): one
#     frame per peer state, the medium's books in the run and in network.csv (its channel
#     columns add up to the medium's totals), the delivered fraction within 0.03 of the software
#     channel's (lockstep, the same scenario, beacon_bytes the lab's datagram) for CSMA, and for
#     ALOHA with the peer states alone on the channel (carries: user_data); with Fast DDS's own
#     traffic on the air too (carries: all) ALOHA delivers less;
#   - bad input: an unknown mac, a rate of 0, a speed beyond the medium's resolution (the medium
#     and run_swarm.sh), a channel in free running without the lab: one line, exit 2.
source "$(dirname "$0")/lib.sh"
use_lab

SENDERS=30
T=0.005      # airtime: (572 + 28 bytes) * 8 / 1 Mbit/s + 200 us
A=0.1        # latency / airtime
SECONDS_=12  # of sending per point (the steady 10 s: 2000 airtimes)
PORT=7411

nl up $LAB --agents $((SENDERS + 1)) > "$WORK/up.log" 2>&1 || fail "netlab up: $(cat "$WORK/up.log")"
for i in $(seq 0 $SENDERS); do
  ip netns exec "wf$LAB-a$i" iptables-legacy -t mangle -A POSTROUTING -d "198.18.$LAB.0/24" -p udp \
    -j NFQUEUE --queue-num 1 || fail "no NFQUEUE rule in agent $i's namespace"
done
sink_addr="$(nl addr $LAB agent 0)"

# medium NAME MAC NODES... : starts the medium (its books under $WORK/NAME), waits until it holds
# every queue.
medium() {
  local name="$1" mac="$2"; shift 2
  local args=()
  for n in "$@"; do args+=(--node "$n"); done
  "$BIN/channel_medium" --mac "$mac" --rate-mbps 1 --preamble-us 200 --latency-us 500 \
    --backoff-us 25000 --range-m 100 --seed 7 "${args[@]}" --books-prefix "$WORK/$name." \
    > "$WORK/$name.log" 2>&1 &
  MEDIUM=$!
  PIDS+=($MEDIUM)
  for _ in $(seq 1 100); do grep -q '^channel_medium: queue' "$WORK/$name.log" && return 0; sleep 0.02; done
  fail "the medium $name did not start: $(cat "$WORK/$name.log")"
}
stop_medium() {
  kill -TERM "$MEDIUM"; wait "$MEDIUM" || fail "the medium exited with $?: $(tail -3 "$WORK/$1.log")"
  grep -q '^channel_medium: [0-9]* frames' "$WORK/$1.log" || fail "the medium $1 wrote no books"
}
# send NAME SECONDS RATE IDS...: each sender agent to the sink at RATE frames/s, then the medium
# stopped (what it still holds let go) and the sink: what the sink received must be what the
# medium delivered and let go, to the packet (its books are the network's, not a model's).
send() {
  local name="$1" secs="$2" rate="$3"; shift 3
  ip netns exec "wf$LAB-a0" "$BIN/channel_probe" sink --port $PORT --seconds 120 > "$WORK/$name.sink" 2>&1 &
  local sink=$!
  PIDS+=($sink)
  for _ in $(seq 1 100); do grep -q listening "$WORK/$name.sink" && break; sleep 0.02; done
  local senders=()
  for i in "$@"; do
    ip netns exec "wf$LAB-a$i" "$BIN/channel_probe" send --to "$sink_addr" --port $PORT --bytes 572 \
      --rate "$rate" --seconds "$secs" --seed "$((i * 1000 + ${#name}))" --id "$i" > "$WORK/$name.send$i" 2>&1 &
    senders+=($!)
    PIDS+=($!)
  done
  for p in "${senders[@]}"; do wait "$p" || fail "a sender of $name failed"; done
  stop_medium "$name"
  sleep 1  # what it let go last reached the sink's socket long before (in the verdict's own call)
  kill -TERM $sink; wait $sink || fail "the sink of $name failed"
  local got delivered released
  got="$(sed -n 's/^channel_probe: received \([0-9]*\)$/\1/p' "$WORK/$name.sink")"
  read -r delivered released <<< "$(sed -n 's/^channel_medium: .*(\([0-9]*\) delivered, .* \([0-9]*\) released at stop;[^)]*).*/\1 \2/p' "$WORK/$name.log")"
  [ -n "$got" ] && [ -n "$released" ] || fail "$name: no count: $(cat "$WORK/$name.sink" "$WORK/$name.log")"
  [ "$got" -eq $((delivered + released)) ] ||
    fail "$name: the sink received $got packets, the medium let $delivered + $released go"
}
# Sums a column of the medium's channel.csv over every node and the seconds [FROM, TO).
column_sum() {
  awk -F, -v c="$2" -v from="$3" -v to="$4" 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == c) k = i; next }
    $1 >= from && $1 < to { s += $k } END { print s + 0 }' "$WORK/$1.channel.csv"
}

clique=()
for i in $(seq 0 $SENDERS); do clique+=("wf$LAB-a$i=198.18.$LAB.$((128 + i))@0,0,0"); done
ids=($(seq 1 $SENDERS))
table="mac G_nominal G S_measured S_theory"
for mac in aloha csma; do
  for g in 0.1 0.25 0.5 1 2; do
    name="$mac-$g"
    medium "$name" $mac "${clique[@]}"
    rate="$(awk -v g=$g -v t=$T -v n=$SENDERS 'BEGIN { print g / t / n }')"
    send "$name" $SECONDS_ "$rate" "${ids[@]}"
    # The steady part: from the first second to the last but one of sending.
    attempts="$(column_sum "$name" attempts 1 $((SECONDS_ - 1)))"
    delivered="$(column_sum "$name" delivered 1 $((SECONDS_ - 1)))"
    read -r gatt s theory <<< "$(awk -v m=$mac -v n="$attempts" -v got="$delivered" -v t=$T -v d=$((SECONDS_ - 2)) -v a=$A 'BEGIN {
      g = n * t / d; s = got * t / d
      if (m == "aloha") th = g * exp(-2 * g); else th = g * exp(-a * g) / (g * (1 + 2 * a) + exp(-a * g))
      printf "%.3f %.4f %.4f", g, s, th }')"
    table="$table
$mac $g $gatt $s $theory"
    tol=0.03; [ $mac = csma ] && tol=0.05
    awk -v s="$s" -v th="$theory" -v tol=$tol 'BEGIN { exit !(s - th <= tol && th - s <= tol) }' ||
      fail "$mac at G = $g (attempts $gatt): delivered S = $s, the theory says $theory (within $tol): $(tail -1 "$WORK/$name.log")"
  done
done
ok "the lab's channel against the textbook (30 senders, one sink, T = 5 ms, a = 0.1):
$(column -t <<< "$table")"

# Hidden terminals: agents 1 and 2 at 160 m, the sink between them; the radio's range (and
# sensing) is 100 m. Each offers 0.15 frames per airtime (30 a second for 8 s).
for layout in hidden sensed; do
  x2=80; [ $layout = sensed ] && x2=20
  medium "$layout" csma "wf$LAB-a0=$sink_addr@0,0,0" "wf$LAB-a1=$(nl addr $LAB agent 1)@-80,0,0" \
    "wf$LAB-a2=$(nl addr $LAB agent 2)@$x2,0,0"
  send "$layout" 8 30 1 2
  eval "$(awk -F, -v l=$layout 'NR > 1 { d += $5; c += $6 } END { printf "%s_share=%.3f %s_collided=%d", l, c / (d + c), l, c }' "$WORK/$layout.channel_pairs.csv")"
done
# Out of each other's sensing range a frame collides when the other's starts within an airtime
# either side (1 - e^(-2 * 0.15) = 0.26 of them, as under ALOHA); in range only when it starts
# within the 0.1 T vulnerable period (about 0.03).
awk -v h="$hidden_share" -v s="$sensed_share" 'BEGIN { exit !(h > 0.15 && s < 0.1) }' ||
  fail "hidden terminals under csma: $hidden_share of the frames collided ($hidden_collided); in sensing range $sensed_share ($sensed_collided)"
ok "hidden terminals collide under csma: $hidden_share of the frames collided at the sink ($hidden_collided); in each other's sensing range $sensed_share ($sensed_collided)"

# A free-running team over the lab with the channel: 6 agents at --speed 2, at 0.5 Mbit/s,
# each state at its seeded offset in its step. The medium folds each peer state's five copies
# into one frame, follows the team's positions, and writes its books in the run; ALOHA loses
# what overlaps, CSMA defers instead. The software channel (lockstep) on the same scenario is
# the yardstick, its beacon_bytes the mean datagram the lab's medium put on the air for a peer
# state (a state carries its links: its size is the team's). With carries: all the lab's
# channel also carries Fast DDS's discovery and liveliness traffic, which the software channel
# does not model; with user_data the peer states alone, as in software. ALOHA's delivered share
# is a random draw on either side (the lab's agents step at phases of their own, the software
# channel's offsets are the seed's): over 300 steps its spread is 0.018 in the lab (seven runs,
# 0.601-0.652) and 0.013 in software (20 seeds), too wide to hold two single draws to 0.03. So
# the user_data run is 900 steps, and the software's yardstick for it the mean of four seeds.
nl down $LAB > /dev/null || fail "netlab down"
delivered_share() {
  /usr/bin/python3 -c 'import json, sys; s = json.load(open(sys.argv[1] + "/summary.json"))
print("%.3f" % (s["msgs_delivered"] / max(1, s["msgs_delivered"] + s["msgs_dropped"])))' "$1"
}
channel=(--set network.radio.channel.rate_mbps=0.5 --set network.radio.channel.beacon_bytes=252)
for run in aloha aloha_ud csma; do
  mac=${run%_ud}
  carries=all steps=300
  [ $run = aloha_ud ] && carries=user_data steps=900
  "$ROOT/scripts/run_swarm.sh" --netns --realtime --speed 2 --uavs 6 --steps $steps --domain $DOMAIN \
    --out "$WORK/run_$run" --no-plots --quiet --set network.radio.channel.mac=$mac "${channel[@]}" \
    --set network.radio.channel.carries=$carries > "$WORK/run_$run.log" 2>&1 ||
    { cat "$WORK/run_$run.log"; fail "the team over the lab's $mac channel ($carries) failed"; }
  books="$(tail -1 "$WORK/run_$run/logs/lab/channel_medium.log")"
  read -r frames data bytes copies delivered collided released off moves <<< "$(sed -n 's/^channel_medium: \([0-9]*\) frames (\([0-9]*\) of RTPS data, \([0-9]*\) bytes on average), \([0-9]*\) copies (\([0-9]*\) delivered, \([0-9]*\) collided,.* \([0-9]*\) released at stop;[^)]*), [0-9]* passed (\([0-9]*\) off the channel).*, \([0-9]*\) moves.*/\1 \2 \3 \4 \5 \6 \7 \8 \9/p' <<< "$books")"
  [ -n "$moves" ] || fail "$run: the medium wrote no books: $books"
  # Each of the 6 x steps peer states to its 5 peers is one frame (with carries: all the medium
  # also carries Fast DDS's heartbeats and acknacks, one per reader; with user_data they pass).
  awk -v c="$copies" -v d="$data" -v n=$((6 * steps)) \
    'BEGIN { exit !(18 * d >= 17 * n && 9 * d <= 10 * n && 18 * c >= 5 * 17 * n) }' ||
    fail "$run: the copies of a peer state were not one frame: $books"
  [ "$moves" -ge $((steps / 2)) ] || fail "$run: the medium heard $moves positions of $steps steps: $books"
  if [ $carries = user_data ]; then
    [ "$frames" -eq "$data" ] && [ "$off" -gt 0 ] || fail "$run: more than the peer states on the channel: $books"
    beacon=$bytes
  fi
  nodes=$(awk -F, 'NR > 1 { print $2 }' "$WORK/run_$run/channel.csv" | sort -u | wc -l)
  [ "$nodes" -eq 6 ] || fail "$run: channel.csv has $nodes agents of 6"
  # network.csv's channel columns: the peer states' copies, per pair and interval, add up to the
  # medium's running totals; with user_data (every copy a peer state's) to its own books, and
  # what passed it is what the bridge counted.
  /usr/bin/python3 - "$WORK/run_$run" $carries "$delivered" "$collided" "$released" <<'PYEOF' ||
import csv, sys
run, carries, delivered, collided, released = sys.argv[1], sys.argv[2], *map(int, sys.argv[3:])
net = list(csv.DictReader(open(run + "/network.csv")))
live = list(csv.DictReader(open(run + "/logs/lab/channel_live.csv")))
total = lambda rows, col: sum(float(r[col]) for r in rows)
for col in ("collided", "queue_dropped", "out_of_range"):
    assert total(net, col) == total(live, col), (col, total(net, col), total(live, col))
assert abs(total(net, "airtime_ms") - total(live, "airtime_ms")) < 1, "airtime"
assert "aloha" not in run or total(live, "collided") > 0, "no collision under aloha"
if carries == "user_data":
    assert (total(live, "collided"), total(live, "delivered")) == (collided, delivered), "live books"
    passed = total(net, "packets")
    assert delivered <= passed <= delivered + released, ("bridge", passed, delivered, released)
PYEOF
    fail "$run: network.csv's channel columns do not add up: $books"
  eval "lab_$run=$(delivered_share "$WORK/run_$run") books_$run='$books'"
done
for mac in aloha csma; do
  steps=300; [ $mac = aloha ] && steps=900
  "$ROOT/scripts/run_swarm.sh" --uavs 6 --steps $steps --domain $DOMAIN --out "$WORK/soft_$mac" --no-plots --quiet \
    --set network.radio.channel.mac=$mac "${channel[@]}" --set network.radio.channel.beacon_bytes="$beacon" \
    > "$WORK/soft_$mac.log" 2>&1 || { cat "$WORK/soft_$mac.log"; fail "lockstep with the $mac channel failed"; }
  eval "soft_$mac=$(delivered_share "$WORK/soft_$mac")"
done
# ALOHA's yardstick: lockstep's seed 1 and wildfire_sim's (the same bytes) seeds 2-4, averaged.
soft_aloha_seeds=$soft_aloha
for seed in 2 3 4; do
  "$BIN/wildfire_sim" --uavs 6 --steps 900 --seed $seed --out "$WORK/soft_aloha_$seed" --no-plots --quiet \
    --set network.radio.channel.mac=aloha "${channel[@]}" --set network.radio.channel.beacon_bytes="$beacon" ||
    fail "wildfire_sim with the aloha channel failed (seed $seed)"
  soft_aloha_seeds="$soft_aloha_seeds $(delivered_share "$WORK/soft_aloha_$seed")"
done
soft_aloha=$(awk -v x="$soft_aloha_seeds" 'BEGIN { n = split(x, a, " "); for (i = 1; i <= n; i++) s += a[i]; printf "%.3f", s / n }')
awk -v l="$lab_csma" -v s="$soft_csma" -v la="$lab_aloha" -v lu="$lab_aloha_ud" -v sa="$soft_aloha" \
  'function near(x, y) { return x - y <= 0.03 && y - x <= 0.03 }
   BEGIN { exit !(near(l, s) && near(lu, sa) && la < lu && lu < l - 0.2) }' ||
  fail "delivered in the lab: aloha $lab_aloha (the peer states alone: $lab_aloha_ud), csma $lab_csma; in software ($beacon-byte beacons): aloha $soft_aloha (seeds 1-4: $soft_aloha_seeds), csma $soft_csma"
pgrep -f "channel_medium.*$WORK" > /dev/null && fail "a medium outlived its run"
[ -z "$(ip netns list | grep "^wf$DOMAIN-")" ] || fail "the runs left their lab behind"
ok "a team over the lab's channel, delivered (software with $beacon-byte beacons): csma $lab_csma ($soft_csma), aloha with the peer states alone $lab_aloha_ud ($soft_aloha), with Fast DDS's traffic too $lab_aloha
  aloha, carries all: $books_aloha
  aloha, carries user_data: $books_aloha_ud
  csma: $books_csma"

# Free running with a channel and no lab, or too fast for the medium: one line, exit 2.
for bad in "" "--netns --speed 50"; do
  # shellcheck disable=SC2086
  msg="$("$ROOT/scripts/run_swarm.sh" --realtime $bad --uavs 2 --steps 10 --domain $DOMAIN --out "$WORK/bad" \
    --set network.radio.channel.mac=aloha "${channel[@]}" 2>&1)"; rc=$?
  [ $rc -eq 2 ] && [ "$(wc -l <<< "$msg")" -eq 1 ] && [ ! -e "$WORK/bad" ] || fail "run_swarm.sh --realtime $bad with a channel: rc $rc: $msg"
done

# Bad input.
for bad in "--mac tdma --rate-mbps 1" "--mac aloha --rate-mbps 0" "--mac aloha --rate-mbps 1000 --speed 100"; do
  # shellcheck disable=SC2086
  msg="$("$BIN/channel_medium" $bad --node "wf$LAB-a0=$sink_addr@0,0,0" --node "wf$LAB-a1=$(nl addr $LAB agent 1)@0,0,0" 2>&1)"; rc=$?
  [ $rc -eq 2 ] && [ "$(wc -l <<< "$msg")" -le 2 ] && grep -q '^channel_medium: ' <<< "$msg" ||
    fail "channel_medium $bad: rc $rc: $msg"
done
grep -q "unknown mac 'tdma'" <<< "$("$BIN/channel_medium" --mac tdma --rate-mbps 1 2>&1)" || fail "an unknown mac is not named"
ok "bad input: one line, exit 2"
