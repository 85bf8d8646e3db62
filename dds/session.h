// One DDS process's life, the same for the fire server, the agents and the
// ground station in both modes: participant -> link -> view -> role, made
// anew when the secured discovery watchdog replaces the participant, then the
// loop (drain the link, poll the role, wait for a sample or the role's next
// wake) until the role stops or Stop() is called. Each app is its options,
// what it builds on a participant (Build) and its final report.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "dds/dds_node.h"
#include "dds/discovery_watchdog.h"
#include "dds/links.h"
#include "protocol/roles.h"
#include "protocol/timeouts.h"
#include "protocol/view_assembler.h"

namespace wildfire {

// Seconds on a monotonic clock, for the roles' `now_s`.
inline double NowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Who a session is and how it runs: the same fields for every process.
struct SessionOptions {
  std::string name;         // in every line it prints: "uav_agent 3"
  std::string participant;  // the DDS participant's name: "uav_agent_3"
  Role kind = Role::kClock;
  int uav_id = -1;
  DdsOptions dds;
  ProtocolTimeouts timeouts;
  bool quiet = false;     // the role's log lines are not printed
  bool watchdog = false;  // replace a secured participant whose discovery is stuck
  int team_size = 0;

  // The part every process fills alike; the participant is named after `name`.
  static SessionOptions Of(const std::string& name, Role kind, const DdsOptions& dds,
                           const ProtocolTimeouts& timeouts, int team_size) {
    SessionOptions o;
    o.name = o.participant = name;
    for (char& c : o.participant)
      if (c == ' ') c = '_';
    o.kind = kind;
    o.dds = dds;
    o.timeouts = timeouts;
    o.team_size = team_size;
    return o;
  }
};

template <class RoleT, class LinkT>
class Session {
 public:
  // What a process runs on one participant. `role` sends through `link` and
  // reads `view` (null for the clock); the link was attached to both.
  struct Parts {
    std::unique_ptr<LinkT> link;
    std::unique_ptr<ViewAssembler> view;
    std::unique_ptr<RoleT> role;
  };
  using Build = std::function<Parts(DdsNode& node)>;

  using Options = SessionOptions;

  // Where the time went from the role's start (its first kRunning) on.
  struct Timing {
    double started_s = -1;  // NowSeconds() at the start; -1: it never started
    double drain_s = 0, poll_s = 0, wait_s = 0;
  };

  Session(const Scenario& s, Options o, Build build)
      : s_(s),
        o_(std::move(o)),
        build_(std::move(build)),
        watchdog_(o_.watchdog && o_.dds.secure, o_.timeouts.DiscoverySeconds(o_.team_size)) {
    Connect();
  }
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  ~Session() { Reset(); }

  // Runs the loop until the role stops (its run_state() is no longer
  // kStarting or kRunning) or Stop(); `each(role, now)` after every poll.
  // Returns the role's state (interrupted() says whether Stop() ended it).
  RunState Run(const std::function<void(RoleT&, double)>& each = nullptr) {
    while (!parts_.link->wait().stopped()) {
      const double now = NowSeconds();
      parts_.link->Drain(now);
      const double polled = NowSeconds();
      const double wake = parts_.role->Poll(polled);
      const double after = NowSeconds();
      if (timing_.started_s >= 0) {
        timing_.drain_s += polled - now;
        timing_.poll_s += after - polled;
      } else if (parts_.role->run_state() == RunState::kRunning) {
        timing_.started_s = after;
      }
      for (const auto& line : parts_.role->TakeLog()) Log(line);
      if (each) each(*parts_.role, after);
      const RunState state = parts_.role->run_state();
      if (state != RunState::kStarting && state != RunState::kRunning) return state;
      if (MaybeReplace(after)) continue;
      parts_.link->wait().Wait(std::min(wake - NowSeconds(), o_.timeouts.max_wait_s));
      if (timing_.started_s >= 0) timing_.wait_s += NowSeconds() - after;
    }
    interrupted_ = true;
    return parts_.role->run_state();
  }

  // After the run: keeps feeding the role until `done(role)` or timeout_s (bounded).
  void Settle(const std::function<bool(RoleT&)>& done, double timeout_s) {
    const double until = NowSeconds() + timeout_s;
    while (!done(*parts_.role) && NowSeconds() < until &&
           parts_.link->wait().Wait(o_.timeouts.settle_poll_s))
      parts_.link->Drain(NowSeconds());
  }

  // Safe from another thread (the signal thread), also while the participant is replaced.
  void Stop() {
    stop_requested_ = true;
    std::lock_guard<std::mutex> lock(mutex_);
    if (parts_.link) parts_.link->wait().Stop();
  }
  bool interrupted() const { return interrupted_; }

  // The current parts: valid until the next Run() or Settle() (a replace makes them anew).
  RoleT& role() { return *parts_.role; }
  LinkT& link() { return *parts_.link; }
  DdsNode& node() { return *node_; }
  const Timing& timing() const { return timing_; }

  void Log(const std::string& line) const {
    if (!o_.quiet) std::fprintf(stderr, "%s: %s\n", o_.name.c_str(), line.c_str());
  }

 private:
  void Reset() {
    parts_.role.reset();  // it sends through the link and reads the view
    parts_.link.reset();  // before the node it refers to
    parts_.view.reset();
    node_.reset();
  }
  void Connect() {
    std::lock_guard<std::mutex> lock(mutex_);
    Reset();
    node_ = std::make_unique<DdsNode>(o_.dds, o_.kind, o_.participant, s_, o_.uav_id);
    parts_ = build_(*node_);
    if (stop_requested_) parts_.link->wait().Stop();
    watchdog_.Connected(NowSeconds());
  }
  // While starting, secured: a participant whose discovery is stuck is
  // replaced (DiscoveryWatchdog). Returns whether it was.
  bool MaybeReplace(double now) {
    std::string why;
    if (!watchdog_.Stuck(
            now, parts_.role->run_state() == RunState::kStarting, parts_.role->LeftOutSince(),
            [&](std::string* m) { return parts_.link->Discovered(m); }, &why))
      return false;
    std::fprintf(stderr, "%s: %s; a new participant (%d of at most %d)\n", o_.name.c_str(),
                 why.c_str(), watchdog_.participants() + 1, DiscoveryWatchdog::kMaxParticipants);
    Connect();
    return true;
  }

  Scenario s_;
  Options o_;
  Build build_;
  DiscoveryWatchdog watchdog_;
  std::mutex mutex_;  // guards parts_.link against Stop() while the parts are replaced
  std::atomic<bool> stop_requested_{false};
  bool interrupted_ = false;
  std::unique_ptr<DdsNode> node_;
  Parts parts_;
  Timing timing_;
};

}  // namespace wildfire
