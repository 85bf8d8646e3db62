// The ground station: the LockstepStation (lockstep) or the FreeRunningStation
// (--realtime) in a Session over DDS. It hears every tick, tile and state and
// writes the same run directory as wildfire_sim, through the same RunRecorder.
#pragma once

#include <string>

#include "config/flags.h"
#include "config/mode_flags.h"
#include "config/timing_flags.h"
#include "dds/dds_node.h"
#include "dds/links.h"
#include "dds/session.h"
#include "io/run_recorder.h"
#include "util/exit_code.h"

namespace wildfire {

struct StationOptions {
  ScenarioFlags scenario;
  DdsOptions dds;
  ModeFlags mode;
  TimingFlags timing;
  std::string out_dir;
  bool quiet = false;
  void AddTo(FlagSet* flags);
};

class GroundStationApp {
 public:
  GroundStationApp(const Scenario& s, const StationOptions& o);
  ExitCode Run();
  // Safe from another thread (the signal thread), also while reconnecting.
  void Stop() { session_.Stop(); }

 private:
  // Writes summary.json: `completed` whether every step was recorded.
  void Finish(bool completed);

  Scenario s_;
  StationOptions o_;
  RunRecorder rec_;
  Session<StationRole, StationLink> session_;
};

}  // namespace wildfire
