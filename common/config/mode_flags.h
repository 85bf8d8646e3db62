// The flags that choose the protocol's mode, the same on every process.
#pragma once

#include "config/flags.h"
#include "config/load_scenario.h"

namespace wildfire {

struct ModeFlags {
  bool realtime = false;  // free-running (else lockstep)
  double speed = 10.0;    // simulated seconds per wall second
  void AddTo(FlagSet* flags) {
    flags->Bool("realtime", &realtime,
                "free-running mode: every process on its own clock, no barrier");
    flags->Double("speed", &speed, 0.01, 1000, "X",
                  "free-running mode: simulated seconds per wall second (default 10)");
  }
  // What only free-running runs may set.
  void Check(const Scenario& s) const { CheckLockstepScenario(s, realtime); }
};

}  // namespace wildfire
