#include "metrics/fire_watch.h"

#include <gtest/gtest.h>

#include <functional>
#include <vector>

#include "test_views.h"

namespace wildfire {
namespace {

// A 100 m field (1 m cells) whose cells burn (I = 200) where `burning(ix, iy)`, else I = 0.
FireView MakeView(const Scenario& s, int revision, const std::function<bool(int, int)>& burning) {
  return ViewOf(
      GridSpec::FromConfig(s.field), [&](int i, int j) { return burning(i, j) ? 200.0f : 0.0f; },
      revision);
}

// Two ignitions: A at (20, 50) from 0 s, B at (80, 50) from 5 s; the watch over them.
class FireWatchTest : public ::testing::Test {
 protected:
  static Scenario TwoIgnitions() {
    Scenario s;
    s.field.size_x_m = s.field.size_y_m = 100;
    s.camera.theta1_deg = s.camera.theta2_deg = 45;
    s.fire.ignitions = {{20, 50, 0.0, 5, 5}, {80, 50, 5.0, 5, 5}};
    return s;
  }
  const Scenario s = TwoIgnitions();
  const Camera cam = Camera::FromConfig(s.camera);
  FireWatch w{s, cam, GridSpec::FromConfig(s.field)};
};

TEST_F(FireWatchTest, CountsCellsEverBurningAndNeverSeenByCellCentres) {
  auto west = [](int i, int) { return i < 40; };
  auto both = [](int i, int) { return i < 40 || i >= 60; };
  // z = 10 at 45 degrees: the FOV [10, 30] x [40, 60] holds 20 x 20 cell centres.
  w.OnFrame(0, MakeView(s, 0, west), {{20, 50, 10}});
  EXPECT_EQ(w.fire_cells_ever(), 4000);
  EXPECT_EQ(w.never_covered(), 4000 - 400);
  // The same cells seen again are not counted twice; a UAV on the ground sees nothing.
  w.OnFrame(100, MakeView(s, 100, both), {{20, 50, 10}, {70, 50, 0}});
  EXPECT_EQ(w.fire_cells_ever(), 8000);
  EXPECT_EQ(w.never_covered(), 8000 - 400);
  // A cell that stops burning stays counted as having burned.
  w.OnFrame(200, MakeView(s, 200, [](int i, int) { return i >= 60; }), {{70, 50, 10}});
  EXPECT_EQ(w.fire_cells_ever(), 8000);
  EXPECT_EQ(w.never_covered(), 8000 - 800);
}

TEST_F(FireWatchTest, AnIgnitionIsSeenThroughTheFireItLitNotTheNearestFire) {
  ASSERT_EQ(w.seen_s().size(), 2u);
  w.OnFrame(0, MakeView(s, 0, [](int i, int) { return i < 40; }), {});
  // At 6 s B is lit, but its cell (80, 50) does not burn yet; A's fire has grown east to
  // x = 75. The cells under the UAV are nearer B than A, but they are A's fire.
  w.OnFrame(60, MakeView(s, 60, [](int i, int) { return i < 75; }), {{70, 50, 4}});
  EXPECT_DOUBLE_EQ(w.seen_s()[0], 60 * s.dt_s);
  EXPECT_LT(w.seen_s()[1], 0) << "A's fire seen near B is not B";
  // From 7 s B's cell burns, apart from A's fire (x in [75, 78) does not burn).
  auto both = [](int i, int) { return i < 75 || i >= 78; };
  w.OnFrame(70, MakeView(s, 70, both), {{70, 50, 4}});
  EXPECT_LT(w.seen_s()[1], 0) << "nobody looked at B's fire yet";
  w.OnFrame(80, MakeView(s, 80, both), {{85, 50, 4}});
  EXPECT_DOUBLE_EQ(w.seen_s()[1], 80 * s.dt_s);
  EXPECT_DOUBLE_EQ(w.seen_s()[0], 60 * s.dt_s) << "seen once";
}

TEST_F(FireWatchTest, AFireIsFollowedAsItMovesAndSeenWhenItsPieceIs) {
  // A's fire burns out at its ignition and its front moves east, a frame at a time: the piece
  // over A's cell at 0 s, then pieces that overlap the one before but no longer hold A's cell.
  for (int k = 0; k < 5; ++k)
    w.OnFrame(10 * k,
              MakeView(s, 10 * k, [k](int i, int) { return i >= 15 + 5 * k && i < 30 + 5 * k; }),
              {});
  // A fire that no ignition lit (it overlaps nothing that burned before) carries no ignition.
  w.OnFrame(
      50, MakeView(s, 50, [](int i, int j) { return (i >= 35 && i < 50) || (i >= 90 && j < 10); }),
      {{95, 5, 3}});
  EXPECT_LT(w.seen_s()[0], 0);
  w.OnFrame(60, MakeView(s, 60, [](int i, int) { return i >= 40 && i < 55; }), {{50, 50, 3}});
  EXPECT_DOUBLE_EQ(w.seen_s()[0], 60 * s.dt_s) << "the front that moved away from A is A's fire";
}

TEST_F(FireWatchTest, TwoFiresGrownIntoOnePieceAreSeenTogether) {
  w.OnFrame(60, MakeView(s, 60, [](int i, int) { return i < 40 || i >= 60; }), {});
  // A diagonal line of burning cells joins them: one piece only when 8-connected.
  w.OnFrame(70, MakeView(s, 70, [](int i, int j) { return i < 40 || i >= 60 || j == i + 10; }),
            {{20, 50, 10}});
  EXPECT_DOUBLE_EQ(w.seen_s()[0], 70 * s.dt_s);
  EXPECT_DOUBLE_EQ(w.seen_s()[1], 70 * s.dt_s) << "B's fire is in the piece the UAV saw";
}

TEST_F(FireWatchTest, AFireNoUavSawLeavesItsIgnitionUnseen) {
  // The UAV looks at unburnt ground between the fires; the cells under it never burn.
  for (int k = 0; k <= 300; k += 100)
    w.OnFrame(k, MakeView(s, k, [](int i, int) { return i < 30 || i >= 70; }), {{50, 50, 5}});
  EXPECT_LT(w.seen_s()[0], 0);
  EXPECT_LT(w.seen_s()[1], 0);
  EXPECT_EQ(w.never_covered(), w.fire_cells_ever());
  // The single fire.ignition is a list of one, lit at 0 s.
  Scenario one;
  one.field.size_x_m = one.field.size_y_m = 100;
  FireWatch w1(one, cam, GridSpec::FromConfig(one.field));
  ASSERT_EQ(w1.ignitions().size(), 1u);
  EXPECT_EQ(w1.ignitions()[0].t_s, 0.0);
}

}  // namespace
}  // namespace wildfire
