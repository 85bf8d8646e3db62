#include "protocol/free_running/clock.h"

#include <algorithm>
#include <cmath>

namespace wildfire {

FreeRunningClock::FreeRunningClock(const Scenario& s, std::vector<double> ros_grid,
                                   const ProtocolTimeouts& t, double speed, ClockOutbox* out)
    : s_(s),
      t_(t),
      period_s_(s.dt_s / speed),
      out_(out),
      fire_(s, std::move(ros_grid)),
      gate_(s.team.uavs, {ClockEndpoint::kTick, ClockEndpoint::kTile},
            t.StartupSeconds(s.team.uavs)) {}

std::vector<std::string> FreeRunningClock::TakeLog() {
  std::vector<std::string> out;
  out.swap(log_);
  return out;
}

void FreeRunningClock::OnState(const StateMsg& m, const Sender& from, double) {
  if (m.join && m.state.id >= 0 && m.state.id < s_.team.uavs) joins_[m.state.id] = from;
}

void FreeRunningClock::OnStation(const StationMsg& m, const Sender& from, double) {
  stations_[from.writer] = {from.participant, m};
}

void FreeRunningClock::OnMatched(ClockEndpoint endpoint, uint64_t participant, bool matched) {
  matched_.Update(endpoint, participant, matched);
}

double FreeRunningClock::Poll(double now_s) {
  if (state_ == RunState::kStarting) {
    std::vector<StartupGate::StationView> stations;
    for (const auto& [w, st] : stations_) stations.push_back({st.first, &st.second});
    const StartupGate::Verdict v = gate_.Check(joins_, stations, matched_, now_s);
    if (!v.open) return now_s + t_.startup_poll_s;
    // Free running, an agent that joins after the start flies too: the run starts
    // even without any (it has no roster to fail on).
    if (!v.log.empty()) log_.push_back(v.log);
    Start(now_s);
  }
  if (state_ != RunState::kRunning) return now_s + t_.idle_poll_s;
  // Step the fire to the wall clock; a frame goes out every publish_every steps.
  const int due = std::min(s_.steps, static_cast<int>(std::floor((now_s - start_s_) / period_s_)));
  if (due - fire_.step() > s_.fire.publish_every)
    late_steps_ += due - fire_.step() - s_.fire.publish_every;
  while (fire_.step() < due) {
    fire_.Step();
    if (fire_.step() % s_.fire.publish_every != 0 && fire_.step() != s_.steps) continue;
    if (fire_.step() % s_.fire.publish_every == 0) PublishBatch();
    TickMsg tick;
    tick.step = fire_.step();
    tick.frame = frame_;
    tick.done = fire_.step() >= s_.steps;
    tick.dropped_samples = dropped_;
    out_->SendTick(tick);
  }
  if (fire_.step() >= s_.steps) {
    state_ = RunState::kDone;
    return now_s + t_.idle_poll_s;
  }
  const int next_frame = (fire_.step() / s_.fire.publish_every + 1) * s_.fire.publish_every;
  return start_s_ + std::min(next_frame, s_.steps) * period_s_;
}

void FreeRunningClock::Start(double now_s) {
  start_s_ = now_s;
  state_ = RunState::kRunning;
  log_.push_back("starting: " + std::to_string(joins_.size()) + " agents joined, " +
                 std::to_string(s_.steps) + " steps at " + std::to_string(s_.dt_s / period_s_) +
                 " simulated s per s");
  PublishBatch();
  TickMsg tick;
  tick.step = 0;
  tick.frame = frame_;
  tick.done = s_.steps == 0;
  out_->SendTick(tick);
  if (s_.steps == 0) state_ = RunState::kDone;
}

void FreeRunningClock::PublishBatch() { frame_ = frames_.Publish(fire_, out_); }

}  // namespace wildfire
