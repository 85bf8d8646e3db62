// The start-up rule, one for both modes. The run starts when every agent is
// ready (its join heard, and its readers of the clock's writers it needs
// matched: in lockstep its radio and the tiles, free running the ticks and the
// tiles) and a station is ready (it says its readers matched, the clock saw its
// tick and tile readers match, and it heard every ready agent's join). Or, once
// ProtocolTimeouts::StartupSeconds have passed, with the ready agents the
// station heard; the log line then names who was missing, on which topic.
// Nothing is published before the start, so no reader can miss a tile version.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "protocol/messages.h"
#include "protocol/transport.h"

namespace wildfire {

class StartupGate {
 public:
  // A station as the clock heard it.
  struct StationView {
    uint64_t participant = 0;
    const StationMsg* status = nullptr;
  };
  struct Verdict {
    bool open = false;        // start now
    std::vector<int> agents;  // who starts: ready, and heard by the station if there is one
    int station = -1;         // the index of a ready station among those given; -1: none
    std::vector<std::string> missing;  // the agents not ready, and why
    std::string log;                   // when it opened without everyone: who was missing
  };

  // `agent_readers`: the clock's writers whose readers an agent must have matched.
  StartupGate(int team_size, std::vector<ClockEndpoint> agent_readers, double startup_s);

  // `joins`: the sender of each id's join.
  Verdict Check(const std::map<int, Sender>& joins, const std::vector<StationView>& stations,
                const MatchedReaders& matched, double now_s);
  // Whether a station is ready; else *missing says what it lacks.
  static bool StationReady(const StationView& st, const MatchedReaders& matched,
                           std::string* missing);
  // Whether a station heard uav `id`'s join from `writer`.
  static bool Heard(const StationMsg& st, int id, uint64_t writer);
  // Seconds since the first Check.
  double waited_s(double now_s) const { return first_s_ < 0 ? 0 : now_s - first_s_; }

 private:
  bool AgentReady(int id, const std::map<int, Sender>& joins, const MatchedReaders& matched,
                  std::string* missing) const;

  int team_;
  std::vector<ClockEndpoint> agent_readers_;
  double startup_s_;
  double first_s_ = -1;
};

}  // namespace wildfire
