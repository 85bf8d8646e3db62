#include "protocol/free_running/agent.h"

#include <algorithm>
#include <cmath>

#include "control/controller.h"
#include "control/initial_team.h"
#include "util/rng.h"

namespace wildfire {

FreeRunningAgent::FreeRunningAgent(const Scenario& s, int id, double speed,
                                   const ProtocolTimeouts& t, ViewAssembler* view, AgentOutbox* out)
    : s_(s),
      cam_(Camera::FromConfig(s.camera)),
      id_(id),
      speed_(speed),
      period_s_(s.dt_s / speed),
      t_(t),
      view_(view),
      out_(out),
      link_(s.seed, s.comm),
      beacon_offsets_(ChannelOn(s.network)) {
  self_.id = id;
}

void FreeRunningAgent::OnTick(const TickMsg& tick, double now_s) {
  last_tick_s_ = now_s;
  if (tick.frame.epoch > frame_.epoch ||
      (tick.frame.epoch == frame_.epoch && tick.frame.revision > frame_.revision))
    frame_ = tick.frame;
  done_ = done_ || tick.done;
  if (state_ == RunState::kStarting && !tick.done) {
    state_ = RunState::kRunning;
    self_ = InitialTeam(s_).at(id_);
    self_.step = tick.step;
    next_step_s_ = now_s;
  }
}

void FreeRunningAgent::OnPeerState(const StateMsg& m, double age_s, double now_s) {
  const int sender = m.state.id;
  if (m.join || sender == id_ || state_ != RunState::kRunning) return;
  ++received_;
  // The radio: in range of where this UAV is now, and not lost by the seeded model;
  // with the distance radio the network has done both (what arrives was heard).
  if (!RadioByDistance(s_.network)) {
    if ((m.state.p - self_.p).norm() > s_.comm.range_m) return;
    if (link_.Lost(id_, sender, m.state.step)) {
      ++self_.msgs_dropped;
      return;
    }
  }
  ++heard_total_;
  latest_[sender] = {m.state, now_s, age_s};
  LinkStat& l = links_[sender];
  l.sender = sender;
  ++l.heard;
  l.latency_sum_s += age_s * speed_;
}

void FreeRunningAgent::Step(double now_s) {
  view_->PrepareIfComplete(frame_);
  std::vector<NeighborPose> nbrs;
  for (auto& [sender, h] : latest_) {
    const double age = (h.age_s + now_s - h.arrived_s) * speed_;
    links_[sender].age_s = age;
    if (age <= s_.comm.max_age_s) nbrs.push_back({sender, h.state.p, h.state.phase});
  }
  const int dropped = self_.msgs_dropped;
  UavState next = StepUav(s_, cam_, self_, nbrs, view_->view());
  next.msgs_delivered = static_cast<int>(nbrs.size());
  next.msgs_dropped = dropped;
  self_ = next;
  StateMsg out;
  out.state = self_;
  out.view_revision = view_->view().revision();
  for (const auto& [sender, l] : links_) out.links.push_back(l);
  out.overruns = static_cast<int>(overruns_);
  out.beacon = IsBeaconStep(s_, self_.step, id_);
  SetFootprint(cam_, &out);
  if (beacon_offsets_) {
    SendPending();  // an overrun's late state first
    const uint64_t h = HashWords(s_.seed, static_cast<uint64_t>(Stream::kChannel),
                                 static_cast<uint64_t>(self_.step), static_cast<uint64_t>(id_));
    pending_ = std::move(out);
    has_pending_ = true;
    send_at_s_ = now_s + ToUnit(h) * period_s_;
  } else {
    out_->SendState(out);
  }
  self_.msgs_dropped = 0;  // losses of the next period
  ++steps_;
}

double FreeRunningAgent::Poll(double now_s) {
  if (first_poll_s_ < 0) first_poll_s_ = now_s;
  if (state_ == RunState::kStarting) {
    if (now_s >= next_join_s_) {
      StateMsg join;
      join.state.id = id_;
      join.join = true;
      out_->SendState(join);
      next_join_s_ = now_s + t_.join_repeat_s;
    }
    if (now_s - first_poll_s_ > t_.ClockSilenceSeconds(false, s_.team.uavs))
      state_ = RunState::kClockLost;
    return next_join_s_;
  }
  if (state_ != RunState::kRunning) return now_s + t_.idle_poll_s;
  if (has_pending_ && now_s >= send_at_s_) SendPending();
  if (now_s >= next_step_s_ && !done_) {
    // A loop that starts more than a period late missed its period: counted,
    // and the schedule starts again from now rather than catching up in a burst.
    if (now_s - next_step_s_ > period_s_) {
      ++overruns_;
      skipped_ += static_cast<long>((now_s - next_step_s_) / period_s_);
      next_step_s_ = now_s;
    }
    Step(now_s);
    next_step_s_ += period_s_;
  }
  if (done_) SendPending(), state_ = RunState::kDone;
  if (now_s - last_tick_s_ > t_.ClockSilenceSeconds(true, s_.team.uavs))
    state_ = RunState::kClockLost;
  return has_pending_ ? std::min(send_at_s_, next_step_s_) : next_step_s_;
}

void FreeRunningAgent::SendPending() {
  if (!has_pending_) return;
  out_->SendState(pending_);
  has_pending_ = false;
}

std::string FreeRunningAgent::Why() const {
  return state_ == RunState::kClockLost ? "heard no fire server for a while" : "";
}

std::string FreeRunningAgent::Report() const {
  return std::to_string(steps_) + " steps, " + std::to_string(overruns_) + " overruns; heard " +
         std::to_string(heard_total_) + " of " + std::to_string(received_) +
         " peer states received (" +
         std::to_string(steps_ ? static_cast<double>(received_) / steps_ : 0.0) + " a step); " +
         std::to_string(skipped_) + " loops due not run";
}

}  // namespace wildfire
