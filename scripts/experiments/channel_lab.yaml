# The shared channel over the network lab (docs/model.md 6.2): free-running agents, real packets
# between namespaces, the lab's medium deciding each beacon's one transmission, its collisions
# (ALOHA) or deferral (non-persistent CSMA). Each agent beacons at its seeded phase in the beacon
# period, as the software channel's (lockstep, wildfire_sim) do. The channel carries everything the agents
# send each other (all: Fast DDS's discovery and liveliness traffic too) or the peer states
# alone (user_data, as the software channel). Beacons every step or every 0.5 s; beacon_bytes
# (252) only sets the medium's speed check: on the air a peer state is the datagram Fast DDS
# sends (284 bytes at 6 UAVs, more at 30: a state carries its links), and at --speed 2 a 252-byte
# beacon is on the air 1.0 ms (1 Mbit/s) or 0.18 ms (6 Mbit/s) of wall time, above the medium's
# 0.1 ms resolution. 600 steps (60 simulated s, 30 s of wall time a run).
#   sudo scripts/sweep.py scripts/experiments/channel_lab.yaml --out runs/sweep-channel-lab
#   (about 20 min here; then scripts/experiments/channel_lab_table.py for the table)
title: shared channel over the lab
base: default
set:
  steps: 600
  output.fire_every: 0
  network.radio.channel.beacon_bytes: 252
axes:
  team.uavs: [10, 30]
  network.radio.channel.rate_mbps: [1, 6]
  network.radio.channel.mac: [aloha, csma]
  network.radio.channel.carries: [all, user_data]
  comm.beacon_period_s: [0, 0.5]        # 0: every step
seeds: [1]
modes: [realtime-netns]
speed: 2
figures:
  - msgs_dropped
  - mean_border_covered_frac
  - min_sep_m
  - mean_cost
