#include "model/spread.h"

#include <gtest/gtest.h>

namespace wildfire {
namespace {

TEST(SpreadTest, CalmWindGivesNoOffset) {
  EXPECT_DOUBLE_EQ(LengthToBreadth(0.0), 1.0);
  EXPECT_DOUBLE_EQ(SpreadOffsetRate(2.0, 0.0), 0.0);
}

TEST(SpreadTest, NegativeWindIsClampedNotNaN) {
  EXPECT_DOUBLE_EQ(LengthToBreadth(-3.0), 1.0);
  EXPECT_DOUBLE_EQ(SpreadOffsetRate(2.0, -3.0), 0.0);
}

TEST(SpreadTest, OffsetOverRateMatchesModelOracles) {
  // docs/model.md section 2.1: c/R = 0.359 at U = 1, 0.487 at U = 5, 0.499 at U = 10.
  EXPECT_NEAR(SpreadOffsetRate(1.0, 1.0), 0.359, 5e-4);
  EXPECT_NEAR(SpreadOffsetRate(1.0, 5.0), 0.487, 5e-4);
  EXPECT_NEAR(SpreadOffsetRate(1.0, 10.0), 0.499, 5e-4);
  // c scales with R.
  EXPECT_NEAR(SpreadOffsetRate(3.0, 5.0), 3.0 * SpreadOffsetRate(1.0, 5.0), 1e-12);
}

}  // namespace
}  // namespace wildfire
