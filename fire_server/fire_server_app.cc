#include "fire_server_app.h"

#include <cstdio>

#include "io/fire_inputs.h"
#include "process_main.h"

namespace wildfire {

void FireServerOptions::AddTo(FlagSet* f) {
  scenario.AddTo(f);
  dds.AddTo(f);
  mode.AddTo(f);
  f->Double("deadline-ms", &deadline_ms, 1, 1e7, "MS",
            "lockstep: drop a member that has not answered a step after this long (default 1000)");
  f->Double("startup-s", &startup_s, 0, 1e5, "S",
            "wait this long for every process before step 0 (default 30 + 0.3 per agent)");
  f->Bool("quiet", &quiet, "print only failures");
}

namespace {
ProtocolTimeouts TimeoutsOf(const FireServerOptions& o) {
  ProtocolTimeouts t = o.timeouts;
  t.deadline_s = o.deadline_ms / 1000.0;
  t.startup_s = o.startup_s;
  return t;
}

std::string Seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f s", s);
  return buf;
}

bool Finished(const WorldClock& c) { return c.phase() == WorldClock::Phase::kFinished; }
bool Finished(const FreeRunningFire& c) { return c.phase() == FreeRunningFire::Phase::kFinished; }
bool Failed(const WorldClock& c) { return c.phase() == WorldClock::Phase::kFailed; }
bool Failed(const FreeRunningFire& c) { return c.phase() == FreeRunningFire::Phase::kFailed; }
bool Running(const WorldClock& c) { return c.phase() == WorldClock::Phase::kRunning; }
bool Running(const FreeRunningFire& c) { return c.phase() == FreeRunningFire::Phase::kRunning; }
bool StationsDone(const WorldClock& c) { return c.StationsDone(); }
bool StationsDone(const FreeRunningFire&) { return true; }  // it waits for nobody
}  // namespace

FireServerApp::FireServerApp(const Scenario& s, const FireServerOptions& o)
    : s_(s), o_(o), node_(o.dds, Role::kClock, "fire_server", s), link_(node_, s, o.mode.realtime) {
  if (o.mode.realtime)
    free_ =
        std::make_unique<FreeRunningFire>(s, LoadRosGrid(s), TimeoutsOf(o), o.mode.speed, &link_);
  else
    lockstep_ = std::make_unique<WorldClock>(s, LoadRosGrid(s), TimeoutsOf(o), &link_);
}

void FireServerApp::Log(const std::string& line) const {
  if (!o_.quiet) std::fprintf(stderr, "fire_server: %s\n", line.c_str());
}

ExitCode FireServerApp::Run() {
  Log("discovery on " + o_.dds.discovery + ":" + std::to_string(o_.dds.DiscoveryPort()) +
      ", domain " + std::to_string(o_.dds.domain) + "; waiting for " +
      std::to_string(s_.team.uavs) + " agents and the ground station" +
      (o_.mode.realtime ? " (free-running)" : ""));
  return lockstep_ ? RunWith(*lockstep_) : RunWith(*free_);
}

template <class Clock>
ExitCode FireServerApp::RunWith(Clock& clock) {
  // Where the time goes once the run has started: taking samples, the clock's
  // own work (the fire, frames, the radio medium, sending), and waiting.
  double t_drain = 0, t_poll = 0, t_wait = 0, started = -1;
  while (!link_.wait().stopped()) {
    const double now = NowSeconds();
    link_.Drain(&clock, now);
    const double polled = NowSeconds();
    const double wake = clock.Poll(polled);
    const double waited = NowSeconds();
    if (started >= 0) {
      t_drain += polled - now;
      t_poll += waited - polled;
    } else if (Running(clock)) {
      started = waited;
    }
    for (const auto& line : clock.TakeLog()) Log(line);
    if (Finished(clock) || Failed(clock)) break;
    link_.wait().Wait(std::min(wake - NowSeconds(), 0.5));
    if (started >= 0) t_wait += NowSeconds() - waited;
  }
  if (started >= 0 && clock.step() > 0)
    Log("time: " + std::to_string(clock.step()) + " steps in " + Seconds(NowSeconds() - started) +
        ": " + Seconds(t_poll) + " fire, frames, radio and sending, " + Seconds(t_drain) +
        " taking samples, " + Seconds(t_wait) + " waiting");
  if (Failed(clock)) {
    std::fprintf(stderr, "fire_server: %s\n", clock.failure().c_str());
    return ExitCode::kFailure;
  }
  if (!Finished(clock)) return ExitCode::kInterrupted;
  // The ground station may still need a repair of the last tick or tiles: stay
  // until it has recorded the last step (bounded), then until every reader acked.
  const double until = NowSeconds() + o_.timeouts.station_timeout_s;
  while (!StationsDone(clock) && NowSeconds() < until && link_.wait().Wait(0.1))
    link_.Drain(&clock, NowSeconds());
  link_.Flush(5.0);
  if (clock.dropped())
    Log("dropped " + std::to_string(clock.dropped()) + " bad samples (last: " + clock.last_drop() +
        ")");
  return ExitCode::kOk;
}

}  // namespace wildfire
