// Strict scenario loading. A YAML file overrides any subset of the embedded
// default (the paper scenario). An unknown key, a wrong type, an out-of-range
// value, or a missing/unparsable file throws ConfigError with one message that
// names the file, the key path, the value and the rule, e.g.
//   scenario.yaml: camera.theta1_deg = -3: must be in (0, 90)
#pragma once

#include <stdexcept>
#include <string>

#include "config/scenario.h"

namespace wildfire {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The paper scenario (docs/model.md, and scripts/scenarios/paper.yaml) with this project's
// documented choices.
Scenario DefaultScenario();

// Default overridden by the YAML text; `source` names it in messages.
Scenario LoadScenarioFromString(const std::string& yaml_text, const std::string& source);
// Default overridden by the file at `path`.
Scenario LoadScenarioFile(const std::string& path);

// Checks every range and cross-field rule; throws ConfigError naming `source`.
void ValidateScenario(const Scenario& s, const std::string& source);

// The resolved scenario as YAML that loads back to the same values.
std::string DumpScenario(const Scenario& s);

// Soft warnings (a scenario that is legal but likely not what was meant), one per line.
std::string ScenarioWarnings(const Scenario& s);

}  // namespace wildfire
