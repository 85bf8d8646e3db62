# Coverage and separation against the lab's distance radio: packets between two UAVs lost
# with p(d) = loss + (loss_at_range - loss) (d / range_m)^exponent, and all of them beyond
# the range, applied by the network to real packets between network namespaces (needs root).
#   sudo scripts/sweep.py scripts/experiments/radio.yaml --out runs/sweep-radio
title: distance radio
base: default               # the paper scenario (scripts/scenarios/paper.yaml)
set:
  steps: 3000               # 5 simulated minutes: long enough for coverage from step 1500
  network.loss: 0.02        # at 0 m
  network.radio.model: distance
axes:
  network.radio.loss_at_range: [0.2, 0.5, 0.8]
  network.radio.exponent: [1, 2, 4]
  network.delay_ms: [0, 10]     # wall ms: at speed 10 that is 0.1 simulated s
seeds: [1, 2, 3]
modes: [realtime-netns]
speed: 10                   # realtime: 10x faster than the simulated clock (300 s -> 30 s a run)
figures:
  - mean_border_covered_frac_from_1500
  - min_sep_after_500_m
  - mean_cost
  - msgs_dropped
