#!/usr/bin/env bash
# The network lab: every process of a run in a network namespace of its own, on
# an isolated bridge, with real packet-level impairments.
#
#   scripts/netlab.sh up LAB --agents N [--config FILE | --scenario JSON] [--books DIR]
#                                                         namespaces, links, rules (DIR: the
#                                                         delay stages' logs and books)
#   scripts/netlab.sh cut [--print] LAB 'A,B,..;C,D,..'   a partition: no packet between the groups
#   scripts/netlab.sh heal [--print] LAB                  every partition healed
#                                                         (--print: the nft statement, to fire later)
#   scripts/netlab.sh exec LAB ROLE [ID] -- CMD...         run CMD in a node's namespace
#   scripts/netlab.sh addr LAB ROLE [ID]                   the node's address
#   scripts/netlab.sh status [LAB]                         what exists
#   scripts/netlab.sh down LAB | --all                     remove it (all labs: --all)
#
# LAB is a number in [0, 255] (run_swarm.sh --netns uses the DDS domain). ROLE is
# fs (fire server), gs (ground station), agent (with its UAV id) or watch: a
# clean node for an observer (a DDS tool watching a run started with
# --discovery simple: scripts/netlab.sh exec LAB watch -- CMD).
#
# Addresses (a shared machine: all traffic stays on it; the plan is written once,
# in scripts/wildfire/lab.py). Only 198.18.0.0/15, the
# range reserved for benchmarking (RFC 2544): lab L is 198.18.L.0/24, the fire
# server .1, the ground station .2, the watcher .3, agent i .(128 + i) (so at most
# 127 agents).
# The bridge lives in a namespace of its own (wf<L>-br) with no uplink: no
# interface of the host's namespace is touched, there is no default route and no
# NAT; each node has its address on eth0, loopback, and a multicast route onto
# the bridge (secured runs discover peers by multicast), nothing else.
#
# Impairments, from the scenario's network: section (strict, like the rest):
#   loss       each packet dropped with this probability (nftables numgen, once per
#              packet: between agents on the bridge, by pair and in steps of 0.005,
#              so that the distance radio can change it; other packets on the
#              sender's egress, in steps of 0.001)
#   radio      model distance: the loss of a pair from the UAVs' distance, and all
#              of it beyond the range (scripts/lab_control.py, which run_swarm.sh
#              starts in every lab run: it also writes the network's books)
#   rate_kbit  the sender's egress rate (htb class for the impaired traffic)
#   delay_ms, jitter_ms
#              every packet in scope held on the sender's egress for delay_ms
#              plus a uniform jitter in [-jitter_ms, +jitter_ms] (jitter_ms <=
#              delay_ms), in order per destination (no link reorders). With tc netem (detected),
#              netem on the impaired class; without it (this machine's kernel),
#              iptables-legacy's NFQUEUE target and a delay stage per node
#              (build/bin/delay_stage, netlab/delay_stage.cc), started before its
#              rule and stopped by down, which leaves its books in DIR. Neither:
#              up fails with one line, exit 2, no lab left behind
#   scope      agents (default): only packets between agents are impaired; the
#              fire server (the UAVs' own cameras) and the ground station (the
#              experimenter's log) are instrumentation and stay clean.
#              all: every packet of the lab (a robustness test of the protocol).
#   partitions [{from_s, until_s, groups: [[ids], [ids]]}]: cut and healed on time
#              by run_swarm.sh (this script's cut and heal).
# Every namespace of lab L is named wf<L>-*; down removes them, and with them
# every link, address, rule and qdisc this script made.
set -uo pipefail
die() { echo "netlab: $*" >&2; exit 2; }

[ "$(id -u)" -eq 0 ] || die "must run as root (network namespaces, nftables, tc); try: sudo $0 $*"
for t in ip nft tc; do
  command -v "$t" > /dev/null || die "'$t' is missing (scripts/setup.sh installs iproute2 and nftables)"
done

