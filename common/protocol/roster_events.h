// Turns the team a station sees at each step into events.csv rows:
// agent_joined (first time), agent_lost, agent_rejoined.
#pragma once

#include <set>

#include "protocol/row_sink.h"

namespace wildfire {

class RosterEvents {
 public:
  // `rows` may be null (bookkeeping only).
  void Update(int step, const std::set<int>& team, RowSink* rows, const char* lost_detail) {
    for (int id : now_)
      if (!team.count(id) && rows) rows->Lost(step, id, lost_detail);
    for (int id : team)
      if (!now_.count(id) && rows) {
        if (ever_.count(id))
          rows->Rejoined(step, id, "back in the team");
        else
          rows->Event(step, "agent_joined", id, step == 0 ? "at start" : "late");
      }
    for (int id : team) ever_.insert(id);
    now_ = team;
  }

 private:
  std::set<int> now_, ever_;
};

}  // namespace wildfire
