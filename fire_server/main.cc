// fire_server: the world clock and the fire (see fire_server_app.h).
#include <csignal>
#include <cstdio>

#include "config/load_scenario.h"
#include "fire_server_app.h"

namespace {
wildfire::FireServerApp* g_app = nullptr;
void OnSignal(int) {
  if (g_app) g_app->Stop();
}
}  // namespace

int main(int argc, char** argv) {
  using namespace wildfire;
  const std::set<std::string> flags = {"config", "uavs", "steps", "seed", "loss", "domain", "deadline-ms", "startup-s",
                                       "quiet", "dump-config", "help"};
  try {
    const CliOptions o = ParseCli(argc, argv, flags);
    if (o.help) {
      std::fputs(CliUsage("fire_server", "The world clock and the fire: publishes fire tiles and ticks over DDS.", flags).c_str(), stdout);
      return 0;
    }
    const Scenario s = ResolveScenario(o);
    if (o.dump_config) {
      std::fputs(DumpScenario(s).c_str(), stdout);
      return 0;
    }
    if (o.domain < 0) throw ConfigError("--domain is required");
    FireServerApp app(s, o);
    g_app = &app;
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    const int rc = app.Run();
    g_app = nullptr;
    return rc;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "fire_server: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fire_server: %s\n", e.what());
    return 1;
  }
}
