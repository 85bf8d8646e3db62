// uav_agent --id I: one UAV of the team (see uav_agent_app.h).
#include "dds/process_main.h"
#include "uav_agent_app.h"

int main(int argc, char** argv) {
  using namespace wildfire;
  AgentOptions o;
  FlagSet flags("uav_agent", "One UAV agent process: the paper's controller over DDS.");
  o.AddTo(&flags);
  return RunProcessMain<UavAgentApp>(argc, argv, flags, o, [&](const Scenario& s) {
    flags.Require("id");
    if (o.id >= s.team.uavs)
      throw ConfigError("--id = " + std::to_string(o.id) +
                        ": must be in [0, team.uavs = " + std::to_string(s.team.uavs) + ")");
    if (!o.dds.peer_multicast.empty() && !o.mode.free_running())
      throw ConfigError("--peer-multicast takes effect only in free-running mode (--realtime)");
  });
}
