#include "protocol/lockstep/radio_medium.h"

#include "util/rng.h"

namespace wildfire {

RadioMedium::RadioMedium(uint64_t seed, const CommConfig& comm) : link_(seed, comm) {}

RadioMedium::RadioMedium(const Scenario& s)
    : link_(s), channel_(ChannelOn(s.network)), seed_(s.seed), dt_s_(s.dt_s) {
  if (!channel_) return;
  const auto& c = s.network.radio.channel;
  params_.mac = MacFromName(c.mac);
  params_.rate_mbps = c.rate_mbps;
  params_.preamble_s = c.preamble_us * 1e-6;
  params_.range_m = link_.range_m();
  params_.sense_range_m = c.sense_range_m;
  params_.backoff_mean_s = c.backoff_us * 1e-6;
  beacon_bytes_ = c.beacon_bytes;
}

std::vector<uint8_t> RadioMedium::RunChannel(int step, const std::vector<UavState>& states) {
  std::vector<Vec3> nodes;
  std::vector<Offer> offers;
  nodes.reserve(states.size());
  offers.reserve(states.size());
  for (size_t i = 0; i < states.size(); ++i) {
    nodes.push_back(states[i].p);
    const double offset =
        ToUnit(HashWords(seed_, static_cast<uint64_t>(Stream::kChannel), step, states[i].id));
    offers.push_back({(step + offset) * dt_s_, static_cast<int>(i), beacon_bytes_});
  }
  beacons_ += static_cast<long>(offers.size());
  const Channel channel(params_, std::move(nodes),
                        HashWords(seed_, static_cast<uint64_t>(Stream::kChannel), step, ~0ULL));
  return channel.Run(offers).received;
}

void RadioMedium::Record(int step, std::vector<UavState> states) {
  Sent sent;
  sent.step = step;
  if (channel_) sent.received = RunChannel(step, states);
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
    Vec3 self_then = self_now;
    size_t self = n;  // the receiver's node on the channel (n: it sent nothing then)
    for (size_t i = 0; i < n; ++i)
      if (states[i].id == receiver) {
        self_then = states[i].p;
        self = i;
      }
    int delivered = 0;
    std::vector<NeighborPose> got;
    if (sent.received.empty() || self == n) {
      got = link_.Receive(receiver, self_then, states, &delivered, dropped);
    } else {
      // The channel first: a state in range it did not carry to us is lost (a collision).
      std::vector<UavState> carried;
      carried.reserve(n);
      for (size_t j = 0; j < n; ++j) {
        if (j != self && !sent.received[j * n + self] && link_.InRange(self_then, states[j].p)) {
          ++*dropped;
          ++collided_;
          continue;
        }
        carried.push_back(states[j]);
      }
      got = link_.Receive(receiver, self_then, carried, &delivered, dropped);
    }
    heard->insert(heard->end(), got.begin(), got.end());
    return;
  }
}

}  // namespace wildfire
