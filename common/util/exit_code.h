// Every program's exit status, in one place (run_swarm.sh and the tests read them).
#pragma once

namespace wildfire {

enum class ExitCode : int {
  kOk = 0,
  kFailure = 1,        // an error while running (I/O, DDS, a bug): the message says which
  kBadInput = 2,       // a bad flag, scenario, file or certificate: the message names it
  kDropped = 3,        // an agent that could not stay in (or get into) the run
  kClockLost = 4,      // the fire server went silent
  kIncomplete = 5,     // the ground station could not complete a step
  kRefused = 6,        // an agent whose UAV id another live process flies
  kInterrupted = 130,  // SIGINT or SIGTERM
};

}  // namespace wildfire
