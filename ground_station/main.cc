// ground_station: hears everything, writes the run directory (see ground_station_app.h).
#include "dds/process_main.h"
#include "ground_station_app.h"

int main(int argc, char** argv) {
  using namespace wildfire;
  StationOptions o;
  FlagSet flags("ground_station", "Hears the whole team over DDS and writes the run directory.");
  o.AddTo(&flags);
  return RunProcessMain<GroundStationApp>(argc, argv, flags, o, [&](const Scenario&) {
    flags.Require("out");
    o.live.Check(flags);
  });
}
