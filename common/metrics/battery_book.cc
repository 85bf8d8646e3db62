#include "metrics/battery_book.h"

#include <algorithm>

#include "control/battery.h"

namespace wildfire {

void BatteryBook::AddStep(int step, const TeamMetrics& m, const std::vector<UavState>& alive) {
  int flying = 0;
  for (const auto& u : alive) {
    min_energy_wh_ = any_ ? std::min(min_energy_wh_, u.energy_wh) : u.energy_wh;
    any_ = true;
    const auto phase = static_cast<Phase>(u.phase);
    flying += phase == Phase::kFlying;
    auto last = phase_.find(u.id);
    const auto was = last == phase_.end() ? phase : static_cast<Phase>(last->second);
    phase_[u.id] = u.phase;
    if (was == Phase::kFlying && phase == Phase::kReturning) {
      open_[u.id] = away_.size();
      away_.push_back({u.id, step, -1, -1});
    }
    auto open = open_.find(u.id);
    if (open == open_.end()) continue;
    Away& a = away_[open->second];
    if (a.landed_step < 0 && phase == Phase::kCharging) a.landed_step = step;
    if (phase == Phase::kFlying) {
      a.back_step = step;
      open_.erase(open);
    }
  }
  const int need = s_.team.uavs - s_.battery.spares;
  min_flying_ = min_flying_ < 0 ? flying : std::min(min_flying_, flying);
  if (flying < need) {
    ++short_steps_;
    border_short_ += m.border_covered_frac;
  } else {
    ++full_steps_;
    border_full_ += m.border_covered_frac;
  }
}

nlohmann::ordered_json BatteryBook::Json() const {
  nlohmann::ordered_json j;
  auto step_s = [&](int step) {
    return step >= 0 ? nlohmann::ordered_json(step * s_.dt_s) : nlohmann::ordered_json();
  };
  nlohmann::ordered_json away = nlohmann::ordered_json::array();
  for (const Away& a : away_)
    away.push_back({{"uav_id", a.uav_id},
                    {"from_s", step_s(a.from_step)},
                    {"landed_s", step_s(a.landed_step)},
                    {"back_s", step_s(a.back_step)}});
  j["returns"] = away_.size();
  j["away"] = away;
  j["min_flying"] = min_flying_;
  j["short_s"] = short_steps_ * s_.dt_s;
  j["mean_border_covered_frac_full"] =
      full_steps_ ? nlohmann::ordered_json(border_full_ / full_steps_) : nlohmann::ordered_json();
  j["mean_border_covered_frac_short"] = short_steps_
                                            ? nlohmann::ordered_json(border_short_ / short_steps_)
                                            : nlohmann::ordered_json();
  j["min_energy_wh"] = min_energy_wh_;
  return j;
}

}  // namespace wildfire
