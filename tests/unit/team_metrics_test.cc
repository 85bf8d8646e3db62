#include "metrics/team_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace wildfire {
namespace {

// A 100 m field: I = 20 (border, phi = 0.08) for x < 50, I = 200 (core) for x >= 50 and y >= 80.
FireView MakeView(const Scenario& s) {
  FireView v(GridSpec::FromConfig(s.field));
  const GridSpec& g = v.grid();
  std::vector<float> tile(g.tile_cells * g.tile_cells);
  for (int t = 0; t < g.tiles(); ++t) {
    const CellBox b = v.TileBox(t);
    for (int j = b.y0; j <= b.y1; ++j)
      for (int i = b.x0; i <= b.x1; ++i)
        tile[(j - b.y0) * g.tile_cells + (i - b.x0)] = i < 50 ? 20.0f : (j >= 80 ? 200.0f : 0.0f);
    v.SetTile(t, tile.data());
  }
  v.SetRevision(0, 0, 1.0);
  return v;
}

TEST(TeamMetricsTest, CostsFractionsAndTeamGeometryByHand) {
  Scenario s;
  s.field.size_x_m = s.field.size_y_m = 100;
  s.camera.theta1_deg = s.camera.theta2_deg = 45;
  const Camera cam = Camera::FromConfig(s.camera);
  const FireView view = MakeView(s);
  const FireStats stats(cam, view);
  EXPECT_EQ(stats.fire_cells(), 50 * 100 + 50 * 20);
  EXPECT_EQ(stats.border_cells(), 50 * 100);
  const double phi = cam.kappa * (cam.i_max - 20);
  // UAVs over [0,40]x[0,40] and [20,60]x[0,40] (z = 20): overlap [20,40]x[0,40].
  const std::vector<Vec3> team{{20, 20, 20}, {40, 20, 20}};
  const TeamMetrics m = ComputeTeamMetrics(s, cam, view.grid(), stats, team);
  const double f = cam.F(20), h1 = 1 / (1 / f + 1 / cam.w), h2 = 1 / (2 / f + 1 / cam.w);
  const double uncovered = cam.w * phi * 5000;
  EXPECT_NEAR(m.cost_uncovered, uncovered, 1e-9 * uncovered);
  // Border cells covered: x in [0,50) within [0,60] -> 50 columns x 40 rows; 800 of them twice.
  const double expect = uncovered - (cam.w - h1) * phi * (2000 - 800) - (cam.w - h2) * phi * 800;
  EXPECT_NEAR(m.cost, expect, 1e-9 * expect);
  EXPECT_NEAR(m.border_covered_frac, 2000.0 / 5000, 1e-12);
  EXPECT_NEAR(m.fire_covered_frac, 2000.0 / 6000, 1e-12);
  EXPECT_NEAR(m.phi_covered_frac, 0.4, 1e-12);
  EXPECT_DOUBLE_EQ(m.min_sep_m, 20.0);
  EXPECT_EQ(m.pairs_below_d, 1);
  EXPECT_EQ(m.comm_components, 1);
  EXPECT_DOUBLE_EQ(m.mean_alt_m, 20.0);
}

TEST(TeamMetricsTest, NoUavMeansUncoveredCostAndSplitGraph) {
  Scenario s;
  s.field.size_x_m = s.field.size_y_m = 100;
  const Camera cam = Camera::FromConfig(s.camera);
  const FireView view = MakeView(s);
  const FireStats stats(cam, view);
  const TeamMetrics none = ComputeTeamMetrics(s, cam, view.grid(), stats, {});
  EXPECT_DOUBLE_EQ(none.cost, none.cost_uncovered);
  EXPECT_TRUE(std::isnan(none.min_sep_m));
  s.comm.range_m = 10;
  const TeamMetrics apart =
      ComputeTeamMetrics(s, cam, view.grid(), stats, {{10, 10, 0}, {90, 90, 0}, {91, 90, 0}});
  EXPECT_EQ(apart.comm_components, 2);
  EXPECT_EQ(apart.agents_alive, 3);
}

}  // namespace
}  // namespace wildfire
