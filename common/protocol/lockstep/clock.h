// The lockstep world clock: the fire, the camera frames, the roster and the
// simulated radio. It owns step k. Rules (docs/protocol.md):
//
// Start-up. Agents ask to join (StateMsg::join); the station reports what it
//   holds (StationMsg). The clock starts when every agent is ready (joined,
//   and its readers matched the clock's radio and tile writers) and a station
//   is ready (its readers matched the tick and tile writers, and it heard every
//   agent's join), or after ProtocolTimeouts::StartupSeconds with the ready
//   ones, logging who is missing on which topic. Nothing is published before
//   the start, so no reader can miss a tile version.
// A step. Tick k and each member's RadioMsg go out; every member answers with
//   its state of step k + 1. Meanwhile the fire steps to k + 1 and, every
//   fire.publish_every steps, its changed tiles go out as a batch, but only
//   once every attached station holds all earlier batches (it never loses a
//   version a keep-last-1 tile writer overwrites). The clock advances when
//   every member has answered or missed its deadline, and never more than
//   station_window_steps ahead of an attached station's last recorded step.
// Deadlines. A member that misses its deadline is dropped, once, and told so
//   (RadioStatus::kDropped); its last state is kept. A member that says it
//   waits for its view of the step's frame (StateMsg::waiting_view) is alive:
//   each notice moves its deadline to deadline_s after it, up to view_wait_s. If no member answered
//   at all, the machine stalled: the clock waits startup_deadline_s more first.
// Joins. A join for an id nobody flies is admitted at the next frame step once
//   the joiner's view is complete (view_revision >= 0), and attached stations
//   heard it: it flies on from the id's last known state (a rejoin: a UAV whose
//   computer rebooted is still in the air) or from its start. A claim for a
//   live id from another writer is refused and held: it is admitted if the
//   owner is lost.
// Pace (SetPace, the fire server's --pace). At most X simulated seconds a wall
//   second: tick k + 1 goes out no earlier than dt (k + 1) / X after tick 0 (a
//   schedule, so after a stall the clock catches up to it at full speed), so a
//   fast machine does not outrun a person watching it or a fault injected by
//   hand. It moves no result: the steps and their messages are the same.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "config/scenario.h"
#include "model/fire_model.h"
#include "protocol/frame_publisher.h"
#include "protocol/lockstep/radio_medium.h"
#include "protocol/messages.h"
#include "protocol/roles.h"
#include "protocol/startup_gate.h"
#include "protocol/timeouts.h"
#include "protocol/transport.h"

namespace wildfire {

class LockstepClock : public ClockRole {
 public:
  LockstepClock(const Scenario& s, std::vector<double> ros_grid, const ProtocolTimeouts& timeouts,
                ClockOutbox* out);

  void OnState(const StateMsg& m, const Sender& from, double now_s) override;
  void OnStation(const StationMsg& m, const Sender& from, double now_s) override;
  // The transport saw a reader of `participant` match (or unmatch) one of the clock's writers.
  void OnMatched(ClockEndpoint endpoint, uint64_t participant, bool matched) override;
  // A sample the transport dropped (malformed, or from a foreign writer): counted in the ticks.
  void CountDropped(const std::string& why) override;

  // Runs the protocol as far as the messages so far allow. Returns when it
  // wants to be polled again at the latest (kNever: only a message can move it).
  double Poll(double now_s) override;
  // Steps the fire to k + 1 if it is not there yet, the first thing Poll does while the
  // members compute. It touches the fire alone (no message, no member, no view), so an
  // in-process caller may run it on another thread beside the members' steps.
  void StepFire();
  // The caller runs StepFire itself, beside the members' steps (wildfire_sim): Poll then
  // steps the fire only when every member has answered and it has not been stepped.
  void SetCallerStepsFire(bool yes) { caller_steps_fire_ = yes; }
  // At most `sim_s_per_wall_s` simulated seconds a wall second (0: as fast as the team answers).
  void SetPace(double sim_s_per_wall_s) { pace_ = sim_s_per_wall_s; }

