// A shared radio channel (the first part of "one radio in one place"; docs/model.md section 6.1):
// a packet is one transmission on the air for its airtime, heard by every node in range unless
// another transmission that node can hear overlaps it there; with CSMA a sender first senses the
// channel and, while a transmission it can sense is on the air, waits a random backoff and senses
// again (non-persistent CSMA). Decided in simulated time from positions, by a discrete-event
// pass over the packets offered; no DDS, no clock.
//
// Simplifications (a radio engineer's list): a disc model (range_m hears and interferes alike,
// sense_range_m senses), no capture (any audible overlap loses the packet), no SINR, no
// acknowledgements or retransmission of a collided packet, a sender is half-duplex (it does not
// receive while it transmits), the backoff is exponential with a fixed mean (no contention
// window growth), and the delay from a sender to a node is latency_s + distance / c.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "types/geometry.h"

namespace wildfire {

enum class Mac { kAloha, kCsma };

struct ChannelParams {
  Mac mac = Mac::kAloha;
  double rate_mbps = 6.0;
  double overhead_bytes = 0.0;   // headers added to every packet's bytes
  double preamble_s = 0.0;       // added to every airtime
  double range_m = 100.0;        // a node hears (and is interfered with) within this
  double sense_range_m = 0.0;    // CSMA: a sender senses transmissions within this (0: range_m)
  double latency_s = 0.0;        // added to the propagation delay of every pair
  double backoff_mean_s = 1e-3;  // CSMA: mean of the exponential wait before sensing again
  int max_attempts = 1000;       // CSMA: a packet that finds the channel busy this often is dropped
};

// A packet handed to a sender's MAC at t_s.
struct Offer {
  double t_s = 0;
  int sender = 0;
  int bytes = 0;
};

struct ChannelOutcome {
  // Per offer (in the order given): when its transmission started (-1: dropped by the MAC),
  // and how many times it sensed the channel (CSMA; 1 under ALOHA).
  std::vector<double> start_s;
  std::vector<int> attempts;
  // Per offer and node (offer * nodes + node): received. A node out of range, the sender
  // itself and a dropped packet: false.
  std::vector<uint8_t> received;
};

// The air: the transmissions on it, in start order, and who hears what. Shared by the one-pass
// Channel below (the lockstep clock's medium) and the lab's medium (netlab/channel_medium.cc),
// which decides online in the run's simulated time: a transmission's reception at a node is
// final once every transmission that starts before its SettledAt is on the air.
class Air {
 public:
  Air(const ChannelParams& p, std::vector<Vec3> nodes);

  double Airtime(int bytes) const;
  // The delay from node a's antenna to node b's.
  double Delay(int a, int b) const;
  bool Hears(int a, int b) const;
  bool Senses(int a, int b) const;
  // Whether `sender` senses a transmission on the air at t (its own included).
  bool Busy(int sender, double t);  // t never before an earlier call's
  // Puts sender's transmission of `bytes` on the air from t (t not before the last start);
  // returns its number (0, 1, ... in start order).
  long Start(int sender, double t, int bytes);
  // Whether node r heard transmission k: r in range of its sender, not the sender, and no
  // other transmission r hears (nor r's own) on the air at r while it arrives.
  bool Heard(long k, int r) const;
  double StartOf(long k) const;
  double EndOf(long k) const;
  int SenderOf(long k) const;
  double SettledAt(long k) const;
  // Forgets the transmissions that no Busy or Heard from t on can need (online use).
  void Forget(double t);
  // A node moved (the lab's live positions); past verdicts are not revisited.
  void Move(int node, const Vec3& p);
  int nodes() const { return static_cast<int>(nodes_.size()); }
  const ChannelParams& params() const { return p_; }

 private:
  struct Tx {
    int sender;
    double start, end;
  };
  const Tx& At(long k) const { return txs_[static_cast<size_t>(k - first_)]; }

  ChannelParams p_;
  std::vector<Vec3> nodes_;
  std::deque<Tx> txs_;  // transmissions first_, first_ + 1, ... (older ones forgotten)
  long first_ = 0;
  size_t first_live_ = 0;  // Busy's scan starts here: every earlier one ended long before
  double max_air_ = 0;
  double MaxDelay() const;
};

class Channel {
 public:
  Channel(const ChannelParams& p, std::vector<Vec3> nodes, uint64_t seed);

  double Airtime(int bytes) const { return air_.Airtime(bytes); }
  double Delay(int a, int b) const { return air_.Delay(a, b); }
  ChannelOutcome Run(const std::vector<Offer>& offers) const;

 private:
  Air air_;
  uint64_t seed_;
};

// Mac from its name (aloha, csma); throws std::invalid_argument naming it otherwise.
Mac MacFromName(const std::string& name);

}  // namespace wildfire
