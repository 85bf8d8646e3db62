#!/usr/bin/env bash
# Delay and jitter on the lab's packets (network.delay_ms, network.jitter_ms):
#   - ping between two agent namespaces, each holding its egress 40 +- 10 ms
#     (uniform): each stage's draws have the mean (40 +- 3 ms) and spread (sd 5.8 ms)
#     of that jitter, no packet left its stage before its draw, and the real RTTs are
#     at least those of the draws (never below 60 ms, mean at least 70 ms) with a
#     spread of their own; how much later than its draw a busy machine lets a packet
#     go is the stage's books' "delay mean", printed, not bounded;
#   - lockstep over a lab that delays every packet (scope all) is slower and
#     still equals wildfire_sim byte for byte;
#   - bad input: jitter_ms above delay_ms, and a host without a way to delay
#     packets: one line, exit 2, no lab left behind.
source "$(dirname "$0")/lib.sh"
use_lab
no_lab() { [ -z "$(ip netns list | grep "^wf$LAB-")" ]; }

# Ping through the delay stages.
cat > "$WORK/delay.yaml" <<YAML
network:
  delay_ms: 40
  jitter_ms: 10
YAML
nl up $LAB --agents 2 --config "$WORK/delay.yaml" --books "$WORK/books" > "$WORK/up.log" 2>&1 || fail "netlab up: $(cat "$WORK/up.log")"
grep -q "delay 40.0 +- 10.0 ms" "$WORK/up.log" || fail "netlab up did not say the delay: $(cat "$WORK/up.log")"
nl exec $LAB agent 0 -- ping -c 60 -i 0.05 -q "$(nl addr $LAB agent 1)" > "$WORK/ping.txt" || fail "ping failed: $(cat "$WORK/ping.txt")"
read -r rmin mean mdev <<< "$(sed -n 's|^rtt [^=]*= \([0-9.]*\)/\([0-9.]*\)/[0-9.]*/\([0-9.]*\) ms.*|\1 \2 \3|p' "$WORK/ping.txt")"
[ -n "$mean" ] || fail "no RTT in: $(cat "$WORK/ping.txt")"
# Never faster than the stages allow (each way at least 40 - 10 ms), on average at least
# their mean (80 ms) less the sampling spread of 60 pings; slower is the machine's load.
awk -v m="$mean" -v lo="$rmin" 'BEGIN { exit !(lo >= 60 && m >= 70) }' || fail "RTT min $rmin ms, mean $mean ms: below what the stages hold"
# Two independent uniform jitters of +-10 ms spread the RTTs (sd 8.2 ms); a machine's
# latency only adds to that.
awk -v d="$mdev" 'BEGIN { exit !(d >= 4) }' || fail "RTT spread $mdev ms: the jitter did not act"
nl down $LAB > /dev/null || fail "netlab down"
books="$(cat "$WORK/books/delay_wf$LAB-a0.log")"
grep -q '^delay_stage: [0-9]* packets, delay mean' <<< "$books" || fail "agent 0's stage wrote no books: $books"
read -r pkts dmean smean ssd <<< "$(sed -n 's/^delay_stage: \([0-9]*\) packets, delay mean \([0-9.]*\) ms.*scheduled mean \([0-9.]*\) ms sd \([0-9.]*\) ms.*/\1 \2 \3 \4/p' <<< "$books")"
[ -n "$ssd" ] || fail "agent 0's stage's books say no schedule: $books"
[ "$pkts" -ge 60 ] || fail "agent 0's stage held $pkts packets, fewer than the 60 pings"
# Its draws: uniform in [30, 50] ms has mean 40 and sd 5.8 (60 or more of them).
awk -v m="$smean" -v s="$ssd" 'BEGIN { exit !(m >= 37 && m <= 43 && s >= 4 && s <= 7.5) }' ||
  fail "agent 0's stage drew delays of mean $smean ms, sd $ssd ms: not 40 +- 10 uniform"
