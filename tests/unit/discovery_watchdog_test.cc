#include "dds/discovery_watchdog.h"

#include <gtest/gtest.h>

#include <string>

namespace wildfire {
namespace {

constexpr double kLimit = 8;
auto Matched(bool matched) {
  return [matched](std::string* missing) {
    *missing = matched ? "" : "wildfire/fire_tile: no writer matched";
    return matched;
  };
}

TEST(DiscoveryWatchdogTest, ReplacesAParticipantWhoseEndpointsDoNotMatchInTime) {
  DiscoveryWatchdog w(true, kLimit);
  w.Connected(0);
  std::string why;
  EXPECT_FALSE(w.Stuck(7.9, true, -1, Matched(false), &why));
  EXPECT_TRUE(w.Stuck(8.0, true, -1, Matched(false), &why));
  EXPECT_NE(why.find("secured discovery incomplete after 8 s (wildfire/fire_tile"),
            std::string::npos)
      << why;
  // A new participant starts its own count.
  w.Connected(8);
  EXPECT_FALSE(w.Stuck(15, true, -1, Matched(false), &why));
  EXPECT_EQ(w.participants(), 2);
}

// The case seen in faults_secure: an agent whose own endpoints all matched, never heard by
// the far side, was left out of the run for good (the watchdog stood down once matched).
TEST(DiscoveryWatchdogTest, StaysArmedOnceMatchedAndReplacesAParticipantLeftOutOfTheRun) {
  DiscoveryWatchdog w(true, kLimit);
  w.Connected(0);
  std::string why;
  EXPECT_FALSE(w.Stuck(2, true, -1, Matched(true), &why));
  // Waiting for the team to gather, matched: never replaced, however long.
  EXPECT_FALSE(w.Stuck(100, true, -1, Matched(false), &why));
  // The run goes on without it since 100 s.
  EXPECT_FALSE(w.Stuck(107.9, true, 100, Matched(true), &why));
  EXPECT_TRUE(w.Stuck(108, true, 100, Matched(true), &why));
  EXPECT_NE(why.find("left out of the run for 8 s"), std::string::npos) << why;
  // Admitted (no longer waiting): left alone.
  EXPECT_FALSE(w.Stuck(200, false, 100, Matched(true), &why));
}

TEST(DiscoveryWatchdogTest, NeverReplacesWhenDisabledAfterTheStartOrBeyondTheLastParticipant) {
  std::string why;
  DiscoveryWatchdog off(false, kLimit);
  off.Connected(0);
  EXPECT_FALSE(off.Stuck(100, true, 0, Matched(false), &why));
  DiscoveryWatchdog w(true, kLimit);
  w.Connected(0);
  EXPECT_FALSE(w.Stuck(100, false, 0, Matched(false), &why));
  for (int i = 1; i < DiscoveryWatchdog::kMaxParticipants; ++i) w.Connected(0);
  EXPECT_FALSE(w.Stuck(100, true, 0, Matched(false), &why));
  EXPECT_FALSE(w.Stuck(100, true, 0, Matched(true), &why));
}

}  // namespace
}  // namespace wildfire
