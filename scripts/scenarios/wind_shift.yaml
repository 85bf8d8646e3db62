# Harder fire 2 (benchmark): the wind turns during the run. NNE at 5 m/s (the paper's) for the
# first 3 minutes, then a front passes: 8 m/s from the west (blowing east) for 3 minutes, then
# it eases to 3 m/s toward the south. The draw around each mean keeps the paper's spreads
# (fire.wind_speed_sd, fire.wind_dir_sd_rad): the head swings, the flank becomes the front.
fire:
  wind_schedule:
    - {t_s: 180, speed_mean: 8, dir_mean_rad: 1.5707963267948966}
    - {t_s: 360, speed_mean: 3, dir_mean_rad: 3.141592653589793}
