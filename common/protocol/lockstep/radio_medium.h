// The simulated radio of the lockstep protocol (docs/model.md section 6), in
// one place for both transports: the clock records the roster's states of each
// step and hands every receiver exactly what its link delivers. A state UAV j
// published for step k reaches UAV i at step k + delay_steps when
// |p_j(k) - p_i(k)| <= r and the seeded link model does not lose it (nor cut it).
// With a shared channel (network.radio.channel.mac aloha or csma), each state of
// step k is first a frame its sender offers the channel's MAC at a seeded offset within
// the step (common/radio/channel_mac.h, the MAC the lab's medium runs, on the positions of
// step k): it waits in the sender's queue (a full queue drops it), defers (csma), goes on
// the air, and a receiver in range that heard another transmission overlap it (or was
// itself on the air) loses it. The MAC runs on across steps, so a frame that leaves its
// sender late, or ends after its step does, is heard at the first step by whose end it has
// settled (plus delay_steps): past saturation the states heard are older, as in the lab.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "comm/link_model.h"
#include "config/scenario.h"
#include "radio/channel.h"
#include "radio/channel_mac.h"
#include "types/uav_state.h"

namespace wildfire {

class RadioMedium {
 public:
  RadioMedium(uint64_t seed, const CommConfig& comm);
  // The scenario's whole software radio (LinkModel(s) and the shared channel): the clock's.
  explicit RadioMedium(const Scenario& s);
  RadioMedium(const RadioMedium&) = delete;  // the MAC's verdicts come back to this one
  RadioMedium& operator=(const RadioMedium&) = delete;

  // The roster's states of `step` (every member's state of that step). With a beacon period
  // (comm.beacon_period_s) only the states of their senders' beacon steps go on the radio
  // (IsBeaconStep: each UAV at its seeded phase in the period), at their seeded offsets in the
  // step as every step's do without one.
  void Record(int step, std::vector<UavState> states);

  // What `receiver` hears at `step`: the recorded states of step - delay from
  // the other members, in range of the receiver's own position then (its
  // `self_now` if it had no state then) and not lost. Appends to *heard and
  // counts losses in *dropped. With the channel, what settled during the step: a sender
  // whose queue drained may be heard twice (older state first), as a radio would hear it.
  void Deliver(int receiver, int step, const Vec3& self_now, std::vector<NeighborPose>* heard,
               int* dropped) const;

  int delay_steps() const { return link_.delay_steps(); }
  // The channel's count so far: beacons sent, and receptions in range lost to it (to an
  // overlap, a full queue or the MAC giving up).
  long beacons() const { return beacons_; }
  long collided() const { return collided_; }

 private:
  // What the channel settled for a receiver during one step: a copy heard (the state) or lost.
  struct Settled {
    bool heard = false;
    UavState state;
  };
  using SettledByReceiver = std::vector<std::vector<Settled>>;  // by the receiver's id
  struct Sent {
    int step = 0;
    std::vector<UavState> states;
    SettledByReceiver settled;  // the channel's verdicts settled by this step's end
  };
  // A copy on the channel: its receiver and its frame's state.
  struct Copy {
    int receiver = 0;
    std::shared_ptr<const UavState> state;
  };
  void RunChannel(int step, const std::vector<UavState>& states, SettledByReceiver* settled);

  LinkModel link_;
  bool channel_ = false;
  MacOptions mac_options_;
  std::unique_ptr<ChannelMac> mac_;        // the channel's MAC, from the first step on
  std::map<uint32_t, Copy> copies_;        // copies the MAC holds, by their packet number
  SettledByReceiver* settling_ = nullptr;  // where the MAC's verdicts go (RunChannel's)
  uint32_t next_packet_ = 0;
  int nodes_ = 0;  // the channel's nodes: the team's ids 0 .. team.uavs - 1
  uint64_t seed_ = 0;
  double dt_s_ = 0.1;
  int beacon_bytes_ = 0;
  int beacon_every_ = 1;           // steps (comm.beacon_period_s)
  std::vector<int> beacon_phase_;  // by id (BeaconPhase); empty: every state goes out
  bool Beacons(int step, int id) const {
    return beacon_phase_.empty() || id < 0 || id >= static_cast<int>(beacon_phase_.size()) ||
           (step + beacon_phase_[static_cast<size_t>(id)]) % beacon_every_ == 0;
  }
  std::deque<Sent> history_;  // last delay + 1 steps
  long beacons_ = 0;
  mutable long collided_ = 0;
};

}  // namespace wildfire
