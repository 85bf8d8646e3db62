// The lab's delay stage's hold (netlab/delay_hold.h), on a fake clock: the delay and
// its jitter, the order per destination, the bound, and the packet parsing.
#include "netlab/delay_hold.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <vector>

namespace wildfire::netlab {
namespace {

// The first 20 bytes of an IPv4 header to 198.18.7.<last>.
std::vector<unsigned char> Header(unsigned char last) {
  std::vector<unsigned char> h = {0x45, 0, 0,   60, 0, 0, 0x40, 0,  64, 17,
                                  0,    0, 198, 18, 7, 1, 198,  18, 7,  last};
  return h;
}

struct Out {
  uint32_t id, dst;
  double held, scheduled;
};

TEST(DelayHoldTest, ReadsTheDestinationOfAVersion4HeaderOnly) {
  auto h = Header(129);
  uint32_t want;
  std::memcpy(&want, h.data() + 16, 4);
  EXPECT_EQ(Ipv4Destination(h.data(), 20), want);
  EXPECT_EQ(Ipv4Destination(h.data(), 19), 0u);  // too short
  h[0] = 0x65;                                   // version 6
  EXPECT_EQ(Ipv4Destination(h.data(), 20), 0u);
  h[0] = 0x44;  // a header length below 5 words
  EXPECT_EQ(Ipv4Destination(h.data(), 20), 0u);
  EXPECT_EQ(Ipv4Destination(nullptr, 20), 0u);
}

TEST(DelayHoldTest, HoldsEachPacketItsDelayAndNoLonger) {
  DelayHold hold({0.040, 0.0, 100, 1});
  const auto h = Header(129);
  ASSERT_TRUE(hold.Arrive(1, h.data(), 20, 10.000));
  ASSERT_TRUE(hold.Arrive(2, h.data(), 20, 10.005));
  std::vector<Out> out;
  auto take = [&out](uint32_t id, uint32_t dst, double held, double scheduled) {
    out.push_back({id, dst, held, scheduled});
  };
  hold.Release(10.039, false, take);
  EXPECT_TRUE(out.empty()) << "released before its 40 ms";
  EXPECT_DOUBLE_EQ(hold.NextRelease(), 10.040);
  hold.Release(10.041, false, take);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].id, 1u);
  EXPECT_NEAR(out[0].scheduled, 0.040, 1e-12);
  EXPECT_NEAR(out[0].held, 0.041, 1e-12);  // released 1 ms late: the books say so
  hold.Release(10.100, false, take);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(hold.held(), 0u);
}

TEST(DelayHoldTest, JitterNeverReordersALink) {
  DelayHold hold({0.040, 0.040, 10000, 7});
  const auto a = Header(129), b = Header(130);
  // Dense (a packet a link every 0.2 ms): most wait behind an earlier, later-drawn one.
  for (uint32_t i = 0; i < 2000; ++i)
    ASSERT_TRUE(hold.Arrive(i, (i % 2 ? a : b).data(), 20, 1e-4 * i));
  std::vector<Out> out;
  hold.Release(1e9, false, [&out](uint32_t id, uint32_t dst, double held, double scheduled) {
    out.push_back({id, dst, held, scheduled});
  });
  ASSERT_EQ(out.size(), 2000u);
  uint32_t last[2] = {0, 0};
  bool first[2] = {true, true};
  double lo = 1, hi = 0;
  for (const Out& o : out) {
    const int link = o.id % 2;
    EXPECT_TRUE(first[link] || o.id > last[link])
        << "packet " << o.id << " overtook " << last[link];
    first[link] = false;
    last[link] = o.id;
    lo = std::min(lo, o.scheduled);
    hi = std::max(hi, o.scheduled);
  }
  // Drawn in [0, 80] ms; a packet behind a later draw waits for it, never less than its own.
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 0.080 + 1e-12);
}

TEST(DelayHoldTest, SparsePacketsGetTheirOwnDraws) {
  // A packet every 100 ms (more than the jitter's 80 ms span): none waits behind another.
  DelayHold hold({0.040, 0.040, 10000, 7});
  const auto a = Header(129);
  for (uint32_t i = 0; i < 400; ++i) ASSERT_TRUE(hold.Arrive(i, a.data(), 20, 0.1 * i));
  double sum = 0, lo = 1, hi = 0;
  int n = 0;
  hold.Release(1e9, false, [&](uint32_t, uint32_t, double, double scheduled) {
    sum += scheduled;
    lo = std::min(lo, scheduled);
    hi = std::max(hi, scheduled);
    ++n;
  });
  ASSERT_EQ(n, 400);
  EXPECT_NEAR(sum / n, 0.040, 0.004) << "uniform in [0, 80] ms has mean 40 ms";
  EXPECT_LT(lo, 0.008);
  EXPECT_GT(hi, 0.072);
}

TEST(DelayHoldTest, ABoundedHoldDropsAndCounts) {
  DelayHold hold({1.0, 0.0, 3, 1});
  const auto h = Header(129);
  int accepted = 0;
  for (uint32_t i = 0; i < 5; ++i) accepted += hold.Arrive(i, h.data(), 20, 0.0);
  EXPECT_EQ(accepted, 3);
  EXPECT_EQ(hold.held(), 3u);
  EXPECT_EQ(hold.overflow(), 2u);
  int released = 0;
  hold.Release(0.0, true, [&released](uint32_t, uint32_t, double, double) { ++released; });
  EXPECT_EQ(released, 3) << "everything held goes out at the end";
}

}  // namespace
}  // namespace wildfire::netlab
