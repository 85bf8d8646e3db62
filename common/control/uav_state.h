// What one UAV is and publishes at a step.
#pragma once

#include <cstdint>
#include <vector>

#include "config/scenario.h"

namespace wildfire {

struct UavState {
  int id = 0;
  int step = 0;         // the step this state belongs to
  Vec3 p;               // position [m]
  Vec3 v;               // velocity of the last step [m/s]
  int zeta = 0;         // 1 while the FOV meets the fire (eq. 24)
  bool has_pd = false;  // p_d exists once the UAV first saw fire
  Vec3 pd;              // virtual desired position (eq. 19)
  bool airborne = false;
  int neighbors = 0;    // physical neighbours heard this step
  int sensing_neighbors = 0;
  double local_cost = 0.0;  // this UAV's part of O as it sees it
  Vec3 grad;                // dO/dp_i as it sees it
  int msgs_delivered = 0;   // neighbour states that reached it this step
  int msgs_dropped = 0;     // in range but lost
};

// A neighbour's pose as received over the (simulated) link.
struct NeighborPose {
  int id = 0;
  Vec3 p;
};

// The team's start: `uavs` UAVs on the ground, drawn in a disc around the
// start point at least start_min_spacing_m apart, from the seed. Every process
// computes the same list and an agent takes its own entry.
std::vector<UavState> InitialTeam(const Scenario& s);

}  // namespace wildfire
