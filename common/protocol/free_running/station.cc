#include "protocol/free_running/station.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "control/initial_team.h"

namespace wildfire {

namespace {
int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}
}  // namespace

FreeRunningStation::FreeRunningStation(const Scenario& s, double speed, RowSink* rows,
                                       ViewAssembler* view, StationOutbox* out,
                                       const ProtocolTimeouts& t)
    : s_(s),
      speed_(speed),
      period_s_(s.dt_s / speed),
      alive_s_(std::max(s.comm.max_age_s / speed, 5 * s.dt_s / speed)),
      rows_(rows),
      view_(view),
      out_(out),
      t_(t) {}

long FreeRunningStation::overruns() const {
  long n = 0;
  for (const auto& [id, a] : agents_) n += a.last.overruns;
  return n;
}

void FreeRunningStation::OnTick(const TickMsg& tick, double now_s) {
  last_tick_s_ = now_s;
  if (tick.step <= last_tick_) return;
  last_tick_ = tick.step;
  frame_ = tick.frame;
  done_ = done_ || tick.done;
  clock_dropped_ = tick.dropped_samples;
  if (state_ == RunState::kStarting) {
    state_ = RunState::kRunning;
    first_step_ = tick.step;
    start_s_ = now_s;
    first_s_ = now_s;
    if (rows_)
      rows_->Event(tick.step, "start", -1,
                   "seed " + std::to_string(s_.seed) + "; free-running at " +
                       std::to_string(speed_) + " simulated s per s");
  }
}

void FreeRunningStation::OnState(const StateMsg& m, const Sender& from, double now_s) {
  const int id = m.state.id;
  if (id < 0 || id >= s_.team.uavs || m.waiting_view) return;  // waiting_view: lockstep only
  if (m.join) {
    auto& w = joins_[id];
    if (w.size() < 4) w.insert(from.writer);
    return;
  }
  // What the sender sent its peers (its beacon steps) while each other agent was in range.
  const bool beacon = IsBeaconStep(s_, m.state.step, id);
  for (const auto& [other, a] : agents_)
    if (beacon && other != id && now_s - a.heard_s <= alive_s_ &&
        (a.last.state.p - m.state.p).norm() <= HearingRangeM(s_))
      ++sent_in_range_[{other, id}];
  Agent& a = agents_[id];
  a.last = m;
  a.heard_s = now_s;
}

void FreeRunningStation::CountMessages(int id, UavState* u) {
  // Cumulative: what the receiver says it heard within range from each sender,
  // and what the senders sent while this station saw the pair within range.
  long heard = 0, sent = 0;
  for (const LinkStat& l : agents_[id].last.links) heard += l.heard;
  for (auto it = sent_in_range_.lower_bound({id, -1});
       it != sent_in_range_.end() && it->first.first == id; ++it)
    sent += it->second;
  Counted& c = counted_[id];
  if (heard < c.heard) c = Counted{0, sent, 0};  // a restarted agent counts from 0 again
  u->msgs_delivered = static_cast<int>(heard - c.heard);
  // The two counts move at their own times (a state is counted as sent when the
  // station hears it, as heard when the receiver next reports): a row reports
  // only what the run's deficit has grown by, so jitter between them never adds up.
  const long deficit = std::max(0L, sent - c.sent_base - heard);
  u->msgs_dropped = static_cast<int>(std::max(0L, deficit - c.dropped));
  c.dropped += u->msgs_dropped;
  c.heard = heard;
}

