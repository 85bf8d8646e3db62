// The simulated radio link (docs/model.md section 6). A state that UAV j published
// at step k reaches UAV i when |p_j(k) - p_i(k)| <= r (eq. 11, symmetric),
// it is not lost and delay_steps steps have passed. Lost: with probability `comm.loss`
// (the fixed radio), or, with network.radio.model = distance, p(d) = network.loss +
// (loss_at_range - network.loss) (d / r)^exponent with r the radio's range; decided by a
// counter-based hash of (seed, i, j, k), so every process and the in-process run agree.
// With the network's schedule in software (lockstep and in process), a state also does not
// cross a cut of network.partitions in effect at k dt.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "config/scenario.h"
#include "types/uav_state.h"

namespace wildfire {

class LinkModel {
 public:
  // The fixed radio alone: comm.range_m, comm.loss (a free-running agent's own rule).
  LinkModel(uint64_t seed, const CommConfig& comm);
  // The scenario's whole software radio: the fixed or the distance model, and the partitions.
  explicit LinkModel(const Scenario& s);

  double range_m() const { return range_m_; }
  bool InRange(const Vec3& a, const Vec3& b) const;
  // The probability that a state between two UAVs d apart (d <= range) is lost.
  double LossAt(double d) const;
  // Whether the message j -> i of step k is lost at distance d (independent of range).
  bool Lost(int receiver, int sender, int step, double d = 0) const;
  // Whether a partition in effect at step `step` separates the two.
  bool Cut(int receiver, int sender, int step) const;
  int delay_steps() const { return delay_steps_; }

  // Filters the states a receiver hears for its step `now`: the senders'
  // states of step now - delay, passed through range, loss and cuts. `self_then` is
  // the receiver's own position at that step. Counts deliveries and losses (a cut is a loss).
  std::vector<NeighborPose> Receive(int receiver, const Vec3& self_then,
                                    const std::vector<UavState>& sent, int* delivered,
                                    int* dropped) const;

 private:
  uint64_t seed_;
  double range_m_;
  double loss_;  // at 0 m
  bool distance_ = false;
  double loss_at_range_ = 0, exponent_ = 1;
  int delay_steps_;
  double dt_s_ = 0.1;
  std::vector<Partition> partitions_;
};

// The distance radio's loss by distance, for the network lab's controller (which programs the
// bridge from it, so that the formula is this file's alone): one JSON object, {"range_m": r,
// "step_m": r / 2000, "loss": [p(0), p(step), ..., p(r)]}; beyond r every packet is lost.
// Throws ConfigError unless network.radio.model is distance.
std::string RadioTableJson(const Scenario& s);

}  // namespace wildfire
