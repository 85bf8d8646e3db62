// Accumulates a run's headline figures from its metrics and UAV rows.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "metrics/team_metrics.h"
#include "types/uav_state.h"

namespace wildfire {

struct AltitudeRange {
  double min_m = 0, max_m = 0;
};

class RunSummary {
 public:
  // The paper checks read the team at these steps (docs/model.md section 7).
  static constexpr int kCoverageFrom = 1500, kSeparationAfter = 500;

  // A loss is recorded before the step it happens at.
  struct Loss {
    int step = 0, uav_id = 0;
    int rejoined_step = -1;    // -1: did not rejoin
    double border_before = 0;  // border coverage at the step before the loss
    int recovery_steps = -1;   // steps until border coverage was back within 1 point (-1: never)
  };

  void AddStep(int step, const TeamMetrics& m, const std::vector<UavState>& alive);
  void AddLostAgent(int step, int uav_id);
  void AddRejoin(int step, int uav_id);

  double final_cost = 0, cost_sum = 0;
  double border_sum = 0, border_sum_from = 0;
  int rows = 0, rows_from = 0;
  double min_sep_m = -1, min_sep_after_m = -1;
  int all_see_fire_step = -1;
  long msgs_delivered = 0, msgs_dropped = 0;
  long uav_steps = 0;  // UAVs in the roster, summed over the steps added
  // From the camera frames (FireWatch): cells ever in Q, those never in a FOV while in Q,
  // and per ignition the time it was first seen (-1: never).
  int fire_cells_ever = 0, fire_cells_never_covered = 0;
  std::vector<double> ignitions_seen_s;
  std::map<int, AltitudeRange> altitude_at;  // every 1000 steps
  std::vector<Loss> losses;
  int last_step = -1;
  double last_border = 0;  // border coverage of the last step added
};

}  // namespace wildfire
