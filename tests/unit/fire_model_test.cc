#include "model/fire_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "model/fire_view.h"

namespace wildfire {
namespace {

Scenario SmallFire(uint64_t seed) {
  Scenario s;
  s.seed = seed;
  s.field.size_x_m = 120;
  s.field.size_y_m = 120;
  s.field.cell_m = 1.0;
  s.field.tile_cells = 16;
  s.fire.ignition = {60, 50, 5, 3};
  return s;
}

TEST(FireModelTest, SameSeedSameFireOtherSeedOtherFire) {
  FireModel a(SmallFire(7)), b(SmallFire(7)), c(SmallFire(8));
  for (int k = 0; k < 300; ++k) {
    a.Step();
    b.Step();
    c.Step();
  }
  EXPECT_EQ(a.undecayed(), b.undecayed());
  EXPECT_EQ(a.sources().size(), b.sources().size());
  EXPECT_NE(a.undecayed(), c.undecayed());
  EXPECT_GT(a.sources().size(), 20u) << "the fire should have grown";
}

TEST(FireModelTest, FireGrowsDownwindAndOnlyFromFrontPoints) {
  FireModel f(SmallFire(3));
  for (int k = 0; k < 600; ++k) f.Step();
  double mean_dy = 0;
  for (const auto& s : f.sources()) mean_dy += s.y_m - 50;
  mean_dy /= f.sources().size();
  EXPECT_GT(mean_dy, 2.0) << "wind blows toward +y (Theta ~ pi/8 from north)";
  // Every source sits in a burned cell and no cell holds two sources.
  std::vector<int> count(f.grid().cells(), 0);
  for (const auto& s : f.sources()) {
    const int ix = f.grid().CellX(s.x_m), iy = f.grid().CellY(s.y_m);
    ASSERT_TRUE(f.Burned(ix, iy));
    EXPECT_EQ(++count[f.grid().Index(ix, iy)], 1);
  }
}

// The incremental field equals a brute-force re-sum over every source.
void ExpectMatchesBruteForce(const Scenario& s, int steps) {
  FireModel f(s);
  for (int k = 0; k < steps; ++k) f.Step();
  const auto& cfg = s.fire;
  const double t = f.t_s();
  const double hx = cfg.truncate_sigmas * cfg.sigma_x_m, hy = cfg.truncate_sigmas * cfg.sigma_y_m;
  double max_rel = 0, peak = 0;
  for (int iy = 0; iy < f.grid().ny; ++iy)
    for (int ix = 0; ix < f.grid().nx; ++ix) {
      const double x = (ix + 0.5) * s.field.cell_m, y = (iy + 0.5) * s.field.cell_m;
      double brute = 0;
      for (const auto& src : f.sources()) {
        const double dx = x - src.x_m, dy = y - src.y_m;
        if (std::fabs(dx) > hx || std::fabs(dy) > hy) continue;
        brute += cfg.amplitude / (2 * M_PI * cfg.sigma_x_m * cfg.sigma_y_m) *
                 std::exp(-(dx * dx / (2 * cfg.sigma_x_m * cfg.sigma_x_m) +
                            dy * dy / (2 * cfg.sigma_y_m * cfg.sigma_y_m))) *
                 std::exp(-cfg.decay_per_s * (t - src.t_s));
      }
      peak = std::max(peak, brute);
      const double inc = f.Intensity(ix, iy);
      if (brute > 1e-12)
        max_rel = std::max(max_rel, std::fabs(inc - brute) / brute);
      else
        EXPECT_LT(std::fabs(inc), 1e-9);
    }
  EXPECT_GT(peak, 1.0);
  EXPECT_LT(max_rel, 1e-9);
}

TEST(FireModelTest, IncrementalIntensityEqualsBruteForceSum) {
  ExpectMatchesBruteForce(SmallFire(5), 400);
}

TEST(FireModelTest, IncrementalIntensityEqualsBruteForceAcrossRebase) {
  Scenario s = SmallFire(5);
  s.fire.decay_per_s = 0.8;  // e^{lambda t} passes e^30 at t = 37.5 s: rebases twice in 80 s
  FireModel probe(s);
  for (int k = 0; k < 800; ++k) probe.Step();
  EXPECT_GE(probe.epoch(), 2);
  ExpectMatchesBruteForce(s, 800);
}

TEST(FireModelTest, DirtyTilesCoverEveryChange) {
  Scenario s = SmallFire(9);
  FireModel f(s);
  FireView view(f.grid());
  PublishFire(f, &view);
  for (int k = 0; k < 250; ++k) {
    f.Step();
    if (k % 7 == 0) PublishFire(f, &view);
  }
  PublishFire(f, &view);
  for (int iy = 0; iy < f.grid().ny; ++iy)
    for (int ix = 0; ix < f.grid().nx; ++ix)
      ASSERT_EQ(view.Undecayed(ix, iy), static_cast<float>(f.undecayed()[f.grid().Index(ix, iy)]));
  EXPECT_NEAR(view.Intensity(60, 50), f.Intensity(60, 50), 1e-6 * f.Intensity(60, 50));
}

// Harder fires: several ignitions on time, firebreaks, a wind schedule.

int BurnedIn(const FireModel& f, int x0, int x1, int y0, int y1) {
  int n = 0;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) n += f.Burned(x, y);
  return n;
}

TEST(FireModelTest, EachIgnitionLightsAtItsTime) {
  Scenario s = SmallFire(4);
  s.fire.ignitions = {{30, 30, 0.0, 4, 2}, {90, 90, 5.0, 4, 2}};
  FireModel f(s);
  EXPECT_GT(BurnedIn(f, 25, 35, 25, 35), 0) << "the first at 0 s";
  EXPECT_EQ(BurnedIn(f, 80, 100, 80, 100), 0);
  EXPECT_EQ(f.pending_ignitions(), 1u);
  for (int k = 0; k < 49; ++k) f.Step();
  EXPECT_EQ(BurnedIn(f, 80, 100, 80, 100), 0) << "not before 5 s";
  f.Step();  // t = 5.0 s
  EXPECT_GT(BurnedIn(f, 85, 95, 85, 95), 0) << "the second at 5 s";
  EXPECT_EQ(f.pending_ignitions(), 0u);
  // The one fire.ignition is a list of one: the same fire as that list.
  Scenario one = SmallFire(4), listed = SmallFire(4);
  listed.fire.ignitions = {{60, 50, 0.0, 5, 3}};
  FireModel a(one), b(listed);
  for (int k = 0; k < 200; ++k) {
    a.Step();
    b.Step();
  }
  EXPECT_EQ(a.undecayed(), b.undecayed());
}

TEST(FireModelTest, AFirebreakDoesNotBurnAndHoldsTheFront) {
  Scenario s = SmallFire(5);
  s.fire.wind_dir_mean_rad = 0;  // toward +y
  s.fire.wind_dir_sd_rad = 0.2;
  s.fire.breaks = {{0, 70, 120, 70, 6}};  // a road across the field at y = 70, 6 m wide
  FireModel f(s);
  for (int y = 67; y <= 72; ++y)
    for (int x = 0; x < 120; ++x) EXPECT_TRUE(f.Unburnable(x, y)) << x << "," << y;
  EXPECT_FALSE(f.Unburnable(60, 66));
  EXPECT_FALSE(f.Unburnable(60, 73));
  for (int k = 0; k < 1500; ++k) f.Step();
  EXPECT_GT(BurnedIn(f, 0, 119, 60, 66), 0) << "the fire reached the road";
  EXPECT_EQ(BurnedIn(f, 0, 119, 67, 72), 0) << "the road never burns";
  EXPECT_EQ(BurnedIn(f, 0, 119, 73, 119), 0) << "nor does anything beyond it";
  // Without the road the same fire crosses y = 73.
  s.fire.breaks.clear();
  FireModel open(s);
  for (int k = 0; k < 1500; ++k) open.Step();
  EXPECT_GT(BurnedIn(open, 0, 119, 73, 119), 0);
}

TEST(FireModelTest, TheWindFollowsItsSchedule) {
  Scenario s = SmallFire(6);
  s.fire.wind_dir_mean_rad = 0;  // +y at first
  s.fire.wind_schedule = {{30.0, 8.0, M_PI}, {60.0, 2.0, M_PI / 2}};
  FireModel f(s);
  double speed, dir;
  f.WindMeans(29.9, &speed, &dir);
  EXPECT_EQ(speed, s.fire.wind_speed_mean);
  EXPECT_EQ(dir, 0.0);
  f.WindMeans(30.0, &speed, &dir);
  EXPECT_EQ(speed, 8.0);
  EXPECT_EQ(dir, M_PI);
  f.WindMeans(1e6, &speed, &dir);
  EXPECT_EQ(dir, M_PI / 2);
  // With the wind turned to -y from 30 s, the fire's late sources lie south of the early ones.
  Scenario steady = SmallFire(6);
  steady.fire.wind_dir_mean_rad = 0;
  FireModel a(s), b(steady);
  for (int k = 0; k < 550; ++k) {
    a.Step();
    b.Step();
  }
  auto late_mean_y = [](const FireModel& m) {
    double sum = 0;
    int n = 0;
    for (const auto& src : m.sources())
      if (src.t_s > 35) sum += src.y_m, ++n;
    return n ? sum / n : 0.0;
  };
  EXPECT_LT(late_mean_y(a), late_mean_y(b) - 5);
}

}  // namespace
}  // namespace wildfire
