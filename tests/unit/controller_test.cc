#include "control/controller.h"

#include <gtest/gtest.h>

#include <cmath>

#include "control/initial_team.h"
#include "util/rng.h"

namespace wildfire {
namespace {

double Norm(const Vec3& a) { return std::sqrt(a.x() * a.x() + a.y() * a.y() + a.z() * a.z()); }

TEST(ControllerTest, RepulsionPushesApartAndVanishesBeyondD) {
  const Vec3 p{100, 100, 50};
  const double d = 30, nu = 6e5;
  const Vec3 u = Repulsion(p, {{1, {120, 100, 50}}}, d, nu, 0);
  EXPECT_LT(u.x(), 0) << "pushed away from the neighbour at +x";
  EXPECT_NEAR(u.y(), 0, 1e-12);
  const double dist = 20;
  EXPECT_NEAR(-u.x(), nu * (1 / dist - 1 / d) / (dist * dist * dist) * dist, 1e-9);
  const Vec3 closer = Repulsion(p, {{1, {110, 100, 50}}}, d, nu, 0);
  EXPECT_GT(Norm(closer), Norm(u)) << "stronger when closer";
  EXPECT_EQ(Norm(Repulsion(p, {{1, {130, 100, 50}}}, d, nu, 0)), 0.0) << "zero at d";
  EXPECT_EQ(Norm(Repulsion(p, {{1, {100, 100, 85}}}, d, nu, 0)), 0.0) << "3-D distance, beyond d";
  const Vec3 z = Repulsion(p, {{1, {100, 100, 60}}}, d, nu, 0);
  EXPECT_LT(z.z(), 0) << "pushed down from a neighbour above";
}

// A fire field that is Q for x >= 60 m only.
struct HalfPlaneView {
  GridSpec g;
  HalfPlaneView() {
    FieldConfig f;
    f.size_x_m = f.size_y_m = 200;
    g = GridSpec::FromConfig(f);
  }
  const GridSpec& grid() const { return g; }
  double Intensity(int ix, int) const { return ix >= 60 ? 50.0 : 0.0; }
};

TEST(ControllerTest, ZetaFlipsExactlyWhenFovMeetsQ) {
  CameraConfig cc;
  cc.theta1_deg = 45;
  const Camera cam = Camera::FromConfig(cc);
  HalfPlaneView view;
  const double z = 20;  // half-width 20 m along x
  EXPECT_FALSE(EvaluateCoverage(cam, view, {39.999, 100, z}, {}).sees_fire);
  EXPECT_TRUE(EvaluateCoverage(cam, view, {40.0, 100, z}, {}).sees_fire)
      << "edge at x = 60 touches Q";
  EXPECT_TRUE(EvaluateCoverage(cam, view, {40.001, 100, z}, {}).sees_fire);
}

TEST(ControllerTest, StepSetsZetaAndStartsPdAtThePosition) {
  Scenario s;
  s.field.size_x_m = s.field.size_y_m = 200;
  s.camera.theta1_deg = 45;
  const Camera cam = Camera::FromConfig(s.camera);
  FireView empty(GridSpec::FromConfig(s.field));
  FireView fire(GridSpec::FromConfig(s.field));
  std::vector<float> tile(64 * 64, 50.0f);
  for (int t = 0; t < fire.grid().tiles(); ++t) fire.SetTile(t, tile.data());
  fire.SetRevision(0, 0, 1.0);
  UavState u;
  u.p = {100, 100, 40};
  u.airborne = true;
  const UavState a = StepUav(s, cam, u, {}, empty);
  EXPECT_EQ(a.zeta, 0);
  EXPECT_FALSE(a.has_pd);
  EXPECT_GT(a.p.x(), u.p.x()) << "no fire in view: heads for the rendezvous at (500, 500, 60)";
  EXPECT_GT(a.p.z(), u.p.z());
  const UavState b = StepUav(s, cam, u, {}, fire);
  EXPECT_EQ(b.zeta, 1);
  ASSERT_TRUE(b.has_pd);
  EXPECT_LE(Norm({b.pd.x() - u.p.x(), b.pd.y() - u.p.y(), b.pd.z() - u.p.z()}),
            s.control.max_pd_step_m + 1e-12);
}

TEST(ControllerTest, SpeedAndAltitudeLimitsHold) {
  Scenario s;
  const Camera cam = Camera::FromConfig(s.camera);
  FireView view(GridSpec::FromConfig(s.field));
  Rng rng(11, Stream::kFire);
  for (int trial = 0; trial < 500; ++trial) {
    UavState u;
    u.id = 0;
    u.airborne = trial % 2 == 0;
    u.p = {1000 * rng.Uniform(), 1000 * rng.Uniform(),
           u.airborne ? s.control.z_min_m + (s.control.z_max_m - s.control.z_min_m) * rng.Uniform()
                      : s.control.z_min_m * rng.Uniform()};
    std::vector<NeighborPose> nb;
    for (int k = 0; k < 3; ++k)  // close neighbours: huge repulsion
      nb.push_back({k + 1,
                    {u.p.x() + 2 * (rng.Uniform() - 0.5), u.p.y() + 2 * (rng.Uniform() - 0.5),
                     u.p.z() + 2 * (rng.Uniform() - 0.5)}});
    const UavState n = StepUav(s, cam, u, nb, view);
    const Vec3 step{n.p.x() - u.p.x(), n.p.y() - u.p.y(), n.p.z() - u.p.z()};
    EXPECT_LE(Norm(step), s.control.max_speed_mps * s.dt_s + 1e-9);
    EXPECT_LE(n.p.z(), s.control.z_max_m);
    if (u.airborne) {
      EXPECT_GE(n.p.z(), s.control.z_min_m);
    }
    EXPECT_GE(n.p.z(), 0.0);
  }
  // Climbing from the ground: airborne once z_min is reached, never below it after.
  UavState u;
  u.p = {300, 300, 0};
  bool was_airborne = false;
  for (int k = 0; k < 400; ++k) {
    u = StepUav(s, cam, u, {}, view);
    if (was_airborne) {
      EXPECT_GE(u.p.z(), s.control.z_min_m);
    }
    was_airborne = u.airborne;
  }
  EXPECT_TRUE(u.airborne);
  EXPECT_NEAR(u.p.z(), s.control.rendezvous.z(), 1.0) << "hovers at the rendezvous";
}

TEST(ControllerTest, InitialTeamIsSpacedOnTheGroundAndSeeded) {
  Scenario s;
  const auto a = InitialTeam(s), b = InitialTeam(s);
  s.seed = 2;
  const auto c = InitialTeam(s);
  ASSERT_EQ(a.size(), 10u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, static_cast<int>(i));
    EXPECT_EQ(a[i].p.z(), 0.0);
    EXPECT_EQ(a[i].p.x(), b[i].p.x());
    for (size_t j = 0; j < i; ++j)
      EXPECT_GE(std::hypot(a[i].p.x() - a[j].p.x(), a[i].p.y() - a[j].p.y()),
                s.team.start_min_spacing_m);
  }
  EXPECT_NE(a[0].p.x(), c[0].p.x());
}

}  // namespace
}  // namespace wildfire

namespace wildfire {
namespace {

TEST(ControllerTest, StartDiscGrowsWithTheTeamAndKeepsThePaperDefault) {
  Scenario s;
  EXPECT_EQ(StartDiscRadius(s.team), s.team.start_radius_m) << "10 UAVs: the paper's 60 m disc";
  for (int n : {60, 100, 500}) {
    s.team.uavs = n;
    const double r = StartDiscRadius(s.team);
    EXPECT_GT(r, 60.0) << n;
    const auto team = InitialTeam(s);
    ASSERT_EQ(static_cast<int>(team.size()), n);
    double farthest = 0;
    for (size_t i = 0; i < team.size(); ++i) {
      farthest = std::max(
          farthest, std::hypot(team[i].p.x() - s.team.start_x_m, team[i].p.y() - s.team.start_y_m));
      for (size_t j = 0; j < i; ++j)
        ASSERT_GE(std::hypot(team[i].p.x() - team[j].p.x(), team[i].p.y() - team[j].p.y()),
                  s.team.start_min_spacing_m);
    }
    EXPECT_LE(farthest, r);
    EXPECT_GT(farthest, 0.8 * r) << "the whole grown disc is used";
  }
}

}  // namespace
}  // namespace wildfire
