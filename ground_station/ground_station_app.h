// The ground station: the LockstepStation (lockstep) or the FreeRunningStation
// (--realtime) in a Session over DDS. It hears every tick, tile and state and
// writes the same run directory as wildfire_sim, through the same RunRecorder.
#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>

#include "config/flags.h"
#include "config/mode_flags.h"
#include "dds/dds_node.h"
#include "dds/links.h"
#include "dds/session.h"
#include "io/run_recorder.h"
#include "live_view.h"
#include "protocol/timing_flags.h"
#include "util/exit_code.h"

namespace wildfire {

struct StationOptions {
  ScenarioFlags scenario;
  DdsOptions dds;
  ModeFlags mode;
  TimingFlags timing;
  LiveFlags live;
  std::string out_dir;
  bool quiet = false;
  void AddTo(FlagSet* flags);
};

class GroundStationApp {
 public:
  GroundStationApp(const Scenario& s, const StationOptions& o);
  ExitCode Run();
  // Safe from another thread (the signal thread), also while reconnecting;
  // with --live-hold, also ends the hold after the run.
  void Stop();

 private:
  // Writes summary.json: `completed` whether every step was recorded.
  void Finish(bool completed);
  // Writes what the run ended with and says why; the exit status.
  ExitCode Report(RunState state);
  // --live-hold: the page stays up until Stop().
  void Hold();

  Scenario s_;
  StationOptions o_;
  RunRecorder rec_;
  // The live view (--live): bound before anything of DDS starts, so a port in
  // use stops the station at once.
  LiveState live_state_;
  std::unique_ptr<LiveServer> live_server_;
  std::unique_ptr<LiveSink> live_sink_;
  std::mutex hold_mu_;
  std::condition_variable hold_cv_;
  bool stopped_ = false;
  Session<StationRole, StationLink> session_;
};

}  // namespace wildfire