  RunState run_state() const override { return state_; }
  std::string Why() const override { return failure_; }
  int step() const override { return k_; }
  const FireModel& fire() const { return fire_; }
  uint64_t dropped() const override { return dropped_; }
  // Member-steps in which a member said it waited for its view (a slow repair).
  long view_waits() const { return view_waits_; }
  const std::string& last_drop() const override { return last_drop_; }
  // Whether every attached station has recorded the last step (the clock's
  // process waits for it before it goes, so nothing is lost at shutdown).
  bool StationsDone() const override;
  // The ids in the roster now, ascending.
  std::vector<int> Roster() const;
  // Lines for a person (start-up, drops, joins, refusals), oldest first.
  std::vector<std::string> TakeLog() override;

 private:
  struct Member {
    uint64_t owner = 0, participant = 0;
    int grace_until = 0;    // the startup deadline applies before this step
    RadioMsg radio;         // its radio of step k, sent again if its state is late
    double radio_s = 0;     // when it was last sent
    double waiting_s = -1;  // when it last said it waits for its view (StateMsg::waiting_view)
  };
  struct Claim {
    Sender from;
    int view_revision = -1;
    double last_s = 0;     // when its last join arrived
    bool refused = false;  // the id was live when claimed
  };
  struct StationSeen {
    uint64_t participant = 0;
    StationMsg status;
    double last_s = 0;
    bool attached = false;
  };

  void Log(const std::string& line) { log_.push_back(line); }
  void Drop(const std::string& why);
  bool HeardByStations(int id, uint64_t writer) const;
  void TryStart(double now_s);
  // Enters `id` in the roster for the writer of claim `c`, flying on from `u`.
  void Admit(int id, const Claim& c, const UavState& u, int grace_until);
  void PublishBatch();
  void Advance(double now_s);
  void SendRadios(const std::set<int>& admitted_now, double now_s);
  void TellDropped(int id, uint64_t owner, double now_s);
  double Deadline(const Member& m) const;
  // When the member of step k is dropped if its state has not arrived: its
  // deadline after the tick, moved on by its notices that it waits for its view.
  double Due(const Member& m) const;
  // Whether attached stations let the clock go on; detaches a silent blocker.
  bool StationsAllow(bool batch, double now_s, double* wake_s);

  Scenario s_;
  ProtocolTimeouts t_;
  ClockOutbox* out_;
  FireModel fire_;
  RadioMedium medium_;
  std::vector<UavState> initial_;

  RunState state_ = RunState::kStarting;
  std::string failure_;
  int k_ = 0;
  std::map<int, Member> roster_;
  std::map<int, UavState> states_;  // the roster's states of step k
  std::map<int, UavState> next_;    // states of step k + 1 received so far
  std::map<int, UavState> last_known_;
  std::map<int, Claim> claims_;
  std::set<uint64_t> refused_writers_;
  std::map<uint64_t, StationSeen> stations_;  // by writer
  MatchedReaders matched_;
  StartupGate gate_;
  std::map<int, uint64_t> dropped_owner_;  // the writer of each id last dropped
  std::map<int, double> drop_notice_s_;    // when it was last told

  FrameRef frame_;             // the frame of tick k
  FrameRef next_frame_;        // the frame of tick k + 1
  bool fire_stepped_ = false;  // the fire is at k + 1
  bool caller_steps_fire_ = false;
  bool batch_due_ = false, batch_sent_ = false;
  FramePublisher frames_;
  double tick_sent_s_ = 0;
  double started_s_ = 0;  // when tick 0 went out
  double pace_ = 0;
  bool stall_logged_ = false;

  uint64_t dropped_ = 0;
  long view_waits_ = 0;
  std::string last_drop_;
  std::vector<std::string> log_;
};

}  // namespace wildfire
