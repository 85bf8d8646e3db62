#!/usr/bin/env bash
# A late agent, started after the run began, joins at the next frame step, gets the
# current fire map (transient-local tiles) and flies. The run is long (8000 steps,
# paced to 8 s or more) because discovering and matching a new process can take seconds.
source "$(dirname "$0")/lib.sh"
out="$WORK/run"
common=(--uavs 3 --steps 8000 --domain $DOMAIN)
"$BIN/ground_station" "${common[@]}" --out "$out" --quiet > "$WORK/gs.log" 2>&1 & PIDS+=($!); gs=$!
"$BIN/fire_server" "${common[@]}" --startup-s 2 --pace 100 --quiet > "$WORK/fs.log" 2>&1 & PIDS+=($!)
for i in 0 1; do "$BIN/uav_agent" "${common[@]}" --id $i --quiet > "$WORK/a$i.log" 2>&1 & PIDS+=($!); done
wait_rows "$out" 200 60 || fail "the run did not reach step 200"
"$BIN/uav_agent" "${common[@]}" --id 2 > "$WORK/a2.log" 2>&1 & PIDS+=($!)
wait $gs || { cat "$WORK/gs.log" "$WORK/fs.log"; fail "ground station failed"; }
join=$(awk -F, '$2=="agent_joined" && $3==2 {print $1}' "$out/events.csv")
[ -n "$join" ] && [ "$join" -gt 200 ] || fail "agent 2 did not join late (events: $(cat "$out/events.csv" | tr '\n' ' '))"
rows2=$(awk -F, '$2==2' "$out/uavs.csv" | wc -l)
[ "$rows2" -eq $(( 8000 - join + 1 )) ] || fail "agent 2 has $rows2 rows after joining at $join"
z_end=$(awk -F, '$2==2 {z=$5} END{print z}' "$out/uavs.csv")
awk -v z="$z_end" 'BEGIN{exit !(z > 10)}' || fail "agent 2 did not take off (z = $z_end)"
grep -q "joined at step" "$WORK/a2.log" || fail "agent 2 did not report its join"
ok "agent 2 joined at step $join and climbed to z = $z_end m"
[ $(( join % 10 )) -eq 0 ] || fail "agent 2 joined at step $join, not at a frame step (fire.publish_every = 10)"
