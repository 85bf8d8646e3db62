#include "protocol/lockstep/agent.h"

#include <map>

#include "control/controller.h"

namespace wildfire {
namespace {

// Each sender's last entry, in the order of those entries (the list itself when no sender
// repeats, as without the shared channel).
std::vector<NeighborPose> NewestOfEach(const std::vector<NeighborPose>& heard) {
  std::map<int, size_t> last;
  for (size_t i = 0; i < heard.size(); ++i) last[heard[i].id] = i;
  if (last.size() == heard.size()) return heard;
  std::vector<NeighborPose> out;
  for (size_t i = 0; i < heard.size(); ++i)
    if (last[heard[i].id] == i) out.push_back(heard[i]);
  return out;
}

}  // namespace

LockstepAgent::LockstepAgent(const Scenario& s, int id, uint64_t self_writer,
                             const ProtocolTimeouts& t, ViewAssembler* view, AgentOutbox* out)
    : s_(s),
      cam_(Camera::FromConfig(s.camera)),
      id_(id),
      self_writer_(self_writer),
      t_(t),
      view_(view),
      out_(out) {
  self_.id = id;
}

std::vector<std::string> LockstepAgent::TakeLog() {
  std::vector<std::string> out;
  out.swap(log_);
  return out;
}

void LockstepAgent::OnRadio(const RadioMsg& m, double now_s) {
  if (m.receiver != id_ || state_ == RunState::kDone || state_ == RunState::kRefused) return;
  last_radio_s_ = now_s;
  switch (m.status) {
    case RadioStatus::kMember:
      if (m.owner == self_writer_) {
        inbox_.push_back(m);
      } else if (state_ == RunState::kStarting) {
        if (foreign_since_s_ < 0) {
          foreign_since_s_ = now_s;
          Log("uav " + std::to_string(id_) + " is flown by another process; waiting up to " +
              std::to_string(static_cast<int>(t_.claim_timeout_s)) + " s for it to be lost");
        }
        if (m.done) state_ = RunState::kRefused;
      }
      break;
    case RadioStatus::kPending:
      if (state_ != RunState::kStarting) break;
      foreign_since_s_ = -1;
      if (pending_since_s_ < 0) pending_since_s_ = now_s;
      join_frame_ = m.frame;
      if (m.done) state_ = RunState::kDone;
      break;
    case RadioStatus::kDropped:
      if (m.owner != self_writer_ || state_ != RunState::kRunning) break;
      Log("dropped from the roster at step " + std::to_string(m.step) + "; asking to rejoin");
      state_ = RunState::kStarting;
      inbox_.clear();
      view_revision_ = -1;
      next_join_s_ = now_s;
      break;
  }
}

std::vector<NeighborPose> LockstepAgent::Neighbours(const RadioMsg& m) {
  // The shared channel can hear a sender twice in a step, its older state first.
  std::vector<NeighborPose> newest = NewestOfEach(m.heard);
  if (BeaconEverySteps(s_) == 1) return newest;
  for (const NeighborPose& n : newest) latest_[n.id] = {n, m.step};
  std::vector<NeighborPose> out;  // by id
  for (auto it = latest_.begin(); it != latest_.end();) {
    if ((m.step - it->second.step) * s_.dt_s > s_.comm.max_age_s * (1 + 1e-9)) {
      it = latest_.erase(it);
      continue;
    }
    out.push_back(it->second.pose);
    ++it;
  }
  return out;
}

void LockstepAgent::StepOn(const RadioMsg& m) {
  // Every state the radio heard is delivered; the controller flies on each sender's newest.
  UavState next = StepUav(s_, cam_, self_, Neighbours(m), view_->view());
  next.msgs_delivered = static_cast<int>(m.heard.size());
  next.msgs_dropped = m.dropped;
  self_ = next;
  last_sent_.state = self_;
  last_sent_.view_revision = m.frame.revision;
  last_sent_.join = false;
  SetFootprint(cam_, &last_sent_);
  out_->SendState(last_sent_);
  last_sent_s_ = now_s_;
}

double LockstepAgent::Poll(double now_s) {
  now_s_ = now_s;
  if (first_poll_s_ < 0) first_poll_s_ = now_s;
  waiting_view_ = false;
  TakeInbox(now_s);
  double wake = waiting_view_ ? wait_notice_s_ + t_.view_wait_notice_s : kNever;
  if (state_ == RunState::kStarting) wake = Join(now_s);
  if (state_ == RunState::kRunning && last_sent_s_ >= 0) wake = std::min(wake, Nudge(now_s));
  if (state_ == RunState::kStarting || state_ == RunState::kRunning)
    wake = std::min(wake, CheckClockSilence(now_s));
  return wake;
}

void LockstepAgent::TakeInbox(double now_s) {
  while (!inbox_.empty() && (state_ == RunState::kStarting || state_ == RunState::kRunning)) {
    const RadioMsg& m = inbox_.front();
    if (m.admit) {  // admitted (or readmitted after a drop): fly on from the clock's state
      self_ = *m.admit;
      latest_.clear();
      if (state_ == RunState::kStarting && m.step > 0)
        Log("joined at step " + std::to_string(m.step));
      state_ = RunState::kRunning;
      foreign_since_s_ = pending_since_s_ = -1;
    }
    if (state_ == RunState::kRunning && m.step + 1 == self_.step && last_sent_s_ >= 0) {
      out_->SendState(last_sent_);  // the clock repeats a radio: our answer was lost
      last_sent_s_ = now_s;
    }
    if (state_ != RunState::kRunning || m.step != self_.step) {  // not ours to step on
      inbox_.pop_front();
      continue;
    }
    if (m.done) {
      state_ = RunState::kDone;
      break;
    }
    if (!view_->Prepare(m.frame)) {  // the frame's tiles are still on their way
      SayWaitingForView(m, now_s);
      waiting_view_ = true;
      break;
    }
    StepOn(m);
    inbox_.pop_front();
  }
}

void LockstepAgent::SayWaitingForView(const RadioMsg& m, double now_s) {
  if (++view_waits_ % 200 == 0) Log("waiting for the fire view: " + view_->Missing(m.frame));
  // Tell the clock we are alive and waiting for the network, not gone.
  if (wait_notice_step_ == m.step && now_s < wait_notice_s_ + t_.view_wait_notice_s) return;
  StateMsg w;
  w.state = self_;
  w.view_revision = m.frame.revision;
  w.waiting_view = true;
  SetFootprint(cam_, &w);
  out_->SendState(w);
  wait_notice_step_ = m.step;
  wait_notice_s_ = now_s;
}

double LockstepAgent::Join(double now_s) {
  if (join_frame_.revision >= 0 && view_revision_ < join_frame_.revision &&
      view_->Prepare(join_frame_)) {
    view_revision_ = join_frame_.revision;
    next_join_s_ = now_s;  // tell the clock at once that the view is complete
  }
  if (now_s >= next_join_s_) {
    StateMsg join;
    join.state = self_;
    join.state.id = id_;
    join.view_revision = view_revision_;
    join.join = true;
    SetFootprint(cam_, &join);
    out_->SendState(join);
    next_join_s_ = now_s + t_.join_repeat_s;
  }
  if (foreign_since_s_ >= 0 && now_s - foreign_since_s_ > t_.claim_timeout_s)
    state_ = RunState::kRefused;
  return next_join_s_;
}

double LockstepAgent::Nudge(double now_s) {
  // Nothing for a while: say where we are (a clock that dropped us answers so).
  const double quiet_since = std::max(last_radio_s_, last_sent_s_);
  if (now_s - quiet_since >= t_.nudge_s) {
    out_->SendState(last_sent_);
    last_sent_s_ = now_s;
  }
  return std::max(last_radio_s_, last_sent_s_) + t_.nudge_s;
}

double LockstepAgent::CheckClockSilence(double now_s) {
  // Silence from the clock: before the start it may be waiting for slow peers.
  const double heard = last_radio_s_ >= 0 ? last_radio_s_ : first_poll_s_;
  const double bound = t_.ClockSilenceSeconds(last_radio_s_ >= 0, s_.team.uavs);
  if (now_s - heard > bound) state_ = RunState::kClockLost;
  return heard + bound;
}

double LockstepAgent::LeftOutSince() const {
  if (state_ != RunState::kStarting) return -1;
  if (pending_since_s_ >= 0) return pending_since_s_;
  // No radio at all: by the end of the start-up time the run has started, and the clock
  // has not heard our join.
  if (last_radio_s_ < 0 && first_poll_s_ >= 0)
    return first_poll_s_ + t_.StartupSeconds(s_.team.uavs);
  return -1;
}

std::string LockstepAgent::Why() const {
  switch (state_) {
    case RunState::kRefused:
      return "uav " + std::to_string(id_) + " is flown by another process (the id is taken)";
    case RunState::kClockLost:
      return "heard no fire server for " + std::to_string(static_cast<int>(t_.clock_silence_s)) +
             " s";
    case RunState::kDone:
      return "the run is finished";
    case RunState::kStarting:
      return "waiting to be admitted";
    case RunState::kRunning:
      return inbox_.empty() ? "flying"
                            : "waiting for the fire view: " + view_->Missing(inbox_.front().frame);
    case RunState::kFailed:  // an agent does not fail on its own: it is refused or loses the clock
      break;
  }
  return "";
}

}  // namespace wildfire
