team: {uavs: 8}
network:
  loss: 0.3
  delay_ms: 50
  partitions:
    - {from_s: 20, until_s: 40, groups: [[0, 1, 2, 3], [4, 5, 6, 7]]}
