# Limited flight time (benchmark; the paper names persistent coverage with limited battery as
# its future work): the paper scenario with a 10 Wh battery per UAV (about 3 minutes of flight
# at the 10 m/s cruise, scaled to the 10-minute run), 7 UAVs in the air and 3 spares parked on
# the pads. A UAV turns home at the energy it needs to fly to its pad plus 1 Wh, lands,
# charges at 600 W (10 Wh in a minute) and waits ready; a ready UAV takes off when the UAVs
# it hears on the pads outnumber the spares, lowest id first. The team starts on a 4 x 3 grid
# of pads 12 m apart around (300, 300). Everything else is scripts/scenarios/paper.yaml.
battery:
  enabled: true
  capacity_wh: 10.0
  spares: 3
