#include "protocol/free_running/clock.h"

#include <algorithm>
#include <cmath>

namespace wildfire {

FreeRunningClock::FreeRunningClock(const Scenario& s, std::vector<double> ros_grid,
                                   const ProtocolTimeouts& t, double speed, ClockOutbox* out)
    : s_(s), t_(t), period_s_(s.dt_s / speed), out_(out), fire_(s, std::move(ros_grid)) {}

RunState FreeRunningClock::run_state() const { return RunStateOf(phase_); }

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
  if (phase_ == Phase::kStarting) {
    if (first_poll_s_ < 0) first_poll_s_ = now_s;
    auto matched = [&](ClockEndpoint e, uint64_t p) { return matched_.Has(e, p); };
    // Ready: every agent joined with its tick and tile readers matched, and a
    // station whose readers matched heard every join.
    std::vector<std::string> missing;
    for (int id = 0; id < s_.team.uavs; ++id) {
      auto j = joins_.find(id);
      if (j == joins_.end())
        missing.push_back("uav " + std::to_string(id) + ": no join heard");
      else if (!matched(ClockEndpoint::kTick, j->second.participant) ||
               !matched(ClockEndpoint::kTile, j->second.participant))
        missing.push_back("uav " + std::to_string(id) +
                          ": its tick or fire_tile reader has not matched");
    }
    bool station = false;
    for (const auto& [w, st] : stations_) {
      const auto& [participant, status] = st;
      bool all = status.ready && matched(ClockEndpoint::kTick, participant) &&
                 matched(ClockEndpoint::kTile, participant);
      for (const auto& [id, from] : joins_)
        all =
            all && std::any_of(status.heard.begin(), status.heard.end(), [&](const RosterEntry& e) {
              return e.id == id && e.owner == from.writer;
            });
      station = station || all;
    }
    if (!station) missing.push_back("no ready ground station that heard every join");
    const bool timed_out = now_s - first_poll_s_ >= t_.StartupSeconds(s_.team.uavs);
    if (!missing.empty() && !timed_out) return now_s + t_.startup_poll_s;
    if (!missing.empty()) {
      std::string line = "start-up after " +
                         std::to_string(static_cast<int>(now_s - first_poll_s_)) + " s without";
      for (const auto& m : missing) line += "; " + m;
      log_.push_back(line);
    }
    Start(now_s);
  }
  if (phase_ != Phase::kRunning) return now_s + 1.0;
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
    phase_ = Phase::kFinished;
    return now_s + 1.0;
  }
  const int next_frame = (fire_.step() / s_.fire.publish_every + 1) * s_.fire.publish_every;
  return start_s_ + std::min(next_frame, s_.steps) * period_s_;
}

void FreeRunningClock::Start(double now_s) {
  start_s_ = now_s;
  phase_ = Phase::kRunning;
  log_.push_back("starting: " + std::to_string(joins_.size()) + " agents joined, " +
                 std::to_string(s_.steps) + " steps at " + std::to_string(s_.dt_s / period_s_) +
                 " simulated s per s");
  PublishBatch();
  TickMsg tick;
  tick.step = 0;
  tick.frame = frame_;
  tick.done = s_.steps == 0;
  out_->SendTick(tick);
  if (s_.steps == 0) phase_ = Phase::kFinished;
}

void FreeRunningClock::PublishBatch() { frame_ = frames_.Publish(fire_, out_); }

}  // namespace wildfire
