// The free-running mode (run_swarm.sh --realtime): no barrier. The fire
// advances on the wall clock, `speed` simulated seconds per wall second, and
// publishes a camera frame every fire.publish_every steps; each agent runs its
// own control loop at the step period on its own clock, publishes its state
// and hears its neighbours directly from them (peer to peer); the ground
// station samples the team at the step period. Rules (docs/protocol.md):
//
// Start. The fire waits, as in lockstep but without radio, for every agent's
//   join and a ready station that heard them (or the start-up timeout), then
//   starts its clock and sends frame 0 and tick 0. An agent starts flying when
//   it hears its first tick, from its start position (a restarted agent starts
//   anew: nobody holds its state in this mode).
// An agent's step. Its view is the last complete frame; its neighbours are the
//   latest states it heard from each sender, each filtered once on arrival by
//   the comm range (the sender's position in the sample against its own) and
//   the seeded loss of (seed, receiver, sender, the sender's step), and used
//   while younger than comm.max_age_s. A loop that starts more than a period
//   late is an overrun: counted (and reported in its state), not absorbed.
// The station. Row k is written one period after row k - 1 on the station's
//   clock, from the last complete frame and every agent's latest state (an
//   agent unheard for max(comm.max_age_s, 5 periods) is not alive). It adds
//   the columns FreeRunningColumns and, at the end, links.csv.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "comm/link_model.h"
#include "config/flags.h"
#include "config/scenario.h"
#include "io/run_recorder.h"
#include "model/coverage.h"
#include "model/fire_model.h"
#include "protocol/frame_publisher.h"
#include "protocol/messages.h"
#include "protocol/roster_events.h"
#include "protocol/timeouts.h"
#include "protocol/transport.h"
#include "protocol/view_assembler.h"

namespace wildfire {

// The flags that choose the mode, the same on every process.
struct ModeFlags {
  bool realtime = false;  // free-running (else lockstep)
  double speed = 10.0;    // simulated seconds per wall second
  void AddTo(FlagSet* flags) {
    flags->Bool("realtime", &realtime,
                "free-running mode: every process on its own clock, no barrier");
    flags->Double("speed", &speed, 0.01, 1000, "X",
                  "free-running mode: simulated seconds per wall second (default 10)");
  }
};

// The fire on the wall clock, with the start-up rule.
class FreeRunningFire {
 public:
  enum class Phase { kStarting, kRunning, kFinished, kFailed };

  FreeRunningFire(const Scenario& s, std::vector<double> ros_grid, const ProtocolTimeouts& t,
                  double speed, ClockOutbox* out);
  void OnState(const StateMsg& m, const Sender& from, double now_s);
  void OnStation(const StationMsg& m, const Sender& from, double now_s);
  void OnMatched(ClockEndpoint endpoint, uint64_t participant, bool matched);
  // A sample the transport dropped: counted in the ticks.
  void CountDropped(const std::string& why) {
    ++dropped_;
    last_drop_ = why;
  }
  uint64_t dropped() const { return dropped_; }
  const std::string& last_drop() const { return last_drop_; }
  // Steps the fire to the wall clock; returns when it wants to be polled next.
  double Poll(double now_s);

  Phase phase() const { return phase_; }
  const std::string& failure() const { return failure_; }
  int step() const { return fire_.step(); }
  // Steps the fire was late for (more than a period behind the wall clock).
  long late_steps() const { return late_steps_; }
  std::vector<std::string> TakeLog();

 private:
  void Start(double now_s);
  void PublishBatch();