awk -v d="$dmean" -v m="$smean" 'BEGIN { exit !(d >= m - 0.01) }' || fail "agent 0's stage let packets go early ($dmean < $smean ms)"
ok "ping through the delay stages: RTT min $rmin, mean $mean ms, mdev $mdev ms; agent 0's stage: $pkts packets, drawn $smean +- $ssd ms, held $dmean ms on average"
no_lab || fail "netlab down left namespaces"

# Lockstep over a delayed lab (every packet): slower, and still wildfire_sim's results.
cat > "$WORK/all.yaml" <<YAML
network:
  delay_ms: 20
  jitter_ms: 5
  scope: all
YAML
"$ROOT/scripts/run_swarm.sh" --netns --config "$WORK/all.yaml" --uavs 4 --steps 60 --domain $DOMAIN \
  --out "$WORK/ls" --no-plots --quiet > "$WORK/ls.log" 2>&1 || { cat "$WORK/ls.log"; fail "lockstep over the delayed lab failed"; }
"$BIN/wildfire_sim" --uavs 4 --steps 60 --out "$WORK/sim" --no-plots --quiet || fail "wildfire_sim failed"
for f in uavs.csv metrics.csv events.csv; do
  cmp -s "$WORK/ls/$f" "$WORK/sim/$f" || fail "$f of lockstep over the delayed lab differs from wildfire_sim"
done
rate=$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["steps_per_s"])' "$WORK/ls/summary.json")
awk -v r="$rate" 'BEGIN { exit !(r < 40) }' || fail "lockstep over a 20 ms lab stepped $rate steps/s: the delay did not act"
grep -q '^delay_stage: [0-9]* packets' "$WORK/ls/logs/lab/delay_wf$DOMAIN-fs.log" || fail "the fire server's stage wrote no books"
no_lab || fail "the delayed run left its lab behind"
ok "lockstep over a lab delaying every packet 20 +- 5 ms: $rate steps/s, equal to wildfire_sim"

# Bad input.
cat > "$WORK/bad.yaml" <<YAML
network:
  delay_ms: 10
  jitter_ms: 20
YAML
msg="$(nl up $LAB --agents 2 --config "$WORK/bad.yaml" 2>&1)"; rc=$?
[ $rc -eq 2 ] && grep -q "network.jitter_ms = 20.0: must not exceed network.delay_ms" <<< "$msg" ||
  fail "jitter above delay: rc $rc: $msg"
no_lab || fail "a refused lab was left behind"
msg="$("$ROOT/scripts/run_swarm.sh" --netns --config "$WORK/bad.yaml" --uavs 2 --steps 10 --domain $DOMAIN --out "$WORK/bad" 2>&1)"; rc=$?
[ $rc -eq 2 ] && grep -q "network.jitter_ms" <<< "$msg" || fail "run_swarm.sh, jitter above delay: rc $rc: $msg"
# A host with no way to delay packets: this kernel has no netem, and without iptables on the
# PATH no NFQUEUE either (the tools netlab.sh needs besides are there).
mkdir -p "$WORK/path"
for t in ip nft tc; do ln -s "$(command -v $t)" "$WORK/path/$t"; done
msg="$(PATH="$WORK/path:/usr/bin:/bin" bash "$ROOT/scripts/netlab.sh" up $LAB --agents 2 --config "$WORK/delay.yaml" 2>&1)"; rc=$?
if ip netns add "wfprobe$$" 2>/dev/null && { ip -n "wfprobe$$" link set lo up; ip netns exec "wfprobe$$" tc qdisc add dev lo root netem delay 1ms 2>/dev/null; }; then
  ip netns del "wfprobe$$"; echo "skipped the no-delay case: this kernel has netem"
else
  ip netns del "wfprobe$$" 2>/dev/null
  [ $rc -eq 2 ] && [ "$(wc -l <<< "$msg")" -eq 1 ] && grep -q "neither tc netem nor iptables NFQUEUE" <<< "$msg" ||
    fail "no way to delay: rc $rc: $msg"
  no_lab || fail "a lab that cannot delay was left behind"
  ok "no netem and no NFQUEUE: '$msg', exit 2"
fi
