// The scenario loader and the programs' flags, from hostile text. The input is a
// YAML document, then optionally a NUL byte and command-line arguments separated
// by NUL bytes ("team: {uavs: 3}\0--steps\0100\0--realtime").
//
// What must hold for every input:
//   - loading either succeeds or throws ConfigError (the one error every main()
//     turns into one line and exit 2); any other exception, a crash or a hang is a bug;
//   - an error's --check --json verdict is one valid JSON object naming the message;
//   - a scenario that loads dumps to YAML that loads back to the same dump (the
//     visitor that loads also dumps), and to JSON that parses, with the same keys;
//   - its warnings and derived values are computed without a fault.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/flags.h"
#include "config/load_scenario.h"
#include "config/mode_flags.h"
#include "invariant.h"
#include "protocol/timing_flags.h"

namespace {

[[noreturn]] void Bug(const std::string& what) { wildfire::fuzz::Broken("scenario_fuzz", what); }

void CheckVerdict(const std::exception* e) {
  const nlohmann::json j = nlohmann::json::parse(wildfire::CheckResultJson(e), nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("ok")) Bug("--check --json is not JSON");
  if (!e) return;
  if (j["ok"] != false || !j["message"].is_string() || j["message"].get<std::string>().empty())
    Bug("the verdict has no message");
  // The message as it was, where it is valid UTF-8 (else with U+FFFD in place of bad bytes).
  bool utf8 = true;
  try {
    (void)nlohmann::json(e->what()).dump();
  } catch (const nlohmann::json::exception&) {
    utf8 = false;
  }
  if (utf8 && j["message"] != e->what()) Bug("the verdict lost the message");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildfire;
  const std::string input(reinterpret_cast<const char*>(data), size);
  const size_t nul = input.find('\0');
  const std::string yaml = input.substr(0, nul);
  std::vector<std::string> args = {"fuzz"};
  if (nul != std::string::npos) {
    size_t at = nul + 1;
    while (at <= input.size() && args.size() < 40) {
      const size_t next = input.find('\0', at);
      args.push_back(input.substr(at, next == std::string::npos ? std::string::npos : next - at));
      if (next == std::string::npos) break;
      at = next + 1;
    }
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  FlagSet flags("fuzz", "");
  ScenarioFlags scenario;
  ModeFlags mode;
  TimingFlags timing;
  bool check = false;
  scenario.AddTo(&flags);
  mode.AddTo(&flags);
  timing.AddTo(&flags);
  flags.Bool("check", &check, "");
  Scenario s;
  try {
    if (!flags.Parse(static_cast<int>(args.size()), argv.data())) return 0;  // --help
    scenario.CheckJsonUse(check);
    // --config names a file: the YAML of the input stands for it (nothing is read from disk).
    s = scenario.Override(LoadScenarioFromString(yaml, "fuzz.yaml"), "fuzz.yaml + command line");
    (void)timing.Resolve();
  } catch (const ConfigError& e) {
    if (std::string(e.what()).empty()) Bug("a ConfigError without a message");
    CheckVerdict(&e);
    return 0;
  } catch (const std::exception& e) {
    Bug(std::string("not a ConfigError: ") + e.what());
  }
  CheckVerdict(nullptr);
  const std::string dump = DumpScenario(s);
  Scenario again;
  try {
    again = LoadScenarioFromString(dump, "dump");
  } catch (const std::exception& e) {
    Bug(std::string("the dump does not load back: ") + e.what() + "\n" + dump);
  }
  if (DumpScenario(again) != dump) Bug("the dump does not load back to itself:\n" + dump);
  const nlohmann::json j = nlohmann::json::parse(DumpScenarioJson(s), nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.size() == 0) Bug("--dump-config --json is not JSON");
  (void)ScenarioWarnings(s);
  return 0;
}
