// fire_server: the world clock and the fire (see fire_server_app.h).
#include "fire_server_app.h"
#include "process_main.h"

int main(int argc, char** argv) {
  return wildfire::RunProcessMain<wildfire::FireServerApp>(
      argc, argv, "fire_server", "The world clock and the fire: publishes fire tiles and ticks over DDS.",
      {"config", "uavs", "steps", "seed", "loss", "domain", "deadline-ms", "startup-s", "quiet",
       "dump-config", "help"},
      nullptr);
}
