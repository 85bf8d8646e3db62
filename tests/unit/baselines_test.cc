// The baseline controllers (control.kind, common/control/baselines.cc): each one's behaviour,
// in a form that fails if it were replaced by another controller.
#include <gtest/gtest.h>

#include <cmath>

#include "control/controller.h"

namespace wildfire {
namespace {

Scenario Small() {
  Scenario s;
  s.field.size_x_m = s.field.size_y_m = 256;
  s.team.uavs = 4;
  s.control.rendezvous = Vec3(128, 128, 60);
  return s;
}

// A view with intensity `inside` on the cells of [cx0, cx1] x [cy0, cy1] and 0 elsewhere.
FireView ViewWith(const Scenario& s, int cx0, int cx1, int cy0, int cy1, float inside) {
  FireView view(GridSpec::FromConfig(s.field));
  const GridSpec& g = view.grid();
  std::vector<float> tile(g.tile_cells * g.tile_cells);
  for (int t = 0; t < g.tiles(); ++t) {
    const CellBox b = view.TileBox(t);
    for (int y = 0; y < g.tile_cells; ++y)
      for (int x = 0; x < g.tile_cells; ++x) {
        const int ix = b.x0 + x, iy = b.y0 + y;
        tile[y * g.tile_cells + x] =
            ix >= cx0 && ix <= cx1 && iy >= cy0 && iy <= cy1 ? inside : 0.0f;
      }
    view.SetTile(t, tile.data());
  }
  view.SetRevision(0, 0, 1.0);
  return view;
}

TEST(BaselinesTest, LawnmowerStripsArePerUavAndTheTargetKeepsItsTimetable) {
  Scenario s = Small();
  s.control.kind = "lawnmower";
  const Camera cam = Camera::FromConfig(s.camera);
  const double strip = 256.0 / 4;
  for (int id = 0; id < 4; ++id)
    for (int k = 0; k < 4000; k += 37) {
      const Vec3 t = LawnmowerTarget(s, cam, id, k);
      EXPECT_GE(t.x(), id * strip - 1e-9) << id << " " << k;
      EXPECT_LE(t.x(), (id + 1) * strip + 1e-9) << id << " " << k;
      EXPECT_GE(t.y(), -1e-9);
      EXPECT_LE(t.y(), 256 + 1e-9);
      EXPECT_EQ(t.z(), s.control.lawnmower.z_m);
    }
  // Along a lane the target moves speed_mps a second, and not at all by the fire.
  const Vec3 a = LawnmowerTarget(s, cam, 1, 10), b = LawnmowerTarget(s, cam, 1, 20);
  EXPECT_NEAR((b - a).norm(), s.control.lawnmower.speed_mps * 10 * s.dt_s, 1e-9);
  // The path is ping-pong: after twice its length the target is back at the start.
  EXPECT_NEAR(LawnmowerTarget(s, cam, 2, 0).y(), 0.0, 1e-9);
}

TEST(BaselinesTest, LawnmowerIsBlindToTheFire) {
  Scenario s = Small();
  s.control.kind = "lawnmower";
  const Camera cam = Camera::FromConfig(s.camera);
  UavState u;
  u.id = 1;
  u.p = {70, 30, 60};
  u.airborne = true;
  u.step = 50;
  const FireView none = ViewWith(s, 0, -1, 0, -1, 0);
  const FireView fire = ViewWith(s, 40, 110, 0, 80, 50.0f);
  const UavState a = StepUav(s, cam, u, {}, none), b = StepUav(s, cam, u, {}, fire);
  EXPECT_EQ(a.p, b.p) << "the sweep does not look";
  EXPECT_EQ(b.zeta, 1) << "but it records what it sees";
  const Vec3 t = LawnmowerTarget(s, cam, 1, 51);
  EXPECT_LT((b.p - t).norm(), (u.p - t).norm()) << "toward its target";
}

TEST(BaselinesTest, NearestBorderIsTheNearestCellBetweenIminAndImaxInTheFov) {
  const Scenario s = Small();
  const Camera cam = Camera::FromConfig(s.camera);
  // A border band at cells x = 100..101 (intensity between I_min and I_max), core beyond.
  FireView view = ViewWith(s, 100, 101, 0, 255, static_cast<float>(0.5 * (cam.i_min + cam.i_max)));
  Vec3 q;
  ASSERT_TRUE(NearestBorder(cam, view, {90, 128.3, 60}, &q));
  EXPECT_DOUBLE_EQ(q.x(), 100.5);
  EXPECT_DOUBLE_EQ(q.y(), 128.5);
  EXPECT_FALSE(NearestBorder(cam, view, {10, 128, 20}, &q)) << "out of the FOV";
  const FireView core = ViewWith(s, 0, 255, 0, 255, static_cast<float>(2 * cam.i_max));
  EXPECT_FALSE(NearestBorder(cam, core, {128, 128, 60}, &q)) << "the saturated core is no border";
}

TEST(BaselinesTest, BorderFollowerGoesToTheBorderWhereThePaperFollowsTheGradient) {
  Scenario s = Small();
  const Camera cam = Camera::FromConfig(s.camera);
  const FireView view =
      ViewWith(s, 100, 101, 0, 255, static_cast<float>(0.5 * (cam.i_min + cam.i_max)));
  UavState u;
  u.id = 0;
  u.p = {90.5, 128.5, 60};  // 10 m from the border cell (100.5, 128.5), at its altitude
  u.airborne = true;
  s.control.kind = "border";
  const UavState b = StepUav(s, cam, u, {}, view);
  EXPECT_NEAR(b.p.x(), u.p.x() + s.control.border.k_b * 10 * s.dt_s, 1e-9) << "k_b (q* - p)";
  EXPECT_EQ(b.p.y(), u.p.y());
  EXPECT_EQ(b.p.z(), u.p.z());
  EXPECT_FALSE(b.has_pd) << "no p_d, no gradient step";
  UavState low = u;
  low.p.z() = 40;
  EXPECT_GT(StepUav(s, cam, low, {}, view).p.z(), 40) << "to its altitude, 60 m";
  s.control.kind = "paper";
  const UavState p = StepUav(s, cam, u, {}, view);
  EXPECT_TRUE(p.has_pd);
  EXPECT_NE(p.p, b.p);
  // Seeing no border (the core fills its view), the follower heads for the rendezvous.
  s.control.kind = "border";
  const FireView core = ViewWith(s, 0, 255, 0, 255, static_cast<float>(2 * cam.i_max));
  u.p = {60, 60, 60};
  const UavState c = StepUav(s, cam, u, {}, core);
  EXPECT_GT(c.p.x(), u.p.x());
  EXPECT_GT(c.p.y(), u.p.y());
  EXPECT_EQ(c.zeta, 1);
}

TEST(BaselinesTest, BordersAndSweepsKeepTheLimits) {
  for (const char* kind : {"lawnmower", "border"}) {
    Scenario s = Small();
    s.control.kind = kind;
    const Camera cam = Camera::FromConfig(s.camera);
    const FireView view =
        ViewWith(s, 100, 140, 100, 140, static_cast<float>(0.5 * (cam.i_min + cam.i_max)));
    UavState u;
    u.id = 3;
    u.p = {20, 200, 0};
    for (int k = 0; k < 600; ++k) {
      const UavState n = StepUav(s, cam, u, {{0, Vec3(40, 200, 0)}}, view);
      EXPECT_LE((n.p - u.p).norm(), s.control.max_speed_mps * s.dt_s + 1e-9) << kind;
      EXPECT_LE(n.p.z(), s.control.z_max_m) << kind;
      if (u.airborne) {
        EXPECT_GE(n.p.z(), s.control.z_min_m) << kind;
      }
      u = n;
    }
    EXPECT_TRUE(u.airborne) << kind;
  }
}

}  // namespace
}  // namespace wildfire
