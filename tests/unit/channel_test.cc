#include "radio/channel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "util/rng.h"

namespace wildfire {
namespace {

bool Received(const ChannelOutcome& o, int offer, int node, int nodes) {
  return o.received[static_cast<size_t>(offer) * nodes + node] != 0;
}

TEST(ChannelTest, AirtimeIsBytesAndOverheadAtTheRatePlusThePreamble) {
  ChannelParams p;
  p.rate_mbps = 6;
  p.overhead_bytes = 28;
  p.preamble_s = 20e-6;
  const Channel ch(p, {Vec3::Zero()}, 1);
  EXPECT_NEAR(ch.Airtime(100), 20e-6 + 128 * 8 / 6e6, 1e-15);
  p.rate_mbps = 0;
  EXPECT_THROW(Channel(p, {Vec3::Zero()}, 1), std::invalid_argument);
  EXPECT_THROW(MacFromName("tdma"), std::invalid_argument);
  EXPECT_EQ(MacFromName("csma"), Mac::kCsma);
}

TEST(ChannelTest, AlohaLosesOverlapsAReceiverCanHearOnly) {
  ChannelParams p;
  p.rate_mbps = 1;  // 100 bytes: 800 us
  // 0 and 1 send; 2 hears both; 3 hears only 0 (1 is 150 m from it).
  const std::vector<Vec3> nodes{{0, 0, 0}, {60, 0, 0}, {30, 0, 0}, {-90, 0, 0}};
  const Channel ch(p, nodes, 1);
  const ChannelOutcome o =
      ch.Run({{0.0, 0, 100}, {400e-6, 1, 100}, {5e-3, 0, 100}, {6e-3, 1, 100}});
  EXPECT_FALSE(Received(o, 0, 2, 4));
  EXPECT_FALSE(Received(o, 1, 2, 4)) << "the overlap loses both at a node that hears both";
  EXPECT_TRUE(Received(o, 0, 3, 4)) << "node 3 cannot hear the interferer";
  EXPECT_FALSE(Received(o, 1, 3, 4)) << "out of range";
  EXPECT_FALSE(Received(o, 0, 1, 4)) << "half-duplex: 1 was sending";
  EXPECT_TRUE(Received(o, 2, 2, 4) && Received(o, 3, 2, 4) && Received(o, 2, 1, 4));
  EXPECT_FALSE(Received(o, 2, 0, 4)) << "a sender does not hear itself";
}

TEST(ChannelTest, CsmaDefersWhileItSensesAndHiddenTerminalsStillCollide) {
  ChannelParams p;
  p.mac = Mac::kCsma;
  p.rate_mbps = 1;
  p.backoff_mean_s = 2e-3;
  // A and C 180 m apart (out of each other's range), B between them hears both.
  const Channel hidden(p, {{0, 0, 0}, {90, 0, 0}, {180, 0, 0}}, 3);
  const ChannelOutcome h = hidden.Run({{0.0, 0, 100}, {300e-6, 2, 100}});
  EXPECT_EQ(h.start_s[1], 300e-6) << "C cannot sense A: it sends at once";
  EXPECT_FALSE(Received(h, 0, 1, 3));
  EXPECT_FALSE(Received(h, 1, 1, 3)) << "hidden terminals collide at B under csma too";
  // C at 50 m senses A, waits, and both reach B.
  const Channel near(p, {{0, 0, 0}, {90, 0, 0}, {50, 0, 0}}, 3);
  const ChannelOutcome n = near.Run({{0.0, 0, 100}, {300e-6, 2, 100}});
  EXPECT_GE(n.start_s[1], 800e-6) << "deferred past A's airtime";
  EXPECT_GE(n.attempts[1], 2);
  EXPECT_TRUE(Received(n, 0, 1, 3) && Received(n, 1, 1, 3));
}

// N senders in one clique around a receiver, packets offered as a Poisson process of G
// packets per airtime in all: (throughput S in packets per airtime at the receiver, the
// attempts per airtime, retries included).
struct Load {
  double s, g_attempts;
};
Load RunClique(const ChannelParams& p, double g, int packets, uint64_t seed) {
  std::vector<Vec3> nodes;
  for (int i = 0; i < 10; ++i) nodes.push_back({10.0 * std::cos(i), 10.0 * std::sin(i), 0});
  nodes.push_back(Vec3::Zero());  // the receiver (never sends)
  const Channel ch(p, nodes, seed);
  const double T = ch.Airtime(100);
  Rng rng(seed, Stream::kChannel);
  std::vector<Offer> offers;
  double t = 0;
  for (int i = 0; i < packets; ++i) {
    t -= T / g * std::log(1.0 - rng.Uniform());
    offers.push_back({t, static_cast<int>(rng.Uniform() * 10), 100});
  }
  const ChannelOutcome o = ch.Run(offers);
  long ok = 0, attempts = 0;
  for (int i = 0; i < packets; ++i) {
    ok += Received(o, i, 10, 11);
    attempts += o.attempts[i];
  }
  return {ok * T / t, attempts * T / t};
}

TEST(ChannelTest, PureAlohaDeliversGTimesEToTheMinus2G) {
  ChannelParams p;
  p.rate_mbps = 1;
  for (double g : {0.1, 0.25, 0.5, 1.0, 2.0}) {
    const Load l = RunClique(p, g, 40000, 7);
    EXPECT_NEAR(l.s, g * std::exp(-2 * g), 0.03) << "G = " << g;
    EXPECT_NEAR(l.g_attempts, g, 0.03 * g) << "ALOHA: one attempt a packet";
  }
}

TEST(ChannelTest, NonPersistentCsmaDeliversKleinrockAndTobagi) {
  // S = G e^{-aG} / (G (1 + 2a) + e^{-aG}), G the attempts per airtime (Kleinrock and Tobagi
  // 1975: the offered traffic, rescheduled packets included), a = delay / airtime.
  for (double a : {0.01, 0.1}) {
    ChannelParams p;
    p.mac = Mac::kCsma;
    p.rate_mbps = 1;
    p.latency_s = a * 800e-6;
    p.backoff_mean_s = 10 * 800e-6;  // long against the airtime: the attempts stay Poisson-like
    for (double g : {0.1, 0.25, 0.5, 0.7}) {
      const Load l = RunClique(p, g, 40000, 11);
      const double G = l.g_attempts;
      const double want = G * std::exp(-a * G) / (G * (1 + 2 * a) + std::exp(-a * G));
      EXPECT_NEAR(l.s, want, 0.05)
          << "a = " << a << ", new packets " << g << ", attempts G = " << G;
      EXPECT_GT(l.s, g * std::exp(-2 * g) - 1e-9) << "csma does no worse than aloha here";
    }
  }
}

}  // namespace
}  // namespace wildfire
