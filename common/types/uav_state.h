// What one UAV is and publishes at a step, and a neighbour's pose as the radio
// delivered it. Value types shared by the controller, the link model, the
// protocol and the metrics.
#pragma once

#include "types/geometry.h"

namespace wildfire {

struct UavState {
  int id = 0;
  int step = 0;               // the step this state belongs to
  Vec3 p = Vec3::Zero();      // position [m]
  Vec3 v = Vec3::Zero();      // velocity of the last step [m/s]
  int zeta = 0;               // 1 while the FOV meets the fire (eq. 24)
  bool has_pd = false;        // p_d exists once the UAV first saw fire
  Vec3 pd = Vec3::Zero();     // virtual desired position (eq. 19) [m]
  bool airborne = false;      // z_min_m reached once
  int neighbors = 0;          // physical neighbours heard this step
  int sensing_neighbors = 0;  // of those, the ones whose FOV overlaps this one's
  double local_cost = 0.0;    // this UAV's part of O as it sees it
  Vec3 grad = Vec3::Zero();   // dO/dp_i as it sees it
  int msgs_delivered = 0;     // neighbour states that reached it this step
  int msgs_dropped = 0;       // in range but lost
  // Limited flight time (control/battery.h; 0 and 0 without the battery).
  int phase = 0;           // Phase: flying, returning, charging, ready
  double energy_wh = 0.0;  // left in the battery
};

// A neighbour's pose as received over the (simulated) link.
struct NeighborPose {
  int id = 0;
  Vec3 p = Vec3::Zero();
  int phase = 0;  // its UavState::phase (control/battery.h)
};

}  // namespace wildfire
