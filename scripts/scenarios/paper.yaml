# The paper scenario (Pham et al. 2017, Section V), spelled out in full.
# This file equals the embedded default of every program (a unit test keeps it
# so): `wildfire_sim` with no --config runs exactly this. Units are SI.
# Values the paper gives are marked [paper]; the rest are this project's
# choices for what it leaves open, each with the reason.

seed: 1
steps: 6000                 # [paper] 6000 time steps
dt_s: 0.1                   # one step = 0.1 s: 6000 steps = 10 min; 1 m/step = 10 m/s

field:
  size_x_m: 1000.0          # a 1 km x 1 km forest around the ignition at (500, 500)
  size_y_m: 1000.0
  cell_m: 1.0               # 1 m cells: the camera samples one intensity per cell
  tile_cells: 64            # 64 x 64-cell tiles (16 KiB float32) are the DDS unit: 256 tiles

fire:
  ros_mps: 2.0              # R, uniform. With the wind below c ~ 0.49 R: the head runs
                            # NNE about 355 m and widens to about 205 m in 6000 steps
  ros_raster: ""            # optional .npy (ny x nx, m/s) replacing ros_mps per cell
  wind_speed_mean: 5.0      # [paper] mu_U = 5
  wind_speed_sd: 2.0        # [paper] sd_U = 2 (draws below 0 are clamped to 0)
  wind_dir_mean_rad: 0.39269908169872414  # [paper] mu_Theta = pi/8, clockwise from north
  wind_dir_sd_rad: 1.0      # [paper] sd_Theta = 1
  decay_per_s: 0.01         # [paper] lambda = 0.01, taken per second
  sigma_x_m: 8.0            # Gaussian spread of a source's heat: with 1 source per cell the
  sigma_y_m: 8.0            # border band [I_min, I_max) is ~10 m wide outside the burn
  amplitude: 1000.0         # A (omitted by the paper): a fresh burn reaches ~700 > I_max,
                            # so the core saturates and the border band exists
  truncate_sigmas: 3.0      # stamps cut at 3 sigma (the tail there is 1% of the peak)
  publish_every: 10         # the camera sees a new thermal frame every 10 steps (1 Hz)
  ignition:
    x_m: 500.0              # [paper] five initial fire front points near (500, 500)
    y_m: 500.0
    points: 5
    radius_m: 5.0

camera:
  focal_b: 10.0             # [paper] b = 10
  pixel_area_s1: 0.0001     # [paper] S1 = 1e-4
  theta1_deg: 30.0          # [paper] half-angle along x
  theta2_deg: 45.0          # [paper] half-angle along y
  i_min: 5.0                # [paper] sensing range [5, 100]
  i_max: 100.0
  kappa: 0.001              # [paper] kappa = 1e-3
  w: 0.05                   # not given: > f(z_max) = 0.0196, so covering a point always
                            # lowers O; ~2.5x above it so coverage outweighs resolution

team:
  uavs: 10                  # [paper] 10 UAVs
  start_x_m: 300.0          # [paper] on the ground around (300, 300)
  start_y_m: 300.0
  start_radius_m: 60.0      # drawn in a 60 m disc ...
  start_min_spacing_m: 12.0 # ... at least 12 m apart (no two start on top of each other)

control:
  rendezvous:               # [paper] p_r = (500, 500, 60)
    x_m: 500.0
    y_m: 500.0
    z_m: 60.0
  safe_distance_m: 30.0     # [paper] d = 30
  k_s: 2000.0               # eq. 19 gain: |grad O| ~ 1e-4..1e-1, so p_d moves up to 0.5 m/step
  k_r: 0.5                  # eq. 20: 5 m/s toward p_r from 10 m away (saturates further out)
  k_d: 0.5                  # eq. 21: weaker than repulsion at 0.8 d, so d holds (tuned:
                            # k_d = 1 let pairs close to 20 m)
  nu: 600000.0              # eq. 22: 20 m/s of push at 20 m, 5 m/s at 25 m
  max_speed_mps: 10.0       # 10 m/s, a small multirotor's cruise
  z_min_m: 15.0             # > b so f stays finite; a safe height above the flames
  z_max_m: 150.0            # a regulatory ceiling of ~150 m
  max_pd_step_m: 0.5        # eq. 19 step saturated: p_d moves at most 5 m/s
  max_pd_lead_m: 5.0        # p_d kept within 5 m of the UAV so the lower level can follow

