// The delay stage's hold (netlab/delay_stage), apart from the kernel's queue so
// that it can be tested and fuzzed: each packet is held delay_s plus a uniform
// jitter in [-jitter_s, +jitter_s], then released, in arrival order per
// destination (a packet is never released before one that arrived ahead of it
// for the same address, so no link reorders). At most max_held packets are
// held; beyond that a packet is dropped, and counted. Time is passed in
// (monotonic seconds).
#pragma once

#include <cstdint>
#include <functional>
#include <queue>
#include <random>
#include <unordered_map>
#include <vector>

namespace wildfire::netlab {

// The IPv4 destination of a packet (network byte order), or 0 when the bytes are not the
// first 20 bytes (or more) of a version-4 header (the kernel's queue copies 20).
uint32_t Ipv4Destination(const unsigned char* packet, int len);

class DelayHold {
 public:
  struct Options {
    double delay_s = 0, jitter_s = 0;  // jitter_s <= delay_s: no negative delay
    size_t max_held = 10000;
    uint64_t seed = 1;
  };
  // What a release says of one packet: its id, destination, how long it was held, and how long
  // it was to be held (its draw, or the wait behind the packet ahead of it to the same address):
  // held_s - scheduled_s is how late the release came.
  using Released =
      std::function<void(uint32_t id, uint32_t dst, double held_s, double scheduled_s)>;

  explicit DelayHold(const Options& o);
  // A packet arrives: false when the hold is full (the packet is to be dropped; counted).
  bool Arrive(uint32_t id, const unsigned char* packet, int len, double now_s);
  // Releases every packet due at `now_s` (every packet with `all`), earliest first.
  void Release(double now_s, bool all, const Released& released);
  // When the next packet is due (infinity: none held).
  double NextRelease() const;
  size_t held() const { return held_.size(); }
  uint64_t overflow() const { return overflow_; }

 private:
  struct Held {
    uint32_t id, dst;
    double arrived, release;
    uint64_t order;  // arrival order: equal release times go out as they came
    bool operator>(const Held& o) const {
      return release > o.release || (release == o.release && order > o.order);
    }
  };
  Options o_;
  std::mt19937_64 rng_;
  std::priority_queue<Held, std::vector<Held>, std::greater<Held>> held_;
  std::unordered_map<uint32_t, double> last_release_;  // by destination address
  uint64_t overflow_ = 0, arrivals_ = 0;
};

}  // namespace wildfire::netlab
