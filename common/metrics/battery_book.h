// What limited flight time did to a run (battery.enabled): when each UAV was away, and how
// the team's border coverage fared while it was short of UAVs in the air.
//
// A UAV is away from the step it turns home until the step it takes off again (or the end);
// the team is short at a step where fewer than team.uavs - battery.spares of the UAVs in the
// roster are flying.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <vector>

#include "config/scenario.h"
#include "metrics/team_metrics.h"
#include "types/uav_state.h"

namespace wildfire {

class BatteryBook {
 public:
  struct Away {
    int uav_id = 0;
    int from_step = 0;     // it turned home
    int landed_step = -1;  // on its pad (-1: not yet)
    int back_step = -1;    // took off again (-1: not in this run)
  };

  explicit BatteryBook(const Scenario& s) : s_(s) {}
  void AddStep(int step, const TeamMetrics& m, const std::vector<UavState>& alive);
  nlohmann::ordered_json Json() const;

  const std::vector<Away>& away() const { return away_; }
  int short_steps() const { return short_steps_; }
  int min_flying() const { return min_flying_; }
  double min_energy_wh() const { return min_energy_wh_; }

 private:
  Scenario s_;
  std::map<int, int> phase_;    // each UAV's phase at the last step added
  std::map<int, size_t> open_;  // a UAV's open away interval (index into away_)
  std::vector<Away> away_;
  int short_steps_ = 0, full_steps_ = 0, min_flying_ = -1;
  double border_short_ = 0, border_full_ = 0;
  double min_energy_wh_ = 0;
  bool any_ = false;
};

}  // namespace wildfire
