#include "ground_station_app.h"

#include <cmath>
#include <cstdio>

#include "io/console.h"
#include "process_main.h"

namespace wildfire {

void StationOptions::AddTo(FlagSet* f) {
  scenario.AddTo(f);
  dds.AddTo(f);
  mode.AddTo(f);
  f->String("out", &out_dir, "DIR", "run directory to write (required)");
  f->Bool("quiet", &quiet, "no progress line or summary table");
}

namespace {
// What the two stations say alike.
bool Done(const Station& s) { return s.status() == Station::Status::kDone; }
bool Done(const FreeRunningStation& s) { return s.status() == FreeRunningStation::Status::kDone; }
bool Failed(const Station& s) { return s.status() == Station::Status::kFailed; }
bool Failed(const FreeRunningStation&) { return false; }
std::string Failure(const Station& s) { return s.failure(); }
std::string Failure(const FreeRunningStation&) { return ""; }
std::vector<std::string> Log(Station& s) { return s.TakeLog(); }
std::vector<std::string> Log(FreeRunningStation&) { return {}; }
uint64_t OwnDropped(const Station& s) { return s.dropped(); }
uint64_t OwnDropped(const FreeRunningStation&) { return 0; }
long Overruns(const Station&) { return -1; }
long Overruns(const FreeRunningStation& s) { return s.overruns(); }
}  // namespace

GroundStationApp::GroundStationApp(const Scenario& s, const StationOptions& o)
    : s_(s), o_(o), rec_(o.out_dir, s, o.mode.realtime), watchdog_(o.dds.secure, s.team.uavs) {
  Connect();
}

void GroundStationApp::Connect() {
  std::lock_guard<std::mutex> lock(connection_mutex_);
  lockstep_.reset();
  free_.reset();
  link_.reset();  // before the node it refers to
  node_.reset();
  node_ = std::make_unique<DdsNode>(o_.dds, Role::kStation, "ground_station", s_);
  link_ = std::make_unique<StationLink>(*node_, s_, o_.mode.realtime);
  view_ = std::make_unique<ViewAssembler>(GridSpec::FromConfig(s_.field));
  if (o_.mode.realtime)
    free_ =
        std::make_unique<FreeRunningStation>(s_, o_.mode.speed, &rec_, view_.get(), link_.get());
  else
    lockstep_ = std::make_unique<Station>(s_, &rec_, view_.get(), link_.get(), ProtocolTimeouts{});
  if (stop_requested_) link_->wait().Stop();
  watchdog_.Connected(NowSeconds());
}

void GroundStationApp::Stop() {
  stop_requested_ = true;
  std::lock_guard<std::mutex> lock(connection_mutex_);
  if (link_) link_->wait().Stop();
}

void GroundStationApp::Finish(bool completed, double wall, int step, uint64_t clock_dropped,
                              uint64_t own_dropped, long overruns) {
  nlohmann::ordered_json extra = {
      {"mode", o_.mode.realtime ? "free-running" : "distributed"},
      {"wall_s", std::round(wall * 1000) / 1000},
      {"steps_per_s", wall > 0 ? std::round(10 * step / wall) / 10 : 0.0},
      {"completed", completed},
      {"dropped_samples",
       {{"fire_server", clock_dropped}, {"ground_station", own_dropped + link_->drops().count}}}};
  if (link_->drops().count)
    std::fprintf(stderr, "ground_station: dropped %llu bad samples (last: %s)\n",
                 static_cast<unsigned long long>(link_->drops().count),
                 link_->drops().last.c_str());
  if (node_->unverified())
    std::fprintf(stderr,
                 "ground_station: ignored %llu states that arrived before their writer was "
                 "discovered\n",
                 static_cast<unsigned long long>(node_->unverified()));
  if (o_.mode.realtime) {
    extra["speed"] = o_.mode.speed;
    extra["overruns"] = overruns;
  }
  rec_.Finish(extra);
}

ExitCode GroundStationApp::Run() { return lockstep_ ? RunWith(lockstep_) : RunWith(free_); }

template <class S>
ExitCode GroundStationApp::RunWith(std::unique_ptr<S>& current) {
  ProgressLine progress(!o_.quiet && s_.output.progress);
  const ProtocolTimeouts t;
  const double started = NowSeconds();
  double last_heard = started;
  int last_step = -1;
  auto finish = [&](bool completed) {
    S& station = *current;
    Finish(completed, station.recording_s(), station.recorded_step(), station.clock_dropped(),
           OwnDropped(station), Overruns(station));
  };
  while (!link_->wait().stopped()) {
    S& station = *current;
    const double now = NowSeconds();
    link_->Drain(&station, view_.get(), now);
    const double wake = station.Poll(now);
    for (const auto& line : Log(station))
      std::fprintf(stderr, "ground_station: %s\n", line.c_str());
    if (station.recorded_step() != last_step) {
      last_step = station.recorded_step();
      last_heard = now;
      progress.Update(last_step, s_.steps, rec_.last());
    }
    if (Done(station) || Failed(station)) break;
    // Silence: before the first step the clock may be waiting for slow peers.
    const double bound =
        last_step < 0 ? t.StartupSeconds(s_.team.uavs) + t.clock_silence_s : t.clock_silence_s;
    if (now - last_heard > bound) {
      progress.Done();
      std::fprintf(stderr, "ground_station: heard no fire server on domain %d for %.0f s\n",
                   o_.dds.domain, bound);
      rec_.Event(last_step, "server_lost", -1, "");
      finish(false);
      return ExitCode::kClockLost;
    }
    std::string missing;
    if (watchdog_.Stuck(
            now, last_step < 0, [&](std::string* m) { return link_->Discovered(m); }, &missing)) {
      std::fprintf(stderr,
                   "ground_station: secured discovery incomplete after %.0f s (%s); a new "
                   "participant (%d of at most %d)\n",
                   watchdog_.age_s(now), missing.c_str(), watchdog_.participants() + 1,
                   DiscoveryWatchdog::kMaxParticipants);
      Connect();
      continue;
    }
    link_->wait().Wait(std::min(wake - NowSeconds(), 0.5));
  }
  S& station = *current;
  progress.Done();
  if (Done(station)) {
    finish(true);
    link_->Flush(2.0);  // the clock hears that the last step is recorded
    if (!o_.quiet) PrintSummaryTable(stdout, rec_.summary(), station.recording_s(), rec_.dir());
    return ExitCode::kOk;
  }
  if (Failed(station)) {
    std::fprintf(stderr, "ground_station: %s\n", Failure(station).c_str());
    finish(false);
    return ExitCode::kIncomplete;
  }
  rec_.Event(last_step, "interrupted", -1, "");
  finish(false);
  return ExitCode::kInterrupted;
}

}  // namespace wildfire
