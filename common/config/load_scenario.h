// Strict scenario loading. A YAML file overrides any subset of the embedded
// default (the paper scenario). An unknown key, a wrong type, an out-of-range
// value, or a missing/unparsable file throws ConfigError with one message that
// names the file, the key path, the value and the rule, e.g.
//   scenario.yaml: camera.theta1_deg = -3: must be in (0, 90)
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "config/scenario.h"

namespace wildfire {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  // An error about one key (a scenario key such as "team.uavs", or a flag such as "--uavs"):
  // the value as written (none when the key has no value to show) and the rule it breaks.
  ConfigError(const std::string& message, std::string key, std::optional<std::string> value = {},
              std::string rule = "")
      : std::runtime_error(message),
        key_(std::move(key)),
        value_(std::move(value)),
        rule_(std::move(rule)) {}
  const std::string& key() const { return key_; }  // empty: the error names no key
  const std::optional<std::string>& value() const { return value_; }
  const std::string& rule() const { return rule_; }

 private:
  std::string key_;
  std::optional<std::string> value_;
  std::string rule_;
};

// The paper scenario (docs/model.md, and scripts/scenarios/paper.yaml) with this project's
// documented choices.
Scenario DefaultScenario();

// One key's value given on its own (--set KEY=VALUE): VALUE is YAML (a scalar, a map of the
// key's sub-keys, or network.partitions' list), read as if it stood at KEY in the file.
using KeyValue = std::pair<std::string, std::string>;

// Default overridden by the YAML text, then by `sets` in order; `source` names it in messages.
Scenario LoadScenarioFromString(const std::string& yaml_text, const std::string& source,
                                const std::vector<KeyValue>& sets = {});
// Default overridden by the file at `path`, then by `sets`.
Scenario LoadScenarioFile(const std::string& path, const std::vector<KeyValue>& sets = {});
// "KEY=VALUE" as a KeyValue; throws ConfigError (naming --set) without a key or an '='.
KeyValue ParseKeyValue(const std::string& text);

// Checks every range and cross-field rule; throws ConfigError naming `source`.
void ValidateScenario(const Scenario& s, const std::string& source);

// The resolved scenario as YAML that loads back to the same values.
std::string DumpScenario(const Scenario& s);
// The same scenario as one JSON object: the YAML dump's keys, nested and ordered the same way,
// each with the same value (numbers as numbers, strings as strings, network.partitions as a list).
std::string DumpScenarioJson(const Scenario& s);
// What `--check --json` prints, one line: {"ok": true}, or for an error {"ok": false, "key": K,
// "value": V, "rule": R, "message": M} (key, value and rule null when the error has none).
std::string CheckResultJson(const std::exception* error);

// Soft warnings (a scenario that is legal but likely not what was meant), one per line.
std::string ScenarioWarnings(const Scenario& s);

}  // namespace wildfire
