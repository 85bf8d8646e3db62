#!/usr/bin/env bash
# A secured team (DDS Security: authentication, access control, encryption).
# Negative tests first:
#   a process with uav 2's identity that claims uav 3 is refused, naming the
#   permissions file, the identity and the rule; a certificate of another CA and
#   an expired one are refused; a missing keystore file is named;
#   an outsider without a certificate reads nothing (0 samples on every topic)
#   and injects nothing; uav 2's identity writing states of uav 1 in its own
#   partition is dropped and counted.
# Then: the secured run equals the unsecured run of the same scenario, byte for byte.
source "$(dirname "$0")/lib.sh"
ks="$WORK/ks"
bash "$ROOT/scripts/make_keystore.sh" "$ks" --uavs 4 > "$WORK/ks.log" 2>&1 || { cat "$WORK/ks.log"; fail "make_keystore.sh failed"; }
bash "$ROOT/scripts/make_bad_identity.sh" "$ks" expired bad_expired > /dev/null 2>&1 || fail "make_bad_identity expired"
bash "$ROOT/scripts/make_bad_identity.sh" "$ks" foreign bad_foreign > /dev/null 2>&1 || fail "make_bad_identity foreign"
team=(--uavs 4 --domain $DOMAIN --secure --keystore "$ks")

refused() {  # expected-text... -- command...
  local want=()
  while [ "$1" != "--" ]; do want+=("$1"); shift; done
  shift
  "$@" > "$WORK/refused.log" 2>&1; local rc=$?
  [ $rc -eq 2 ] || { cat "$WORK/refused.log"; fail "$* exited $rc, expected 2"; }
  [ "$(grep -c . "$WORK/refused.log")" -le 3 ] || { cat "$WORK/refused.log"; fail "a refusal should be one clear line"; }
  for w in "${want[@]}"; do grep -qF -- "$w" "$WORK/refused.log" || { cat "$WORK/refused.log"; fail "the refusal does not say '$w'"; }; done
}
refused "identities/uav_2/permissions.p7s" "identity uav_2" "publishing wildfire/uav_state in partition uav_3" -- \
  "$BIN/uav_agent" "${team[@]}" --id 3 --identity uav_2
refused "identities/bad_foreign/cert.pem" "identity bad_foreign" -- "$BIN/uav_agent" "${team[@]}" --id 0 --identity bad_foreign
refused "identities/bad_expired/cert.pem" "identity bad_expired" "expired" -- "$BIN/uav_agent" "${team[@]}" --id 0 --identity bad_expired
refused "$WORK/none" -- "$BIN/uav_agent" --uavs 4 --domain $DOMAIN --secure --keystore "$WORK/none" --id 0
refused "--secure needs --keystore" -- "$BIN/fire_server" --uavs 4 --domain $DOMAIN --secure
ok "refused: uav 2 claiming uav 3, a foreign CA, an expired certificate, a missing keystore"

out="$WORK/secure"
# Paced (24 s or more), so that the attackers (5-8 s) meet a live run on any machine, the forger
# even after two new participants: a secured participant that Fast DDS 2.9.1 leaves without key
# material hears no tick, and the forger replaces it after DiscoveryWatchdog::Seconds (6 s for
# 4 UAVs). Paced 6 s, the run had ended before the forger's second participant (CI, once in 4:
# four participants, "heard no tick of the run in 28 s").
"$ROOT/scripts/run_swarm.sh" --steps 6000 --pace 25 "${team[@]}" --out "$out" --no-plots --quiet > "$WORK/swarm.log" 2>&1 &
PIDS+=($!); swarm=$!
wait_rows "$out" 20 60 || { tail -n 3 "$out"/logs/*.log; fail "the secured run did not start"; }
"$BIN/hostile_participant" --uavs 4 --domain $DOMAIN --simple-discovery --listen --seconds 5 > "$WORK/outsider.log" 2>&1 &
PIDS+=($!); outsider=$!
"$BIN/hostile_participant" --uavs 4 --domain $DOMAIN --simple-discovery --seconds 5 > "$WORK/intruder.log" 2>&1 &
PIDS+=($!); intruder=$!
"$BIN/hostile_participant" "${team[@]}" --identity uav_2 --pose-as 2 --seconds 8 > "$WORK/forger.log" 2>&1 &
PIDS+=($!); forger=$!
wait $swarm || { cat "$WORK/swarm.log"; fail "the secured run failed"; }
wait $outsider
grep -q "received 0 ticks, 0 tiles, 0 states, 0 radio samples" "$WORK/outsider.log" ||
  { cat "$WORK/outsider.log"; fail "a participant without a certificate received samples of the secured team"; }
wait $intruder
grep -q "heard no tick" "$WORK/intruder.log" || { cat "$WORK/intruder.log"; fail "the intruder heard the secured run"; }
grep -q "bad samples" "$WORK/intruder.log" && fail "the intruder attacked the secured run"
wait $forger
cat "$WORK/forger.log"
grep -q "sent [1-9][0-9]* bad samples" "$WORK/forger.log" || fail "uav 2's identity could not attack (the test attacked nothing)"
grep -q "refused:.*publishing wildfire/tick" "$WORK/forger.log" || fail "uav 2's identity was allowed to publish ticks"
/usr/bin/python3 -c "import json,sys; d=json.load(open('$out/summary.json'))['dropped_samples']; print('dropped:', d); sys.exit(0 if d['fire_server'] > 0 and d['ground_station'] > 0 else 1)" ||
  fail "the forged states were not counted"

plain="$WORK/plain"
"$ROOT/scripts/run_swarm.sh" --steps 6000 --uavs 4 --domain $DOMAIN --out "$plain" --no-plots --quiet > "$WORK/plain.log" 2>&1 ||
  { cat "$WORK/plain.log"; fail "the unsecured run failed"; }
for f in uavs.csv metrics.csv events.csv fire/6000.npy; do
  cmp "$plain/$f" "$out/$f" ||
    { diff <(cut -d, -f1-2 "$plain/events.csv") <(cut -d, -f1-2 "$out/events.csv") >&2
      fail "$f of the secured run differs from the unsecured run"; }
done
ok "secured run equals the unsecured one; outsiders read and injected nothing; forged states dropped"
