#include "fire_server_app.h"

#include <cstdio>
#include <memory>

#include "io/fire_inputs.h"
#include "protocol/free_running/clock.h"
#include "protocol/lockstep/clock.h"

namespace wildfire {

void FireServerOptions::AddTo(FlagSet* f) {
  scenario.AddTo(f);
  dds.AddTo(f);
  mode.AddTo(f);
  timing.AddTo(f);
  f->Double("pace", &pace, 0, 1e6, "X",
            "lockstep: at most X simulated seconds a wall second (default 0: as fast as the team "
            "answers); the results are the same");
  f->Bool("quiet", &quiet, "print only failures");
}

namespace {

std::string Seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f s", s);
  return buf;
}

SessionOptions SessionOptionsOf(const Scenario& s, const FireServerOptions& o) {
  SessionOptions so =
      SessionOptions::Of("fire_server", Role::kClock, o.dds, o.timing.Resolve(), s.team.uavs);
  so.quiet = o.quiet;
  return so;
}

}  // namespace

FireServerApp::FireServerApp(const Scenario& s, const FireServerOptions& o)
    : s_(s), o_(o), session_(s, SessionOptionsOf(s, o), [s, o](DdsNode& node) {
        Session<ClockRole, ClockLink>::Parts p;
        p.link = std::make_unique<ClockLink>(node, s, o.mode.kind);
        if (o.mode.free_running())
          p.role = std::make_unique<FreeRunningClock>(s, LoadRosGrid(s), o.timing.Resolve(),
                                                      o.mode.speed, p.link.get());
        else {
          auto clock =
              std::make_unique<LockstepClock>(s, LoadRosGrid(s), o.timing.Resolve(), p.link.get());
          clock->SetPace(o.pace);
          p.role = std::move(clock);
        }
        p.link->Attach(p.role.get());
        return p;
      }) {}

ExitCode FireServerApp::Run() {
  session_.Log((o_.dds.SimpleDiscovery() ? std::string("simple discovery (SPDP/SEDP)")
                                         : "discovery on " + o_.dds.discovery.server + ":" +
                                               std::to_string(o_.dds.DiscoveryPort())) +
               ", domain " + std::to_string(o_.dds.domain) + "; waiting for " +
               std::to_string(s_.team.uavs) + " agents and the ground station" +
               (o_.mode.free_running() ? " (free-running)" : ""));
  const RunState state = session_.Run();
  ClockRole& clock = session_.role();
  // Where the time went once the run had started: taking samples, the clock's
  // own work (the fire, frames, the radio medium, sending), and waiting.
  const auto& t = session_.timing();
  if (t.started_s >= 0 && clock.step() > 0)
    session_.Log("time: " + std::to_string(clock.step()) + " steps in " +
                 Seconds(NowSeconds() - t.started_s) + ": " + Seconds(t.poll_s) +
                 " fire, frames, radio and sending, " + Seconds(t.drain_s) + " taking samples, " +
                 Seconds(t.wait_s) + " waiting");
  if (state == RunState::kFailed) {
    std::fprintf(stderr, "fire_server: %s\n", clock.Why().c_str());
    return ExitCode::kFailure;
  }
  if (state != RunState::kDone) return ExitCode::kInterrupted;
  // The ground station may still need a repair of the last tick or tiles: stay
  // until it has recorded the last step (bounded), then until every reader acked.
  const ProtocolTimeouts timeouts = o_.timing.Resolve();
  session_.Settle([](ClockRole& c) { return c.StationsDone(); }, timeouts.station_timeout_s);
  session_.link().Flush(timeouts.flush_s);
  if (clock.dropped())
    session_.Log("dropped " + std::to_string(clock.dropped()) +
                 " bad samples (last: " + clock.last_drop() + ")");
  return ExitCode::kOk;
}

}  // namespace wildfire