lab_ok() { [[ "$1" =~ ^[0-9]+$ ]] && [ "$1" -le 255 ] || die "LAB = '$1': must be a number in [0, 255]"; }
# The plan of names and addresses is written once, in scripts/wildfire/lab.py: its constants.
lab_py=(/usr/bin/python3 "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/wildfire/lab.py")
eval "$("${lab_py[@]}" shell)" || die "scripts/wildfire/lab.py shell failed"
host() { echo "$LAB_PREFIX.$1.$2"; }  # lab host
agent_addr() { host "$1" $((LAB_AGENT_BASE + $2)); }  # lab id
ns_of() {  # lab role [id]
  case "$2" in
    fs) echo "wf$1-fs" ;;
    gs) echo "wf$1-gs" ;;
    agent) echo "wf$1-a$3" ;;
    watch) echo "wf$1-w" ;;
    *) die "role '$2': must be fs, gs, agent or watch" ;;
  esac
}
addr_of() {  # lab role [id]
  case "$2" in
    fs) host "$1" $LAB_FS ;;
    gs) host "$1" $LAB_GS ;;
    watch) host "$1" $LAB_WATCH ;;
    agent)
      [[ "${3:-}" =~ ^[0-9]+$ ]] && [ "$3" -lt $LAB_MAX_AGENTS ] || die "agent id '${3:-}': must be in [0, $((LAB_MAX_AGENTS - 1))]"
      agent_addr "$1" "$3" ;;
    *) die "role '$2': must be fs, gs, agent or watch" ;;
  esac
}
namespaces() { ip netns list 2>/dev/null | awk '{print $1}' | grep -E "^wf$1-" ; }
# The lab's MTU: jumbo frames, so that a datagram of up to 8900 bytes is one frame (Fast DDS
# sizes its datagrams by the interface's MTU, dds_node.cc). With 1500, a state sample of 60
# agents (a state carries its links) needs RTPS fragments, which Fast DDS 2.9.1 failed to send
# for the agents' telemetry ("Cannot add RTPS submesage ... Buffer too small").
LAB_MTU=9000
# A node's MAC, fixed by its address (locally administered: 02:00 and the address's 4 bytes).
mac_of() { local IFS=.; set -- $1; printf '02:00:%02x:%02x:%02x:%02x' "$1" "$2" "$3" "$4"; }
# Every address a node of lab L may have (the fire server, the station, the watcher, each agent
# id), as `ip -batch` lines making each one's neighbour entry permanent, but `own`'s.
# No subshell a line (mac_of's form, inline): with two a line, 34 nodes took 24 s of forks to
# add their 130 entries each (a lab of 31 agents came up in 31 s, where it had taken 7).
neighbours() {  # lab own
  local h i p
  IFS=. read -ra p <<< "$LAB_PREFIX"
  for h in $LAB_FS $LAB_GS $LAB_WATCH $(for ((i = 0; i < LAB_MAX_AGENTS; ++i)); do echo $((LAB_AGENT_BASE + i)); done); do
    [ "$LAB_PREFIX.$1.$h" = "$2" ] ||
      printf 'neigh replace %s.%s.%s lladdr 02:00:%02x:%02x:%02x:%02x dev eth0 nud permanent\n' \
        "$LAB_PREFIX" "$1" "$h" "${p[0]}" "${p[1]}" "$1" "$h"
  done
}

