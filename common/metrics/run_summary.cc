#include "metrics/run_summary.h"

#include <algorithm>
#include <cmath>

namespace wildfire {

void RunSummary::AddLostAgent(int step, int uav_id) {
  Loss l;
  l.step = step;
  l.uav_id = uav_id;
  l.border_before = last_border;
  losses.push_back(l);
}

void RunSummary::AddRejoin(int step, int uav_id) {
  for (auto it = losses.rbegin(); it != losses.rend(); ++it)
    if (it->uav_id == uav_id && it->rejoined_step < 0) {
      it->rejoined_step = step;
      return;
    }
}

void RunSummary::AddStep(int step, const TeamMetrics& m, const std::vector<UavState>& alive) {
  // Recovery: border coverage back to within 1 percentage point of its value before the loss.
  for (Loss& l : losses)
    if (l.recovery_steps < 0 && m.border_covered_frac >= l.border_before - 0.01)
      l.recovery_steps = step - l.step;
  last_border = m.border_covered_frac;
  ++rows;
  last_step = step;
  final_cost = m.cost;
  cost_sum += m.cost;
  border_sum += m.border_covered_frac;
  if (step >= kCoverageFrom) {
    border_sum_from += m.border_covered_frac;
    ++rows_from;
  }
  if (!std::isnan(m.min_sep_m)) {
    if (min_sep_m < 0 || m.min_sep_m < min_sep_m) min_sep_m = m.min_sep_m;
    if (step > kSeparationAfter && (min_sep_after_m < 0 || m.min_sep_m < min_sep_after_m))
      min_sep_after_m = m.min_sep_m;
  }
  msgs_delivered += m.msgs_delivered;
  msgs_dropped += m.msgs_dropped;
  uav_steps += static_cast<long>(alive.size());
  if (all_see_fire_step < 0 && !alive.empty() &&
      std::all_of(alive.begin(), alive.end(), [](const UavState& u) { return u.zeta == 1; }))
    all_see_fire_step = step;
  auto record = [&](int at) {
    AltitudeRange r{1e300, -1e300};
    for (const auto& u : alive) {
      r.min_m = std::min(r.min_m, u.p.z());
      r.max_m = std::max(r.max_m, u.p.z());
    }
    if (!alive.empty()) altitude_at[at] = r;
  };
  if (step % 1000 == 0) record(step);
}

}  // namespace wildfire
