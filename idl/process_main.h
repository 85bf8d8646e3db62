// The shape every DDS process's main() shares: parse flags, --help and
// --dump-config, check the flags the process needs, build the one app class,
// route SIGINT/SIGTERM to its Stop(), run it; only here are errors caught,
// printed as one line, and turned into an exit status (2: bad input, 1: failure).
#pragma once

#include <chrono>
#include <csignal>
#include <cstdio>
#include <functional>
#include <set>
#include <string>
#include <thread>

#include "config/cli.h"
#include "config/load_scenario.h"

namespace wildfire {

namespace internal {
inline std::function<void()>& StopHook() {
  static std::function<void()> hook;
  return hook;
}
inline void OnStopSignal(int) {
  if (StopHook()) StopHook()();
}
}  // namespace internal

// `check` throws ConfigError for missing or bad process-specific flags.
template <class App>
int RunProcessMain(int argc, char** argv, const char* name, const char* what,
                   const std::set<std::string>& flags,
                   const std::function<void(const Scenario&, const CliOptions&)>& check) {
  try {
    const CliOptions o = ParseCli(argc, argv, flags);
    if (o.help) {
      std::fputs(CliUsage(name, what, flags).c_str(), stdout);
      return 0;
    }
    const Scenario s = ResolveScenario(o);
    if (o.dump_config) {
      std::fputs(DumpScenario(s).c_str(), stdout);
      return 0;
    }
    if (o.domain < 0) throw ConfigError("--domain is required");
    if (check) check(s, o);
    int rc;
    {
      App app(s, o);
      internal::StopHook() = [&app] { app.Stop(); };
      std::signal(SIGINT, internal::OnStopSignal);
      std::signal(SIGTERM, internal::OnStopSignal);
      rc = app.Run();
      std::signal(SIGINT, SIG_DFL);
      std::signal(SIGTERM, SIG_DFL);
      internal::StopHook() = nullptr;
      // The run is over and its results written; tearing the participant down must not
      // keep the process alive (a supervisor waits for it). Bound it.
      std::thread([rc, name] {
        std::this_thread::sleep_for(std::chrono::seconds(10));
        std::fprintf(stderr, "%s: DDS teardown took over 10 s; exiting\n", name);
        std::_Exit(rc);
      }).detach();
    }
    return rc;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return 1;
  }
}

}  // namespace wildfire