  Scenario s_;
  ProtocolTimeouts t_;
  double period_s_;
  ClockOutbox* out_;
  FireModel fire_;
  Phase phase_ = Phase::kStarting;
  std::string failure_;
  double first_poll_s_ = -1, start_s_ = 0;
  std::map<int, Sender> joins_;
  std::map<uint64_t, std::pair<uint64_t, StationMsg>> stations_;  // writer -> (participant, status)
  std::map<ClockEndpoint, std::multiset<uint64_t>> matched_;
  FrameRef frame_;
  FramePublisher frames_;
  long late_steps_ = 0;
  uint64_t dropped_ = 0;
  std::string last_drop_;
  std::vector<std::string> log_;
};

// One agent on its own clock.
class FreeRunningAgent {
 public:
  enum class Status { kJoining, kFlying, kDone, kClockLost };

  FreeRunningAgent(const Scenario& s, int id, double speed, const ProtocolTimeouts& t,
                   ViewAssembler* view, AgentOutbox* out);
  // A tick: the start, then each frame (and the end).
  void OnTick(const TickMsg& tick, double now_s);
  // A peer's state as it arrived; `age_s` is how old it was then [wall s].
  void OnPeerState(const StateMsg& m, double age_s, double now_s);
  // Runs the loop; returns when it wants to be polled next (its next period).
  double Poll(double now_s);

  Status status() const { return status_; }
  const UavState& state() const { return self_; }
  long overruns() const { return overruns_; }
  long steps() const { return steps_; }
  // Peer states received, and those that passed the range filter and the loss.
  long received() const { return received_; }
  long heard() const { return heard_total_; }

 private:
  struct Heard {
    UavState state;
    double arrived_s = 0;  // monotonic, wall
    double age_s = 0;      // its age on arrival, wall
  };
  void Step(double now_s);

  Scenario s_;
  Camera cam_;
  int id_;
  double speed_, period_s_;
  ProtocolTimeouts t_;
  ViewAssembler* view_;
  AgentOutbox* out_;
  LinkModel link_;
  Status status_ = Status::kJoining;
  UavState self_;
  FrameRef frame_;  // the newest frame announced
  bool done_ = false;
  double next_join_s_ = 0, next_step_s_ = 0, last_tick_s_ = -1, first_poll_s_ = -1;
  std::map<int, Heard> latest_;
  std::map<int, LinkStat> links_;
  long overruns_ = 0, steps_ = 0, received_ = 0, heard_total_ = 0;
};

// The ground station's sampling of a free-running team.
class FreeRunningStation {
 public:
  enum class Status { kWaiting, kRecording, kDone };

  FreeRunningStation(const Scenario& s, double speed, RunRecorder* rec, ViewAssembler* view,
                     StationOutbox* out);
  void SetReady(bool ready) { ready_ = ready; }
  void OnTick(const TickMsg& tick, double now_s);
  void OnState(const StateMsg& m, const Sender& from, double now_s);
  // Writes the rows that are due; returns when it wants to be polled next.
  double Poll(double now_s);

  Status status() const { return status_; }
  int recorded_step() const { return recorded_; }
  long overruns() const;
  double recording_s() const { return last_s_ - first_s_; }
  uint64_t clock_dropped() const { return clock_dropped_; }

 private:
  struct Agent {
    StateMsg last;
    double heard_s = 0;
  };
  void Record(int step, double now_s);
  void Finish();
  void SendStatus(double now_s);

  Scenario s_;
  double speed_, period_s_, alive_s_;
  RunRecorder* rec_;
  ViewAssembler* view_;
  StationOutbox* out_;
  Status status_ = Status::kWaiting;
  bool ready_ = false;
  std::map<int, std::set<uint64_t>> joins_;  // id -> writers that asked for it
  std::map<int, Agent> agents_;
  RosterEvents roster_events_;
  std::map<std::pair<int, int>, long> sent_in_range_;  // (receiver, sender)
  FrameRef frame_;
  int first_step_ = 0, recorded_ = -1, last_tick_ = -1;
  bool done_ = false;
  uint64_t clock_dropped_ = 0;
  double start_s_ = 0, first_s_ = 0, last_s_ = 0, status_s_ = -1;
  StationMsg sent_;
};

}  // namespace wildfire
