// The simulated radio of the lockstep protocol (docs/model.md section 6), in
// one place for both transports: the clock records the roster's states of each
// step and hands every receiver exactly what its link delivers. A state UAV j
// published for step k reaches UAV i at step k + delay_steps when
// |p_j(k) - p_i(k)| <= r and the seeded link model does not lose it (nor cut it).
#pragma once

#include <cstdint>
#include <deque>
#include <utility>
#include <vector>

#include "comm/link_model.h"
#include "config/scenario.h"
#include "types/uav_state.h"

namespace wildfire {

class RadioMedium {
 public:
  RadioMedium(uint64_t seed, const CommConfig& comm);
  // The scenario's whole software radio (LinkModel(s)): the clock's.
  explicit RadioMedium(const LinkModel& link) : link_(link) {}

  // The roster's states of `step` (every member's state of that step).
  void Record(int step, std::vector<UavState> states);

  // What `receiver` hears at `step`: the recorded states of step - delay from
  // the other members, in range of the receiver's own position then (its
  // `self_now` if it had no state then) and not lost. Appends to *heard and
  // counts losses in *dropped.
  void Deliver(int receiver, int step, const Vec3& self_now, std::vector<NeighborPose>* heard,
               int* dropped) const;

  int delay_steps() const { return link_.delay_steps(); }

 private:
  LinkModel link_;
  std::deque<std::pair<int, std::vector<UavState>>> history_;  // last delay + 1 steps
};

}  // namespace wildfire
