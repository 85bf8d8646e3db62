#!/usr/bin/env bash
# The distance radio (network.radio.model distance) enforced by the lab, and the
# network's own books (network.csv, radio.csv):
#   - a free-running lab run of 10 agents: the delivery the bridge counted in each
#     10 m distance bin with 300 packets or more is within 0.05 of what p(d) says for
#     the distances the packets crossed; no fresh state was heard across more than
#     range_m plus the motion of the network's stale picture (as stale as the radio's
#     own books say it was: radio.csv's lag, which is the machine's);
#   - the agents' links.csv heard counts equal the bridge's delivered packets of
#     peer states within 3% (in total and for every busy pair);
#   - the radio followed the team through the whole run (its update rate and lag are
#     printed: how fast is scripts/bench_radio.sh's business);
#   - a scheduled cut wins over the radio: nothing fresh heard across it once in effect;
#   - bad input: the radio without --netns or in lockstep, loss_at_range outside
#     [0, 1], exponent <= 0, comm.loss with the radio: one line, exit 2, no lab.
source "$(dirname "$0")/lib.sh"
use_lab
no_lab() { [ -z "$(ip netns list | grep "^wf$LAB-")" ]; }

cat > "$WORK/radio.yaml" <<YAML
network:
  loss: 0.05
  radio: {model: distance, range_m: 60, loss_at_range: 0.6, exponent: 2}
  partitions: [{from_s: 24, until_s: 32, groups: [[0, 1, 2, 3, 4], [5, 6, 7, 8, 9]]}]
YAML
"$ROOT/scripts/run_swarm.sh" --netns --realtime --speed 2 --config "$WORK/radio.yaml" --uavs 10 --steps 400 \
  --domain $DOMAIN --out "$WORK/run" --no-plots --quiet > "$WORK/run.log" 2>&1 ||
  { cat "$WORK/run.log"; fail "the free-running run over the radio lab failed"; }
no_lab || fail "the run left its lab behind"
for f in network.csv radio.csv links.csv heard.csv partitions.csv; do
  [ -s "$WORK/run/$f" ] || fail "the run wrote no $f"
done

