#include "radio/channel.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <stdexcept>

#include "util/rng.h"

namespace wildfire {
namespace {
constexpr double kLightMps = 299792458.0;

struct Tx {
  int offer, sender;
  double start, end;
};
}  // namespace

Mac MacFromName(const std::string& name) {
  if (name == "aloha") return Mac::kAloha;
  if (name == "csma") return Mac::kCsma;
  throw std::invalid_argument("unknown mac '" + name + "' (known: aloha, csma)");
}

Channel::Channel(const ChannelParams& p, std::vector<Vec3> nodes, uint64_t seed)
    : p_(p), nodes_(std::move(nodes)), seed_(seed) {
  if (!(p_.rate_mbps > 0)) throw std::invalid_argument("channel rate_mbps must be > 0");
  if (p_.sense_range_m <= 0) p_.sense_range_m = p_.range_m;
}

double Channel::Airtime(int bytes) const {
  return p_.preamble_s + (bytes + p_.overhead_bytes) * 8.0 / (p_.rate_mbps * 1e6);
}

double Channel::Delay(int a, int b) const {
  return p_.latency_s + (nodes_[a] - nodes_[b]).norm() / kLightMps;
}

bool Channel::Hears(int a, int b) const {
  return (nodes_[a] - nodes_[b]).squaredNorm() <= p_.range_m * p_.range_m;
}

bool Channel::Senses(int a, int b) const {
  return (nodes_[a] - nodes_[b]).squaredNorm() <= p_.sense_range_m * p_.sense_range_m;
}

ChannelOutcome Channel::Run(const std::vector<Offer>& offers) const {
  const int n = static_cast<int>(nodes_.size());
  ChannelOutcome out;
  out.start_s.assign(offers.size(), -1.0);
  out.attempts.assign(offers.size(), 0);
  out.received.assign(offers.size() * n, 0);
  // The MAC, in time order: each event is an offer sensing (or, under ALOHA, taking) the air.
  using Event = std::pair<double, int>;  // (time, offer)
  std::priority_queue<Event, std::vector<Event>, std::greater<Event>> due;
  for (size_t i = 0; i < offers.size(); ++i) due.push({offers[i].t_s, static_cast<int>(i)});
  Rng rng(seed_, Stream::kChannel);
  std::vector<Tx> txs;  // in start order
  size_t first_live = 0;
  double max_air = 0;
  for (const Offer& o : offers) max_air = std::max(max_air, Airtime(o.bytes));
  const double max_delay = p_.latency_s + p_.sense_range_m / kLightMps;
  while (!due.empty()) {
    const auto [t, i] = due.top();
    due.pop();
    const Offer& o = offers[i];
    ++out.attempts[i];
    bool busy = false;
    if (p_.mac == Mac::kCsma) {
      while (first_live < txs.size() && txs[first_live].start + max_air + max_delay < t)
        ++first_live;
      for (size_t k = first_live; k < txs.size() && !busy; ++k) {
        const Tx& q = txs[k];
        const double d = q.sender == o.sender ? 0.0 : Delay(q.sender, o.sender);
        busy = (q.sender == o.sender || Senses(q.sender, o.sender)) && q.start + d <= t &&
               t < q.end + d;
      }
    }
    if (busy) {
      if (out.attempts[i] < p_.max_attempts)
        due.push({t - p_.backoff_mean_s * std::log(1.0 - rng.Uniform()), i});
      continue;
    }
    out.start_s[i] = t;
    txs.push_back({i, o.sender, t, t + Airtime(o.bytes)});
  }
  // Reception: a node in range hears a packet unless another transmission it hears overlaps
  // it at the node (or the node is sending then).
  const double window = max_air + 2 * (p_.latency_s + p_.range_m / kLightMps);
  for (size_t a = 0; a < txs.size(); ++a) {
    const Tx& p = txs[a];
    for (int r = 0; r < n; ++r) {
      if (r == p.sender || !Hears(p.sender, r)) continue;
      const double s = p.start + Delay(p.sender, r), e = p.end + Delay(p.sender, r);
      // Whether transmission q is on the air at r during [s, e).
      auto overlaps = [&](const Tx& q) {
        if (q.sender == r) return q.start < e && s < q.end;  // half-duplex
        if (!Hears(q.sender, r)) return false;
        const double d = Delay(q.sender, r);
        return q.start + d < e && s < q.end + d;
      };
      bool lost = false;
      for (size_t b = a; b-- > 0 && !lost && txs[b].start > p.start - window;)
        lost = overlaps(txs[b]);
      for (size_t b = a + 1; b < txs.size() && !lost && txs[b].start < p.end + window; ++b)
        lost = overlaps(txs[b]);
      out.received[static_cast<size_t>(p.offer) * n + r] = !lost;
    }
  }
  return out;
}

}  // namespace wildfire
