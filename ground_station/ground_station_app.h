// The ground station: the Station (lockstep) or the FreeRunningStation
// (--realtime) over DDS. It hears every tick, tile and state and writes the
// same run directory as wildfire_sim, through the same RunRecorder.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>

#include "config/flags.h"
#include "dds_node.h"
#include "discovery_watchdog.h"
#include "io/run_recorder.h"
#include "links.h"
#include "protocol/free_running.h"
#include "protocol/station.h"
#include "protocol/view_assembler.h"
#include "util/exit_code.h"

namespace wildfire {

struct StationOptions {
  ScenarioFlags scenario;
  DdsOptions dds;
  ModeFlags mode;
  std::string out_dir;
  bool quiet = false;

  void AddTo(FlagSet* flags);
};

class GroundStationApp {
 public:
  GroundStationApp(const Scenario& s, const StationOptions& o);
  ExitCode Run();
  // Safe from another thread (the signal thread), also while reconnecting.
  void Stop();

 private:
  // The DDS side and the station on it, made anew (DiscoveryWatchdog).
  void Connect();
  template <class S>
  ExitCode RunWith(std::unique_ptr<S>& station);
  void Finish(bool completed, double wall_s, int step, uint64_t clock_dropped, uint64_t own_dropped,
              long overruns);

  Scenario s_;
  StationOptions o_;
  RunRecorder rec_;
  std::mutex connection_mutex_;  // guards link_ against Stop() while it is replaced
  std::atomic<bool> stop_requested_{false};
  DiscoveryWatchdog watchdog_;
  std::unique_ptr<DdsNode> node_;
  std::unique_ptr<StationLink> link_;
  std::unique_ptr<ViewAssembler> view_;
  std::unique_ptr<Station> lockstep_;
  std::unique_ptr<FreeRunningStation> free_;
};

}  // namespace wildfire
