# Coverage and separation against packet loss on the neighbour links (comm.loss),
# in one process and over real DDS in real time between network namespaces.
#   scripts/sweep.py scripts/experiments/loss.yaml --out runs/sweep-loss
title: packet loss
base: default               # the paper scenario (scripts/scenarios/paper.yaml)
set:
  steps: 3000               # 5 simulated minutes: long enough for coverage from step 1500
axes:
  comm.loss: [0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7]
seeds: [1, 2, 3]
modes: [inprocess, realtime-netns]
emulate:                    # realtime-netns: the loss is real packets dropped (network.loss), not the link model
  comm.loss: network.loss
speed: 10                   # realtime: 10x faster than the simulated clock (300 s -> 30 s a run)
figures:
  - mean_border_covered_frac_from_1500
  - min_sep_after_500_m
  - mean_cost
  - msgs_dropped
