// The simulated radio of the lockstep protocol (docs/model.md section 6), in
// one place for both transports: the clock records the roster's states of each
// step and hands every receiver exactly what its link delivers. A state UAV j
// published for step k reaches UAV i at step k + delay_steps when
// |p_j(k) - p_i(k)| <= r and the seeded link model does not lose it (nor cut it).
// With a shared channel (network.radio.channel.mac aloha or csma), each state of
// step k is first one transmission on the channel (common/radio/channel.h) at a
// seeded offset within the step, from the positions of step k: a receiver that
// heard another transmission overlap it (or was itself on the air) loses it.
#pragma once

#include <cstdint>
#include <deque>
#include <utility>
#include <vector>

#include "comm/link_model.h"
#include "config/scenario.h"
#include "radio/channel.h"
#include "types/uav_state.h"

namespace wildfire {

class RadioMedium {
 public:
  RadioMedium(uint64_t seed, const CommConfig& comm);
  // The scenario's whole software radio (LinkModel(s) and the shared channel): the clock's.
  explicit RadioMedium(const Scenario& s);

  // The roster's states of `step` (every member's state of that step).
  void Record(int step, std::vector<UavState> states);

  // What `receiver` hears at `step`: the recorded states of step - delay from
  // the other members, in range of the receiver's own position then (its
  // `self_now` if it had no state then) and not lost. Appends to *heard and
  // counts losses in *dropped.
  void Deliver(int receiver, int step, const Vec3& self_now, std::vector<NeighborPose>* heard,
               int* dropped) const;

  int delay_steps() const { return link_.delay_steps(); }
  // The channel's count so far: beacons sent, and receptions in range lost to it.
  long beacons() const { return beacons_; }
  long collided() const { return collided_; }

 private:
  struct Sent {
    int step = 0;
    std::vector<UavState> states;
    std::vector<uint8_t> received;  // the channel's verdict (sender * n + receiver); empty: off
  };
  std::vector<uint8_t> RunChannel(int step, const std::vector<UavState>& states);

  LinkModel link_;
  bool channel_ = false;
  ChannelParams params_;
  uint64_t seed_ = 0;
  double dt_s_ = 0.1;
  int beacon_bytes_ = 0;
  std::deque<Sent> history_;  // last delay + 1 steps
  long beacons_ = 0;
  mutable long collided_ = 0;
};

}  // namespace wildfire
