#include "config/cli.h"

#include <cerrno>
#include <cstdlib>
#include <map>
#include <vector>

#include "config/load_scenario.h"

namespace wildfire {
namespace {

struct FlagInfo {
  bool takes_value;
  const char* arg;
  const char* help;
};

const std::map<std::string, FlagInfo>& Flags() {
  static const std::map<std::string, FlagInfo> flags = {
      {"config", {true, "FILE", "scenario YAML overriding the embedded paper scenario"}},
      {"out", {true, "DIR", "run directory to write"}},
      {"uavs", {true, "N", "team size (team.uavs)"}},
      {"steps", {true, "K", "steps to run (steps)"}},
      {"seed", {true, "S", "scenario seed (seed)"}},
      {"loss", {true, "P", "link loss probability in [0, 1] (comm.loss)"}},
      {"domain", {true, "D", "DDS domain id in [0, 232]"}},
      {"id", {true, "I", "this agent's UAV id in [0, team.uavs)"}},
      {"deadline-ms", {true, "MS", "drop an agent that misses a step by this long (default 1000)"}},
      {"startup-s", {true, "S", "wait this long for the whole team before step 0 (default 30 + N/2)"}},
      {"quiet", {false, "", "no progress line or summary table"}},
      {"no-plots", {false, "", "do not render figures at the end"}},
      {"dump-config", {false, "", "print the resolved scenario as YAML and exit"}},
      {"help", {false, "", "print this help and exit"}},
  };
  return flags;
}

double ParseNumber(const std::string& flag, const std::string& v) {
  errno = 0;
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || errno != 0)
    throw ConfigError("--" + flag + " = " + v + ": must be a number");
  return d;
}

long long ParseInteger(const std::string& flag, const std::string& v, long long lo, long long hi) {
  errno = 0;
  char* end = nullptr;
  const long long n = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno != 0 || n < lo || n > hi)
    throw ConfigError("--" + flag + " = " + v + ": must be an integer in [" + std::to_string(lo) +
                      ", " + std::to_string(hi) + "]");
  return n;
}

}  // namespace

CliOptions ParseCli(int argc, char** argv, const std::set<std::string>& allowed) {
  CliOptions o;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "-h") a = "--help";
    if (a.rfind("--", 0) != 0) throw ConfigError("unexpected argument '" + a + "' (see --help)");
    std::string name = a.substr(2), value;
    const size_t eq = name.find('=');
    bool has_inline = false;
    if (eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      has_inline = true;
    }
    auto it = Flags().find(name);
    if (it == Flags().end() || !allowed.count(name))
      throw ConfigError("unknown flag --" + name + " (see --help)");
    if (it->second.takes_value && !has_inline) {
      if (i + 1 >= argc) throw ConfigError("--" + name + " needs a value (" + it->second.arg + ")");
      value = argv[++i];
    }
    if (!it->second.takes_value && has_inline) throw ConfigError("--" + name + " takes no value");
    if (name == "config") o.config_path = value;
    else if (name == "out") o.out_dir = value;
    else if (name == "uavs") o.uavs = static_cast<int>(ParseInteger(name, value, 1, 1000));
    else if (name == "steps") o.steps = static_cast<int>(ParseInteger(name, value, 1, 100000000));
    else if (name == "seed") o.seed = static_cast<uint64_t>(ParseInteger(name, value, 0, (1LL << 62)));
    else if (name == "loss") {
      o.loss = ParseNumber(name, value);
      if (!(*o.loss >= 0 && *o.loss <= 1)) throw ConfigError("--loss = " + value + ": must be in [0, 1]");
    } else if (name == "domain") o.domain = static_cast<int>(ParseInteger(name, value, 0, 232));
    else if (name == "id") o.id = static_cast<int>(ParseInteger(name, value, 0, 999));
    else if (name == "deadline-ms") {
      o.deadline_ms = ParseNumber(name, value);
      if (!(o.deadline_ms > 0 && o.deadline_ms < 1e7))
        throw ConfigError("--deadline-ms = " + value + ": must be in (0, 1e7)");
    } else if (name == "startup-s") {
      o.startup_s = ParseNumber(name, value);
      if (!(o.startup_s >= 0 && o.startup_s < 1e5))
        throw ConfigError("--startup-s = " + value + ": must be in [0, 1e5)");
    } else if (name == "quiet") o.quiet = true;
    else if (name == "no-plots") o.no_plots = true;
    else if (name == "dump-config") o.dump_config = true;
    else if (name == "help") o.help = true;
  }
  return o;
}

std::string CliUsage(const std::string& program, const std::string& what,
                     const std::set<std::string>& allowed) {
  std::string out = "usage: " + program + " [flags]\n" + what + "\n\nflags:\n";
  for (const auto& [name, info] : Flags()) {
    if (!allowed.count(name)) continue;
    std::string left = "  --" + name + (info.takes_value ? " " + std::string(info.arg) : "");
    left.resize(std::max<size_t>(left.size() + 2, 22), ' ');
    out += left + info.help + "\n";
  }
  return out;
}

Scenario ResolveScenario(const CliOptions& o) {
  Scenario s = o.config_path.empty() ? DefaultScenario() : LoadScenarioFile(o.config_path);
  if (o.uavs) s.team.uavs = *o.uavs;
  if (o.steps) s.steps = *o.steps;
  if (o.seed) s.seed = *o.seed;
  if (o.loss) s.comm.loss = *o.loss;
  if (o.no_plots) s.output.plots = false;
  ValidateScenario(s, o.config_path.empty() ? "command line" : o.config_path + " + command line");
  return s;
}

}  // namespace wildfire
