#!/usr/bin/env bash
# What the lab's shared-channel medium (build/bin/channel_medium) costs and how far it keeps up:
# N nodes in one clique, each sending beacons to all the others (one datagram to each: the
# copies of one frame, as Fast DDS sends a peer state), at B beacons a second per node.
#
#   sudo scripts/bench_medium.sh [--seconds S] [--lab L] [--mac aloha|csma] [--rate-mbps R]
#                                [--bytes N] [--beacons "B ..."] N...
#                                (default: 10 s, lab 253, csma at 24 Mbit/s, 284 bytes,
#                                 B = "2 5 10", N = 30 100)
#
# No DDS and no agents: a lab of N nodes and N probes (build/bin/channel_probe, Poisson times);
# the receivers drop the datagrams at their INPUT (no socket, no ICMP). The medium runs at
# --speed 1. Prints, per point: the copies a second the probes sent, those the medium read and
# those the kernel dropped before it (its queue full, or its socket's buffer), the medium's CPU (share of one
# core, and per copy), how late it ran its events (mean, max), the frames it put on the air a
# second and the share of copies delivered. The every-step beacon (10 a second) of 100 UAVs is
# 99 000 copies a second.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${WILDFIRE_BIN:-$root/build/bin}"
seconds=10 lab=253 mac=csma rate=24 bytes=284 beacons="2 5 10" sizes=()
number() { [[ "$2" =~ ^[0-9]+(\.[0-9]+)?$ ]] || { echo "bench_medium: $1 '$2': a number" >&2; exit 2; }; }
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) number "$1" "${2:-}"; seconds="$2"; shift 2 ;;
    --lab) [[ "${2:-}" =~ ^[0-9]+$ && "$2" -le 255 ]] || { echo "bench_medium: --lab '${2:-}': in [0, 255]" >&2; exit 2; }; lab="$2"; shift 2 ;;
    --mac) [[ "${2:-}" =~ ^(aloha|csma)$ ]] || { echo "bench_medium: --mac '${2:-}': aloha or csma" >&2; exit 2; }; mac="$2"; shift 2 ;;
    --rate-mbps) number "$1" "${2:-}"; rate="$2"; shift 2 ;;
    --bytes) [[ "${2:-}" =~ ^[0-9]+$ && "$2" -ge 64 && "$2" -le 1400 ]] || { echo "bench_medium: --bytes '${2:-}': in [64, 1400]" >&2; exit 2; }; bytes="$2"; shift 2 ;;
    --beacons) for b in ${2:-}; do number "$1" "$b"; done; beacons="${2:-}"; shift 2 ;;
    -h|--help) sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) [[ "$1" =~ ^[0-9]+$ && "$1" -ge 2 && "$1" -le 120 ]] || { echo "bench_medium: '$1': a team size in [2, 120]" >&2; exit 2; }; sizes+=("$1"); shift ;;
  esac
