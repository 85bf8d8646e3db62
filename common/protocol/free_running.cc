#include "protocol/free_running.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "control/controller.h"
#include "control/initial_team.h"
#include "protocol/frame_publisher.h"

namespace wildfire {

namespace {
int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}
}  // namespace

// --- the fire -------------------------------------------------------------

FreeRunningFire::FreeRunningFire(const Scenario& s, std::vector<double> ros_grid,
                                 const ProtocolTimeouts& t, double speed, ClockOutbox* out)
    : s_(s), t_(t), period_s_(s.dt_s / speed), out_(out), fire_(s, std::move(ros_grid)) {}

std::vector<std::string> FreeRunningFire::TakeLog() {
  std::vector<std::string> out;
  out.swap(log_);
  return out;
}

void FreeRunningFire::OnState(const StateMsg& m, const Sender& from, double) {
  if (m.join && m.state.id >= 0 && m.state.id < s_.team.uavs) joins_[m.state.id] = from;
}

void FreeRunningFire::OnStation(const StationMsg& m, const Sender& from, double) {
  stations_[from.writer] = {from.participant, m};
}

void FreeRunningFire::OnMatched(ClockEndpoint endpoint, uint64_t participant, bool matched) {
  auto& set = matched_[endpoint];
  if (matched) {
    set.insert(participant);
  } else if (auto it = set.find(participant); it != set.end()) {
    set.erase(it);
  }
}

