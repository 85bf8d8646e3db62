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
//
// A participant's own view is half the pair: its endpoints can all match while
// the far side never decodes its data (seen: an agent whose matches were all
// complete was never heard by the fire server, and the run started and went on
// without it). So the watchdog stays armed until the role is admitted: a role
// that knows the run goes on without it (ProtocolRole::LeftOutSince) for as long
// as the limit is replaced too.
#pragma once

#include <cstdio>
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
    matched_ = false;
    ++participants_;
  }
  // Whether to replace the participant now: enabled, still waiting for the
  // start or admission, participants left, and either not yet fully matched
  // (`discovered` says, and names what is missing) for longer than the limit,
  // or matched but left out of the running run (since `left_out_since_s`, a
  // negative value: not) for that long. *why says which, for the log.
  template <class DiscoveredFn>
  bool Stuck(double now_s, bool waiting, double left_out_since_s, DiscoveredFn discovered,
             std::string* why) {
    if (!enabled_ || !waiting || participants_ >= kMaxParticipants) return false;
    if (!matched_) {
      std::string missing;
      matched_ = discovered(&missing);
      if (!matched_) {
        *why = "secured discovery incomplete after " + Seconds1(now_s - since_s_) + " s (" +
               missing + ")";
        return now_s - since_s_ >= limit_s_;
      }
    }
    if (left_out_since_s < 0 || now_s - left_out_since_s < limit_s_) return false;
    *why = "secured discovery complete here, but left out of the run for " +
           Seconds1(now_s - left_out_since_s) +
           " s (the fire server or the station never matched this participant)";
    return true;
  }
  int participants() const { return participants_; }

 private:
  static std::string Seconds1(double s) {
    char b[32];
    std::snprintf(b, sizeof b, "%.0f", s);
    return b;
  }
  bool enabled_;
  double limit_s_;
  double since_s_ = 0;
  int participants_ = 0;
  bool matched_ = false;  // every endpoint of this participant matched
};

}  // namespace wildfire
