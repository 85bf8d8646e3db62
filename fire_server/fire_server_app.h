// The fire server: the LockstepClock (lockstep, common/protocol/lockstep/) or
// the FreeRunningClock (--realtime, common/protocol/free_running/) in a
// Session over DDS. It owns the fire, plays the radio medium in lockstep, and
// hosts discovery.
#pragma once

#include <string>

#include "config/flags.h"
#include "config/mode_flags.h"
#include "dds/dds_node.h"
#include "dds/links.h"
#include "dds/session.h"
#include "protocol/timing_flags.h"
#include "util/exit_code.h"

namespace wildfire {

struct FireServerOptions {
  ScenarioFlags scenario;
  DdsOptions dds;
  ModeFlags mode;
  TimingFlags timing;
  double pace = 0;  // lockstep: at most this many simulated seconds a wall second (0: no limit)
  bool quiet = false;
  void AddTo(FlagSet* flags);
};

class FireServerApp {
 public:
  FireServerApp(const Scenario& s, const FireServerOptions& o);
  ExitCode Run();
  void Stop() { session_.Stop(); }

 private:
  Scenario s_;
  FireServerOptions o_;
  Session<ClockRole, ClockLink> session_;
};

}  // namespace wildfire
