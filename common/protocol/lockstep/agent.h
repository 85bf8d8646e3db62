// One UAV agent in the lockstep protocol, whatever carries its messages:
// it asks to join (repeating the request until admitted), builds its camera
// view for the frame its radio names, and on each RadioMsg of step k runs the
// paper's controller on what its radio heard and sends its state of step k + 1.
// Dropped from the roster (it missed a deadline), it asks to rejoin; a radio for
// its id owned by another process means the id is taken: after
// claim_timeout_s it gives up (kRefused). A repeated radio (the clock did not
// get the answer) is answered with the same state again; an agent that has
// heard nothing for a second sends its last state again, which tells a clock
// that dropped it to say so again. A member whose radio names a frame it does
// not yet hold whole says so (StateMsg::waiting_view) every
// view_wait_notice_s: the clock then waits for it rather than dropping it.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "config/scenario.h"
#include "model/coverage.h"
#include "protocol/messages.h"
#include "protocol/roles.h"
#include "protocol/timeouts.h"
#include "protocol/transport.h"
#include "protocol/view_assembler.h"

namespace wildfire {

class LockstepAgent : public AgentRole {
 public:
  // `view` assembles the frames (the caller offers it tiles); `self_writer` is
  // how the transport names this agent's state writer (Sender::writer).
  LockstepAgent(const Scenario& s, int id, uint64_t self_writer, const ProtocolTimeouts& t,
                ViewAssembler* view, AgentOutbox* out);

  void OnRadio(const RadioMsg& m, double now_s) override;
  // Sends joins while joining and steps on every radio whose frame is ready.
  // Returns when it wants to be polled again at the latest (tiles and radio
  // arriving are reasons to poll sooner).
  double Poll(double now_s) override;

  RunState run_state() const override { return state_; }
  const UavState& state() const override { return self_; }
  int id() const { return id_; }
  // Why it stopped (kRefused, kClockLost), or what it waits for.
  std::string Why() const override;
  std::vector<std::string> TakeLog() override;
  double LeftOutSince() const override;

 private:
  void Log(const std::string& line) { log_.push_back(line); }
  void StepOn(const RadioMsg& m);  // at now_s_
  // The parts of Poll: the radios taken in order; the wait for a frame's tiles said
  // to the clock; the joins repeated; the nudge when quiet; the clock's silence.
  // Each of the last three returns when it wants to be polled again.
  void TakeInbox(double now_s);
  void SayWaitingForView(const RadioMsg& m, double now_s);
  double Join(double now_s);
  double Nudge(double now_s);
  double CheckClockSilence(double now_s);

  Scenario s_;
  Camera cam_;
  int id_;
  uint64_t self_writer_;
  ProtocolTimeouts t_;
  ViewAssembler* view_;
  AgentOutbox* out_;
  RunState state_ = RunState::kStarting;
  UavState self_;
  std::deque<RadioMsg> inbox_;
  StateMsg last_sent_;  // sent again when the clock repeats a radio
  double last_sent_s_ = -1;
  FrameRef join_frame_;     // the frame a pending radio named
  int view_revision_ = -1;  // the frame our view was complete for while joining
  double next_join_s_ = 0;
  double first_poll_s_ = -1;
  double now_s_ = 0;
  double last_radio_s_ = -1;
  double foreign_since_s_ = -1;  // another process flies our id since
  double pending_since_s_ = -1;  // the running clock calls us pending since (not yet admitted)
  long view_waits_ = 0;
  bool waiting_view_ = false;  // the last Poll stopped at a radio whose frame is incomplete
  int wait_notice_step_ = -1;  // the step of the radio we last said we wait on
  double wait_notice_s_ = -1;  // when we said it
  std::vector<std::string> log_;
  // With a beacon period (comm.beacon_period_s > 0): each neighbour's newest state heard and
  // the step it arrived at; the controller flies on those heard within comm.max_age_s, as a
  // free-running agent does. Without one (the paper) a step flies on that step's arrivals.
  struct Heard {
    NeighborPose pose;
    int step = 0;
  };
  std::map<int, Heard> latest_;
  std::vector<NeighborPose> Neighbours(const RadioMsg& m);
};

}  // namespace wildfire
