#include "protocol/lockstep/clock.h"

#include <algorithm>

#include "control/initial_team.h"

namespace wildfire {

LockstepClock::LockstepClock(const Scenario& s, std::vector<double> ros_grid,
                             const ProtocolTimeouts& timeouts, ClockOutbox* out)
    : s_(s),
      t_(timeouts),
      out_(out),
      fire_(s, std::move(ros_grid)),
      medium_(s),
      initial_(InitialTeam(s)),
      gate_(s.team.uavs, {ClockEndpoint::kRadio, ClockEndpoint::kTile},
            timeouts.StartupSeconds(s.team.uavs)) {}

void LockstepClock::Drop(const std::string& why) {
  ++dropped_;
  last_drop_ = why;
}

void LockstepClock::CountDropped(const std::string& why) { Drop(why); }

void LockstepClock::OnMatched(ClockEndpoint endpoint, uint64_t participant, bool matched) {
  matched_.Update(endpoint, participant, matched);
}

bool LockstepClock::StationsDone() const {
  for (const auto& [w, st] : stations_)
    if (st.attached && st.status.recorded_step < s_.steps) return false;
  return true;
}

std::vector<int> LockstepClock::Roster() const {
  std::vector<int> ids;
  for (const auto& [id, m] : roster_) ids.push_back(id);
  return ids;
}

std::vector<std::string> LockstepClock::TakeLog() {
  std::vector<std::string> out;
  out.swap(log_);
  return out;
}

void LockstepClock::OnState(const StateMsg& m, const Sender& from, double now_s) {
  const int id = m.state.id;
  if (id < 0 || id >= s_.team.uavs) {
    Drop("uav_id " + std::to_string(id) + " outside the team");
    return;
  }
  if (state_ == RunState::kDone || state_ == RunState::kFailed) return;
  auto member = roster_.find(id);
  if (m.join) {
    if (member != roster_.end() && member->second.owner == from.writer) return;  // a repeat
    auto claim = claims_.find(id);
    // A claimant repeats its join; one silent for a few repeats has gone away.
    if (claim != claims_.end() && claim->second.from.writer != from.writer &&
        now_s - claim->second.last_s > t_.claim_silent_s) {
      claims_.erase(claim);
      claim = claims_.end();
    }
    if (claim != claims_.end() && claim->second.from.writer != from.writer) {
      if (refused_writers_.insert(from.writer).second) {
        Drop("a second process claims uav " + std::to_string(id));
        Log("refused a second claim of uav " + std::to_string(id) +
            ": another process already claims it");
      }
      return;
    }
    Claim& c = claims_[id];
    c.from = from;
    c.view_revision = std::max(c.view_revision, m.view_revision);
    c.last_s = now_s;
    if (member != roster_.end() && !c.refused) {
      c.refused = true;
      Drop("a second process claims live uav " + std::to_string(id));
      Log("refused a claim of uav " + std::to_string(id) +
          ": it is live (another process flies it); held until that process is lost");
    }
    return;
  }
  if (member == roster_.end()) {
    // A dropped member that does not know it yet (its notice was lost): tell it again.
    auto d = dropped_owner_.find(id);
    if (d != dropped_owner_.end() && d->second == from.writer) TellDropped(id, from.writer, now_s);
    return;  // a state from before a loss, or of an id not admitted
  }
  if (member->second.owner != from.writer) {
    Drop("a second writer claims uav " + std::to_string(id));
    return;
  }
  if (m.waiting_view) {  // alive, its view of this step's frame is still on the way
    if (state_ == RunState::kRunning && m.state.step == k_ && !next_.count(id)) {
      if (member->second.waiting_s < tick_sent_s_) ++view_waits_;
      member->second.waiting_s = now_s;
    }
    return;
  }
  if (state_ != RunState::kRunning || m.state.step <= k_) return;  // late or repeated
  if (m.state.step > k_ + 1) {
    Drop("state of uav " + std::to_string(id) + " for step " + std::to_string(m.state.step) +
         " at step " + std::to_string(k_));
    return;
  }
  if (member->second.waiting_s >= tick_sent_s_ && now_s - tick_sent_s_ > t_.deadline_s)
    Log("uav " + std::to_string(id) + " answered step " + std::to_string(k_ + 1) + " after " +
        std::to_string(static_cast<int>(1000 * (now_s - tick_sent_s_))) +
        " ms: its view of frame " + std::to_string(frame_.revision) +
        " took that long to arrive (it said so, and was waited for)");
  next_.emplace(id, m.state);
}

void LockstepClock::OnStation(const StationMsg& m, const Sender& from, double now_s) {
  StationSeen& st = stations_[from.writer];
  st.participant = from.participant;
  st.status = m;
  st.last_s = now_s;
}

bool LockstepClock::HeardByStations(int id, uint64_t writer) const {
  for (const auto& [w, st] : stations_)
    if (st.attached && !StartupGate::Heard(st.status, id, writer)) return false;
  return true;
}

void LockstepClock::TryStart(double now_s) {
  std::map<int, Sender> joins;
  for (const auto& [id, c] : claims_) joins[id] = c.from;
  std::vector<StartupGate::StationView> stations;
  for (const auto& [w, st] : stations_) stations.push_back({st.participant, &st.status});
  const StartupGate::Verdict v = gate_.Check(joins, stations, matched_, now_s);
  if (!v.open) return;
  if (!v.log.empty()) Log(v.log);
  if (v.station >= 0)
    for (auto& [w, st] : stations_) {
      std::string why;
      st.attached = StartupGate::StationReady({st.participant, &st.status}, matched_, &why);
    }
  const std::vector<int>& ready = v.agents;
  if (ready.empty()) {
    state_ = RunState::kFailed;
    failure_ = "no agent was ready after " +
               std::to_string(static_cast<int>(gate_.waited_s(now_s))) + " s (" +
               (v.missing.empty() ? "the ground station has heard none" : v.missing.front()) + ")";
    return;
  }
  for (int id : ready) {
    Admit(id, claims_.at(id), initial_[id], t_.startup_grace_steps);
    claims_.erase(id);
  }
  state_ = RunState::kRunning;
  Log("starting: " + std::to_string(roster_.size()) + " agents, " + std::to_string(s_.steps) +
      " steps");
  PublishBatch();
  frame_ = next_frame_;
  batch_sent_ = false;
  std::vector<UavState> states;
  for (const auto& [id, u] : states_) states.push_back(u);
  medium_.Record(0, states);
  std::set<int> admitted;
  for (const auto& [id, m] : roster_) admitted.insert(id);
  SendRadios(admitted, now_s);
  tick_sent_s_ = started_s_ = now_s;
  if (s_.steps == 0) state_ = RunState::kDone;
}

void LockstepClock::Admit(int id, const Claim& c, const UavState& u, int grace_until) {
  Member& m = roster_[id];
  m.owner = c.from.writer;
  m.participant = c.from.participant;
  m.grace_until = grace_until;
  states_[id] = u;
  last_known_[id] = u;
}

void LockstepClock::PublishBatch() {
  next_frame_ = frames_.Publish(fire_, out_);
  batch_sent_ = true;
}

double LockstepClock::Deadline(const Member& m) const {
  return k_ < m.grace_until ? t_.startup_deadline_s : t_.deadline_s;
}

double LockstepClock::Due(const Member& m) const {
  double due = tick_sent_s_ + Deadline(m);
  if (m.waiting_s >= tick_sent_s_)  // it said it waits for its view of this step's frame
    due = std::max(due, std::min(m.waiting_s + t_.deadline_s, tick_sent_s_ + t_.view_wait_s));
  return due;
}

bool LockstepClock::StationsAllow(bool batch, double now_s, double* wake_s) {
  bool allow = true;
  for (auto& [w, st] : stations_) {
    if (!st.attached) continue;
    const bool blocks = batch ? st.status.held_batch < frames_.last_batch()
                              : st.status.recorded_step < k_ + 1 - t_.station_window_steps;
    if (!blocks) continue;
    if (now_s - st.last_s >= t_.station_timeout_s) {
      st.attached = false;
      Log("the ground station sent no status for " +
          std::to_string(static_cast<int>(t_.station_timeout_s)) +
          " s while the clock waited for it; no longer waiting for it");
      continue;
    }
    allow = false;
    *wake_s = std::min(*wake_s, st.last_s + t_.station_timeout_s);
  }
  return allow;
}

void LockstepClock::TellDropped(int id, uint64_t owner, double now_s) {
  auto last = drop_notice_s_.find(id);
  if (last != drop_notice_s_.end() && now_s - last->second < t_.resend_s) return;
  drop_notice_s_[id] = now_s;
  RadioMsg r;
  r.receiver = id;
  r.step = k_;
  r.status = RadioStatus::kDropped;
  r.owner = owner;
  out_->SendRadio(r);
}

void LockstepClock::SendRadios(const std::set<int>& admitted_now, double now_s) {
  TickMsg tick;
  tick.step = k_;
  tick.frame = frame_;
  tick.done = k_ >= s_.steps;
  for (const auto& [id, m] : roster_) {
    tick.roster.push_back({id, m.owner});
    tick.states.push_back(states_.at(id));
  }
  tick.dropped_samples = dropped_;
  out_->SendTick(tick);
  for (auto& [id, m] : roster_) {
    RadioMsg& r = m.radio;
    r = RadioMsg();
    r.receiver = id;
    r.step = k_;
    r.frame = frame_;
    r.status = RadioStatus::kMember;
    r.owner = m.owner;
    r.done = tick.done;
    if (admitted_now.count(id)) r.admit = states_.at(id);
    medium_.Deliver(id, k_, states_.at(id).p, &r.heard, &r.dropped);
    out_->SendRadio(r);
    m.radio_s = now_s;
  }
  for (const auto& [id, c] : claims_) {
    if (roster_.count(id)) continue;  // a held claim: the member's radio reaches that id
    RadioMsg r;
    r.receiver = id;
    r.step = k_;
    r.frame = frame_;
    r.status = RadioStatus::kPending;
    r.done = tick.done;
    out_->SendRadio(r);
  }
}

void LockstepClock::Advance(double now_s) {
  // Members that did not answer in time leave the roster, once each.
  for (auto it = roster_.begin(); it != roster_.end();) {
    const int id = it->first;
    if (next_.count(id)) {
      ++it;
      continue;
    }
    const Member& m = it->second;
    Log("dropped uav " + std::to_string(id) + " at step " + std::to_string(k_ + 1) +
        ": no state within " + std::to_string(static_cast<int>(1000 * Deadline(m))) + " ms" +
        (m.waiting_s >= tick_sent_s_
             ? " (it waited for its view of frame " + std::to_string(frame_.revision) +
                   "; last said so " +
                   std::to_string(static_cast<int>(1000 * (now_s - m.waiting_s))) + " ms ago)"
             : std::string()));
    dropped_owner_[id] = it->second.owner;
    drop_notice_s_.erase(id);
    TellDropped(id, it->second.owner, now_s);
    it = roster_.erase(it);
  }
  ++k_;
  states_.clear();
  for (auto& [id, u] : next_) {
    states_[id] = u;
    last_known_[id] = u;
  }
  next_.clear();
  stall_logged_ = false;
  if (batch_due_) frame_ = next_frame_;
  // Joins and rejoins enter at frame steps, when the tiles of the new frame are out.
  std::set<int> admitted;
  if (batch_due_) {
    for (auto it = claims_.begin(); it != claims_.end();) {
      const int id = it->first;
      if (roster_.count(id) || it->second.view_revision < 0 ||
          !HeardByStations(id, it->second.from.writer)) {
        ++it;
        continue;
      }
      auto known = last_known_.find(id);
      UavState u = known != last_known_.end() ? known->second : initial_[id];
      u.step = k_;
      Log("uav " + std::to_string(id) + (known != last_known_.end() ? " rejoined" : " joined") +
          " at step " + std::to_string(k_));
      Admit(id, it->second, u, k_ + t_.startup_grace_steps);
      admitted.insert(id);
      it = claims_.erase(it);
    }
  }
  std::vector<UavState> states;
  for (const auto& [id, u] : states_) states.push_back(u);
  medium_.Record(k_, states);
  SendRadios(admitted, now_s);
  tick_sent_s_ = now_s;
  fire_stepped_ = false;
  batch_due_ = batch_sent_ = false;
  if (k_ >= s_.steps) state_ = RunState::kDone;
}

void LockstepClock::StepFire() {
  if (state_ != RunState::kRunning || fire_stepped_) return;
  fire_.Step();
  fire_stepped_ = true;
  batch_due_ = fire_.step() % s_.fire.publish_every == 0;
}

double LockstepClock::Poll(double now_s) {
  if (state_ == RunState::kStarting) {
    TryStart(now_s);
    if (state_ == RunState::kStarting) return now_s + t_.startup_poll_s;
  }
  while (state_ == RunState::kRunning) {
    // The fire steps while the members compute; a frame goes out when stations allow.
    if (!caller_steps_fire_) StepFire();
    double wake = kNever;
    if (batch_due_ && !batch_sent_) {
      if (!StationsAllow(true, now_s, &wake)) return wake;
      PublishBatch();
    }
    // Every member answered, or missed its deadline?
    bool waiting = false;
    bool any_answer = !next_.empty();
    for (auto& [id, m] : roster_) {
      if (next_.count(id)) continue;
      if (now_s >= m.radio_s + t_.resend_s) {  // its radio or its state may be lost
        out_->SendRadio(m.radio);
        m.radio_s = now_s;
      }
      wake = std::min(wake, m.radio_s + t_.resend_s);
      double due = Due(m);
      if (!any_answer) due += t_.startup_deadline_s;  // nobody answered: a stalled machine
      if (now_s < due) {
        waiting = true;
        wake = std::min(wake, due);
      }
    }
    if (waiting) {
      if (!any_answer && !stall_logged_ && !roster_.empty() &&
          now_s >= tick_sent_s_ + t_.deadline_s) {
        stall_logged_ = true;
        Log("no member answered step " + std::to_string(k_ + 1) + " within " +
            std::to_string(static_cast<int>(1000 * t_.deadline_s)) +
            " ms: the machine may have stalled; waiting longer before dropping anyone");
      }
      return wake;
    }
    if (!fire_stepped_) {  // the caller did not step it beside the members
      StepFire();
      continue;
    }
    if (!StationsAllow(false, now_s, &wake)) return wake;
    if (pace_ > 0) {  // not ahead of the pace: tick k + 1 at dt (k + 1) / pace after the start
      const double due = started_s_ + s_.dt_s * (k_ + 1) / pace_;
      if (now_s < due) return due;
    }
    Advance(now_s);
  }
  return kNever;
}

}  // namespace wildfire
