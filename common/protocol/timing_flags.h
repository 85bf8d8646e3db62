// The timing flags every process takes (fire_server, uav_agent, ground_station;
// run_swarm.sh passes the same to all), onto ProtocolTimeouts.
#pragma once

#include "config/flags.h"
#include "protocol/timeouts.h"

namespace wildfire {

struct TimingFlags {
  double deadline_ms = 1000;
  double startup_s = -1;
  double clock_silence_s = ProtocolTimeouts{}.clock_silence_s;
  double station_timeout_s = ProtocolTimeouts{}.station_timeout_s;

  void AddTo(FlagSet* f) {
    f->Double("deadline-ms", &deadline_ms, 1, 1e7, "MS",
              "lockstep: drop a member that has not answered a step after this long "
              "(default 1000)");
    f->Double("startup-s", &startup_s, 0, 1e5, "S",
              "wait this long for every process before step 0 (default 30 + 0.3 per agent)");
    f->Double("clock-silence-s", &clock_silence_s, 1, 1e5, "S",
              "an agent or station that hears no fire server this long stops, plus the "
              "start-up wait before the first tick (default 60)");
    f->Double("station-timeout-s", &station_timeout_s, 1, 1e5, "S",
              "lockstep: a silent station is no longer waited for after this long (default 10)");
  }
  ProtocolTimeouts Resolve() const {
    ProtocolTimeouts t;
    t.deadline_s = deadline_ms / 1000.0;
    t.startup_s = startup_s;
    t.clock_silence_s = clock_silence_s;
    t.station_timeout_s = station_timeout_s;
    return t;
  }
};

}  // namespace wildfire
