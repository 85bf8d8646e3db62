#include "protocol/lockstep/radio_medium.h"

#include <algorithm>
#include <map>
#include <memory>

#include "util/rng.h"

namespace wildfire {

RadioMedium::RadioMedium(uint64_t seed, const CommConfig& comm) : link_(seed, comm) {}

RadioMedium::RadioMedium(const Scenario& s)
    : link_(s),
      channel_(ChannelOn(s.network)),
      nodes_(s.team.uavs),
      seed_(s.seed),
      dt_s_(s.dt_s),
      beacon_every_(BeaconEverySteps(s)) {
  if (beacon_every_ > 1)
    for (int id = 0; id < s.team.uavs; ++id) beacon_phase_.push_back(BeaconPhase(s, id));
  if (!channel_) return;
  const auto& c = s.network.radio.channel;
  ChannelParams& p = mac_options_.params;
  p.mac = MacFromName(c.mac);
  p.rate_mbps = c.rate_mbps;
  p.preamble_s = c.preamble_us * 1e-6;
  p.range_m = link_.range_m();
  p.sense_range_m = c.sense_range_m;
  p.backoff_mean_s = c.backoff_us * 1e-6;
  mac_options_.queue_packets = c.queue_packets;
  mac_options_.seed = HashWords(seed_, static_cast<uint64_t>(Stream::kChannel), ~0ULL);
  mac_options_.pair_books = false;
  beacon_bytes_ = c.beacon_bytes;
}

void RadioMedium::RunChannel(int step, const std::vector<UavState>& states,
                             SettledByReceiver* settled) {
  if (!mac_) {
    std::vector<Vec3> nodes(static_cast<size_t>(nodes_), Vec3::Zero());
    for (const UavState& u : states) nodes[static_cast<size_t>(u.id)] = u.p;
    mac_ = std::make_unique<
        ChannelMac>(mac_options_, std::move(nodes), [this](int, uint32_t packet, bool heard) {
      auto it = copies_.find(packet);
      if (it == copies_.end()) return;  // a beacon's copy to its sender: airtime alone
      (*settling_)[static_cast<size_t>(it->second.receiver)].push_back({heard, *it->second.state});
      copies_.erase(it);
    });
  }
  settled->assign(static_cast<size_t>(nodes_), {});
  settling_ = settled;
  for (const UavState& u : states) mac_->Move(u.id, u.p);
  // The step's beacons in time order (ties by id), each offered to the receivers then in
  // range; a beacon no one is in range of still takes the air (a copy to its sender, which
  // never hears itself).
  std::vector<std::pair<double, size_t>> order;
  order.reserve(states.size());
  for (size_t i = 0; i < states.size(); ++i) {
    if (!Beacons(step, states[i].id)) continue;  // not its beacon step
    const double offset =
        ToUnit(HashWords(seed_, static_cast<uint64_t>(Stream::kChannel), step, states[i].id));
    order.push_back({(step + offset) * dt_s_, i});
  }
  std::sort(order.begin(), order.end(), [&](const auto& a, const auto& b) {
    return a.first != b.first ? a.first < b.first : states[a.second].id < states[b.second].id;
  });
  std::vector<std::pair<int, uint32_t>> copies;  // (receiver, packet) of one beacon
  for (const auto& [t, i] : order) {
    const UavState& u = states[i];
    auto state = std::make_shared<const UavState>(u);
    const uint64_t key = HashWords(seed_, static_cast<uint64_t>(Stream::kChannel), step, u.id);
    copies.clear();
    for (const UavState& r : states) {
      if (r.id == u.id || !link_.InRange(u.p, r.p)) continue;
      copies_[next_packet_] = {r.id, state};
      copies.push_back({r.id, next_packet_++});
    }
    if (copies.empty()) copies.push_back({u.id, next_packet_++});
    mac_->ArriveAll(t, u.id, copies, key, beacon_bytes_);
    ++beacons_;
  }
  mac_->Advance((step + 1) * dt_s_);
  settling_ = nullptr;
}

void RadioMedium::Record(int step, std::vector<UavState> states) {
  Sent sent;
  sent.step = step;
  if (channel_) RunChannel(step, states, &sent.settled);
  sent.states = std::move(states);
  history_.push_back(std::move(sent));
  while (!history_.empty() && history_.front().step < step - link_.delay_steps())
    history_.pop_front();
}

void RadioMedium::Deliver(int receiver, int step, const Vec3& self_now,
                          std::vector<NeighborPose>* heard, int* dropped) const {
  const int sent_at = step - link_.delay_steps();
  for (const Sent& sent : history_) {
    if (sent.step != sent_at) continue;
    const std::vector<UavState>& states = sent.states;
    const size_t n = states.size();
    Vec3 self_then = self_now;  // where it was then (where it is now if it sent nothing)
    for (size_t i = 0; i < n; ++i)
      if (states[i].id == receiver) self_then = states[i].p;
    int delivered = 0;
    std::vector<NeighborPose> got;
    if (!channel_ && beacon_phase_.empty()) {
      got = link_.Receive(receiver, self_then, states, &delivered, dropped);
    } else if (!channel_) {
      std::vector<UavState> sent_out;  // the states of their senders' beacon steps
      for (const UavState& u : states)
        if (Beacons(sent_at, u.id)) sent_out.push_back(u);
      got = link_.Receive(receiver, self_then, sent_out, &delivered, dropped);
    } else {
      // The channel first: what it settled for us by this step's end, in the order it
      // settled (a sender's queue is a FIFO: its newest state last); a copy it did not carry
      // is lost.
      std::vector<UavState> carried;
      for (const Settled& c : sent.settled[static_cast<size_t>(receiver)]) {
        if (c.heard) {
          carried.push_back(c.state);
          continue;
        }
        ++*dropped;
        ++collided_;
      }
      got = link_.Receive(receiver, self_then, carried, &delivered, dropped);
    }
    heard->insert(heard->end(), got.begin(), got.end());
    return;
  }
}

}  // namespace wildfire
