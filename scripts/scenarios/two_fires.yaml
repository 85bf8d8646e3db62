# Harder fire 1 (benchmark): two ignitions, the second two minutes after the first and 350 m
# away, so a team that gathered on the first must split or leave the second unseen.
# Everything else is the paper scenario (scripts/scenarios/paper.yaml).
fire:
  ignitions:
    - {x_m: 400, y_m: 420, t_s: 0, points: 5, radius_m: 5}
    - {x_m: 650, y_m: 680, t_s: 120, points: 5, radius_m: 5}
