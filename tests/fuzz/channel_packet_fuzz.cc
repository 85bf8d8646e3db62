// The lab's channel (common/radio/channel_mac.h, what netlab/channel_medium runs on the kernel's
// queues) fed packets of any bytes from any node at any times. The input: the MAC (even:
// aloha, odd: csma; its other bits the fold window) and the sender's queue size, then
// operations of four bytes each (kind, sender, receiver, time step in 10 us) and, for a
// packet, a length byte and its bytes (an RTPS message or anything else: FoldKey reads them).
//
// What must hold:
//   - no fault (FoldKey never reads past a packet, whatever it claims of itself);
//   - every packet gets exactly one verdict, never before it arrived;
//   - at the end, after Flush, nothing is held and verdicts = arrivals; the pair books add up
//     (copies = delivered + collided + out of range + queue dropped + released at the end), and
//     the user data's books lie within them.
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "invariant.h"
#include "radio/channel_mac.h"

namespace {

[[noreturn]] void Bug(const std::string& what) {
  wildfire::fuzz::Broken("channel_packet_fuzz", what);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using wildfire::ChannelMac;
  if (size < 2) return 0;
  wildfire::MacOptions o;
  o.params.mac = data[0] % 2 ? wildfire::Mac::kCsma : wildfire::Mac::kAloha;
  o.params.rate_mbps = 1;
  o.params.range_m = 100;
  o.params.latency_s = 1e-5;
  o.params.backoff_mean_s = 1e-4;
  o.params.max_attempts = 20;
  o.queue_packets = 1 + data[1] % 8;
  o.fold_s = (data[0] / 2 % 4) * 2e-3;  // 0 to 6 ms: late copies join ended and settled frames
  const std::vector<wildfire::Vec3> nodes = {wildfire::Vec3(0, 0, 0), wildfire::Vec3(60, 0, 0),
                                             wildfire::Vec3(120, 0, 0), wildfire::Vec3(0, 50, 0)};
  std::map<std::pair<int, uint32_t>, int> verdicts;
  std::map<std::pair<int, uint32_t>, double> arrived;
  double now = 0;
  ChannelMac mac(o, nodes, [&](int node, uint32_t packet, bool) {
    if (!arrived.count({node, packet})) Bug("a verdict for a packet that never arrived");
    if (++verdicts[{node, packet}] > 1) Bug("two verdicts for one packet");
  });
  uint32_t next_id = 0;
  for (size_t at = 2; at + 4 <= size;) {
    const uint8_t kind = data[at], src = data[at + 1] % 4, dst = data[at + 2] % 4;
    now += data[at + 3] * 1e-5;
    at += 4;
    if (kind % 4 == 0) {
      mac.Advance(now);
      continue;
    }
    if (at >= size) break;
    const int len = std::min<int>(data[at], static_cast<int>(size - at - 1));
    const unsigned char* payload = data + at + 1;
    at += 1 + static_cast<size_t>(len);
    if (src == dst) continue;
    unsigned carried = wildfire::kNoData;
    const uint64_t key = wildfire::FoldKey(payload, len, &carried);
    if ((carried & wildfire::kUserData) && !(carried & wildfire::kData))
      Bug("user data that is not data");
    const uint32_t id = next_id++;
    arrived[{src, id}] = now;
    mac.Arrive(now, src, dst, id, key, 28 + len, carried);
  }
  mac.Flush();
  if (mac.held() != 0) Bug("packets held after the flush");
  if (verdicts.size() != arrived.size()) Bug("a packet without a verdict");
  long copies = 0, accounted = 0;
  for (const auto& [pair, b] : mac.pair_books()) {
    copies += b.copies;
    accounted += b.delivered + b.collided + b.out_of_range + b.queue_dropped;
  }
  if (copies != static_cast<long>(arrived.size()) || accounted + mac.flushed() != copies)
    Bug("the pair books do not add up");
  for (const auto& [pair, u] : mac.user_pair_books()) {
    const auto& b = mac.pair_books().at(pair);
    if (u.copies > b.copies || u.delivered > b.delivered || u.collided > b.collided ||
        u.airtime_s > b.airtime_s + 1e-9 ||
        u.delivered + u.collided + u.out_of_range + u.queue_dropped > u.copies)
      Bug("the user data's books are not within the pair's");
  }
  return 0;
}
