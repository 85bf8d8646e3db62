#!/usr/bin/env bash
# The floor benchmark (bench/dds_floor) runs and says what it measured: a small
# barrier in both variants and a small exchange, each worker a process of its
# own, on this test's domain; bad flags are refused with exit 2.
source "$(dirname "$0")/lib.sh"
for answer in waitset listener; do
  out="$(timeout 60 "$BIN/dds_floor" --mode barrier --agents 3 --steps 200 --answer $answer --domain $DOMAIN 2>&1)" ||
    fail "barrier ($answer) failed: $out"
  grep -qE "^barrier agents=3 answer=$answer .* steps=200 wall_s=[0-9.]+ steps_per_s=[0-9.]+ resends=[0-9]+$" <<< "$out" ||
    fail "barrier ($answer) printed: $out"
done
out="$(timeout 60 "$BIN/dds_floor" --mode exchange --agents 3 --rate 50 --seconds 2 --domain $DOMAIN 2>&1)" || fail "exchange failed: $out"
grep -qE "^exchange agents=3 senders=3 multicast=no rate_hz=50 .* deliveries_per_s=[0-9]+ .* cpu_us_per_delivery=[0-9.]+ .* write_cpu_us_per_sample=[0-9.]+ late_loops=[0-9.]+% loops_run=[0-9.]+%$" <<< "$out" ||
  fail "exchange printed: $out"
# Something was delivered (how much a second is the machine's: scripts/bench_floor.sh prints it).
d=$(sed -n 's/.*deliveries_per_s=\([0-9]*\).*/\1/p' <<< "$out")
[ "$d" -gt 0 ] || fail "3 workers at 50 Hz delivered nothing: $out"
# One sender, its two readers sharing a multicast group: Fast DDS then sends to the group
# alone (a locator two readers share replaces their unicast ones), so what arrives came by it.
out="$(timeout 60 "$BIN/dds_floor" --mode exchange --agents 3 --senders 1 --rate 50 --seconds 2 --peer-multicast 239.255.0.2 --domain $DOMAIN 2>&1)" ||
  fail "exchange over multicast failed: $out"
grep -qE "^exchange agents=3 senders=1 multicast=239.255.0.2 .* sender_cpu_us_per_sample=[0-9.]+ write_cpu_us_per_sample=[0-9.]+ " <<< "$out" ||
  fail "exchange over multicast printed: $out"
s=$(sed -n 's/.*delivered_of_sent=\([0-9.]*\).*/\1/p' <<< "$out")
awk -v s="$s" 'BEGIN { exit !(s > 0.5) }' || fail "over multicast the readers got $s of the samples sent: $out"
for bad in "--peer-multicast 10.0.0.1" "--peer-multicast 239.255.0.2 --transport shm" "--senders 4"; do
  # shellcheck disable=SC2086
  "$BIN/dds_floor" --mode exchange --agents 3 $bad --domain $DOMAIN > "$WORK/err" 2>&1; rc=$?
  [ $rc -eq 2 ] && [ "$(wc -l < "$WORK/err")" -eq 1 ] || fail "$bad: exit $rc: $(cat "$WORK/err")"
done
"$BIN/dds_floor" --agents 3 --domain $DOMAIN > "$WORK/err" 2>&1; rc=$?
[ $rc -eq 2 ] && grep -q "mode" "$WORK/err" || fail "no --mode: exit $rc: $(cat "$WORK/err")"
"$BIN/dds_floor" --mode exchange --agents 1 --domain $DOMAIN > "$WORK/err" 2>&1; rc=$?
[ $rc -eq 2 ] || fail "an exchange of one: exit $rc"
ok "dds_floor: barrier (both variants), exchange and exchange over multicast ran and reported; bad flags exit 2"
