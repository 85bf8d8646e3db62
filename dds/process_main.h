// The shape every DDS process's main() shares: parse the program's flags,
// answer --help and --dump-config, check them, build the one app class and run
// it. SIGINT and SIGTERM are taken by a thread of their own (blocked everywhere
// else before any DDS thread starts) and turned into the app's Stop(). Only
// here are errors caught, printed as one line, and turned into an exit status.
#pragma once

#include <pthread.h>
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <exception>
#include <functional>
#include <string>
#include <thread>

#include "config/flags.h"
#include "config/load_scenario.h"
#include "protocol/timeouts.h"
#include "util/exit_code.h"

namespace wildfire {

// `Options` has `scenario` (ScenarioFlags), `dds` (DdsOptions) and `mode` (ModeFlags); `check`
// throws ConfigError for a bad combination of flags and scenario.
template <class App, class Options>
int RunProcessMain(int argc, char** argv, FlagSet& flags, Options& o,
                   const std::function<void(const Scenario&)>& check = nullptr) {
  const std::string name = flags.program();
  bool check_only = false;
  flags.Bool("check", &check_only,
             "check every flag and the scenario, then exit (0, or 2 with the message) without "
             "starting anything (run_swarm.sh checks what it passes on this way; --json: as JSON)");
  try {
    if (!flags.Parse(argc, argv)) {
      std::fputs(flags.Usage().c_str(), stdout);
      return 0;
    }
    o.scenario.CheckJsonUse(check_only);
    const Scenario s = o.scenario.Resolve();
    if (o.scenario.Dumps()) {
      std::fputs(o.scenario.Dump(s).c_str(), stdout);
      return 0;
    }
    o.dds.Check(flags);
    if (check) check(s);
    if (check_only) return o.scenario.CheckPassed();
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGINT);
    sigaddset(&signals, SIGTERM);
    sigaddset(&signals, SIGUSR1);  // the run ended: the signal thread stops
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);
    ExitCode rc = ExitCode::kFailure;
    {
      App app(s, o);
      std::thread waiter([&app, &signals] {
        int sig = 0;
        sigwait(&signals, &sig);
        if (sig != SIGUSR1) app.Stop();
      });
      // A failure of the run still stops the signal thread before it is reported.
      std::exception_ptr failure;
      try {
        rc = app.Run();
      } catch (...) {
        failure = std::current_exception();
      }
      pthread_kill(waiter.native_handle(), SIGUSR1);
      waiter.join();
      if (failure) std::rethrow_exception(failure);
      // The run is over and its results written; tearing the participant down must
      // not keep the process alive (a supervisor waits for it). Bound it.
      std::thread([rc, name] {
        const double bound_s = ProtocolTimeouts{}.teardown_s;
        std::this_thread::sleep_for(std::chrono::duration<double>(bound_s));
        std::fprintf(stderr, "%s: DDS teardown took over %.0f s; exiting\n", name.c_str(), bound_s);
        std::fflush(nullptr);  // _Exit skips stdio: a redirected summary must not vanish
        std::_Exit(static_cast<int>(rc));
      }).detach();
    }
    return static_cast<int>(rc);
  } catch (const std::exception& e) {  // a ConfigError exits 2, any other 1 (--check --json: JSON)
    return ReportError(name, argc, argv, e);
  }
}

}  // namespace wildfire
