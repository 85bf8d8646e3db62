// The free-running mode's clock (run_swarm.sh --realtime): no barrier. The
// fire advances on the wall clock, `speed` simulated seconds per wall second,
// and publishes a camera frame every fire.publish_every steps, each with a
// tick naming it. Rules (docs/protocol.md):
//
// Start. As in lockstep but without radio: the clock waits for every agent's
//   join and a ready station that heard them (or the start-up timeout), then
//   starts its clock and sends frame 0 and tick 0.
// Late steps. A fire step more than a period behind the wall clock is counted
//   (late_steps), not absorbed: the fire catches up at once.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "config/scenario.h"
#include "model/fire_model.h"
#include "protocol/frame_publisher.h"
#include "protocol/messages.h"
#include "protocol/roles.h"
#include "protocol/startup_gate.h"
#include "protocol/timeouts.h"
#include "protocol/transport.h"

namespace wildfire {

class FreeRunningClock : public ClockRole {
 public:
  FreeRunningClock(const Scenario& s, std::vector<double> ros_grid, const ProtocolTimeouts& t,
                   double speed, ClockOutbox* out);
  void OnState(const StateMsg& m, const Sender& from, double now_s) override;
  void OnStation(const StationMsg& m, const Sender& from, double now_s) override;
  void OnMatched(ClockEndpoint endpoint, uint64_t participant, bool matched) override;
  void CountDropped(const std::string& why) override {
    ++dropped_;
    last_drop_ = why;
  }
  uint64_t dropped() const override { return dropped_; }
  const std::string& last_drop() const override { return last_drop_; }
  // Steps the fire to the wall clock; returns when it wants to be polled next.
  double Poll(double now_s) override;

  RunState run_state() const override { return state_; }
  std::string Why() const override { return failure_; }
  int step() const override { return fire_.step(); }
  // It waits for nobody at the end: the station samples on its own clock.
  bool StationsDone() const override { return true; }
  // Steps the fire was late for (more than a period behind the wall clock).
  long late_steps() const { return late_steps_; }
  std::vector<std::string> TakeLog() override;

 private:
  void Start(double now_s);
  void PublishBatch();

  Scenario s_;
  ProtocolTimeouts t_;
  double period_s_;
  ClockOutbox* out_;
  FireModel fire_;
  RunState state_ = RunState::kStarting;
  std::string failure_;
  double start_s_ = 0;
  std::map<int, Sender> joins_;
  std::map<uint64_t, std::pair<uint64_t, StationMsg>> stations_;  // writer -> (participant, status)
  MatchedReaders matched_;
  StartupGate gate_;
  FrameRef frame_;
  FramePublisher frames_;
  long late_steps_ = 0;
  uint64_t dropped_ = 0;
  std::string last_drop_;
  std::vector<std::string> log_;
};

}  // namespace wildfire
