#include "protocol/lockstep/radio_medium.h"

namespace wildfire {

RadioMedium::RadioMedium(uint64_t seed, const CommConfig& comm) : link_(seed, comm) {}

void RadioMedium::Record(int step, std::vector<UavState> states) {
  history_.emplace_back(step, std::move(states));
  while (!history_.empty() && history_.front().first < step - link_.delay_steps())
    history_.pop_front();
}

void RadioMedium::Deliver(int receiver, int step, const Vec3& self_now,
                          std::vector<NeighborPose>* heard, int* dropped) const {
  const int sent_at = step - link_.delay_steps();
  for (const auto& [at, states] : history_) {
    if (at != sent_at) continue;
    Vec3 self_then = self_now;
    for (const UavState& u : states)
      if (u.id == receiver) self_then = u.p;
    int delivered = 0;
    const std::vector<NeighborPose> got =
        link_.Receive(receiver, self_then, states, &delivered, dropped);
    heard->insert(heard->end(), got.begin(), got.end());
    return;
  }
}

}  // namespace wildfire
