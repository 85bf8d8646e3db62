#include "metrics/team_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "test_views.h"
#include "util/rng.h"

namespace wildfire {
namespace {

// A 100 m field: I = 20 (border, phi = 0.08) for x < 50, I = 200 (core) for x >= 50 and y >= 80.
FireView MakeView(const Scenario& s) {
  return ViewOf(GridSpec::FromConfig(s.field),
                [](int i, int j) { return i < 50 ? 20.0f : (j >= 80 ? 200.0f : 0.0f); });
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

// The row prefix sums, eight rows side by side (AVX) or one after another, equal sums
// taken here along each row from the box's first column, in the same order, bit for bit.
TEST(TeamMetricsTest, FireStatsPrefixSumsEqualARowByRowSum) {
  Scenario s;
  s.field.size_x_m = 300;
  s.field.size_y_m = 203;  // 203 rows: the last block of eight is partial
  s.field.tile_cells = 32;
  FireView view(GridSpec::FromConfig(s.field));
  const GridSpec& g = view.grid();
  Rng rng(3, Stream::kFire);
  std::vector<float> tile(g.tile_cells * g.tile_cells);
  for (int t = 0; t < g.tiles(); ++t) {
    for (float& x : tile)
      x = rng.Uniform() < 0.3   ? 0.0f
          : rng.Uniform() < 0.1 ? (rng.Uniform() < 0.5 ? 10.0f : 200.0f)  // I_min, I_max
                                : static_cast<float>(160 * rng.Uniform());
    view.SetTile(t, tile.data());
  }
  view.SetRevision(0, 0, 0.5);  // exact: some cells sit at I_min and I_max
  const Camera cam = Camera::FromConfig(s.camera);
  FireStats vec, scalar;
  vec.Rebuild(cam, view, true);
  scalar.Rebuild(cam, view, false);
  const CellBox& box = vec.box();
  ASSERT_FALSE(box.empty());
  int fire_total = 0, border_total = 0;
  double phi_total = 0.0;
  int checked = 0;
  for (int iy = box.y0; iy <= box.y1; ++iy) {
    std::vector<double> phi(1, 0.0);
    std::vector<int> fire(1, 0), border(1, 0);
    for (int ix = box.x0; ix <= box.x1; ++ix) {
      const double I = view.Intensity(ix, iy);
      phi.push_back(phi.back() + cam.Phi(I));
      fire.push_back(fire.back() + (I >= cam.i_min));
      border.push_back(border.back() + (I >= cam.i_min && I < cam.i_max));
    }
    fire_total += fire.back();
    border_total += border.back();
    phi_total += phi.back();
    for (int k = 0; k < 6; ++k) {
      const int a = box.x0 + static_cast<int>((box.x1 - box.x0 + 1) * rng.Uniform());
      const int b = a + static_cast<int>((box.x1 - a + 1) * rng.Uniform());
      for (const FireStats* st : {&vec, &scalar}) {
        double p;
        int f, bd;
        st->RowSums(iy, a, b, &p, &f, &bd);
        EXPECT_EQ(p, phi[b - box.x0 + 1] - phi[a - box.x0]) << "row " << iy;
        EXPECT_EQ(f, fire[b - box.x0 + 1] - fire[a - box.x0]);
        EXPECT_EQ(bd, border[b - box.x0 + 1] - border[a - box.x0]);
      }
      ++checked;
    }
  }
  for (const FireStats* st : {&vec, &scalar}) {
    EXPECT_EQ(st->fire_cells(), fire_total);
    EXPECT_EQ(st->border_cells(), border_total);
    EXPECT_EQ(st->phi_sum(), phi_total);
  }
  EXPECT_GT(fire_total, 0);
  EXPECT_GT(border_total, 0);
  EXPECT_EQ(checked, 6 * (box.y1 - box.y0 + 1));
}

}  // namespace
}  // namespace wildfire
