// ground_station: hears everything, writes the run directory (see ground_station_app.h).
#include "ground_station_app.h"
#include "process_main.h"

int main(int argc, char** argv) {
  using namespace wildfire;
  return RunProcessMain<GroundStationApp>(
      argc, argv, "ground_station", "Hears the whole team over DDS and writes the run directory.",
      {"config", "out", "uavs", "steps", "seed", "loss", "domain", "quiet", "dump-config", "help"},
      [](const Scenario&, const CliOptions& o) {
        if (o.out_dir.empty()) throw ConfigError("--out is required");
      });
}
