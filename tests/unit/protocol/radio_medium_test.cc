#include "protocol/lockstep/radio_medium.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>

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

// The shared channel in software: every state of a step is a frame its sender offers the MAC
// at a seeded offset within the step, and a copy is heard at the step by whose end it has
// settled. Beacons as long as the step itself (1000 bytes at 80 kbit/s: 0.1 s) always overlap
// and always end in a later step: under ALOHA nobody hears anybody; under CSMA a sender that
// senses one on the air waits, and its beacon goes after it; none (the default) delivers all.
Scenario ChannelScenario(const std::string& mac, double rate_mbps, int uavs = 2) {
  Scenario s;
  s.team.uavs = uavs;
  s.network.radio.channel.mac = mac;
  s.network.radio.channel.rate_mbps = rate_mbps;
  s.network.radio.channel.beacon_bytes = 1000;
  s.network.radio.channel.preamble_us = 0;
  return s;
}

std::pair<size_t, int> HeardBy(RadioMedium& m, int receiver, int step = 7) {
  std::vector<NeighborPose> heard;
  int dropped = 0;
  m.Deliver(receiver, step, Vec3(0, 0, 20), &heard, &dropped);
  return {heard.size(), dropped};
}

// Records `team` at step 7 and nothing at steps 8 .. last (the clock's order: each step
// recorded, then delivered); what each of receivers 0 .. n - 1 heard over them, summed.
std::vector<std::pair<size_t, int>> HeardOver(RadioMedium& m, const std::vector<UavState>& team,
                                              int n, int last) {
  std::vector<std::pair<size_t, int>> sum(static_cast<size_t>(n), {0, 0});
  for (int k = 7; k <= last; ++k) {
    m.Record(k, k == 7 ? team : std::vector<UavState>{});
    for (int r = 0; r < n; ++r) {
      const auto [h, d] = HeardBy(m, r, k);
      sum[static_cast<size_t>(r)].first += h;
      sum[static_cast<size_t>(r)].second += d;
    }
  }
  return sum;
}

TEST(RadioMediumTest, TheChannelLosesOverlappingBeaconsUnderAlohaAndDefersThemUnderCsma) {
  const std::vector<UavState> pair = {At(0, 7, 0), At(1, 7, 40)};
  for (const char* mac : {"none", "aloha", "csma"}) {
    RadioMedium m(ChannelScenario(mac, 0.08));
    if (std::string(mac) != "none") {
      RadioMedium first(ChannelScenario(mac, 0.08));
      EXPECT_EQ(HeardOver(first, pair, 1, 7)[0], std::make_pair(size_t{0}, 0))
          << mac << ": a 0.1 s beacon offered within step 7 has not ended by its end";
    }
    const auto [heard, dropped] = HeardOver(m, pair, 1, 10)[0];
    if (std::string(mac) == "aloha") {
      EXPECT_EQ(heard, 0u) << "two 0.1 s transmissions in one 0.1 s step always overlap";
      EXPECT_EQ(dropped, 1);
      EXPECT_EQ(m.collided(), 1);
    } else {
      EXPECT_EQ(heard, 1u) << mac;
      EXPECT_EQ(dropped, 0) << mac;
    }
    EXPECT_EQ(m.beacons(), std::string(mac) == "none" ? 0 : 2) << mac;
  }
}

TEST(RadioMediumTest, TheChannelDeliversAtTheTextbookRateAndTheSameSeedGivesTheSameVerdicts) {
  // 40 UAVs in one clique, 1000-byte beacons at 6 Mbit/s (1.33 ms) every 0.1 s step:
  // G = 40 * 1.33 / 100 = 0.53; pure ALOHA delivers e^-2G = 0.34 of them.
  std::vector<UavState> team;
  for (int i = 0; i < 40; ++i) team.push_back(At(i, 7, i));
  const double g = 40 * (1000 * 8 / 6e6) / 0.1;
  long heard = 0, due = 0;
  for (int seed = 1; seed <= 50; ++seed) {
    Scenario s = ChannelScenario("aloha", 6, 40);
    s.seed = seed;
    RadioMedium m(s), again(s);
    const auto a = HeardOver(m, team, 40, 8);
    EXPECT_EQ(a, HeardOver(again, team, 40, 8));
    for (const auto& [h, d] : a) {
      heard += static_cast<long>(h);
      due += static_cast<long>(h) + d;
    }
  }
  EXPECT_EQ(due, 50L * 40 * 39);
  EXPECT_NEAR(static_cast<double>(heard) / due, std::exp(-2 * g), 0.03);
}

