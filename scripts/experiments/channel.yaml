# Coverage and separation against the load on a shared radio channel (network.radio.channel,
# docs/model.md 6.1), in software: every state of a step is one 1024-byte transmission at a
# seeded offset within the step, through its sender's queue (queue_packets, 50; the lab's MAC,
# run on across the steps); a receiver loses it when another transmission it hears overlaps it
# (ALOHA), or the sender first waits while it senses one (non-persistent CSMA; hidden terminals
# still collide), and a full queue drops it. A beacon every step (the paper) or every 0.5 s
# (comm.beacon_period_s: each UAV at its seeded phase in the period; its neighbours' states
# count for comm.max_age_s, 1 s). The offered load G = N x airtime / beacon period runs from
# 0.008 (10 UAVs at 24 Mbit/s, 0.5 s) to 8.2 (100 UAVs at 1 Mbit/s, every step). mac: none is
# the independent pipes of before (the rate does nothing there). Exact and replayable: lockstep
# gives the same bytes.
#   scripts/sweep.py scripts/experiments/channel.yaml --out runs/sweep-channel   (about 8 min)
title: shared channel
base: default
set:
  steps: 3000
  output.fire_every: 0
  network.radio.channel.beacon_bytes: 1024
axes:
  team.uavs: [10, 30, 60, 100]
  network.radio.channel.rate_mbps: [1, 6, 24]
  network.radio.channel.mac: [none, aloha, csma]
  comm.beacon_period_s: [0, 0.5]
seeds: [1, 2]
modes: [inprocess]
figures:
  - mean_border_covered_frac_from_1500
  - min_sep_after_500_m
  - mean_cost
  - msgs_dropped
