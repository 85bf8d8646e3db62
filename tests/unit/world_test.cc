#include "sim/world.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "sim/worker_pool.h"

namespace wildfire {
namespace {

Scenario Short(int uavs, int steps) {
  Scenario s;
  s.team.uavs = uavs;
  s.steps = steps;
  return s;
}

// A task that throws on a helper thread (the station's record on a full disk) reaches the
// caller of Run, after every other index has run, and the pool keeps working.
TEST(WorkerPoolTest, AnExceptionOnAnyThreadReachesTheCaller) {
  WorkerPool pool(2);
  for (int rep = 0; rep < 50; ++rep) {
    std::atomic<int> ran{0};
    const int thrower = rep % 8;
    try {
      pool.Run(8, [&](int i) {
        ++ran;
        if (i == thrower) throw std::runtime_error("task " + std::to_string(i));
      });
      FAIL() << "nothing thrown";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "task " + std::to_string(thrower));
    }
    EXPECT_EQ(ran.load(), 8);
  }
  std::atomic<int> ran{0};
  pool.Run(8, [&](int) { ++ran; });
  EXPECT_EQ(ran.load(), 8);
}

TEST(WorldTest, SameSeedSameRun) {
  World a(Short(4, 400)), b(Short(4, 400));
  for (int k = 0; k < 400; ++k) {
    a.Step();
    b.Step();
  }
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(a.uavs()[i].p.x(), b.uavs()[i].p.x());
    EXPECT_EQ(a.uavs()[i].p.z(), b.uavs()[i].p.z());
  }
}

TEST(WorldTest, FireIsIndependentOfTheTeam) {
  World a(Short(2, 300)), b(Short(7, 300));
  for (int k = 0; k < 300; ++k) {
    a.Step();
    b.Step();
  }
  EXPECT_EQ(a.fire().undecayed(), b.fire().undecayed());
  EXPECT_EQ(a.view().revision(), 300);
}

TEST(WorldTest, ViewAdvancesOnlyEveryPublishEverySteps) {
  Scenario s = Short(1, 30);
  s.fire.publish_every = 10;
  World w(s);
  for (int k = 1; k <= 25; ++k) {
    w.Step();
    EXPECT_EQ(w.view().revision(), (k / 10) * 10) << "step " << k;
  }
}

TEST(WorldTest, LossAndDelayChangeWhatAgentsHear) {
  Scenario lossy = Short(6, 200);
  lossy.comm.loss = 0.5;
  Scenario clean = Short(6, 200);
  World a(clean), b(lossy);
  long heard_a = 0, heard_b = 0, dropped_b = 0;
  for (int k = 0; k < 200; ++k) {
    a.Step();
    b.Step();
    for (const auto& u : a.uavs()) heard_a += u.msgs_delivered;
    for (const auto& u : b.uavs()) {
      heard_b += u.msgs_delivered;
      dropped_b += u.msgs_dropped;
    }
  }
  EXPECT_GT(heard_a, 0);
  EXPECT_NEAR(static_cast<double>(dropped_b) / (heard_b + dropped_b), 0.5, 0.05);
  Scenario delayed = Short(3, 10);
  delayed.comm.delay_steps = 4;
  World d(delayed);
  for (int k = 0; k < 4; ++k) {
    d.Step();
    for (const auto& u : d.uavs()) EXPECT_EQ(u.neighbors, 0) << "nothing arrives before the delay";
  }
  d.Step();
  EXPECT_GT(d.uavs()[0].neighbors, 0);
}

}  // namespace
}  // namespace wildfire
