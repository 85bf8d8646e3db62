#include "protocol/startup_gate.h"

#include <algorithm>

namespace wildfire {

namespace {
const char* TopicOf(ClockEndpoint e) {
  switch (e) {
    case ClockEndpoint::kTick:
      return "tick";
    case ClockEndpoint::kTile:
      return "fire_tile";
    case ClockEndpoint::kRadio:
      break;
  }
  return "radio";
}
}  // namespace

StartupGate::StartupGate(int team_size, std::vector<ClockEndpoint> agent_readers, double startup_s)
    : team_(team_size), agent_readers_(std::move(agent_readers)), startup_s_(startup_s) {}

bool StartupGate::Heard(const StationMsg& st, int id, uint64_t writer) {
  return std::any_of(st.heard.begin(), st.heard.end(),
                     [&](const RosterEntry& e) { return e.id == id && e.owner == writer; });
}

bool StartupGate::AgentReady(int id, const std::map<int, Sender>& joins,
                             const MatchedReaders& matched, std::string* missing) const {
  auto j = joins.find(id);
  if (j == joins.end()) {
    *missing = "no join heard";
    return false;
  }
  std::string m;
  for (ClockEndpoint e : agent_readers_)
    if (!matched.Has(e, j->second.participant))
      m += std::string(m.empty() ? "" : ", ") + TopicOf(e);
  if (!m.empty()) *missing = "its reader of " + m + " has not matched";
  return m.empty();
}

bool StartupGate::StationReady(const StationView& st, const MatchedReaders& matched,
                               std::string* missing) {
  std::string m;
  if (!st.status->ready) m = "its readers have not matched";
  for (ClockEndpoint e : {ClockEndpoint::kTick, ClockEndpoint::kTile})
    if (!matched.Has(e, st.participant))
      m += std::string(m.empty() ? "" : "; ") + TopicOf(e) + " reader not matched";
  *missing = m;
  return m.empty();
}

StartupGate::Verdict StartupGate::Check(const std::map<int, Sender>& joins,
                                        const std::vector<StationView>& stations,
                                        const MatchedReaders& matched, double now_s) {
  if (first_s_ < 0) first_s_ = now_s;
  const bool timed_out = now_s - first_s_ >= startup_s_;
  Verdict v;
  std::vector<int> ready;
  for (int id = 0; id < team_; ++id) {
    std::string why;
    if (AgentReady(id, joins, matched, &why))
      ready.push_back(id);
    else
      v.missing.push_back("uav " + std::to_string(id) + ": " + why);
  }
  // A station must also have heard the agents that start, or it could not record them.
  std::string station_missing = "no ground station heard";
  for (size_t i = 0; i < stations.size(); ++i) {
    std::string why;
    if (StationReady(stations[i], matched, &why)) {
      v.station = static_cast<int>(i);
      break;
    }
    station_missing = "ground station: " + why;
  }
  std::vector<int> unheard;
  for (int id : ready)
    if (v.station >= 0 && !Heard(*stations[v.station].status, id, joins.at(id).writer))
      unheard.push_back(id);
    else
      v.agents.push_back(id);
  const bool all = static_cast<int>(ready.size()) == team_ && v.station >= 0 && unheard.empty();
  v.open = all || timed_out;
  if (!v.open || all) return v;
  v.log = "start-up: " + std::to_string(ready.size()) + " of " + std::to_string(team_) +
          " agents ready after " + std::to_string(static_cast<int>(now_s - first_s_)) + " s";
  for (const auto& m : v.missing) v.log += "; " + m;
  if (v.station < 0) v.log += "; " + station_missing + " (the run is not recorded)";
  for (int id : unheard) v.log += "; the ground station has not heard uav " + std::to_string(id);
  return v;
}

}  // namespace wildfire
