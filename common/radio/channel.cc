#include "radio/channel.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <stdexcept>

#include "util/rng.h"

namespace wildfire {
namespace {
constexpr double kLightMps = 299792458.0;

}  // namespace

Mac MacFromName(const std::string& name) {
  if (name == "aloha") return Mac::kAloha;
  if (name == "csma") return Mac::kCsma;
  throw std::invalid_argument("unknown mac '" + name + "' (known: aloha, csma)");
}

Air::Air(const ChannelParams& p, std::vector<Vec3> nodes) : p_(p), nodes_(std::move(nodes)) {
  if (!(p_.rate_mbps > 0)) throw std::invalid_argument("channel rate_mbps must be > 0");
  if (p_.sense_range_m <= 0) p_.sense_range_m = p_.range_m;
}

double Air::Airtime(int bytes) const {
  return p_.preamble_s + (bytes + p_.overhead_bytes) * 8.0 / (p_.rate_mbps * 1e6);
}

double Air::Delay(int a, int b) const {
  return p_.latency_s + (nodes_[a] - nodes_[b]).norm() / kLightMps;
}

bool Air::Hears(int a, int b) const {
  return (nodes_[a] - nodes_[b]).squaredNorm() <= p_.range_m * p_.range_m;
}

bool Air::Senses(int a, int b) const {
  return (nodes_[a] - nodes_[b]).squaredNorm() <= p_.sense_range_m * p_.sense_range_m;
}

double Air::MaxDelay() const {
  return p_.latency_s + std::max(p_.range_m, p_.sense_range_m) / kLightMps;
}

bool Air::Busy(int sender, double t) {
  while (first_live_ < txs_.size() && txs_[first_live_].start + max_air_ + MaxDelay() < t)
    ++first_live_;
  for (size_t k = first_live_; k < txs_.size(); ++k) {
    const Tx& q = txs_[k];
    const double d = q.sender == sender ? 0.0 : Delay(q.sender, sender);
    if ((q.sender == sender || Senses(q.sender, sender)) && q.start + d <= t && t < q.end + d)
      return true;
  }
  return false;
}

long Air::Start(int sender, double t, int bytes) {
  const double air = Airtime(bytes);
  max_air_ = std::max(max_air_, air);
  txs_.push_back({sender, t, t + air});
  return first_ + static_cast<long>(txs_.size()) - 1;
}

bool Air::Heard(long k, int r) const {
  const Tx& p = At(k);
  if (r == p.sender || !Hears(p.sender, r)) return false;
  const double s = p.start + Delay(p.sender, r), e = p.end + Delay(p.sender, r);
  // Whether transmission q is on the air at r during [s, e).
  auto overlaps = [&](const Tx& q) {
    if (q.sender == r) return q.start < e && s < q.end;  // half-duplex
    if (!Hears(q.sender, r)) return false;
    const double d = Delay(q.sender, r);
    return q.start + d < e && s < q.end + d;
  };
  const double window = max_air_ + 2 * MaxDelay();
  const size_t a = static_cast<size_t>(k - first_);
  for (size_t b = a; b-- > 0 && txs_[b].start > p.start - window;)
    if (overlaps(txs_[b])) return false;
  for (size_t b = a + 1; b < txs_.size() && txs_[b].start < p.end + window; ++b)
    if (overlaps(txs_[b])) return false;
  return true;
}

double Air::StartOf(long k) const { return At(k).start; }
double Air::EndOf(long k) const { return At(k).end; }
int Air::SenderOf(long k) const { return At(k).sender; }
double Air::SettledAt(long k) const { return At(k).end + MaxDelay(); }

void Air::Forget(double t) {
  while (!txs_.empty() && txs_.front().end + 2 * MaxDelay() < t) {
    txs_.pop_front();
    ++first_;
    if (first_live_ > 0) --first_live_;
  }
}

void Air::Move(int node, const Vec3& p) { nodes_[static_cast<size_t>(node)] = p; }

Channel::Channel(const ChannelParams& p, std::vector<Vec3> nodes, uint64_t seed)
    : air_(p, std::move(nodes)), seed_(seed) {}

ChannelOutcome Channel::Run(const std::vector<Offer>& offers) const {
  const int n = air_.nodes();
  const ChannelParams& p = air_.params();
  ChannelOutcome out;
  out.start_s.assign(offers.size(), -1.0);
  out.attempts.assign(offers.size(), 0);
  out.received.assign(offers.size() * n, 0);
  // The MAC, in time order: each event is an offer sensing (or, under ALOHA, taking) the air.
  using Event = std::pair<double, int>;  // (time, offer)
  std::priority_queue<Event, std::vector<Event>, std::greater<Event>> due;
  for (size_t i = 0; i < offers.size(); ++i) due.push({offers[i].t_s, static_cast<int>(i)});
  Rng rng(seed_, Stream::kChannel);
  Air air = air_;
  std::vector<std::pair<long, int>> sent;  // (transmission, offer)
  while (!due.empty()) {
    const auto [t, i] = due.top();
    due.pop();
    const Offer& o = offers[i];
    ++out.attempts[i];
    if (p.mac == Mac::kCsma && air.Busy(o.sender, t)) {
      if (out.attempts[i] < p.max_attempts)
        due.push({t - p.backoff_mean_s * std::log(1.0 - rng.Uniform()), i});
      continue;
    }
    out.start_s[i] = t;
    sent.push_back({air.Start(o.sender, t, o.bytes), i});
  }
  for (const auto& [k, i] : sent)
    for (int r = 0; r < n; ++r) out.received[static_cast<size_t>(i) * n + r] = air.Heard(k, r);
  return out;
}

}  // namespace wildfire
