#include "ground_station_app.h"

#include <cmath>
#include <cstdio>
#include <memory>

#include "io/console.h"
#include "protocol/free_running/station.h"
#include "protocol/lockstep/station.h"

namespace wildfire {

void StationOptions::AddTo(FlagSet* f) {
  scenario.AddTo(f);
  dds.AddTo(f);
  mode.AddTo(f);
  timing.AddTo(f);
  live.AddTo(f);
  f->String("out", &out_dir, "DIR", "run directory to write (required)");
  f->Bool("quiet", &quiet, "no progress line or summary table");
}

namespace {

SessionOptions SessionOptionsOf(const Scenario& s, const StationOptions& o) {
  // --quiet silences the progress line and the table, not the log.
  SessionOptions so =
      SessionOptions::Of("ground_station", Role::kStation, o.dds, o.timing.Resolve(), s.team.uavs);
  so.watchdog = true;
  return so;
}

}  // namespace

GroundStationApp::GroundStationApp(const Scenario& s, const StationOptions& o)
    : s_(s),
      o_(o),
      rec_(o.out_dir, s, o.mode.kind),
      live_server_(o.live.port ? std::make_unique<LiveServer>(o.live, &live_state_) : nullptr),
      live_sink_(o.live.port ? std::make_unique<LiveSink>(s, o.mode.kind, &rec_, &live_state_)
                             : nullptr),
      session_(s, SessionOptionsOf(s, o), [this](DdsNode& node) {
        Session<StationRole, StationLink>::Parts p;
        p.link = std::make_unique<StationLink>(node, s_, o_.mode.kind);
        p.view = std::make_unique<ViewAssembler>(GridSpec::FromConfig(s_.field));
        RowSink* rows = live_sink_ ? static_cast<RowSink*>(live_sink_.get()) : &rec_;
        if (o_.mode.free_running())
          p.role = std::make_unique<FreeRunningStation>(s_, o_.mode.speed, rows, p.view.get(),
                                                        p.link.get(), o_.timing.Resolve());
        else
          p.role = std::make_unique<LockstepStation>(s_, rows, p.view.get(), p.link.get(),
                                                     o_.timing.Resolve());
        p.link->Attach(p.role.get(), p.view.get());
        return p;
      }) {}

void GroundStationApp::Stop() {
  session_.Stop();
  {
    std::lock_guard<std::mutex> lock(hold_mu_);
    stopped_ = true;
  }
  hold_cv_.notify_all();
}

void GroundStationApp::Hold() {
  if (!live_server_ || !o_.live.hold) return;
  std::fprintf(stderr,
               "ground_station: the run is over; the live view stays up at %s until Ctrl-C\n",
               live_server_->url().c_str());
  std::unique_lock<std::mutex> lock(hold_mu_);
  hold_cv_.wait(lock, [this] { return stopped_; });
}

void GroundStationApp::Finish(bool completed) {
  StationRole& station = session_.role();
  const StationLink& link = session_.link();
  const double wall = station.recording_s();
  const int step = station.recorded_step();
  nlohmann::ordered_json extra = {
      {"mode", o_.mode.free_running() ? "free-running" : "distributed"},
      {"wall_s", std::round(wall * 1000) / 1000},
      {"steps_per_s", wall > 0 ? std::round(10 * step / wall) / 10 : 0.0},
      {"completed", completed},
      {"dropped_samples",
       {{"fire_server", station.clock_dropped()},
        {"ground_station", station.dropped() + link.drops().count}}}};
  if (link.drops().count)
    std::fprintf(stderr, "ground_station: dropped %llu bad samples (last: %s)\n",
                 static_cast<unsigned long long>(link.drops().count), link.drops().last.c_str());
  if (session_.node().unverified())
    std::fprintf(stderr,
                 "ground_station: ignored %llu states that arrived before their writer was "
                 "discovered\n",
                 static_cast<unsigned long long>(session_.node().unverified()));
  if (o_.mode.free_running()) {
    extra["speed"] = o_.mode.speed;
    extra["overruns"] = station.overruns();
  }
  rec_.Finish(extra);
}

namespace {
const char* EndName(RunState state) {
  switch (state) {
    case RunState::kDone:
      return "done";
    case RunState::kClockLost:
      return "fire server lost";
    case RunState::kFailed:
      return "failed";
    default:
      return "interrupted";
  }
}
}  // namespace

ExitCode GroundStationApp::Run() {
  if (live_server_)
    std::fprintf(stderr, "ground_station: live view at %s\n", live_server_->url().c_str());
  ProgressLine progress(!o_.quiet && s_.output.progress);
  int last_step = -1;
  const RunState state = session_.Run([&](StationRole& station, double) {
    if (station.recorded_step() == last_step) return;
    last_step = station.recorded_step();
    progress.Update(last_step, s_.steps, rec_.last());
  });
  progress.Done();
  if (live_sink_) {
    live_sink_->End(EndName(state));
    std::fprintf(stderr, "ground_station: live view: %llu frames sent over %llu streams\n",
                 static_cast<unsigned long long>(live_state_.frames_sent()),
                 static_cast<unsigned long long>(live_state_.streams()));
  }
  const ExitCode rc = Report(state);
  Hold();
  return rc;
}

ExitCode GroundStationApp::Report(RunState state) {
  StationRole& station = session_.role();
  switch (state) {
    case RunState::kDone:
      Finish(true);
      // The clock hears that the last step is recorded.
      session_.link().Flush(o_.timing.Resolve().final_flush_s);
      if (!o_.quiet) PrintSummaryTable(stdout, rec_.summary(), station.recording_s(), rec_.dir());
      return ExitCode::kOk;
    case RunState::kClockLost:
      std::fprintf(stderr, "ground_station: %s on domain %d\n", station.Why().c_str(),
                   o_.dds.domain);
      Finish(false);
      return ExitCode::kClockLost;
    case RunState::kFailed:
      std::fprintf(stderr, "ground_station: %s\n", station.Why().c_str());
      Finish(false);
      return ExitCode::kIncomplete;
    default:
      rec_.Event(station.recorded_step(), "interrupted", -1, "");
      Finish(false);
      return ExitCode::kInterrupted;
  }
}

}  // namespace wildfire
