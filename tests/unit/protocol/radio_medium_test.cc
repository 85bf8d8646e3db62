#include "protocol/lockstep/radio_medium.h"

#include <gtest/gtest.h>

namespace wildfire {
namespace {

UavState At(int id, int step, double x) {
  UavState u;
  u.id = id;
  u.step = step;
  u.p = Vec3(x, 0, 20);
  return u;
}

TEST(RadioMediumTest, DeliversTheStatesOfStepKMinusDelayInRangeOfTheReceiverThen) {
  CommConfig c;
  c.range_m = 100;
  c.delay_steps = 2;
  RadioMedium m(1, c);
  m.Record(0, {At(0, 0, 0), At(1, 0, 50), At(2, 0, 150)});
  m.Record(1, {At(0, 1, 0), At(1, 1, 60)});
  m.Record(2, {At(0, 2, 500), At(1, 2, 70), At(2, 2, 160)});
  std::vector<NeighborPose> heard;
  int dropped = 0;
  m.Deliver(0, 1, Vec3(0, 0, 20), &heard, &dropped);
  EXPECT_TRUE(heard.empty()) << "nothing before the delay has passed";
  m.Deliver(0, 2, Vec3(500, 0, 20), &heard, &dropped);
  ASSERT_EQ(heard.size(), 1u) << "uav 0 was at x = 0 at step 0: hears uav 1 (50 m), not 2 (150 m)";
  EXPECT_EQ(heard[0].id, 1);
  EXPECT_EQ(heard[0].p.x(), 50) << "the position sent at step 0";
  heard.clear();
  m.Deliver(3, 2, Vec3(100, 0, 20), &heard, &dropped);
  EXPECT_EQ(heard.size(), 3u) << "a receiver with no state at step 0 listens from where it is now";
  EXPECT_EQ(dropped, 0);
}

TEST(RadioMediumTest, LossIsTheLinkModelsSeededDecision) {
  CommConfig c;
  c.loss = 0.5;
  RadioMedium m(9, c);
  LinkModel link(9, c);
  std::vector<UavState> team;
  for (int i = 0; i < 20; ++i) team.push_back(At(i, 4, i));
  m.Record(4, team);
  std::vector<NeighborPose> heard;
  int dropped = 0;
  m.Deliver(0, 4, Vec3(0, 0, 20), &heard, &dropped);
  EXPECT_EQ(heard.size() + dropped, 19u);
  for (const auto& n : heard) EXPECT_FALSE(link.Lost(0, n.id, 4));
  EXPECT_GT(dropped, 3);
  EXPECT_GT(heard.size(), 3u);
}

}  // namespace
}  // namespace wildfire
