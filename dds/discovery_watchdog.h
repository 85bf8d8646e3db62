// The secured start-up watchdog of the agents and the ground station.
//
// Fast DDS 2.9.1 sometimes leaves one direction between two secured
// participants without key material for good: the pair authenticated, but one
// side never decodes the other's discovery data, so their endpoints never match
// ("No key material yet", logged at warning level, repeats). Measured on the
// reference 2-core machine: 1 start-up in 8 to 12 with 6 participants, on shared
// memory and on UDP alike, in any pair (agent and fire server, agent and
// station, station and fire server). Nothing in the run can repair that pair,
// so a process that is still waiting for the start and whose endpoints have not
// all matched after ProtocolTimeouts::DiscoverySeconds replaces its participant: the new one
// authenticates afresh with everyone. The fire server takes a new writer's join
// once the old claim is silent (LockstepClock), so the run still starts with the
// whole team, on time.
#pragma once

#include <string>

#include "protocol/timeouts.h"

namespace wildfire {

class DiscoveryWatchdog {
 public:
  static constexpr int kMaxParticipants = 5;
  // How long a secured participant may take to match all its endpoints, by
  // default (ProtocolTimeouts::DiscoverySeconds).
  static double Seconds(int team_size) { return ProtocolTimeouts{}.DiscoverySeconds(team_size); }

  DiscoveryWatchdog(bool enabled, double limit_s) : enabled_(enabled), limit_s_(limit_s) {}

  // A participant was (re)created at now_s.
  void Connected(double now_s) {
    since_s_ = now_s;
    done_ = false;
    ++participants_;
  }
  // Whether to replace the participant now: enabled, still waiting for the
  // start, not yet fully matched (`discovered` says, and names what is missing
  // in *why), for longer than the limit, and participants left.
  template <class DiscoveredFn>
  bool Stuck(double now_s, bool waiting, DiscoveredFn discovered, std::string* why) {
    if (!enabled_ || !waiting || done_) return false;
    if (discovered(why)) {
      done_ = true;
      return false;
    }
    return now_s - since_s_ >= limit_s_ && participants_ < kMaxParticipants;
  }
  double age_s(double now_s) const { return now_s - since_s_; }
  int participants() const { return participants_; }

 private:
  bool enabled_;
  double limit_s_;
  double since_s_ = 0;
  int participants_ = 0;
  bool done_ = false;
};

}  // namespace wildfire