done
[ ${#sizes[@]} -gt 0 ] || sizes=(30 100)
[ "$(id -u)" -eq 0 ] || { echo "bench_medium: needs root (the lab)" >&2; exit 2; }
for p in channel_medium channel_probe; do
  [ -x "$bin/$p" ] || { echo "bench_medium: no $bin/$p (build first)" >&2; exit 2; }
done
work="$(mktemp -d /tmp/wildfire_bench_medium.XXXXXX)"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2> /dev/null; done
  wait 2> /dev/null
  bash "$root/scripts/netlab.sh" down $lab > /dev/null 2>&1
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
port=7411
echo "channel_medium, $mac at $rate Mbit/s, $bytes-byte beacons, one clique, $seconds s a point (machine: $(nproc) cores)"
printf '%6s %8s %10s %10s %9s %9s %9s %10s %10s %9s %10s\n' nodes beacons sent/s copies/s kdrop/s cpu_core us/copy late_ms max_ms frames/s delivered
for n in "${sizes[@]}"; do
  bash "$root/scripts/netlab.sh" up $lab --agents "$n" > "$work/up.log" 2>&1 || { cat "$work/up.log" >&2; exit 1; }
  nodes=() addrs=()
  for i in $(seq 0 $((n - 1))); do
    a="$(bash "$root/scripts/netlab.sh" addr $lab agent "$i")"
    addrs+=("$a")
    nodes+=(--node "wf$lab-a$i=$a@$((i % 10)),$((i / 10)),0")
    ip netns exec "wf$lab-a$i" iptables-legacy -t mangle -A POSTROUTING -d "198.18.$lab.0/24" -p udp \
      -j NFQUEUE --queue-num 1 --queue-bypass || exit 1
    ip netns exec "wf$lab-a$i" iptables-legacy -A INPUT -p udp --dport $port -j DROP || exit 1
  done
  for b in $beacons; do
    "$bin/channel_medium" --mac "$mac" --rate-mbps "$rate" --preamble-us 20 --range-m 1000 \
      --min-frame-bytes "$bytes" --seed 1 "${nodes[@]}" \
      > "$work/medium.log" 2>&1 &
    medium=$!
    pids+=($medium)
    for _ in $(seq 1 250); do grep -q '^channel_medium: queue' "$work/medium.log" && break; sleep 0.02; done
    grep -q '^channel_medium: queue' "$work/medium.log" || { cat "$work/medium.log" >&2; exit 1; }
    senders=()
    t0=$(date +%s.%N)
    for i in $(seq 0 $((n - 1))); do
      to="$(printf '%s,' "${addrs[@]:0:$i}" "${addrs[@]:$((i + 1))}")"
      ip netns exec "wf$lab-a$i" "$bin/channel_probe" send --to "${to%,}" --port $port \
        --bytes $((bytes - 28)) --rate "$b" --seconds "$seconds" --seed "$((i + 1))" --id "$i" \
        > "$work/send$i.log" 2>&1 &
      senders+=($!)
      pids+=($!)
    done
    for p in "${senders[@]}"; do wait "$p"; done
    wall="$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')"
    cpu0="$(awk '{ print $14 + $15 }' /proc/$medium/stat)"
    # What the kernel dropped before the medium saw it: each namespace's queue 1 (queue full,
    # or the netlink socket's buffer), and what the probes sent.
    kdrop=0
    for i in $(seq 0 $((n - 1))); do
      d="$(ip netns exec "wf$lab-a$i" awk '$1 == 1 { print $6 + $7 }' /proc/net/netfilter/nfnetlink_queue)"
      kdrop=$((kdrop + ${d:-0}))
    done
    sent="$(cat "$work"/send*.log | awk -v n="$n" '/^channel_probe: sent/ { s += $3 } END { print s * (n - 1) }')"
    kill -TERM $medium; wait $medium
    line="$(grep '^channel_medium: [0-9]* frames' "$work/medium.log")"
    [ -n "$line" ] || { cat "$work/medium.log" >&2; exit 1; }
    /usr/bin/python3 - "$line" "$n" "$b" "$wall" "$cpu0" "$(getconf CLK_TCK)" "$sent" "$kdrop" <<'PY'
import re, sys
line, n, b, wall, ticks, hz = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5]), float(sys.argv[6])
sent, kdrop = float(sys.argv[7]), float(sys.argv[8])
g = lambda pat: float(re.search(pat, line).group(1))
frames, copies, delivered = g(r"^channel_medium: (\d+) frames"), g(r"(\d+) copies"), g(r"\((\d+) delivered")
print("%6d %8g %10.0f %10.0f %9.0f %9.2f %9.1f %10.3f %10.1f %9.0f %10.3f" % (
    n, b, sent / wall, copies / wall, kdrop / wall, ticks / hz / wall, g(r"([0-9.]+) us of CPU a copy"),
    g(r"late by ([0-9.]+) ms mean"), g(r"ms mean ([0-9.]+) ms max"), frames / wall,
    delivered / max(1.0, copies)))
PY
  done
  bash "$root/scripts/netlab.sh" down $lab > /dev/null 2>&1
done