# Adds a node: namespace, veth into the bridge, address, loopback, multicast route.
add_node() {  # lab role id
  local lab="$1" ns addr port
  ns="$(ns_of "$1" "$2" "$3")" addr="$(addr_of "$1" "$2" "$3")"
  port="${ns#wf$lab-}"
  ip netns add "$ns" || return 1
  ip -n "$ns" link add eth0 address "$(mac_of "$addr")" mtu $LAB_MTU type veth peer name "$port" netns "wf$lab-br" mtu $LAB_MTU || return 1
  ip -n "$ns" addr add "$addr/24" dev eth0 || return 1
  # Neighbours known, not learnt: the kernel keeps one ARP table for all namespaces, its
  # entries learnt by ARP capped at gc_thresh3 (1024 here) together; a lab of N nodes learns
  # N x (N - 1). Past 1024 (33 nodes: 30 agents and the rest) the kernel refuses new entries
  # ("neighbor table overflow") and the packets to those neighbours fail at once with ENOBUFS
  # (UdpSndbufErrors): at 60 agents the station lost 25 agents' telemetry, and the agents 45%
  # of the states due. Permanent entries do not count against the cap.
  neighbours "$lab" "$addr" | ip -n "$ns" -batch - || return 1
  ip -n "$ns" link set lo up || return 1
  ip -n "$ns" link set eth0 up || return 1
  ip -n "$ns" route add 224.0.0.0/4 dev eth0 || return 1
  ip -n "wf$lab-br" link set "$port" master br0 up || return 1
  # The node's own table: its egress impairments (empty until set), and RTPS
  # accepted only from the lab (a mitigation: Fast DDS 2.9.1 parses packets from
  # anyone before authentication; docs/security.md).
  ip netns exec "$ns" nft -f - <<EOF || return 1
table inet wildfire {
  chain out {
    type filter hook output priority 0; policy accept;
  }
  chain in {
    type filter hook input priority 0; policy accept;
    iifname != "lo" meta l4proto udp ip saddr != $LAB_NET counter drop
    iifname != "lo" meta nfproto ipv6 counter drop
  }
}
EOF
}

# How this kernel delays packets: netem, the NFQUEUE stage, or none (probed in
# a scratch namespace, once).
delay_method() {
  local probe="wfprobe$$" m=none
  ip netns add "$probe" 2> /dev/null || { echo none; return; }
  ip -n "$probe" link set lo up
  if ip netns exec "$probe" tc qdisc add dev lo root netem delay 1ms > /dev/null 2>&1; then m=netem
  elif command -v iptables-legacy > /dev/null &&
       ip netns exec "$probe" iptables-legacy -t mangle -A POSTROUTING -d "$LAB_NET" -j NFQUEUE --queue-num 0 > /dev/null 2>&1; then m=nfqueue
  fi
  ip netns del "$probe"
  echo "$m"
}
stage_bin="${WILDFIRE_BIN:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/build/bin}/delay_stage"

# Delays a node's egress to `dst` by the NFQUEUE stage: the stage first (it
# must hold the queue before a packet is sent to it), then the rule.
delay_stage_on() {  # ns dst delay_ms jitter_ms books_dir seed
  local ns="$1" log="$5/delay_$1.log"
  mkdir -p "$5" || return 1
  ip netns exec "$ns" "$stage_bin" --queue 0 --delay-ms "$3" --jitter-ms "$4" --seed "$6" \
    --books "$5/delay_$1.csv" > "$log" 2>&1 &
  for _ in $(seq 1 100); do grep -q '^delay_stage: queue' "$log" 2>/dev/null && break; sleep 0.02; done
  grep -q '^delay_stage: queue' "$log" || { cat "$log" >&2; return 1; }
  ip netns exec "$ns" iptables-legacy -t mangle -A POSTROUTING -d "$2" -j NFQUEUE --queue-num 0
}

per_mille() { awk -v l="$1" 'BEGIN { printf "%d", l * 1000 + 0.5 }'; }

