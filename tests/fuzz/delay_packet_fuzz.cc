// The lab's delay stage (netlab/delay_hold, what netlab/delay_stage runs on the
// kernel's queue) fed packets of any bytes at any times. The input: delay,
// jitter (at most the delay) and the hold's size, then operations of three bytes
// (kind, time step, length) each: a release, or a packet whose bytes follow.
//
// What must hold:
//   - no fault; the hold never holds more than its size (beyond it, drops counted);
//   - nothing is released before it has been held delay - jitter;
//   - per destination, packets leave in the order they came (no link reorders);
//   - at the end everything held is released: released + dropped = arrived.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "invariant.h"
#include "netlab/delay_hold.h"

namespace {

[[noreturn]] void Bug(const std::string& what) {
  wildfire::fuzz::Broken("delay_packet_fuzz", what);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using wildfire::netlab::DelayHold;
  if (size < 3) return 0;
  DelayHold::Options o;
  o.delay_s = data[0] * 1e-3;
  o.jitter_s = o.delay_s * (data[1] % 101) / 100.0;
  o.max_held = 1 + data[2] % 64;
  o.seed = data[1];
  DelayHold hold(o);
  double now = 0;
  uint32_t next_id = 0;
  uint64_t arrived = 0, dropped = 0, released = 0;
  std::map<uint32_t, uint32_t> last_id;  // by destination: the last id released
  auto check = [&](bool all) {
    return [&, all](uint32_t id, uint32_t dst, double held_s, double scheduled_s) {
      ++released;
      if (!all && held_s < o.delay_s - o.jitter_s - 1e-9) Bug("released before its delay");
      if (!all && held_s < scheduled_s - 1e-9) Bug("released before it was scheduled");
      if (scheduled_s < o.delay_s - o.jitter_s - 1e-9) Bug("scheduled below delay - jitter");
      auto it = last_id.find(dst);
      if (it != last_id.end() && id < it->second) Bug("a link reordered its packets");
      last_id[dst] = id;
    };
  };
  for (size_t at = 3; at + 3 <= size;) {
    const uint8_t op = data[at], dt = data[at + 1], n = data[at + 2];
    at += 3;
    now += dt * 1e-4;
    if (op % 4 == 0) {
      hold.Release(now, false, check(false));
      continue;
    }
    const size_t len = std::min<size_t>(n % 64, size - at);
    if (hold.Arrive(next_id++, data + at, static_cast<int>(len), now))
      ++arrived;
    else
      ++dropped;
    at += len;
    if (hold.held() > o.max_held) Bug("the hold holds more than its size");
  }
  hold.Release(now, true, check(true));
  if (hold.held() != 0 || released != arrived || hold.overflow() != dropped)
    Bug("packets went missing in the hold");
  return 0;
}
