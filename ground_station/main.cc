// ground_station: hears everything, writes the run directory (see ground_station_app.h).
#include <csignal>
#include <cstdio>

#include "config/load_scenario.h"
#include "ground_station_app.h"

namespace {
wildfire::GroundStationApp* g_app = nullptr;
void OnSignal(int) {
  if (g_app) g_app->Stop();
}
}  // namespace

int main(int argc, char** argv) {
  using namespace wildfire;
  const std::set<std::string> flags = {"config", "out", "uavs", "steps", "seed", "loss", "domain",
                                       "quiet", "dump-config", "help"};
  try {
    const CliOptions o = ParseCli(argc, argv, flags);
    if (o.help) {
      std::fputs(CliUsage("ground_station", "Hears the whole team over DDS and writes the run directory.", flags).c_str(), stdout);
      return 0;
    }
    const Scenario s = ResolveScenario(o);
    if (o.dump_config) {
      std::fputs(DumpScenario(s).c_str(), stdout);
      return 0;
    }
    if (o.domain < 0) throw ConfigError("--domain is required");
    if (o.out_dir.empty()) throw ConfigError("--out is required");
    GroundStationApp app(s, o);
    g_app = &app;
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    const int rc = app.Run();
    g_app = nullptr;
    return rc;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "ground_station: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ground_station: %s\n", e.what());
    return 1;
  }
}
