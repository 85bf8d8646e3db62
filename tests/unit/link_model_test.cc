#include "comm/link_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "config/load_scenario.h"

namespace wildfire {
namespace {

TEST(LinkModelTest, RangeIsSymmetricAndInclusive) {
  CommConfig c;
  c.range_m = 100;
  LinkModel link(1, c);
  const Vec3 a{0, 0, 0}, b{60, 80, 0}, far{60, 80, 0.01};
  EXPECT_TRUE(link.InRange(a, b));  // exactly 100 m
  EXPECT_TRUE(link.InRange(b, a));
  EXPECT_FALSE(link.InRange(a, far));
  EXPECT_FALSE(link.InRange(far, a));
}

TEST(LinkModelTest, LossRateWithinThreeSigmaAndDeterministic) {
  CommConfig c;
  c.loss = 0.2;
  LinkModel link(42, c), again(42, c), other(43, c);
  int lost = 0, differ = 0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const int i = k % 10, j = (k / 10) % 10, step = k / 100;
    const bool l = link.Lost(i, j, step);
    lost += l;
    ASSERT_EQ(l, again.Lost(i, j, step)) << "same (seed, i, j, k), same answer";
    differ += l != other.Lost(i, j, step);
  }
  const double sigma = std::sqrt(n * 0.2 * 0.8);
  EXPECT_LT(std::fabs(lost - 0.2 * n), 3 * sigma) << lost;
  EXPECT_GT(differ, n / 10) << "another seed, another pattern";
  CommConfig none;
  EXPECT_FALSE(LinkModel(42, none).Lost(1, 2, 3));
}

TEST(LinkModelTest, ReceiveFiltersRangeAndLossAndCounts) {
  CommConfig c;
  c.range_m = 100;
  c.loss = 0.5;
  LinkModel link(5, c);
  std::vector<UavState> sent(4);
  for (int i = 0; i < 4; ++i) {
    sent[i].id = i;
    sent[i].step = 7;
  }
  sent[1].p = {50, 0, 0};
  sent[2].p = {150, 0, 0};  // out of range of 0
  sent[3].p = {0, 99, 0};
  int delivered = 0, dropped = 0;
  const auto got = link.Receive(0, sent[0].p, sent, &delivered, &dropped);
  EXPECT_EQ(delivered + dropped, 2) << "only the two in range are messages";
  EXPECT_EQ(static_cast<int>(got.size()), delivered);
  for (const auto& g : got) {
    EXPECT_NE(g.id, 0);
    EXPECT_NE(g.id, 2);
    EXPECT_FALSE(link.Lost(0, g.id, 7));
  }
}

TEST(LinkModelTest, DistanceRadioLosesByTheCurveAndNothingBeyondRange) {
  Scenario s;
  s.seed = 3;
  s.network.radio.model = "distance";
  s.network.radio.range_m = 200;  // not comm.range_m (100)
  s.network.loss = 0.1;
  s.network.radio.loss_at_range = 0.7;
  s.network.radio.exponent = 2;
  const LinkModel link(s);
  EXPECT_DOUBLE_EQ(link.range_m(), 200);
  EXPECT_DOUBLE_EQ(link.LossAt(0), 0.1);
  EXPECT_DOUBLE_EQ(link.LossAt(100), 0.1 + 0.6 * 0.25);
  EXPECT_DOUBLE_EQ(link.LossAt(200), 0.7);
  EXPECT_TRUE(link.InRange({0, 0, 0}, {200, 0, 0}));
  EXPECT_FALSE(link.InRange({0, 0, 0}, {200.01, 0, 0}));
  // The measured loss at three distances follows the curve (3 sigma), from one hash per message.
  for (double d : {0.0, 100.0, 190.0}) {
    int lost = 0;
    const int n = 60000;
    for (int k = 0; k < n; ++k) lost += link.Lost(k % 7, 7 + k % 5, k / 35, d);
    const double p = link.LossAt(d);
    EXPECT_LT(std::fabs(lost - p * n), 3 * std::sqrt(n * p * (1 - p))) << d;
  }
  // comm.loss does not apply to the distance radio; the fixed radio of the same seed ignores d.
  Scenario f = s;
  f.network.radio.model = "fixed";
  f.comm.loss = 0.3;
  const LinkModel fixed(f);
  EXPECT_DOUBLE_EQ(fixed.range_m(), 100);
  EXPECT_EQ(fixed.Lost(1, 2, 3, 0), fixed.Lost(1, 2, 3, 99));
}

TEST(LinkModelTest, TheRadioTableIsTheCurveTheLabProgramsItsBridgeFrom) {
  Scenario s;
  s.network.radio.model = "distance";
  s.network.radio.range_m = 200;
  s.network.loss = 0.1;
  s.network.radio.loss_at_range = 0.7;
  const nlohmann::json t = nlohmann::json::parse(RadioTableJson(s));
  EXPECT_DOUBLE_EQ(t["range_m"].get<double>(), 200);
  EXPECT_DOUBLE_EQ(t["step_m"].get<double>(), 0.1);
  const auto& loss = t["loss"];
  ASSERT_EQ(loss.size(), 2001u);
  const LinkModel link(s);
  for (size_t k : {0, 1, 777, 1000, 2000})
    EXPECT_DOUBLE_EQ(loss[k].get<double>(), link.LossAt(0.1 * static_cast<double>(k))) << k;
  s.network.radio.model = "fixed";
  EXPECT_THROW(RadioTableJson(s), ConfigError);
}

TEST(LinkModelTest, APartitionCutsBetweenItsGroupsWhileInEffect) {
  Scenario s;
  s.dt_s = 0.1;
  Partition p;
  p.from_s = 1.0;
  p.until_s = 2.0;
  p.groups = {{0, 1}, {2}};
  s.network.partitions = {p};
  const LinkModel link(s);
  EXPECT_FALSE(link.Cut(0, 2, 9)) << "t = 0.9 s: before";
  EXPECT_TRUE(link.Cut(0, 2, 10)) << "t = 1.0 s: from_s is in";
  EXPECT_TRUE(link.Cut(2, 1, 19)) << "both ways";
  EXPECT_FALSE(link.Cut(2, 1, 20)) << "t = 2.0 s: until_s is out";
  EXPECT_FALSE(link.Cut(0, 1, 15)) << "one group";
  EXPECT_FALSE(link.Cut(3, 2, 15)) << "3 is in no group: it hears every side";
  std::vector<UavState> sent(3);
  for (int i = 0; i < 3; ++i) {
    sent[i].id = i;
    sent[i].step = 15;
    sent[i].p = {10.0 * i, 0, 0};
  }
  int delivered = 0, dropped = 0;
  const auto got = link.Receive(0, sent[0].p, sent, &delivered, &dropped);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].id, 1);
  EXPECT_EQ(delivered, 1);
  EXPECT_EQ(dropped, 1) << "a cut is a loss in range";
}

}  // namespace
}  // namespace wildfire