void FreeRunningStation::Record(int step, double now_s) {
  view_->PrepareIfComplete(frame_);
  std::vector<UavState> alive;
  std::set<int> team;
  std::vector<int> ids;
  for (auto& [id, a] : agents_) {
    if (now_s - a.heard_s > alive_s_) continue;
    UavState u = a.last.state;
    u.step = step;  // the row's step: each agent counts its own
    CountMessages(id, &u);
    alive.push_back(u);
    team.insert(id);
    ids.push_back(id);
  }
  roster_events_.Update(step, team, rows_, "no state heard within max(comm.max_age_s, 5 steps)");
  // The links that delivered a state within comm.max_age_s, as their receivers report them.
  FreeRunningColumns x;
  std::vector<HeardRow> heard;
  std::vector<int> parent(ids.size());
  std::iota(parent.begin(), parent.end(), 0);
  double age_sum = 0;
  int ages = 0;
  for (size_t i = 0; i < ids.size(); ++i)
    for (const LinkStat& l : agents_[ids[i]].last.links) {
      if (l.age_s < 0 || l.age_s > s_.comm.max_age_s) continue;
      age_sum += l.age_s;
      ++ages;
      heard.push_back({ids[i], l.sender, l.age_s});
      x.neighbor_age_max_s = std::max(x.neighbor_age_max_s, l.age_s);
      auto j = std::find(ids.begin(), ids.end(), l.sender);
      if (j != ids.end())
        parent[Find(parent, static_cast<int>(i))] = Find(parent, static_cast<int>(j - ids.begin()));
    }
  for (size_t i = 0; i < ids.size(); ++i)
    x.heard_components += Find(parent, static_cast<int>(i)) == static_cast<int>(i);
  x.neighbor_age_mean_s = ages ? age_sum / ages : 0.0;
  x.overruns = overruns();
  if (rows_) {
    rows_->Record(step, view_->view(), alive, &x);
    rows_->WriteHeard(step, heard);
  }
  recorded_ = step;
  last_s_ = now_s;
}

void FreeRunningStation::Finish() {
  std::vector<LinkRow> rows;
  std::set<std::pair<int, int>> pairs;
  for (const auto& [pair, n] : sent_in_range_) pairs.insert(pair);
  for (const auto& [id, a] : agents_)
    for (const LinkStat& l : a.last.links) pairs.insert({id, l.sender});
  for (const auto& [receiver, sender] : pairs) {
    LinkRow r;
    r.receiver = receiver;
    r.sender = sender;
    auto s = sent_in_range_.find({receiver, sender});
    r.sent_in_range = s == sent_in_range_.end() ? 0 : s->second;
    auto a = agents_.find(receiver);
    if (a != agents_.end())
      for (const LinkStat& l : a->second.last.links)
        if (l.sender == sender) {
          r.heard = l.heard;
          r.mean_age_s = l.heard ? l.latency_sum_s / l.heard : 0.0;
        }
    rows.push_back(r);
  }
  if (rows_) {
    rows_->WriteLinks(rows);
    rows_->Event(recorded_, "finished", -1, "");
  }
  state_ = RunState::kDone;
}

void FreeRunningStation::SendStatus(double now_s) {
  StationMsg m;
  m.ready = ready_;
  for (const auto& [id, writers] : joins_)
    for (uint64_t w : writers) m.heard.push_back({id, w});
  m.recorded_step = recorded_;
  const bool changed = m.ready != sent_.ready || m.heard.size() != sent_.heard.size();
  if (!changed && status_s_ >= 0 && now_s - status_s_ < t_.status_heartbeat_s) return;
  out_->SendStatus(m);
  sent_ = m;
  status_s_ = now_s;
}

double FreeRunningStation::Poll(double now_s) {
  if (state_ == RunState::kDone || state_ == RunState::kClockLost) return kNever;
  SendStatus(now_s);
  // Silence from the clock: before the first tick it may be waiting for slow peers.
  if (first_poll_s_ < 0) first_poll_s_ = now_s;
  const double heard = last_tick_s_ >= 0 ? last_tick_s_ : first_poll_s_;
  const double bound = t_.ClockSilenceSeconds(last_tick_s_ >= 0, s_.team.uavs);
  if (now_s - heard > bound) {
    state_ = RunState::kClockLost;
    if (rows_) rows_->Event(recorded_, "server_lost", -1, "");
    return kNever;
  }
  if (state_ != RunState::kRunning) return std::min(now_s + 0.1, heard + bound);
  // Rows are due one period apart on this clock; at the end, every row up to the last step.
  int due = first_step_ + static_cast<int>(std::floor((now_s - start_s_) / period_s_));
  if (done_) due = s_.steps;
  due = std::min(due, s_.steps);
  while (recorded_ < due) Record(recorded_ < first_step_ ? first_step_ : recorded_ + 1, now_s);
  if (done_ && recorded_ >= s_.steps) {
    Finish();
    return kNever;
  }
  return std::min({status_s_ + t_.status_heartbeat_s,
                   start_s_ + (recorded_ + 1 - first_step_) * period_s_, heard + bound});
}

std::string FreeRunningStation::Why() const {
  if (state_ != RunState::kClockLost) return "";
  return "heard no fire server for " +
         std::to_string(static_cast<int>(t_.ClockSilenceSeconds(last_tick_s_ >= 0, s_.team.uavs))) +
         " s";
}

}  // namespace wildfire
