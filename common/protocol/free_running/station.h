// The ground station of the free-running mode: it samples the team on its own
// clock. Row k is written one period after row k - 1, from the last complete
// frame and every agent's latest state (an agent unheard for
// max(comm.max_age_s, 5 periods) is not alive). It adds the columns
// FreeRunningColumns and, at the end, links.csv.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "config/scenario.h"
#include "protocol/messages.h"
#include "protocol/roles.h"
#include "protocol/roster_events.h"
#include "protocol/row_sink.h"
#include "protocol/timeouts.h"
#include "protocol/transport.h"
#include "protocol/view_assembler.h"

namespace wildfire {

class FreeRunningStation : public StationRole {
 public:
  // `rows` may be null (bookkeeping only, nothing written).
  FreeRunningStation(const Scenario& s, double speed, RowSink* rows, ViewAssembler* view,
                     StationOutbox* out, const ProtocolTimeouts& t);
  void SetReady(bool ready) override { ready_ = ready; }
  void OnTick(const TickMsg& tick, double now_s) override;
  void OnState(const StateMsg& m, const Sender& from, double now_s) override;
  // Writes the rows that are due; returns when it wants to be polled next.
  double Poll(double now_s) override;

  RunState run_state() const override { return state_; }
  std::string Why() const override;
  std::vector<std::string> TakeLog() override { return {}; }
  int recorded_step() const override { return recorded_; }
  long overruns() const override;
  double recording_s() const override { return last_s_ - first_s_; }
  uint64_t clock_dropped() const override { return clock_dropped_; }
  uint64_t dropped() const override { return 0; }

 private:
  struct Agent {
    StateMsg last;
    double heard_s = 0;
  };
  void Record(int step, double now_s);
  // The row's message counts of receiver `id`, with lockstep's meaning: of the
  // neighbour states due within range since its last row (sent while the
  // station saw the pair within comm.range_m), those its radio heard
  // (msgs_delivered) and those it did not, lost by the seeded model or by the
  // network (msgs_dropped).
  void CountMessages(int id, UavState* u);
  void Finish();
  void SendStatus(double now_s);

  Scenario s_;
  double speed_, period_s_, alive_s_;
  RowSink* rows_;
  ViewAssembler* view_;
  StationOutbox* out_;
  ProtocolTimeouts t_;
  RunState state_ = RunState::kStarting;
  bool ready_ = false;
  std::map<int, std::set<uint64_t>> joins_;  // id -> writers that asked for it
  std::map<int, Agent> agents_;
  RosterEvents roster_events_;
  std::map<std::pair<int, int>, long> sent_in_range_;  // (receiver, sender)
  struct Counted {
    long heard = 0;      // the receiver's heard total at its last row
    long sent_base = 0;  // the sent-in-range total when its count (re)started
    long dropped = 0;    // reported so far
  };
  std::map<int, Counted> counted_;  // by receiver
  FrameRef frame_;
  int first_step_ = 0, recorded_ = -1, last_tick_ = -1;
  double first_poll_s_ = -1, last_tick_s_ = -1;
  bool done_ = false;
  uint64_t clock_dropped_ = 0;
  double start_s_ = 0, first_s_ = 0, last_s_ = 0, status_s_ = -1;
  StationMsg sent_;
};

}  // namespace wildfire
