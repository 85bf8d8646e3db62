// What the team saw of the fire over a run, for the benchmark (docs/model.md section 7):
// at each camera frame (the first step that uses it, with the team's positions then), the
// cells in Q are marked as having burned, and those whose centre lies in some UAV's FOV
// (z > 0) as seen while burning; each ignition is seen at the first frame where a seen cell
// in Q lies nearer to it than to any other ignition lit by then.
#pragma once

#include <cstdint>
#include <vector>

#include "config/scenario.h"
#include "model/coverage.h"
#include "model/fire_view.h"

namespace wildfire {

class FireWatch {
 public:
  FireWatch(const Scenario& s, const Camera& cam, const GridSpec& grid);

  // A new frame, first used at `step`, with the positions of the UAVs in the roster then.
  void OnFrame(int step, const FireView& view, const std::vector<Vec3>& alive);

  int fire_cells_ever() const { return ever_; }
  int never_covered() const { return ever_ - covered_; }
  // Per ignition (IgnitionsOf order): the simulated time it was first seen, -1 never.
  const std::vector<double>& seen_s() const { return seen_s_; }
  const std::vector<Ignition>& ignitions() const { return ignitions_; }

 private:
  void Attribute(double t, double x, double y);

  Camera cam_;
  GridSpec grid_;
  double dt_s_, i_min_;
  std::vector<Ignition> ignitions_;
  std::vector<double> seen_s_;
  int unseen_;
  std::vector<uint8_t> mark_;  // per cell: kBurned, kSeen
  int ever_ = 0, covered_ = 0;
};

}  // namespace wildfire
