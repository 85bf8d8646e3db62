// Command-line flags shared by every program (wildfire_sim, fire_server,
// uav_agent, ground_station). Flags override the scenario file.
#pragma once

#include <optional>
#include <set>
#include <string>

#include "config/scenario.h"

namespace wildfire {

struct CliOptions {
  std::string config_path;  // empty: the embedded paper scenario
  std::string out_dir;
  bool quiet = false, dump_config = false, help = false, no_plots = false;
  int domain = -1;
  int id = -1;
  double deadline_ms = -1;  // DDS programs: how long to wait for a missing agent
  double startup_s = -1;    // fire_server: how long to wait for the team at start
  std::optional<int> uavs, steps;
  std::optional<uint64_t> seed;
  std::optional<double> loss;
};

// Parses argv. `allowed` names the flags this program takes (without "--").
// Throws ConfigError naming the flag and what is wrong.
CliOptions ParseCli(int argc, char** argv, const std::set<std::string>& allowed);

// The usage lines of the allowed flags.
std::string CliUsage(const std::string& program, const std::string& what,
                     const std::set<std::string>& allowed);

// The embedded default, overridden by --config and then by the flags; validated.
Scenario ResolveScenario(const CliOptions& opts);

}  // namespace wildfire
