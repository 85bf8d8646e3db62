// fire_server: the world clock and the fire (see fire_server_app.h).
#include "dds/process_main.h"
#include "fire_server_app.h"

int main(int argc, char** argv) {
  using namespace wildfire;
  FireServerOptions o;
  FlagSet flags(
      "fire_server",
      "The world clock and the fire: publishes fire tiles, ticks and each agent's radio over\n"
      "DDS, and runs discovery for the domain.");
  o.AddTo(&flags);
  return RunProcessMain<FireServerApp>(argc, argv, flags, o, [&o](const Scenario&) {
    if (o.pace > 0 && o.mode.free_running())
      throw ConfigError("--pace takes effect only in lockstep (free running: --speed)", "--pace",
                        std::to_string(o.pace), "lockstep only");
  });
}