double FreeRunningFire::Poll(double now_s) {
  if (phase_ == Phase::kStarting) {
    if (first_poll_s_ < 0) first_poll_s_ = now_s;
    auto matched = [&](ClockEndpoint e, uint64_t p) { return matched_[e].count(p) > 0; };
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
    if (!missing.empty() && !timed_out) return now_s + 0.05;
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

void FreeRunningFire::Start(double now_s) {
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

void FreeRunningFire::PublishBatch() { frame_ = frames_.Publish(fire_, out_); }

// --- an agent --------------------------------------------------------------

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
      link_(s.seed, s.comm) {
  self_.id = id;
}

void FreeRunningAgent::OnTick(const TickMsg& tick, double now_s) {
  last_tick_s_ = now_s;
  if (tick.frame.epoch > frame_.epoch ||
      (tick.frame.epoch == frame_.epoch && tick.frame.revision > frame_.revision))
    frame_ = tick.frame;
  done_ = done_ || tick.done;
  if (status_ == Status::kJoining && !tick.done) {
    status_ = Status::kFlying;
    self_ = InitialTeam(s_).at(id_);
    self_.step = tick.step;
    next_step_s_ = now_s;
  }
}

void FreeRunningAgent::OnPeerState(const StateMsg& m, double age_s, double now_s) {
  const int sender = m.state.id;
  if (m.join || sender == id_ || status_ != Status::kFlying) return;
  ++received_;
  // The radio: in range of where this UAV is now, and not lost by the seeded model.
  if ((m.state.p - self_.p).norm() > s_.comm.range_m) return;
  if (link_.Lost(id_, sender, m.state.step)) {
    ++self_.msgs_dropped;
    return;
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
    if (age <= s_.comm.max_age_s) nbrs.push_back({sender, h.state.p});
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
  out_->SendState(out);
  self_.msgs_dropped = 0;  // losses of the next period
  ++steps_;
}

double FreeRunningAgent::Poll(double now_s) {
  if (first_poll_s_ < 0) first_poll_s_ = now_s;
  if (status_ == Status::kJoining) {
    if (now_s >= next_join_s_) {
      StateMsg join;
      join.state.id = id_;
      join.join = true;
      out_->SendState(join);
      next_join_s_ = now_s + t_.join_repeat_s;
    }
    if (now_s - first_poll_s_ > t_.StartupSeconds(s_.team.uavs) + t_.clock_silence_s)
      status_ = Status::kClockLost;
    return next_join_s_;
  }
  if (status_ != Status::kFlying) return now_s + 1.0;
  if (now_s >= next_step_s_ && !done_) {
    // A loop that starts more than a period late missed its period: counted,
    // and the schedule starts again from now rather than catching up in a burst.
    if (now_s - next_step_s_ > period_s_) {
      ++overruns_;
      next_step_s_ = now_s;
    }
    Step(now_s);
    next_step_s_ += period_s_;
  }
  if (done_) status_ = Status::kDone;
  if (now_s - last_tick_s_ > t_.clock_silence_s) status_ = Status::kClockLost;
  return next_step_s_;
}

// --- the station -----------------------------------------------------------

FreeRunningStation::FreeRunningStation(const Scenario& s, double speed, RunRecorder* rec,
                                       ViewAssembler* view, StationOutbox* out)
    : s_(s),
      speed_(speed),
      period_s_(s.dt_s / speed),
      alive_s_(std::max(s.comm.max_age_s / speed, 5 * s.dt_s / speed)),
      rec_(rec),
      view_(view),
      out_(out) {}

long FreeRunningStation::overruns() const {
  long n = 0;
  for (const auto& [id, a] : agents_) n += a.last.overruns;
  return n;
}

void FreeRunningStation::OnTick(const TickMsg& tick, double now_s) {
  if (tick.step <= last_tick_) return;
  last_tick_ = tick.step;
  frame_ = tick.frame;
  done_ = done_ || tick.done;
  clock_dropped_ = tick.dropped_samples;
  if (status_ == Status::kWaiting) {
    status_ = Status::kRecording;
    first_step_ = tick.step;
    start_s_ = now_s;
    first_s_ = now_s;
    if (rec_)
      rec_->Event(tick.step, "start", -1,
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
  // What the sender sent while each other agent was in range.
  for (const auto& [other, a] : agents_)
    if (other != id && now_s - a.heard_s <= alive_s_ &&
        (a.last.state.p - m.state.p).norm() <= s_.comm.range_m)
      ++sent_in_range_[{other, id}];
  Agent& a = agents_[id];
  a.last = m;
  a.heard_s = now_s;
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
    alive.push_back(u);
    team.insert(id);
    ids.push_back(id);
  }
  roster_events_.Update(step, team, rec_, "no state heard within max(comm.max_age_s, 5 steps)");
  // The links that delivered a state within comm.max_age_s, as their receivers report them.
  FreeRunningColumns x;
  std::vector<int> parent(ids.size());
  std::iota(parent.begin(), parent.end(), 0);
  double age_sum = 0;
  int ages = 0;
  for (size_t i = 0; i < ids.size(); ++i)
    for (const LinkStat& l : agents_[ids[i]].last.links) {
      if (l.age_s < 0 || l.age_s > s_.comm.max_age_s) continue;
      age_sum += l.age_s;
      ++ages;
      x.neighbor_age_max_s = std::max(x.neighbor_age_max_s, l.age_s);
      auto j = std::find(ids.begin(), ids.end(), l.sender);
      if (j != ids.end())
        parent[Find(parent, static_cast<int>(i))] = Find(parent, static_cast<int>(j - ids.begin()));
    }
  for (size_t i = 0; i < ids.size(); ++i)
    x.heard_components += Find(parent, static_cast<int>(i)) == static_cast<int>(i);
  x.neighbor_age_mean_s = ages ? age_sum / ages : 0.0;
  x.overruns = overruns();
  if (rec_) rec_->Record(step, view_->view(), alive, &x);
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
  if (rec_) {
    rec_->WriteLinks(rows);
    rec_->Event(recorded_, "finished", -1, "");
  }
  status_ = Status::kDone;
}

void FreeRunningStation::SendStatus(double now_s) {
  StationMsg m;
  m.ready = ready_;
  for (const auto& [id, writers] : joins_)
    for (uint64_t w : writers) m.heard.push_back({id, w});
  m.recorded_step = recorded_;
  const bool changed = m.ready != sent_.ready || m.heard.size() != sent_.heard.size();
  if (!changed && status_s_ >= 0 && now_s - status_s_ < 1.0) return;
  out_->SendStatus(m);
  sent_ = m;
  status_s_ = now_s;
}

double FreeRunningStation::Poll(double now_s) {
  SendStatus(now_s);
  if (status_ != Status::kRecording) return now_s + (status_ == Status::kDone ? 1.0 : 0.1);
  // Rows are due one period apart on this clock; at the end, every row up to the last step.
  int due = first_step_ + static_cast<int>(std::floor((now_s - start_s_) / period_s_));
  if (done_) due = s_.steps;
  due = std::min(due, s_.steps);
  while (recorded_ < due) Record(recorded_ < first_step_ ? first_step_ : recorded_ + 1, now_s);
  if (done_ && recorded_ >= s_.steps) {
    Finish();
    return now_s + 1.0;
  }
  return std::min(status_s_ + 1.0, start_s_ + (recorded_ + 1 - first_step_) * period_s_);
}

}  // namespace wildfire
