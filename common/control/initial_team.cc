#include "control/initial_team.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "control/battery.h"
#include "util/rng.h"

namespace wildfire {

std::vector<UavState> InitialTeam(const Scenario& s) {
  if (s.battery.enabled) {  // on the pads, full, the spares ready
    std::vector<UavState> team(s.team.uavs);
    for (int i = 0; i < s.team.uavs; ++i) {
      team[i].id = i;
      team[i].p = PadOf(s, i);
      team[i].energy_wh = s.battery.capacity_wh;
      team[i].phase =
          static_cast<int>(i >= s.team.uavs - s.battery.spares ? Phase::kReady : Phase::kFlying);
    }
    return team;
  }
  Rng rng(s.seed, Stream::kTeamStart);
  const double radius = StartDiscRadius(s.team);
  const double min2 = s.team.start_min_spacing_m * s.team.start_min_spacing_m;
  std::vector<UavState> team;
  team.reserve(s.team.uavs);
  long attempts = 0;
  while (static_cast<int>(team.size()) < s.team.uavs) {
    if (++attempts > 10000000)
      throw std::runtime_error("cannot place " + std::to_string(s.team.uavs) + " UAVs " +
                               std::to_string(s.team.start_min_spacing_m) + " m apart in a " +
                               std::to_string(radius) + " m disc");
    const double r = radius * std::sqrt(rng.Uniform());
    const double a = 2.0 * M_PI * rng.Uniform();
    Vec3 p(s.team.start_x_m + r * std::cos(a), s.team.start_y_m + r * std::sin(a), 0.0);
    p.x() = std::clamp(p.x(), 0.0, s.field.size_x_m);
    p.y() = std::clamp(p.y(), 0.0, s.field.size_y_m);
    const bool ok = std::none_of(team.begin(), team.end(), [&](const UavState& u) {
      const double dx = u.p.x() - p.x(), dy = u.p.y() - p.y();
      return dx * dx + dy * dy < min2;
    });
    if (!ok) continue;
    UavState u;
    u.id = static_cast<int>(team.size());
    u.p = p;
    team.push_back(u);
  }
  return team;
}

}  // namespace wildfire