# Impairs a node's egress to `dst` (a prefix or address set): loss (to loss_dst,
# '-' for none: packets between agents lose on the bridge), rate, delay.
impair() {  # ns dst loss_dst loss rate_kbit [delay_ms jitter_ms method books seed]
  local ns="$1" dst="$2" loss_dst="$3" loss="$4" rate="$5" delay="${6:-0}" jitter="${7:-0}" method="${8:-none}"
  if [ "$loss_dst" != - ] && awk -v l="$loss" 'BEGIN { exit !(l > 0) }'; then
    ip netns exec "$ns" nft add rule inet wildfire out ip daddr "$loss_dst" numgen random mod 1000 '<' "$(per_mille "$loss")" drop ||
      return 1
  fi
  local delayed=0 netem=0
  awk -v d="$delay" 'BEGIN { exit !(d > 0) }' && delayed=1
  [ $delayed -eq 1 ] && [ "$method" = netem ] && netem=1
  if awk -v r="$rate" 'BEGIN { exit !(r > 0) }' || [ $netem -eq 1 ]; then
    local kbit=10000000
    awk -v r="$rate" 'BEGIN { exit !(r > 0) }' && kbit="$(awk -v r="$rate" 'BEGIN { printf "%d", r }')"
    ip netns exec "$ns" tc qdisc add dev eth0 root handle 1: htb default 1 || return 1
    ip netns exec "$ns" tc class add dev eth0 parent 1: classid 1:1 htb rate 10gbit || return 1
    ip netns exec "$ns" tc class add dev eth0 parent 1: classid 1:2 htb rate "${kbit}kbit" ceil "${kbit}kbit" || return 1
    ip netns exec "$ns" tc filter add dev eth0 parent 1: protocol ip u32 match ip dst "$dst" flowid 1:2 || return 1
    # netem's own jitter is uniform without a distribution table; it reorders
    # packets whose drawn delays cross unless told not to, which its pfifo child prevents.
    [ $netem -eq 1 ] && { ip netns exec "$ns" tc qdisc add dev eth0 parent 1:2 handle 20: netem delay "${delay}ms" "${jitter}ms" || return 1; }
  fi
  if [ $delayed -eq 1 ] && [ "$method" = nfqueue ]; then delay_stage_on "$ns" "$dst" "$delay" "$jitter" "$9" "${10}" || return 1; fi
  return 0
}

# The network: section of a scenario, resolved by the strict loader (or its dump, as the
# launcher has it: --scenario JSON).
network_of() {  # config json -> "loss rate delay jitter scope"
  local bin dump
  if [ -n "$2" ]; then
    dump="$(cat "$2")" || die "up: --scenario $2: cannot read it"
  else
    bin="${WILDFIRE_BIN:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/build/bin}/wildfire_sim"
    [ -x "$bin" ] || die "build/bin/wildfire_sim is missing (scripts/build.sh)"
    dump="$("$bin" ${1:+--config "$1"} --dump-config --json)" || exit 2
  fi
  /usr/bin/python3 -c '
import json, sys
n = json.load(sys.stdin)["network"]
print(n["loss"], n["rate_kbit"], n["delay_ms"], n["jitter_ms"], n["scope"])' <<< "$dump"
}