/usr/bin/python3 - "$WORK/run" > "$WORK/check.txt" 2>&1 <<'PY' || { cat "$WORK/check.txt"; fail "the radio's books disagree"; }
import csv, math, sys
run = sys.argv[1]
loss, at_range, range_m, exponent, dt, v_max = 0.05, 0.6, 60.0, 2.0, 0.1, 10.0
rows = lambda f: list(csv.DictReader(open("%s/%s" % (run, f))))
p = lambda d: 1.0 if d > range_m else loss + (at_range - loss) * (d / range_m) ** exponent
bad = []
# 1. Delivery by distance, from the bridge's counters.
bins = {}
for r in rows("network.csv"):
    if not r["dist_m"]:
        continue
    if 24 <= float(r["t_s"]) <= 32 + 2:
        continue  # the cut's (a books interval is 2 simulated s at speed 2)
    d, n, lost = float(r["dist_m"]), int(r["packets"]), int(r["dropped"])
    b = bins.setdefault(int(d // 10), [0, 0, 0.0])
    b[0] += n
    b[1] += n - lost
    b[2] += n * (1 - p(d))
checked = 0
for k in sorted(bins):
    n, got, want = bins[k]
    if n < 300:
        continue
    checked += 1
    line = "%3d-%3d m: %6d packets, delivered %.3f, p(d) says %.3f" % (10 * k, 10 * k + 10, n, got / n, want / n)
    print(line)
    if abs(got / n - want / n) > 0.05:
        bad.append(line)
if checked < 4:
    bad.append("only %d distance bins with 300 packets" % checked)
# Beyond the range (with a margin for the interval's motion) the bridge let nothing through.
far = [r for r in rows("network.csv") if r["dist_m"] and float(r["dist_m"]) > range_m + 20 and int(r["dropped"]) < int(r["packets"])]
far_packets = sum(int(r["packets"]) for r in rows("network.csv") if r["dist_m"] and float(r["dist_m"]) > range_m + 20)
print("beyond %g m: %d packets sent, rows with a delivery: %d" % (range_m + 20, far_packets, len(far)))
if far:
    bad.append("delivered beyond the range: %s" % far[:3])
# 2. No fresh state heard across more than the range plus the stale picture's motion: the
# radio's positions were lag_steps behind the station when in place (radio.csv, its worst),
# the station a period behind the agents, the state a step; two UAVs close at 2 v_max.
pos = {(int(r["step"]), int(r["uav_id"])): (float(r["x_m"]), float(r["y_m"]), float(r["z_m"])) for r in rows("uavs.csv")}
upd = rows("radio.csv")
lags = sorted(int(r["lag_steps"]) for r in upd)
margin = 2 * (max(lags) + 3) * v_max * dt
worst, fresh = 0.0, 0
for r in rows("heard.csv"):
    if float(r["age_s"]) > dt:
        continue
    s = int(r["step"])
    a, b = pos.get((s, int(r["receiver"]))), pos.get((s, int(r["sender"])))
    if a and b:
        fresh += 1
        worst = max(worst, math.dist(a, b))
print("fresh states heard: %d, farthest %.1f m (range %g + %g m)" % (fresh, worst, range_m, margin))
if fresh < 1000 or worst > range_m + margin:
    bad.append("fresh states heard: %d, farthest %.1f m" % (fresh, worst))
# 3. What the agents heard is what the network delivered.
net = {}
for r in rows("network.csv"):
    key = (int(r["src"]), int(r["dst"]))
    net[key] = net.get(key, 0) + int(r["packets"]) - int(r["dropped"])
heard = {(int(r["sender"]), int(r["receiver"])): int(r["heard"]) for r in rows("links.csv")}
total_net, total_heard = sum(net.values()), sum(heard.values())
print("peer states: the network delivered %d, the agents heard %d" % (total_net, total_heard))
if not total_net or abs(total_heard - total_net) > 0.03 * total_net:
    bad.append("heard %d vs delivered %d" % (total_heard, total_net))
for key, n in net.items():
    if n >= 100 and abs(heard.get(key, 0) - n) > 0.05 * n:
        bad.append("pair %s: heard %d, delivered %d" % (key, heard.get(key, 0), n))
# 4. The radio followed the team through the run: updates from its start to its end, none
# from the future. (How often and how late is printed: it depends on the machine.)
ms = sorted(float(r["apply_ms"]) for r in upd)
steps = sorted(int(r["step"]) for r in upd)
print("radio updates: %d for 400 steps, lag p95 %d steps, max %d, apply median %.1f ms" % (
    len(upd), lags[int(0.95 * len(lags))], lags[-1], ms[len(ms) // 2]))
if not upd or steps[0] > 50 or steps[-1] < 350 or lags[0] < 0:
    bad.append("radio updates %d, from step %s to %s, lag min %s" % (
        len(upd), steps[0] if steps else None, steps[-1] if steps else None, lags[0] if lags else None))
# 5. The cut wins over the radio: nothing fresh heard across it, from 10 steps (0.5 s of
# wall time) after the network confirmed it (partitions.csv) until the heal was fired.
part = rows("partitions.csv")
cut_at, heal_at = int(part[0]["in_effect_step"]), int(part[1]["step"])
group = lambda i: 0 if i < 5 else 1
cross = [r for r in rows("heard.csv") if cut_at + 10 <= int(r["step"]) < heal_at and float(r["age_s"]) <= dt
         and group(int(r["receiver"])) != group(int(r["sender"]))]
if heal_at - cut_at < 40:
    bad.append("the cut was in effect only from step %d to %d" % (cut_at, heal_at))
print("fresh states heard across the cut: %d" % len(cross))
if cross:
    bad.append("heard across the cut: %s" % cross[:3])
if bad:
    print("FAILED:\n  " + "\n  ".join(bad))
    sys.exit(1)
PY
sed 's/^/  /' "$WORK/check.txt"
ok "the distance radio: delivery by distance as p(d), range cut, heard = delivered, cut over radio"

# Bad input: one line, exit 2, no lab.
refuse() {  # expected-text config [run_swarm flags...]
  local want="$1" cfg="$2" msg rc; shift 2
  msg="$("$ROOT/scripts/run_swarm.sh" --config "$cfg" --uavs 2 --steps 10 --domain $DOMAIN --out "$WORK/bad" "$@" 2>&1)"; rc=$?
  [ $rc -eq 2 ] && [ "$(wc -l <<< "$msg")" -eq 1 ] && grep -q -- "$want" <<< "$msg" || fail "expected '$want', exit 2: rc $rc: $msg"
  [ ! -e "$WORK/bad" ] || fail "a refused run made $WORK/bad"
  no_lab || fail "a refused run left a lab"
}
printf 'network:\n  radio: {model: distance}\n' > "$WORK/on.yaml"
refuse "radio distance.*takes effect only with --netns" "$WORK/on.yaml" --realtime
refuse "network.radio.model = distance needs --realtime" "$WORK/on.yaml" --netns
printf 'network:\n  radio: {model: distance, loss_at_range: 1.5}\n' > "$WORK/b1.yaml"
refuse "network.radio.loss_at_range = 1.5: must be in \[0, 1\]" "$WORK/b1.yaml" --netns --realtime
printf 'network:\n  radio: {model: distance, exponent: 0}\n' > "$WORK/b2.yaml"
refuse "network.radio.exponent = 0: must be > 0" "$WORK/b2.yaml" --netns --realtime
printf 'comm: {loss: 0.1}\nnetwork:\n  radio: {model: distance}\n' > "$WORK/b3.yaml"
refuse "comm.loss = 0.1: must be 0 with network.radio.model distance" "$WORK/b3.yaml" --netns --realtime
ok "bad radio input refused with one line, exit 2, nothing left"
