#include "protocol/lockstep/station.h"

#include <algorithm>

namespace wildfire {
namespace {
// A station sends its status at least this often while running, so the clock
// knows it is alive, and after this many newly recorded steps.
constexpr int kStatusEverySteps = 20;
// Candidates kept per (step, id): the owner's state plus a few impostors.
constexpr size_t kMaxCandidates = 4;
}  // namespace

LockstepStation::LockstepStation(const Scenario& s, RowSink* rows, ViewAssembler* view,
                                 StationOutbox* out, const ProtocolTimeouts& t)
    : s_(s), rows_(rows), view_(view), out_(out), t_(t) {}

std::vector<std::string> LockstepStation::TakeLog() {
  std::vector<std::string> out;
  out.swap(log_);
  return out;
}

void LockstepStation::OnTick(const TickMsg& tick, double now_s) {
  last_tick_s_ = now_s;  // a replay too: the clock is alive
  (void)now_s;
  if (tick.step <= last_tick_) return;  // a replay
  if (last_tick_ < 0 && tick.step > 0) late_ = true;
  last_tick_ = tick.step;
  clock_dropped_ = tick.dropped_samples;
  ticks_.push_back(tick);
}

void LockstepStation::OnState(const StateMsg& m, const Sender& from, double now_s) {
  (void)now_s;
  const int id = m.state.id;
  if (id < 0 || id >= s_.team.uavs) {
    ++dropped_;
    return;
  }
  if (m.join) {
    // Who asked to fly which id: the clock admits a joiner only once the station
    // hears that very writer. A few writers per id at most (the rest are hostile).
    auto& writers = heard_joins_[id];
    if (writers.size() < kMaxCandidates || writers.count(from.writer)) writers.insert(from.writer);
    return;
  }
  if (m.waiting_view) return;  // for the clock: the member's state of this step came before
  const int step = m.state.step;
  if (step <= recorded_) return;  // late
  if (step > recorded_ + 2 * t_.station_window_steps + 2) {
    ++dropped_;  // further ahead than the clock can be: not an honest state
    return;
  }
  auto& cands = states_[step][id];
  for (const Candidate& c : cands)
    if (c.writer == from.writer) return;  // a repeat
  if (cands.size() >= kMaxCandidates) {
    ++dropped_;
    return;
  }
  cands.push_back({from.writer, m.state});
}

bool LockstepStation::Complete(const TickMsg& t, std::vector<UavState>* alive) const {
  alive->clear();
  auto at = states_.find(t.step);
  for (const RosterEntry& r : t.roster) {
    const UavState* u = nullptr;
    for (const UavState& a : t.states)  // the clock's: the station needs nothing else
      if (a.id == r.id) u = &a;
    if (!u && at != states_.end()) {
      auto it = at->second.find(r.id);
      if (it != at->second.end())
        for (const Candidate& c : it->second)
          if (c.writer == r.owner) u = &c.state;
    }
    if (!u) return false;
    alive->push_back(*u);
  }
  return true;
}

void LockstepStation::Record(const TickMsg& t, std::vector<UavState> alive, double now_s) {
  const int k = t.step;
  if (state_ == RunState::kStarting) {
    state_ = RunState::kRunning;
    first_record_s_ = now_s;
    if (rows_)
      rows_->Event(
          k, "start", -1,
          "seed " + std::to_string(s_.seed) +
              (late_ ? "; late station: steps before " + std::to_string(k) + " not recorded" : ""));
  }
  // Count the impostors this step had: candidates of roster ids from other writers.
  if (auto at = states_.find(k); at != states_.end())
    for (const RosterEntry& r : t.roster)
      if (auto it = at->second.find(r.id); it != at->second.end())
        for (const Candidate& c : it->second) dropped_ += c.writer != r.owner;
  std::set<int> roster;
  for (const RosterEntry& r : t.roster) roster.insert(r.id);
  roster_events_.Update(k, roster, rows_, "no state within the deadline");
  if (rows_) rows_->Record(k, view_->view(), alive, nullptr);
  recorded_ = k;
  last_record_s_ = now_s;
  states_.erase(states_.begin(), states_.upper_bound(k));
  if (t.done) {
    if (rows_) rows_->Event(k, "finished", -1, "");
    state_ = RunState::kDone;
  }
}

double LockstepStation::Poll(double now_s) {
  while (!ticks_.empty() && (state_ == RunState::kStarting || state_ == RunState::kRunning)) {
    const TickMsg& t = ticks_.front();
    std::vector<UavState> alive;
    const bool view_ok = view_->Prepare(t.frame);
    if (view_ok && Complete(t, &alive)) {
      Record(t, std::move(alive), now_s);
      ticks_.pop_front();
      wait_since_s_ = -1;
      wait_reports_ = 0;
      continue;
    }
    // A late station skips the steps it cannot assemble until one it can.
    if (late_ && state_ == RunState::kStarting && ticks_.size() > 1) {
      ticks_.pop_front();
      continue;
    }
    // Never wait silently, and never for ever.
    if (wait_since_s_ < 0) wait_since_s_ = now_s;
    const double waited = now_s - wait_since_s_;
    const std::string what = !view_ok ? view_->Missing(t.frame) : "a roster member's state";
    if (waited > t_.record_report_s * (wait_reports_ + 1)) {
      ++wait_reports_;
      Log("waiting " + std::to_string(static_cast<int>(waited)) + " s for step " +
          std::to_string(t.step) + ": " + what);
    }
    if (waited > t_.record_timeout_s) {
      if (rows_) rows_->Event(t.step, !view_ok ? "view_incomplete" : "states_incomplete", -1, what);
      state_ = RunState::kFailed;
      failure_ = "step " + std::to_string(t.step) + " could not be completed in " +
                 std::to_string(static_cast<int>(t_.record_timeout_s)) + " s: " + what;
      break;
    }
    SendStatus(now_s, false);
    return std::min(wait_since_s_ + t_.record_report_s * (wait_reports_ + 1),
                    sent_s_ + t_.status_heartbeat_s);
  }
  // The last step recorded: say so at once (the clock waits for it before it goes).
  SendStatus(now_s, state_ == RunState::kDone && sent_.recorded_step != recorded_);
  if (state_ == RunState::kDone || state_ == RunState::kFailed) return kNever;
  // Silence from the clock: before the first tick it may be waiting for slow peers.
  if (first_poll_s_ < 0) first_poll_s_ = now_s;
  const double heard = last_tick_s_ >= 0 ? last_tick_s_ : first_poll_s_;
  const double bound = t_.ClockSilenceSeconds(last_tick_s_ >= 0, s_.team.uavs);
  if (now_s - heard > bound) {
    state_ = RunState::kClockLost;
    failure_ = "heard no fire server for " + std::to_string(static_cast<int>(bound)) + " s";
    if (rows_) rows_->Event(recorded_, "server_lost", -1, "");
    return kNever;
  }
  return std::min(sent_s_ + t_.status_heartbeat_s, heard + bound);
}

void LockstepStation::SendStatus(double now_s, bool force) {
  StationMsg m;
  m.ready = ready_;
  for (const auto& [id, writers] : heard_joins_)
    for (uint64_t w : writers) m.heard.push_back({id, w});
  m.held_batch = view_->HeldBatch();
  m.recorded_step = recorded_;
  auto same = [](const std::vector<RosterEntry>& a, const std::vector<RosterEntry>& b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(),
                                              [](const RosterEntry& x, const RosterEntry& y) {
                                                return x.id == y.id && x.owner == y.owner;
                                              });
  };
  const bool changed = m.ready != sent_.ready || !same(m.heard, sent_.heard) ||
                       m.held_batch != sent_.held_batch ||
                       m.recorded_step >= sent_.recorded_step + kStatusEverySteps;
  if (!force && !changed && sent_s_ >= 0 && now_s - sent_s_ < t_.status_heartbeat_s) return;
  out_->SendStatus(m);
  sent_ = m;
  sent_s_ = now_s;
}

}  // namespace wildfire
