// The shared channel's online MAC (common/radio/channel_mac.h) on a fake clock: folding, order,
// queues, collisions and deferral, decided as the shared Air decides them.
#include "radio/channel_mac.h"

#include <gtest/gtest.h>

#include <map>
#include <utility>
#include <vector>

namespace wildfire {
namespace {

// 1 Mbit/s, no preamble: a 125-byte frame is on the air for 1 ms.
MacOptions Options(Mac mac) {
  MacOptions o;
  o.params.mac = mac;
  o.params.rate_mbps = 1.0;
  o.params.range_m = 100;
  o.params.latency_s = 1e-4;
  o.params.backoff_mean_s = 2e-3;
  o.queue_packets = 2;
  return o;
}

struct Verdicts {
  std::map<std::pair<int, uint32_t>, bool> got;  // (node, packet) -> accepted
  ChannelMac::Verdict Sink() {
    return [this](int node, uint32_t packet, bool accept) {
      EXPECT_TRUE(got.emplace(std::make_pair(node, packet), accept).second) << "twice: " << packet;
    };
  }
};

// An RTPS message as Fast DDS sends a best-effort sample to one reader: header (sender's GUID
// prefix), INFO_DST (the reader's participant), DATA (reader id, writer id, sequence number).
// `kind`: the writer's entity kind (0x03: an application's writer without a key; 0xc2: a
// builtin one, e.g. discovery's).
std::vector<unsigned char> Rtps(unsigned char dst, unsigned char reader, uint32_t sn,
                                unsigned char kind = 0x03) {
  std::vector<unsigned char> m = {'R', 'T', 'P', 'S', 2, 3, 1, 15};
  m.insert(m.end(), 12, 0xaa);                          // GUID prefix
  m.insert(m.end(), {0x0e, 0x01, 12, 0});               // INFO_DST, little endian, 12 bytes
  m.insert(m.end(), 12, dst);                           //   the reader's participant
  m.insert(m.end(), {0x15, 0x05, 24, 0, 0, 0, 16, 0});  // DATA, 24 bytes; extra flags, to QoS
  m.insert(m.end(), {0, 0, 0, reader});                 //   reader id
  m.insert(m.end(), {0, 0, 1, kind});                   //   writer id
  m.insert(m.end(), {0, 0, 0, 0, static_cast<unsigned char>(sn), 0, 0, 0});  // SN
  m.insert(m.end(), {0, 1, 0, 0});                                           //   payload
  return m;
}

TEST(FoldKeyTest, TheCopiesOfOneSampleForTwoReadersShareAKeyAndNothingElseDoes) {
  const auto a = Rtps(1, 7, 5), b = Rtps(2, 9, 5), next = Rtps(1, 7, 6);
  unsigned data = kNoData;
  const uint64_t ka = FoldKey(a.data(), static_cast<int>(a.size()), &data);
  EXPECT_EQ(data, kData | kUserData);
  EXPECT_EQ(ka, FoldKey(b.data(), static_cast<int>(b.size()))) << "other reader, same sample";
  EXPECT_NE(ka, FoldKey(next.data(), static_cast<int>(next.size()))) << "the next sample";
  // No data (an acknack or heartbeat is for its reader alone): the whole payload is the key.
  auto hb = a;
  hb[36] = 0x07;  // HEARTBEAT instead of DATA
  auto hb2 = hb;
  hb2[30] = 2;  // another reader's participant
  EXPECT_NE(FoldKey(hb.data(), static_cast<int>(hb.size()), &data),
            FoldKey(hb2.data(), static_cast<int>(hb2.size())));
  EXPECT_EQ(data, kNoData);
  // A builtin endpoint's sample (discovery, liveliness) is data, not user data.
  const auto spdp = Rtps(1, 7, 5, 0xc2);
  FoldKey(spdp.data(), static_cast<int>(spdp.size()), &data);
  EXPECT_EQ(data, kData);
  // A message that claims more than it has: read within its bytes (ASan would say).
  for (size_t n = 0; n < a.size(); ++n) FoldKey(a.data(), static_cast<int>(n));
}

const std::vector<Vec3> kClique = {Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(20, 0, 0)};

TEST(ChannelMacTest, TheCopiesOfOneDatagramAreOneFrameAndEachReceiverHearsIt) {
  Verdicts v;
  ChannelMac mac(Options(Mac::kAloha), kClique, v.Sink());
  mac.Arrive(0.0, 0, 1, 11, 42, 125);
  mac.Arrive(1e-6, 0, 2, 12, 42, 125);  // the same payload to the other receiver
  EXPECT_EQ(mac.frames(), 1);
  EXPECT_EQ(mac.held(), 2);
  mac.Advance(0.5e-3);
  EXPECT_TRUE(v.got.empty()) << "a copy let go before its frame was settled";
  mac.Advance(0.01);
  EXPECT_TRUE(v.got.at({0, 11}));
  EXPECT_TRUE(v.got.at({0, 12}));
  EXPECT_EQ(mac.node_books()[0].at(0).transmissions, 1);
  EXPECT_EQ(mac.node_books()[0].at(0).delivered, 2);
  EXPECT_EQ(mac.held(), 0);
  // Each pair's books carry the frame's airtime once (1 ms); the user data's books are these.
  for (int dst : {1, 2}) {
    EXPECT_NEAR(mac.pair_books().at({0, dst}).airtime_s, 1e-3, 1e-12);
    EXPECT_EQ(mac.user_pair_books().at({0, dst}).delivered, 1);
  }
}

TEST(ChannelMacTest, ALateCopyWithinTheFoldWindowTakesItsFramesVerdict) {
  Verdicts v;
  MacOptions o = Options(Mac::kAloha);
  o.fold_s = 5e-3;
  ChannelMac mac(o, kClique, v.Sink());
  // Node 0's frame alone on the air (0-1 ms), settled; its copy for node 2 reaches the kernel
  // 4 ms after the first: the same transmission, which node 2 heard.
  mac.Arrive(0.0, 0, 1, 1, 42, 125);
  mac.Advance(3e-3);
  mac.Arrive(4e-3, 0, 2, 2, 42, 125);
  EXPECT_TRUE(v.got.at({0, 2}));
  EXPECT_EQ(mac.frames(), 1) << "a late copy made a frame of its own";
  EXPECT_EQ(mac.late_copies(), 1);
  EXPECT_NEAR(mac.max_spread_s(), 4e-3, 1e-12);
  // Two frames that overlap (10-11 ms and 10.5-11.5 ms): lost at node 0; the first's late copy
  // for node 2 is lost too (node 2 was sending while it was on the air).
  mac.Arrive(10e-3, 1, 0, 3, 50, 125);
  mac.Arrive(10.5e-3, 2, 0, 4, 51, 125);
  mac.Advance(13e-3);
  mac.Arrive(14e-3, 1, 2, 5, 50, 125);
  EXPECT_FALSE(v.got.at({1, 3}));
  EXPECT_FALSE(v.got.at({2, 4}));
  EXPECT_FALSE(v.got.at({1, 5}));
  EXPECT_EQ(mac.frames(), 3);
  // Past the window the same key is a new frame.
  mac.Arrive(20e-3, 0, 1, 6, 42, 125);
  mac.Advance(1.0);
  EXPECT_EQ(mac.frames(), 4);
  EXPECT_TRUE(v.got.at({0, 6}));
  EXPECT_EQ(mac.held(), 0);
}

TEST(ChannelMacTest, OnlyCopiesOfUserDataAreInTheUserDataBooks) {
  Verdicts v;
  ChannelMac mac(Options(Mac::kAloha), kClique, v.Sink());
  mac.Arrive(0.0, 0, 1, 1, 42, 125, kData);    // a builtin sample (discovery)
  mac.Arrive(0.0, 0, 2, 2, 43, 125, kNoData);  // a heartbeat
  mac.Arrive(0.0, 0, 1, 3, 44, 125);           // a peer state
  mac.Advance(1.0);
  EXPECT_EQ(mac.data_frames(), 2);
  EXPECT_EQ(mac.data_bytes(), 250);
  EXPECT_EQ(mac.pair_books().at({0, 1}).delivered, 2);
  ASSERT_EQ(mac.user_pair_books().size(), 1u);
  const PairBooks& user = mac.user_pair_books().at({0, 1});
  EXPECT_EQ(user.copies, 1);
  EXPECT_EQ(user.delivered, 1);
  EXPECT_NEAR(user.airtime_s, 1e-3, 1e-12);
  EXPECT_EQ(v.got.size(), 3u);
}

TEST(ChannelMacTest, AlohaLosesOverlapsAndANodeSendsItsFramesOneAtATime) {
  Verdicts v;
  ChannelMac mac(Options(Mac::kAloha), kClique, v.Sink());
  mac.Arrive(0.0, 0, 2, 1, 1, 125);
  mac.Arrive(0.5e-3, 1, 2, 2, 2, 125);  // overlaps node 0's frame at node 2: both lost
  mac.Arrive(0.6e-3, 0, 2, 3, 3, 125);  // node 0's next frame waits for its first to end
  mac.Advance(0.1);
  EXPECT_FALSE(v.got.at({0, 1}));
  EXPECT_FALSE(v.got.at({1, 2}));
  EXPECT_FALSE(v.got.at({0, 3})) << "starts at 1 ms, while node 1's frame is on the air";
  EXPECT_EQ(mac.pair_books().at({0, 2}).collided, 2);
  EXPECT_DOUBLE_EQ(mac.node_books()[0].at(0).airtime_s, 2e-3);
}

TEST(ChannelMacTest, CsmaDefersWhileItSensesAndAFullQueueDrops) {
  Verdicts v;
  ChannelMac mac(Options(Mac::kCsma), kClique, v.Sink());
  mac.Arrive(0.0, 0, 2, 1, 1, 125);
  mac.Arrive(0.5e-3, 1, 2, 2, 2, 125);  // node 1 senses node 0's frame: it defers
  mac.Arrive(0.6e-3, 1, 2, 3, 3, 125);
  mac.Arrive(0.7e-3, 1, 2, 4, 4, 125);  // node 1's queue (2) is full: dropped at once
  EXPECT_FALSE(v.got.at({1, 4}));
  mac.Advance(1.0);
  EXPECT_TRUE(v.got.at({0, 1}));
  EXPECT_TRUE(v.got.at({1, 2}));
  EXPECT_TRUE(v.got.at({1, 3}));
  EXPECT_EQ(mac.pair_books().at({1, 2}).queue_dropped, 1);
  EXPECT_GT(mac.node_books()[1].at(0).defer_s, 0);
  EXPECT_GE(mac.node_books()[1].at(0).attempts, 3);
}

TEST(ChannelMacTest, TwoSendersWhoCannotSenseEachOtherCollideAtTheNodeBetween) {
  Verdicts v;
  const std::vector<Vec3> line = {Vec3(-80, 0, 0), Vec3(0, 0, 0), Vec3(80, 0, 0)};
  ChannelMac mac(Options(Mac::kCsma), line, v.Sink());
  mac.Arrive(0.0, 0, 1, 1, 1, 125);
  mac.Arrive(0.5e-3, 2, 1, 2, 2, 125);
  mac.Advance(0.1);
  EXPECT_FALSE(v.got.at({0, 1}));
  EXPECT_FALSE(v.got.at({2, 2}));
  EXPECT_EQ(mac.node_books()[2].at(0).attempts, 1)
      << "node 2 cannot sense node 0: it does not defer";
}

TEST(ChannelMacTest, FlushLetsGoEverythingHeldAndOutOfRangeIsCounted) {
  Verdicts v;
  const std::vector<Vec3> far = {Vec3(0, 0, 0), Vec3(500, 0, 0)};
  ChannelMac mac(Options(Mac::kAloha), far, v.Sink());
  mac.Arrive(0.0, 0, 1, 1, 1, 125);
  mac.Advance(0.1);
  EXPECT_FALSE(v.got.at({0, 1}));
  EXPECT_EQ(mac.pair_books().at({0, 1}).out_of_range, 1);
  mac.Arrive(0.2, 0, 1, 2, 2, 125);
  mac.Flush();
  EXPECT_TRUE(v.got.at({0, 2}));
  EXPECT_EQ(mac.flushed(), 1);
  EXPECT_EQ(mac.held(), 0);
}

}  // namespace
}  // namespace wildfire
