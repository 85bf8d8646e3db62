// uav_agent --id I: one UAV of the team (see uav_agent_app.h).
#include <csignal>
#include <cstdio>

#include "config/load_scenario.h"
#include "uav_agent_app.h"

namespace {
wildfire::UavAgentApp* g_app = nullptr;
void OnSignal(int) {
  if (g_app) g_app->Stop();
}
}  // namespace

int main(int argc, char** argv) {
  using namespace wildfire;
  const std::set<std::string> flags = {"config", "uavs", "steps", "seed", "loss", "domain", "id",
                                       "quiet", "dump-config", "help"};
  try {
    const CliOptions o = ParseCli(argc, argv, flags);
    if (o.help) {
      std::fputs(CliUsage("uav_agent", "One UAV agent process: the paper's controller over DDS.", flags).c_str(), stdout);
      return 0;
    }
    const Scenario s = ResolveScenario(o);
    if (o.dump_config) {
      std::fputs(DumpScenario(s).c_str(), stdout);
      return 0;
    }
    if (o.domain < 0) throw ConfigError("--domain is required");
    if (o.id < 0 || o.id >= s.team.uavs)
      throw ConfigError("--id = " + std::to_string(o.id) + ": must be in [0, team.uavs = " + std::to_string(s.team.uavs) + ")");
    UavAgentApp app(s, o);
    g_app = &app;
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    const int rc = app.Run();
    g_app = nullptr;
    return rc;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "uav_agent: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "uav_agent: %s\n", e.what());
    return 1;
  }
}
