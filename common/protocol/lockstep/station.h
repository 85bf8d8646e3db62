// The ground station's bookkeeping in the lockstep protocol: it hears every
// tick, tile and state and writes step k's row (through a RowSink) once it
// holds tick k, the frame it names and the step-k state of every roster
// member, from the writer the roster names as the id's owner. It reports what
// it holds to the clock (StationMsg), which never overwrites a tile version or
// runs further ahead than the station can follow.
//
// A station present from step 0 records every step. One that starts late (its
// first tick is past 0) records from the first step it can assemble and says so
// in events.csv. Roster changes become events: agent_joined, agent_lost,
// agent_rejoined. A step it cannot complete within record_timeout_s fails the
// run (a row computed on anything else would be silently wrong).
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <set>
#include <string>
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

class LockstepStation : public StationRole {
 public:
  // `view` assembles the frames (the caller offers it tiles); `rows` may be null
  // (bookkeeping only, nothing written).
  LockstepStation(const Scenario& s, RowSink* rows, ViewAssembler* view, StationOutbox* out,
                  const ProtocolTimeouts& t);

  // The transport: this station's readers have matched the clock's writers.
  void SetReady(bool ready) override { ready_ = ready; }
  void OnTick(const TickMsg& tick, double now_s) override;
  void OnState(const StateMsg& m, const Sender& from, double now_s) override;
  // Records every step it can and sends its status when it changed. Returns
  // when it wants to be polled again at the latest.
  double Poll(double now_s) override;

  RunState run_state() const override { return state_; }
  std::string Why() const override { return failure_; }
  int recorded_step() const override { return recorded_; }
  uint64_t clock_dropped() const override { return clock_dropped_; }
  uint64_t dropped() const override { return dropped_; }
  // Wall seconds from the first recorded step to the last (by the times Poll was given).
  double recording_s() const override { return last_record_s_ - first_record_s_; }
  std::vector<std::string> TakeLog() override;

 private:
  struct Candidate {
    uint64_t writer;
    UavState state;
  };
  bool Complete(const TickMsg& t, std::vector<UavState>* alive) const;
  void Record(const TickMsg& t, std::vector<UavState> alive, double now_s);
  void SendStatus(double now_s, bool force);
  void Log(const std::string& line) { log_.push_back(line); }

  Scenario s_;
  RowSink* rows_;
  ViewAssembler* view_;
  StationOutbox* out_;
  ProtocolTimeouts t_;
  RunState state_ = RunState::kStarting;
  std::string failure_;
  bool ready_ = false;
  std::deque<TickMsg> ticks_;
  int last_tick_ = -1;
  double first_poll_s_ = -1, last_tick_s_ = -1;  // clock silence
  bool late_ = false;                            // the first tick heard was past step 0
  std::map<int, std::map<int, std::vector<Candidate>>> states_;  // step -> id -> candidates
  std::map<int, std::set<uint64_t>> heard_joins_;                // id -> writers that asked for it
  RosterEvents roster_events_;
  int recorded_ = -1;
  double wait_since_s_ = -1;
  int wait_reports_ = 0;
  double first_record_s_ = 0, last_record_s_ = 0;
  StationMsg sent_;
  double sent_s_ = -1;
  uint64_t clock_dropped_ = 0, dropped_ = 0;
  std::vector<std::string> log_;
};

}  // namespace wildfire
