// What the lab's command-line tools (delay_stage, channel_medium, channel_probe) share: the
// monotonic clock they keep their books on, and a stop flag that SIGTERM and SIGINT raise.
#pragma once

#include <signal.h>
#include <time.h>

namespace wildfire::netlab {

// Seconds of CLOCK_MONOTONIC.
inline double MonotonicSeconds() {
  timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Raised by SIGTERM and SIGINT once StopOnSignals() ran.
inline volatile sig_atomic_t g_stop = 0;

inline void StopOnSignals() {
  struct sigaction sa {};
  sa.sa_handler = [](int) { g_stop = 1; };
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
}

}  // namespace wildfire::netlab
