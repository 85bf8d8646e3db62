// The paper scenario end to end (10 UAVs, 6000 steps, default seed): the
// results the issue asks the implementation to show.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "config/load_scenario.h"
#include "metrics/team_metrics.h"
#include "sim/world.h"

namespace wildfire {
namespace {

TEST(PaperScenarioTest, DeploysCoversTheBorderKeepsDistanceAndSpreadsAltitudes) {
  const Scenario s = DefaultScenario();
  const Camera cam = Camera::FromConfig(s.camera);
  World world(s);
  int all_see_fire = -1;
  double border_sum = 0, min_sep_after_500 = 1e9;
  int border_rows = 0;
  FireStats stats;
  int stats_rev = -1;
  std::map<int, std::pair<double, double>> alt;
  while (world.step() < s.steps) {
    world.Step();
    const int k = world.step();
    if (world.view().revision() != stats_rev) {
      stats = FireStats(cam, world.view());
      stats_rev = world.view().revision();
    }
    std::vector<Vec3> poses;
    bool all = true;
    for (const auto& u : world.uavs()) {
      poses.push_back(u.p);
      all &= u.zeta == 1;
    }
    if (all && all_see_fire < 0) all_see_fire = k;
    const TeamMetrics m = ComputeTeamMetrics(s, cam, world.view().grid(), stats, poses);
    if (k >= 1500) {
      border_sum += m.border_covered_frac;
      ++border_rows;
    }
    if (k > 500) min_sep_after_500 = std::min(min_sep_after_500, m.min_sep_m);
    if (k == 1000 || k == 3000 || k == 6000) {
      double lo = 1e9, hi = -1e9;
      for (const auto& p : poses) {
        lo = std::min(lo, p.z());
        hi = std::max(hi, p.z());
      }
      alt[k] = {lo, hi};
    }
  }
  EXPECT_GE(all_see_fire, 0);
  EXPECT_LE(all_see_fire, 1000) << "every UAV sees fire by step 1000";
  EXPECT_GE(border_sum / border_rows, 0.90) << "border coverage from step 1500";
  EXPECT_GE(min_sep_after_500, 0.8 * s.control.safe_distance_m);
  for (const auto& [k, r] : alt)
    std::printf("altitude at %d: %.1f .. %.1f m\n", k, r.first, r.second);
  EXPECT_GT(alt[6000].second - alt[6000].first, alt[1000].second - alt[1000].first - 1e-9)
      << "altitudes spread as the fire grows";
  EXPECT_GT(alt[6000].second - alt[6000].first, 30.0);
}

}  // namespace
}  // namespace wildfire
