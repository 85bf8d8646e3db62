// The simulated radio link (docs/model.md section 6). A state that UAV j published
// at step k reaches UAV i when |p_j(k) - p_i(k)| <= r (eq. 11, symmetric),
// it is not lost (probability `loss`, decided by a counter-based hash of
// (seed, i, j, k), so every process and the in-process run agree), and
// delay_steps steps have passed.
#pragma once

#include <cstdint>
#include <vector>

#include "config/scenario.h"
#include "types/uav_state.h"

namespace wildfire {

class LinkModel {
 public:
  LinkModel(uint64_t seed, const CommConfig& comm) : seed_(seed), comm_(comm) {}

  bool InRange(const Vec3& a, const Vec3& b) const;
  // Whether the message j -> i of step k is lost (independent of range).
  bool Lost(int receiver, int sender, int step) const;
  int delay_steps() const { return comm_.delay_steps; }

  // Filters the states a receiver hears for its step `now`: the senders'
  // states of step now - delay, passed through range and loss. `self_then` is
  // the receiver's own position at that step. Counts deliveries and losses.
  std::vector<NeighborPose> Receive(int receiver, const Vec3& self_then,
                                    const std::vector<UavState>& sent, int* delivered,
                                    int* dropped) const;

 private:
  uint64_t seed_;
  CommConfig comm_;
};

}  // namespace wildfire