cmd="${1:-}"; shift || true
case "$cmd" in
  up)
    lab="${1:-}"; shift || true; lab_ok "$lab"
    agents="" config="" scenario="" books="/tmp/wildfire_netlab.$lab"
    while [ $# -gt 0 ]; do
      case "$1" in
        --agents) agents="${2:-}"; shift 2 ;;
        --config) config="${2:-}"; shift 2 ;;
        --scenario) scenario="${2:-}"; shift 2 ;;
        --books) books="${2:-}"; shift 2 ;;
        *) die "up: unknown argument '$1'" ;;
      esac
    done
    [[ "$agents" =~ ^[0-9]+$ ]] && [ "$agents" -ge 1 ] && [ "$agents" -le $LAB_MAX_AGENTS ] ||
      die "up: --agents N: N must be in [1, $LAB_MAX_AGENTS] (agent i is $LAB_PREFIX.L.($LAB_AGENT_BASE + i))"
    [ -z "$(namespaces "$lab")" ] || die "lab $lab exists (scripts/netlab.sh down $lab)"
    read -r loss rate delay jitter scope < <(network_of "$config" "$scenario") || exit 2
    [ -n "${scope:-}" ] || exit 2
    method=none
    if awk -v d="$delay" 'BEGIN { exit !(d > 0) }'; then
      method="$(delay_method)"
      [ "$method" != none ] || die "up: network.delay_ms = $delay: this kernel has neither tc netem nor iptables NFQUEUE (Debian's iptables package gives iptables-legacy)"
      [ "$method" != nfqueue ] || [ -x "$stage_bin" ] || die "up: build/bin/delay_stage is missing (scripts/build.sh)"
    fi
    fail() { echo "netlab: up $lab failed at: $1; removing the lab" >&2; "$0" down "$lab" > /dev/null 2>&1; exit 1; }
    ip netns add "wf$lab-br" || fail "namespace wf$lab-br"
    ip -n "wf$lab-br" link add br0 mtu $LAB_MTU type bridge mcast_snooping 0 || fail "bridge"
    ip -n "wf$lab-br" link set br0 up || fail "bridge up"
    # The bridge carries every packet between two agents, once: it keeps the network's
    # books (tx, rx: RTPS user-data packets per ordered pair, the odd ports of the
    # RTPS port rule), drops what a partition cuts (cut: scripts/netlab.sh cut), and
    # loses packets by pair: the map radio sends a pair's packets to the chain of its
    # loss level, l<k> dropping a packet with probability k/200 (k = 200: drop; no
    # element: no loss). network.loss for all pairs here; the distance radio
    # (scripts/lab_control.py) rewrites the map from the UAVs' positions.
    {
      echo "table bridge wildfire {"
      echo "  set cut { type ipv4_addr . ipv4_addr; }"
      echo "  set tx { type ipv4_addr . ipv4_addr; counter; }"
      echo "  set rx { type ipv4_addr . ipv4_addr; counter; }"
      echo "  map radio { type ipv4_addr . ipv4_addr : verdict; }"
      for ((k = 1; k < 200; k++)); do echo "  chain l$k { numgen random mod 1000 < $((5 * k)) drop; }"; done
      echo "  chain cross {"
      echo "    type filter hook forward priority 0; policy accept;"
      echo "    udp dport & 1 == 1 ip saddr . ip daddr @tx"
      echo "    ip saddr . ip daddr @cut drop"
      echo "    ip saddr . ip daddr vmap @radio"
      echo "    udp dport & 1 == 1 ip saddr . ip daddr @rx"
      echo "  }"
      echo "}"
    } | ip netns exec "wf$lab-br" nft -f - || fail "the bridge's table"
    pairs="" lost="" level="$(awk -v l="$loss" 'BEGIN { printf "%d", l * 200 + 0.5 }')"
    verdict="jump l$level"; [ "$level" -ge 200 ] && verdict=drop
    for ((i = 0; i < agents; i++)); do
      for ((j = 0; j < agents; j++)); do
        [ $i -eq $j ] && continue
        pair="$(agent_addr "$lab" $i) . $(agent_addr "$lab" $j)"
        pairs+="$pair, "
        [ "$level" -gt 0 ] && lost+="$pair : $verdict, "
      done
    done
    if [ -n "$pairs" ]; then
      { echo "add element bridge wildfire tx { ${pairs%, } }"
        echo "add element bridge wildfire rx { ${pairs%, } }"
        if [ -n "$lost" ]; then echo "add element bridge wildfire radio { ${lost%, } }"; fi
      } | ip netns exec "wf$lab-br" nft -f - || fail "the bridge's pairs"
    fi
    add_node "$lab" fs 0 || fail "fire server node"
    add_node "$lab" gs 0 || fail "ground station node"
    add_node "$lab" watch 0 || fail "watcher node"
    for ((i = 0; i < agents; i++)); do add_node "$lab" agent "$i" || fail "agent $i node"; done
    # Agents talk to agents in 198.18.L.128/25 (their losses on the bridge); scope all
    # impairs the whole /24, the rest of it on the sender's egress.
    if [ "$scope" = all ]; then
      for ns in "wf$lab-fs" "wf$lab-gs"; do
        impair "$ns" "$(host "$lab" 0)/24" "$(host "$lab" 0)/24" "$loss" "$rate" "$delay" "$jitter" "$method" "$books" 1000 || fail "impairments of $ns"
      done
      dst="$(host "$lab" 0)/24" loss_dst="$(host "$lab" 0)/25"
    else
      dst="$(agent_addr "$lab" 0)/25" loss_dst=-
    fi
    for ((i = 0; i < agents; i++)); do
      impair "wf$lab-a$i" "$dst" "$loss_dst" "$loss" "$rate" "$delay" "$jitter" "$method" "$books" "$i" || fail "impairments of agent $i"
    done
    echo "netlab: lab $lab up: $agents agents on $(host "$lab" 0)/24 (fire server .$LAB_FS, ground station .$LAB_GS, watcher .$LAB_WATCH, agents .$LAB_AGENT_BASE+);" \
      "loss $loss, rate ${rate} kbit (0: unlimited), delay ${delay} +- ${jitter} ms ($method), scope $scope"
    ;;
  cut)
    # --print: the nft statement only, for a caller that fires it on time.
    print=0; [ "${1:-}" = "--print" ] && { print=1; shift; }
    lab="${1:-}"; lab_ok "$lab"
    stmt="$("${lab_py[@]}" cut "$lab" "${2:-}")" || exit 2
    if [ $print -eq 1 ]; then echo "$stmt"; else ip netns exec "wf$lab-br" nft "$stmt" || die "cut: the bridge refused the rule"; fi
    ;;
  heal)
    print=0; [ "${1:-}" = "--print" ] && { print=1; shift; }
    lab="${1:-}"; lab_ok "$lab"
    stmt="$("${lab_py[@]}" heal "$lab")" || exit 2
    if [ $print -eq 1 ]; then echo "$stmt"; else ip netns exec "wf$lab-br" nft "$stmt" || die "heal: the bridge refused"; fi
    ;;
  exec)
    lab="${1:-}"; lab_ok "$lab"; role="${2:-}"; shift 2 || die "exec LAB ROLE [ID] -- CMD"
    id=0
    if [ "$role" = agent ]; then id="${1:-}"; shift; fi
    [ "${1:-}" = "--" ] && shift
    [ $# -gt 0 ] || die "exec: no command"
    exec ip netns exec "$(ns_of "$lab" "$role" "$id")" "$@"
    ;;
  addr)
    lab="${1:-}"; lab_ok "$lab"; addr_of "$lab" "${2:-}" "${3:-0}"
    ;;
  status)
    if [ -n "${1:-}" ]; then labs="$1"; lab_ok "$1"; else
      labs="$(ip netns list 2>/dev/null | awk '{print $1}' | sed -nE 's/^wf([0-9]+)-.*/\1/p' | sort -un)"; fi
    [ -n "$labs" ] || { echo "netlab: no lab"; exit 0; }
    for l in $labs; do
      n="$(namespaces "$l" | grep -cE -- "-a[0-9]+$")"
      cut="$(ip netns exec "wf$l-br" nft list set bridge wildfire cut 2>/dev/null | grep -o '198[0-9.]* \. 198[0-9.]*' | wc -l)"
      echo "lab $l: $(namespaces "$l" | wc -l) namespaces ($n agents), $(host "$l" 0)/24, $cut directed pairs cut"
    done
    ;;
  down)
    if [ "${1:-}" = "--all" ]; then labs="$(ip netns list 2>/dev/null | awk '{print $1}' | sed -nE 's/^wf([0-9]+)-.*/\1/p' | sort -un)"
    else lab="${1:-}"; lab_ok "$lab"; labs="$lab"; fi
    for l in $labs; do
      # The delay stages first, by SIGTERM: each releases what it holds and writes its books.
      stages=""
      for ns in $(namespaces "$l"); do
        for p in $(ip netns pids "$ns" 2>/dev/null); do
          [ "$(readlink "/proc/$p/exe" 2>/dev/null)" = "$stage_bin" ] && { kill -TERM "$p" 2>/dev/null; stages+=" $p"; }
        done
      done
      for _ in $(seq 1 50); do
        alive=0; for p in $stages; do kill -0 "$p" 2>/dev/null && alive=1; done
        [ $alive -eq 0 ] && break; sleep 0.02
      done
      # Deleting a namespace removes its links, addresses, rules and qdiscs.
      for ns in $(namespaces "$l"); do ip netns pids "$ns" 2>/dev/null | xargs -r kill -KILL 2>/dev/null; ip netns del "$ns"; done
    done
    left="$(for l in $labs; do namespaces "$l"; done)"
    [ -z "$left" ] || die "down: could not remove: $left"
    ;;
  ""|-h|--help) sed -n '2,50p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  *) die "unknown command '$cmd' (see --help)" ;;
esac
