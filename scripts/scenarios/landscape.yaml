# Harder fire 3 (benchmark): a synthetic landscape with firebreaks. A river runs NW-SE north
# of the ignition, 16 m wide; a road crosses it east of the ignition, 8 m wide; a lake (a short
# wide break) lies north-west. The paper's NNE wind drives the head into the river, which holds
# it, and the front runs along the bank: a long straight border the team must spread along.
fire:
  breaks:
    - {x0_m: 250, y0_m: 760, x1_m: 850, y1_m: 560, width_m: 16}   # the river
    - {x0_m: 640, y0_m: 300, x1_m: 640, y1_m: 900, width_m: 8}    # the road
    - {x0_m: 380, y0_m: 640, x1_m: 430, y1_m: 660, width_m: 60}   # the lake
