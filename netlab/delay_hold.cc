#include "netlab/delay_hold.h"

#include <cstring>
#include <limits>

namespace wildfire::netlab {

uint32_t Ipv4Destination(const unsigned char* p, int len) {
  if (!p || len < 20 || (p[0] >> 4) != 4 || (p[0] & 0x0f) < 5) return 0;
  uint32_t dst = 0;
  std::memcpy(&dst, p + 16, 4);
  return dst;
}

DelayHold::DelayHold(const Options& o) : o_(o), rng_(o.seed) {}

bool DelayHold::Arrive(uint32_t id, const unsigned char* packet, int len, double now_s) {
  if (held_.size() >= o_.max_held) {  // bounded: beyond it a packet is dropped, and counted
    ++overflow_;
    return false;
  }
  std::uniform_real_distribution<double> u(-o_.jitter_s, o_.jitter_s);
  double release = now_s + o_.delay_s + (o_.jitter_s > 0 ? u(rng_) : 0.0);
  const uint32_t dst = Ipv4Destination(packet, len);
  double& last = last_release_[dst];
  if (release < last) release = last;  // no reordering on a link
  last = release;
  held_.push({id, dst, now_s, release, arrivals_++});
  return true;
}

void DelayHold::Release(double now_s, bool all, const Released& released) {
  while (!held_.empty() && (all || held_.top().release <= now_s)) {
    const Held h = held_.top();
    held_.pop();
    released(h.id, h.dst, now_s - h.arrived, h.release - h.arrived);
  }
}

double DelayHold::NextRelease() const {
  return held_.empty() ? std::numeric_limits<double>::infinity() : held_.top().release;
}

}  // namespace wildfire::netlab
