// The flags that choose the protocol's mode, the same on every process.
#pragma once

#include "config/flags.h"
#include "config/load_scenario.h"
#include "config/mode.h"

namespace wildfire {

struct ModeFlags {
  Mode kind = Mode::kLockstep;
  double speed = 10.0;  // free-running: simulated seconds per wall second
  bool free_running() const { return kind == Mode::kFreeRunning; }
  void AddTo(FlagSet* flags) {
    flags->Switch("realtime", "free-running mode: every process on its own clock, no barrier",
                  [this] { kind = Mode::kFreeRunning; });
    flags->Double("speed", &speed, 0.01, 1000, "X",
                  "free-running mode: simulated seconds per wall second (default 10)");
  }
};

}  // namespace wildfire
