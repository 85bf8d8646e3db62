#!/usr/bin/env bash
# What a beacon costs its sender: one sendto per reader (the unicast locators Fast DDS uses
# by default) against one sendto to a multicast group the readers share (a multicast locator
# on the peer-state readers, DdsOptions::peer_multicast). Bare Fast DDS with the project's
# participants, QoS and peer-state sample (build/bin/dds_floor exchange), on loopback.
#
#   one sender   N processes, worker 0 publishes at 100 Hz and the others take: the CPU its
#                thread spends inside write() per sample (a synchronous writer's sends; on
#                loopback the kernel delivers each datagram in the sender's system call, so
#                this includes the receivers' stack), and its whole process's CPU per sample
#   all to all   N processes each publishing at 10 Hz (the paper's every-step beacon in real
#                time, no range filter): the machine's CPU, per delivery, late loops
#
#   scripts/bench_beacon.sh [--seconds S] [--reps R] [N ...]     (defaults: 8, 1, 10 30 100)
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="$root/build/bin"
seconds=8 reps=1 teams=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --reps) reps="$2"; shift 2 ;;
    -h|--help) sed -n '2,14p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "bench_beacon: unknown argument '$1' (see --help)" >&2; exit 2 ;;
    *) [[ "$1" =~ ^[0-9]+$ ]] && [ "$1" -ge 2 ] && [ "$1" -le 200 ] ||
         { echo "bench_beacon: a team size is 2-200, not '$1'" >&2; exit 2; }
       teams+=("$1"); shift ;;
  esac
done
[[ "$seconds" =~ ^[0-9]+$ ]] && [ "$seconds" -ge 1 ] && [ "$seconds" -le 600 ] ||
  { echo "bench_beacon: --seconds is 1-600, not '$seconds'" >&2; exit 2; }
[[ "$reps" =~ ^[0-9]+$ ]] && [ "$reps" -ge 1 ] && [ "$reps" -le 20 ] ||
  { echo "bench_beacon: --reps is 1-20, not '$reps'" >&2; exit 2; }
[ ${#teams[@]} -gt 0 ] || teams=(10 30 100)
bash "$root/scripts/build_if_missing.sh" dds_floor || exit 1
group=239.255.0.2
domain() { /usr/bin/python3 "$root/scripts/wildfire/supervisor.py" domain --prog bench_beacon; }
field() { sed -n "s/.* $1=\([^ ]*\).*/\1/p" <<< "$2"; }
floor() {  # N SENDERS RATE [--peer-multicast G]: dds_floor's line
  "$bin/dds_floor" --mode exchange --agents "$1" --senders "$2" --rate "$3" --seconds "$seconds" \
    --domain "$(domain)" "${@:4}" || { echo "bench_beacon: dds_floor failed ($*)" >&2; exit 1; }
}
echo "== $(nproc) cores, $(uname -m), $(date -u +%F), Fast DDS $(dpkg-query -W -f='${Version}' libfastrtps2.9 2>/dev/null || echo 2.9), ${seconds} s a run, $reps rep(s)"
echo "one sender at 100 Hz, CPU per sample in us: write() unicast / multicast (ratio); its process unicast / multicast"
for n in "${teams[@]}"; do
  for ((r = 0; r < reps; ++r)); do
    u="$(floor "$n" 1 100)" || exit 1
    m="$(floor "$n" 1 100 --peer-multicast "$group")" || exit 1
    printf '  %3d processes (%3d readers): write %7s / %7s (%.2f); process %7s / %7s; delivered %s / %s\n' \
      "$n" $((n - 1)) "$(field write_cpu_us_per_sample "$u")" "$(field write_cpu_us_per_sample "$m")" \
      "$(echo "scale=4; $(field write_cpu_us_per_sample "$m") / $(field write_cpu_us_per_sample "$u")" | bc)" \
      "$(field sender_cpu_us_per_sample "$u")" "$(field sender_cpu_us_per_sample "$m")" \
      "$(field delivered_of_sent "$u")" "$(field delivered_of_sent "$m")"
  done
done
echo "all to all at 10 Hz: machine cores, us per delivery, delivered, late loops: unicast | multicast"
for n in "${teams[@]}"; do
  for ((r = 0; r < reps; ++r)); do
    u="$(floor "$n" 0 10)" || exit 1
    m="$(floor "$n" 0 10 --peer-multicast "$group")" || exit 1
    printf '  %3d processes: %s cores, %s us, %s, %s | %s cores, %s us, %s, %s\n' "$n" \
      "$(field cpu_cores "$u")" "$(field cpu_us_per_delivery "$u")" "$(field delivered_of_sent "$u")" "$(field late_loops "$u")" \
      "$(field cpu_cores "$m")" "$(field cpu_us_per_delivery "$m")" "$(field delivered_of_sent "$m")" "$(field late_loops "$m")"
  done
done
