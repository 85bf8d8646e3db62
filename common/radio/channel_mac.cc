#include "radio/channel_mac.h"

#include <algorithm>
#include <cmath>

namespace wildfire {
namespace {

constexpr uint64_t kFnvBasis = 1469598103934665603ULL;
uint64_t Fnv(uint64_t h, const unsigned char* p, int n) {
  for (int i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ULL;
  return h;
}

}  // namespace

uint64_t FoldKey(const unsigned char* p, int len, unsigned* carried) {
  if (carried) *carried = kNoData;
  constexpr int kHeader = 20;  // "RTPS", version, vendor, GUID prefix
  if (len < kHeader || p[0] != 'R' || p[1] != 'T' || p[2] != 'P' || p[3] != 'S')
    return Fnv(kFnvBasis, p, len);
  uint64_t h = Fnv(kFnvBasis, p + 8, 12);
  unsigned what = kNoData;
  for (int at = kHeader; at + 4 <= len;) {
    const unsigned char id = p[at], flags = p[at + 1];
    const int length = (flags & 1) ? p[at + 2] | p[at + 3] << 8 : p[at + 2] << 8 | p[at + 3];
    const int body = at + 4;
    // DATA (0x15) and DATA_FRAG (0x16): extra flags, octets to inline QoS, reader id, then the
    // writer id (4) and sequence number (8), and for a fragment its starting number (4).
    const int tail = id == 0x16 ? 20 : 16;
    if ((id == 0x15 || id == 0x16) && body + 4 + tail <= len) {
      h = Fnv(h, p + body + 8, tail - 4);
      what |= kData;
      if ((p[body + 11] & 0xc0) == 0) what |= kUserData;  // the writer id's entity kind
    }
    if (length == 0) break;  // the last submessage runs to the end of the message
    at = body + length;
  }
  if (carried) *carried = what;
  return what ? h : Fnv(kFnvBasis, p, len);
}

ChannelMac::ChannelMac(const MacOptions& options, std::vector<Vec3> nodes, Verdict verdict)
    : options_(options),
      air_(options.params, nodes),
      verdict_(std::move(verdict)),
      rng_(options.seed, Stream::kChannel),
      nodes_(nodes.size()),
      node_books_(nodes.size()) {}

NodeSecond& ChannelMac::SecondOf(int node, double t) {
  Node& n = nodes_[static_cast<size_t>(node)];
  const long second = static_cast<long>(std::floor(t));
  if (second != n.book_second) {  // a map's elements stay put: the pointer holds
    n.book = &node_books_[static_cast<size_t>(node)][second];
    n.book_second = second;
  }
  return *n.book;
}

void ChannelMac::Arrive(double t, int src, int dst, uint32_t packet, uint64_t key, int bytes,
                        unsigned carried) {
  Advance(t);
  Place(t, src, dst, packet, key, bytes, carried);
}

void ChannelMac::ArriveAll(double t, int src, const std::vector<std::pair<int, uint32_t>>& copies,
                           uint64_t key, int bytes, unsigned carried) {
  // Between two copies of one datagram at one instant, Advance(t) could only run the first
  // sensing of the frame the first copy made; a later copy joins that frame queued or on the
  // air alike, so one Advance gives the same verdicts.
  Advance(t);
  for (const auto& [dst, packet] : copies) Place(t, src, dst, packet, key, bytes, carried);
}

void ChannelMac::Place(double t, int src, int dst, uint32_t packet, uint64_t key, int bytes,
                       unsigned carried) {
  Node& n = nodes_[static_cast<size_t>(src)];
  const bool user = carried & kUserData;
  Tally(src, dst, t, user, &PairBooks::copies);
  // A copy of a frame still queued, on the air, or settled within the fold window joins it.
  const Copy copy{dst, packet};
  for (auto& f : n.queue)
    if (f->key == key) return Join(*f, t, copy, false);
  for (auto& f : n.air)
    if (f->key == key && (t < air_.EndOf(f->tx) || t - f->first_s <= options_.fold_s))
      return Join(*f, t, copy, false);
  for (auto& f : n.recent)
    if (f->key == key && t - f->first_s <= options_.fold_s) return Join(*f, t, copy, true);
  NodeSecond& sec = SecondOf(src, t);
  if (static_cast<int>(n.queue.size()) >= options_.queue_packets) {
    ++sec.queue_dropped;
    Tally(src, dst, t, user, &PairBooks::queue_dropped);
    verdict_(src, packet, false);
    return;
  }
  auto f = std::make_unique<Frame>();
  f->src = src;
  f->key = key;
  f->bytes = bytes;
  f->user = user;
  f->first_s = t;
  // ALOHA: after the node's own frame. CSMA: at once (its own frame on the air is a busy
  // channel it senses, and it backs off like any other).
  f->next_s = options_.params.mac == Mac::kCsma ? t : std::max(t, n.own_end);
  f->copies.push_back({dst, packet});
  ++held_;
  ++frames_;
  if (carried & kData) ++data_frames_, data_bytes_ += bytes;
  n.queue.push_back(std::move(f));
  sec.queue_max = std::max(sec.queue_max, static_cast<int>(n.queue.size()));
  if (n.queue.size() == 1) Reschedule(src);
}

void ChannelMac::Reschedule(int node) {
  Node& n = nodes_[static_cast<size_t>(node)];
  auto relist = [&](int kind, const auto& frames) {
    const bool due = !frames.empty();
    const double when = due ? frames.front()->next_s : 0.0;
    if (n.listed[kind] == due && (!due || n.at[kind] == when)) return;
    ++n.generation[kind];  // the entry listed before, if any, is stale
    n.listed[kind] = due;
    n.at[kind] = when;
    if (!due) return;
    events_.push_back({when, kind, node, n.generation[kind]});
    std::push_heap(events_.begin(), events_.end());
  };
  relist(kSettle, n.air);
  relist(kStep, n.queue);
}

void ChannelMac::SkipStale() const {
  while (!events_.empty()) {
    const Event& e = events_.front();
    const Node& n = nodes_[static_cast<size_t>(e.node)];
    if (n.listed[e.kind] && n.generation[e.kind] == e.generation) return;
    std::pop_heap(events_.begin(), events_.end());
    events_.pop_back();
  }
}

double ChannelMac::NextEvent() const {
  SkipStale();
  return events_.empty() ? std::numeric_limits<double>::infinity() : events_.front().when;
}

void ChannelMac::Advance(double t) {
  for (;;) {
    SkipStale();
    if (events_.empty() || events_.front().when > t) break;
    const Event e = events_.front();
    std::pop_heap(events_.begin(), events_.end());
    events_.pop_back();
    nodes_[static_cast<size_t>(e.node)].listed[e.kind] = false;
    now_ = std::max(now_, e.when);
    if (e.kind == kSettle)
      Settle(e.node);
    else
      Step(e.node, e.when);
    Reschedule(e.node);
  }
  now_ = std::max(now_, t);
  // What the air must still remember: the frames on it, and those a late copy may still join.
  double oldest = now_;
  for (Node& n : nodes_) {
    while (!n.recent.empty() && now_ - n.recent.front()->first_s > options_.fold_s)
      n.recent.pop_front();
    for (const auto* q : {&n.air, &n.recent})
      if (!q->empty()) oldest = std::min(oldest, air_.StartOf(q->front()->tx));
  }
  air_.Forget(oldest);
}

void ChannelMac::Step(int node, double t) {
  Node& n = nodes_[static_cast<size_t>(node)];
  Frame& f = *n.queue.front();
  const ChannelParams& p = options_.params;
  NodeSecond& sec = SecondOf(node, t);
  ++f.attempts;
  ++sec.attempts;
  if (p.mac == Mac::kCsma && air_.Busy(node, t)) {
    if (f.attempts >= p.max_attempts) {
      Drop(f, t);
      n.queue.pop_front();
      if (!n.queue.empty()) n.queue.front()->next_s = std::max(n.queue.front()->next_s, t);
      return;
    }
    const double wait = -p.backoff_mean_s * std::log(1.0 - rng_.Uniform());
    sec.defer_s += wait;
    f.next_s = t + wait;
    return;
  }
  f.tx = air_.Start(node, t, f.bytes);
  f.next_s = air_.SettledAt(f.tx);
  n.own_end = air_.EndOf(f.tx);
  ++sec.transmissions;
  sec.airtime_s += n.own_end - t;
  ChargeBusy(f.tx);
  n.air.push_back(std::move(n.queue.front()));
  n.queue.pop_front();
  if (n.queue.empty()) return;
  // The next frame: under ALOHA when this one ends; under CSMA it backs off first (it would
  // otherwise sense at once, find its own frame on the air, and count an attempt no other
  // node could have made: the theory's attempts are the others').
  double& next = n.queue.front()->next_s;
  if (p.mac == Mac::kAloha) {
    next = std::max(next, n.own_end);
  } else {
    const double wait = -p.backoff_mean_s * std::log(1.0 - rng_.Uniform());
    sec.defer_s += wait;
    next = std::max(next, t + wait);
  }
}

void ChannelMac::ChargeBusy(long tx) {
  const int j = air_.SenderOf(tx);
  const double s = air_.StartOf(tx), e = air_.EndOf(tx);
  for (size_t i = 0; i < nodes_.size(); ++i) {
    const int node = static_cast<int>(i);
    if (node != j && !air_.Senses(j, node)) continue;
    const double d = node == j ? 0.0 : air_.Delay(j, node);
    Node& n = nodes_[i];
    const double from = std::max(s + d, n.busy_end);
    if (e + d > from) SecondOf(node, s).busy_s += e + d - from;
    n.busy_end = std::max(n.busy_end, e + d);
  }
}

void ChannelMac::Join(Frame& f, double t, const Copy& c, bool settled) {
  max_spread_s_ = std::max(max_spread_s_, t - f.first_s);
  if (f.tx >= 0 && t >= air_.EndOf(f.tx)) ++late_copies_;
  if (settled) return Judge(f, c);
  f.copies.push_back(c);
  ++held_;
}

void ChannelMac::Judge(const Frame& f, const Copy& c) {
  const double start = air_.StartOf(f.tx), air = air_.EndOf(f.tx) - start;
  const bool heard = air_.Heard(f.tx, c.dst);
  NodeSecond& sec = SecondOf(f.src, start);
  if (heard) {
    Tally(f.src, c.dst, start, f.user, &PairBooks::delivered, air), ++sec.delivered;
  } else if (air_.Hears(f.src, c.dst)) {
    Tally(f.src, c.dst, start, f.user, &PairBooks::collided, air), ++sec.collided;
  } else {
    Tally(f.src, c.dst, start, f.user, &PairBooks::out_of_range, air);
  }
  verdict_(f.src, c.packet, heard);
}

void ChannelMac::Settle(int node) {
  Node& n = nodes_[static_cast<size_t>(node)];
  Frame& f = *n.air.front();
  for (const Copy& c : f.copies) Judge(f, c), --held_;
  f.copies.clear();
  if (options_.fold_s > 0) n.recent.push_back(std::move(n.air.front()));
  n.air.pop_front();
}

void ChannelMac::Drop(Frame& f, double t) {
  ++SecondOf(f.src, t).queue_dropped;
  for (const Copy& c : f.copies) {
    Tally(f.src, c.dst, t, f.user, &PairBooks::queue_dropped);
    verdict_(f.src, c.packet, false);
    --held_;
  }
}

void ChannelMac::Tally(int src, int dst, double t, bool user, long PairBooks::*what,
                       double airtime_s) {
  if (!options_.pair_books) return;
  PairBooks* books[] = {&pair_books_[{src, dst}],
                        &pair_seconds_[{src, dst, static_cast<long>(std::floor(t))}],
                        user ? &user_pair_books_[{src, dst}] : nullptr};
  for (PairBooks* b : books) {
    if (!b) continue;
    ++(b->*what);
    b->airtime_s += airtime_s;
  }
}

void ChannelMac::Flush() {
  for (size_t i = 0; i < nodes_.size(); ++i) {
    for (auto* q : {&nodes_[i].air, &nodes_[i].queue}) {
      for (auto& f : *q)
        for (const Copy& c : f->copies)
          verdict_(static_cast<int>(i), c.packet, true), --held_, ++flushed_;
      q->clear();
    }
    Reschedule(static_cast<int>(i));
  }
}

}  // namespace wildfire