comm:
  range_m: 100.0            # [paper] r = 100
  loss: 0.0                 # lossless link by default
  delay_steps: 0            # states heard the step they are sent
  max_age_s: 1.0            # a neighbour's state counts while younger than 1 s (free running; with a beacon period, every mode)
  beacon_period_s: 0.0      # a UAV's state to its peers every this (s); 0 = every step

network:                    # the network lab (run_swarm.sh --netns) only: real packets impaired
  loss: 0.0                 # per packet, nftables
  rate_kbit: 0.0            # per agent, tbf; 0 = unlimited
  delay_ms: 0.0             # per packet, on the sender's egress (tc netem, or the NFQUEUE delay stage)
  jitter_ms: 0.0            # each packet's delay uniform in [delay_ms - jitter_ms, delay_ms + jitter_ms]
  scope: agents             # agents: only between agents; all: every packet of the lab
  partitions: []            # [{from_s: 60, until_s: 120, groups: [[0, 1, 2], [3, 4]]}]
  radio:
    model: fixed            # fixed: loss at every distance, the agents keep comm.range_m;
                            # distance: the bridge drops by distance (below), agents hear what passes
    range_m: 0.0            # beyond it every packet between two agents is dropped; 0 = comm.range_m
    loss_at_range: 0.6      # p(d) = loss + (loss_at_range - loss) (d / range_m)^exponent
    exponent: 2.0
    channel:                # a shared channel (lockstep and wildfire_sim: in software)
      mac: none             # none: every pair an independent pipe; aloha | csma: a beacon is one
                            # transmission, lost where another one a receiver hears overlaps it
      rate_mbps: 6.0        # airtime = preamble + 8 beacon_bytes / rate
      sense_range_m: 0.0    # csma: a sender senses transmissions within this; 0 = the radio's range
      queue_packets: 50     # a sender's queue (in software a sender has one beacon a step)
      beacon_bytes: 128     # one peer state on the air, headers (RTPS, UDP, IP) included
      preamble_us: 20.0     # added to every airtime
      backoff_us: 100.0     # csma: mean of the exponential wait before sensing again
      carries: all          # the lab's medium: all (Fast DDS's own traffic on the air too) |
                            # user_data (the peer states alone, as the software channel)

battery:                    # limited flight time (not in the paper; its future work): off
  enabled: false            # on: each UAV flies on a battery, returns to its pad, charges, and
                            # the spares take over (scripts/scenarios/battery.yaml)
  capacity_wh: 10.0         # scaled to the 10-min run: ~3 min of flight (a real pack: 20-30 min)
  hover_w: 150.0            # the draw in the air at rest, a ~2 kg multirotor
  speed_w_per_mps2: 0.5     # + 0.5 |v_xy|^2: 200 W at the 10 m/s cruise
  climb_w_per_mps: 40.0     # + 40 max(v_z, 0): climbing at 10 m/s draws 550 W
  reserve_wh: 1.0           # turns home at the energy to fly there + this
  charge_w: 600.0           # the pad restores 10 Wh in a minute (a battery swap, in effect)
  spares: 0                 # of team.uavs, the highest ids start parked, charged and ready

output:
  metrics_every: 1          # metrics every step (cheap: a sweep over FOV row segments)
  fire_every: 1000          # fire/<step>.npy every 1000 steps (4 MB each): ~35 MB a run
  progress: true
  plots: true
