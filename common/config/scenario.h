// The scenario: every parameter of a run, as plain structs. The embedded
// default is the paper's scenario (docs/model.md; scripts/scenarios/paper.yaml); a YAML file
// overrides any subset (see load_scenario.h). Units are SI unless the suffix says so.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "types/geometry.h"
#include "util/rng.h"

namespace wildfire {

struct FieldConfig {
  double size_x_m = 1000.0;
  double size_y_m = 1000.0;
  double cell_m = 1.0;
  int tile_cells = 64;  // tiles of tile_cells x tile_cells cells (the DDS unit)
};

struct IgnitionConfig {
  double x_m = 500.0;
  double y_m = 500.0;
  int points = 5;
  double radius_m = 5.0;  // front points drawn uniformly in this disc
};

// One of several ignitions (fire.ignitions): where, when (simulated s) and how big.
struct Ignition {
  double x_m = 500.0, y_m = 500.0, t_s = 0.0;
  double points = 5;  // a whole number: front points drawn in the disc
  double radius_m = 5.0;
};

// The wind's means from t_s on (fire.wind_schedule), each step's draw around them with the
// fire's wind_speed_sd and wind_dir_sd_rad.
struct WindChange {
  double t_s = 0.0, speed_mean = 5.0, dir_mean_rad = 0.0;
};

// A strip that does not burn (fire.breaks): the cells whose centre lies within width_m / 2 of
// the segment from (x0_m, y0_m) to (x1_m, y1_m): a river, a road; a lake is a wide short one.
struct Firebreak {
  double x0_m = 0, y0_m = 0, x1_m = 0, y1_m = 0, width_m = 10.0;
};

struct FireConfig {
  double ros_mps = 2.0;          // uniform steady-state rate of spread R
  std::string ros_raster;        // optional .npy (float, shape ny x nx, row = y) of R in m/s
  double wind_speed_mean = 5.0;  // mu_U
  double wind_speed_sd = 2.0;    // sd_U
  double wind_dir_mean_rad = 0.39269908169872414;  // mu_Theta = pi/8, clockwise from +y
  double wind_dir_sd_rad = 1.0;
  double decay_per_s = 0.01;  // lambda
  double sigma_x_m = 8.0;
  double sigma_y_m = 8.0;
  double amplitude = 1000.0;     // A, heat release per source
  double truncate_sigmas = 3.0;  // Gaussian stamp cut at this many sigma
  int publish_every = 10;        // steps between published fire views (camera frames)
  IgnitionConfig ignition;
  // Several ignitions, each with its place, time and size; empty: the one fire.ignition at 0 s.
  std::vector<Ignition> ignitions;
  // The wind's means changing during the run, in time order; before the first change (or
  // without any) wind_speed_mean and wind_dir_mean_rad.
  std::vector<WindChange> wind_schedule;
  std::vector<Firebreak> breaks;
};

// The most ignitions a scenario may list (the run's books tag a burning cell's fires as one
// 64-bit mask: metrics/fire_watch.h).
constexpr int kMaxIgnitions = 64;

// The run's ignitions in order: fire.ignitions, or the one fire.ignition at 0 s.
inline std::vector<Ignition> IgnitionsOf(const FireConfig& f) {
  if (!f.ignitions.empty()) return f.ignitions;
  return {{f.ignition.x_m, f.ignition.y_m, 0.0, static_cast<double>(f.ignition.points),
           f.ignition.radius_m}};
}

struct CameraConfig {
  double focal_b = 10.0;        // b
  double pixel_area_s1 = 1e-4;  // S1
  double theta1_deg = 30.0;     // half-angle along x
  double theta2_deg = 45.0;     // half-angle along y
  double i_min = 5.0;
  double i_max = 100.0;
  double kappa = 1e-3;
  double w = 0.05;  // prior of uncovered points, > f(z_max)
};

struct TeamConfig {
  int uavs = 10;
  double start_x_m = 300.0;
  double start_y_m = 300.0;
  double start_radius_m = 60.0;  // start positions drawn in this disc, on the ground
  double start_min_spacing_m = 12.0;
};

struct ControlConfig {
  Vec3 rendezvous = Vec3(500.0, 500.0, 60.0);  // p_r
  double safe_distance_m = 30.0;               // d
  double k_s = 2000.0;
  double k_r = 0.5;
  double k_d = 0.5;
  double nu = 6e5;
  double max_speed_mps = 10.0;
  double z_min_m = 15.0;
  double z_max_m = 150.0;
  double max_pd_step_m = 0.5;  // |p_d(k+1) - p_d(k)| saturation per step
  double max_pd_lead_m = 5.0;  // |p_d - p| saturation (p_d stays reachable)
  // Which controller flies the team (common/control/controller.h): "paper" (eqs. 16-24), or a
  // baseline to compare it with: "lawnmower" (a fixed sweep of a box, blind to the fire) or
  // "border" (to the nearest fire border cell its camera sees, by potential fields, with no
  // coverage gradient). Every mode runs each with the same messages.
  std::string kind = "paper";
  // The lawnmower: UAV i of N sweeps the i-th of N strips of [x0, x1] x [y0, y1] (x1, y1 = 0:
  // the field's far edges) in lanes one footprint wide at z_m, back and forth along its path
  // at speed_mps (its target moves on a fixed timetable: no state beyond the step).
  struct Lawnmower {
    double x0_m = 0, y0_m = 0, x1_m = 0, y1_m = 0;
    double z_m = 60.0;
    double speed_mps = 5.0;
  } lawnmower;
  // The border follower: attraction k_b to the nearest border cell (I_min <= I < I_max) in its
  // FOV, altitude held at z_m, the repulsion of eq. 22; seeing no border, it flies to p_r (k_r).
  struct Border {
    double z_m = 60.0;
    double k_b = 0.5;
  } border;
};

struct CommConfig {
  double range_m = 100.0;  // r
  double loss = 0.0;
  int delay_steps = 0;
  // Free-running mode: a neighbour's state is used while younger than this
  // (simulated seconds since it arrived).
  double max_age_s = 1.0;
  // Free-running mode: a UAV sends its state to its peers every beacon_period_s
  // (simulated s, a whole number of steps); 0: every step, the paper. An
  // experiment knob that trades the neighbours' freshness for deliveries.
  double beacon_period_s = 0.0;
};

// A scheduled cut of the network lab: from from_s to until_s (simulated
// seconds), no packet crosses between the groups (UAV ids).
struct Partition {
  double from_s = 0, until_s = 0;
  std::vector<std::vector<int>> groups;
};

// The emulated network of the lab mode (run_swarm.sh --netns): impairments of
// real packets between the processes' network namespaces.
struct NetworkConfig {
  double loss = 0.0;     // probability a packet is dropped (nftables, per packet)
  double rate_kbit = 0;  // each agent's outgoing rate limit (tbf), 0: unlimited
  double delay_ms = 0;   // extra one-way latency of each packet, on the sender's egress
  double jitter_ms =
      0;  // each packet's delay uniform in [delay_ms - jitter_ms, delay_ms + jitter_ms]
  // agents: between agents only (the fire server is the UAVs' own cameras and
  // the ground station the experimenter's log); all: every packet of the lab.
  std::string scope = "agents";
  std::vector<Partition> partitions;
  // The radio (network.radio): fixed, loss is the same at every distance and
  // the agents keep their own range rule; distance, the lab's bridge drops a
  // packet between two agents d apart with p(d) = loss + (loss_at_range - loss)
  // (d / range_m)^exponent, and every packet beyond range_m, from their live
  // positions; the agents then hear what the network lets through.
  struct Radio {
    std::string model = "fixed";
    double range_m = 0;  // 0: comm.range_m
    double loss_at_range = 0.6;
    double exponent = 2;
    // A shared channel (network.radio.channel; common/radio/channel.h, docs/model.md 6.1):
    // none, every pair an independent pipe; aloha or csma, a beacon is one transmission of
    // beacon_bytes for its airtime, lost at a receiver that hears another overlap it. Run in
    // software (lockstep, wildfire_sim): each UAV's beacon at a seeded offset within its step.
    struct Channel {
      std::string mac = "none";
      double rate_mbps = 6.0;
      double sense_range_m = 0;  // csma: senses within this; 0: the radio's range
      int queue_packets = 50;    // a sender's queue (the lab's medium and the software channel)
      int beacon_bytes = 128;    // one state on the air: CDR, RTPS, UDP and IP headers
      double preamble_us = 20;   // added to every airtime
      double backoff_us = 100;   // csma: mean of the exponential wait before sensing again
      // The lab's medium: all (every UDP packet between agents, Fast DDS's discovery,
      // liveliness, heartbeats and acknacks too) or user_data (the peer states only, the rest
      // off the channel, as the software channel, which carries the peer states alone).
      std::string carries = "all";
    } channel;
  } radio;
};

// The largest network.radio.channel.queue_packets: a receiver loses at most (team - 1) x
// (this + 1) copies in one step (every sender's queue and its new beacon settling at once).
constexpr int kMaxQueuePackets = 100000;

// The shared channel is on (network.radio.channel.mac is not none).
inline bool ChannelOn(const NetworkConfig& n) { return n.radio.channel.mac != "none"; }

// The distance radio is on: the network, not the agents, decides who hears whom.
inline bool RadioByDistance(const NetworkConfig& n) { return n.radio.model == "distance"; }

// Limited flight time (off by default): each UAV carries a battery it draws by flight; at
// the energy it needs to fly home plus reserve_wh it returns to its pad (its start position),
// lands, charges (or has its battery swapped) at charge_w and waits ready; the `spares` highest
// ids start parked, charged and ready, and a ready UAV takes off when the UAVs it hears on the
// pads outnumber the spares (docs/model.md, "Limited flight time").
struct BatteryConfig {
  bool enabled = false;
  double capacity_wh = 10.0;
  double hover_w = 150.0;         // the draw in the air at rest
  double speed_w_per_mps2 = 0.5;  // + this * |v_xy|^2
  double climb_w_per_mps = 40.0;  // + this * max(v_z, 0)
  double reserve_wh = 1.0;        // margin over the energy to fly home
  double charge_w = 600.0;        // the pad's rate
  int spares = 0;                 // of team.uavs, the highest ids
};

struct OutputConfig {
  int metrics_every = 1;
  int fire_every = 1000;
  bool progress = true;
  bool plots = true;
};

struct Scenario {
  uint64_t seed = 1;
  int steps = 6000;
  double dt_s = 0.1;
  FieldConfig field;
  FireConfig fire;
  CameraConfig camera;
  TeamConfig team;
  ControlConfig control;
  CommConfig comm;
  NetworkConfig network;
  BatteryConfig battery;
  OutputConfig output;
};

// Every how many steps a UAV sends its state to its peers (comm.beacon_period_s).
inline int BeaconEverySteps(const Scenario& s) {
  return s.comm.beacon_period_s > 0 ? static_cast<int>(std::lround(s.comm.beacon_period_s / s.dt_s))
                                    : 1;
}
// UAV id's phase in the beacon period, 0 .. BeaconEverySteps - 1: a seeded hash of (seed, id),
// so the team's beacons spread over the period as independent radios' would (not all in one
// step). 0 without a beacon period.
inline int BeaconPhase(const Scenario& s, int id) {
  const int every = BeaconEverySteps(s);
  if (every == 1) return 0;
  return static_cast<int>(
      HashWords(s.seed, static_cast<uint64_t>(Stream::kBeacon), static_cast<uint64_t>(id)) %
      static_cast<uint64_t>(every));
}
// UAV id's state of step k goes to the peers too: k + its phase a multiple of BeaconEverySteps
// (the agents send by it, the station counts by it, the software radio carries by it).
inline bool IsBeaconStep(const Scenario& s, int step, int id) {
  return (step + BeaconPhase(s, id)) % BeaconEverySteps(s) == 0;
}

// The range beyond which the network drops every packet between two agents
// (network.radio.range_m, 0: comm.range_m); the agents' own range without the distance radio.
inline double HearingRangeM(const Scenario& s) {
  if (RadioByDistance(s.network) && s.network.radio.range_m > 0) return s.network.radio.range_m;
  return s.comm.range_m;
}

}  // namespace wildfire