TEST(RadioMediumTest, PastSaturationTheQueuesFillAndTheStatesHeardAreOlder) {
  // Three senders in one clique, 0.05 s beacons (1000 bytes at 160 kbit/s) every 0.1 s step:
  // they offer 0.15 s of air a step, and CSMA carries them one after the other, so at most
  // two frames a step go, each heard by the two others: a 2-frame queue must drop. A state
  // heard late is that of an earlier step. (Each step on an air of its own, all three would
  // go, deferred past the step's end, and every due state would be heard at once.)
  const int steps = 40;
  std::vector<UavState> team;
  for (int i = 0; i < 3; ++i) team.push_back(At(i, 0, 10 * i));
  auto sent_at = [](const NeighborPose& n) {  // x = 10 id + step / 1000
    return static_cast<int>(std::lround((n.p.x() - 10 * n.id) * 1000));
  };
  Scenario s = ChannelScenario("csma", 0.16, 3);
  s.network.radio.channel.queue_packets = 2;
  s.network.radio.channel.backoff_us = 1000;
  RadioMedium m(s);
  long heard = 0, dropped = 0, late = 0;
  for (int k = 0; k < steps; ++k) {
    for (auto& u : team) {
      u.step = k;
      u.p.x() = 10 * u.id + k / 1000.0;
    }
    m.Record(k, team);
    for (int r = 0; r < 3; ++r) {
      std::vector<NeighborPose> got;
      int d = 0;
      m.Deliver(r, k, Vec3(0, 0, 20), &got, &d);
      heard += static_cast<long>(got.size());
      dropped += d;
      for (const auto& n : got) late += sent_at(n) < k;
    }
  }
  const long due = 3L * 2 * steps;
  EXPECT_LE(heard + dropped, due);
  EXPECT_LE(heard, 2 * (2L * steps + 1)) << "two 0.05 s frames a step, each heard twice";
  EXPECT_GT(heard, due / 2) << "the channel is full, not idle";
  EXPECT_GT(dropped, due / 10) << "a full queue drops; collided counts it: " << m.collided();
  EXPECT_GT(late, heard / 2) << "a state waits in its sender's queue: heard at a later step";
}

// With a beacon period (comm.beacon_period_s 0.5: every 5th step) only the states of their
// senders' beacon steps go on the radio (each UAV at its seeded phase), with the link model
// alone and on the shared channel: over steps 0 .. 11 a receiver hears each peer exactly at
// that peer's beacon steps, and nothing is counted lost in between; the channel carries one
// beacon per UAV and beacon step.
TEST(RadioMediumTest, WithABeaconPeriodOnlyTheBeaconStepsStatesGoOut) {
  for (const std::string mac : {"none", "csma"}) {
    SCOPED_TRACE(mac);
    Scenario s = ChannelScenario(mac, 6, 3);
    s.comm.beacon_period_s = 0.5;
    RadioMedium m(s);
    long due = 0, beacons = 0;
    for (int k = 0; k <= 11; ++k) {
      m.Record(k, {At(0, k, 0), At(1, k, 10), At(2, k, 20)});
      std::vector<NeighborPose> heard;
      int dropped = 0;
      m.Deliver(0, k, Vec3(0, 0, 20), &heard, &dropped);
      std::vector<int> expected, got;
      for (int j : {1, 2})
        if (IsBeaconStep(s, k, j)) expected.push_back(j);
      for (const auto& n : heard) got.push_back(n.id);
      EXPECT_EQ(got, expected) << "step " << k;
      EXPECT_EQ(dropped, 0) << "step " << k;
      due += static_cast<long>(expected.size());
      for (int j : {0, 1, 2}) beacons += IsBeaconStep(s, k, j);
    }
    EXPECT_GE(due, 4) << "each peer beacons at least twice in 12 steps";
    if (mac == "csma") {
      EXPECT_EQ(m.beacons(), beacons);
    }
  }
}

}  // namespace
}  // namespace wildfire
