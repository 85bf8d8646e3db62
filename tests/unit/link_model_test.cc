#include "comm/link_model.h"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace wildfire
