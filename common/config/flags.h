// Command-line flags: each program declares its flags, each bound to a typed
// field of its own options struct (the field's value is the default). Parsing
// is strict: an unknown flag, a missing or malformed value, or a value out of
// range throws ConfigError naming the flag, the value and the rule, e.g.
//   --uavs = 0: must be an integer in [1, 1000]
#pragma once

#include <cstdint>
#include <exception>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "config/load_scenario.h"
#include "config/scenario.h"

namespace wildfire {

class FlagSet {
 public:
  FlagSet(std::string program, std::string summary);

  void Bool(const std::string& name, bool* target, const std::string& help);
  // A flag without a value: `on` runs when it is given.
  void Switch(const std::string& name, const std::string& help, std::function<void()> on);
  void Int(const std::string& name, int* target, long long lo, long long hi, const std::string& arg,
           const std::string& help);
  void Int(const std::string& name, std::optional<int>* target, long long lo, long long hi,
           const std::string& arg, const std::string& help);
  void Uint64(const std::string& name, std::optional<uint64_t>* target, const std::string& arg,
              const std::string& help);
  // A number in [lo, hi].
  void Double(const std::string& name, double* target, double lo, double hi, const std::string& arg,
              const std::string& help);
  void Double(const std::string& name, std::optional<double>* target, double lo, double hi,
              const std::string& arg, const std::string& help);
  void String(const std::string& name, std::string* target, const std::string& arg,
              const std::string& help);
  // One of `choices`.
  void Choice(const std::string& name, std::string* target, const std::vector<std::string>& choices,
              const std::string& help);

  // One of `choices`, each a name and the value it stands for.
  template <class E>
  void Enum(const std::string& name, E* target,
            const std::vector<std::pair<std::string, E>>& choices, const std::string& help) {
    std::vector<std::string> names;
    for (const auto& c : choices) names.push_back(c.first);
    ChoiceIndex(name, names, help, [=](size_t i) { *target = choices[i].second; });
  }
  // One of `names`; `set` is given its index.
  void ChoiceIndex(const std::string& name, const std::vector<std::string>& names,
                   const std::string& help, std::function<void(size_t)> set);
  // A value that `parse` turns into its type; parse throws ConfigError for a bad one.
  void Parsed(const std::string& name, const std::string& arg, const std::string& help,
              std::function<void(const std::string&)> parse);

  // Parses argv. Returns false when --help was given (the caller prints Usage()).
  bool Parse(int argc, char** argv);
  // Throws ConfigError unless flag `name` was given.
  void Require(const std::string& name) const;
  bool Given(const std::string& name) const;
  std::string Usage() const;
  const std::string& program() const { return program_; }

 private:
  struct Flag {
    std::string name, arg, help;
    bool takes_value;
    std::function<void(const std::string&)> set;
    bool given = false;
  };
  void Add(Flag f);
  Flag* Find(const std::string& name);
  const Flag* Find(const std::string& name) const;

  std::string program_, summary_;
  std::vector<Flag> flags_;
};

// The flags every program takes to choose its scenario: the embedded paper
// scenario, overridden by --config FILE, overridden by the single-key flags.
struct ScenarioFlags {
  std::string config;          // empty: the embedded default
  std::vector<KeyValue> sets;  // --set KEY=VALUE, over the file, in order
  std::optional<int> uavs, steps;
  std::optional<uint64_t> seed;
  std::optional<double> loss;
  bool dump_config = false;
  bool radio_table = false;  // --radio-table: the distance radio's p(d), as JSON (the lab's)
  bool json = false;         // --dump-config and --check answer in JSON

  void AddTo(FlagSet* flags);
  // Loads, overrides and validates (throws ConfigError naming the source).
  Scenario Resolve() const;
  // The single-key flags over `s`, validated (`source` names it in messages).
  Scenario Override(Scenario s, const std::string& source) const;
  // Throws ConfigError for --json without --dump-config or --check (`check`: --check given).
  void CheckJsonUse(bool check) const;
  // --dump-config or --radio-table: the program prints Dump(s) and exits.
  bool Dumps() const { return dump_config || radio_table; }
  // What --dump-config prints: YAML, or JSON with --json; with --radio-table the distance
  // radio's RadioTableJson (comm/link_model.h).
  std::string Dump(const Scenario& s) const;
  // A passed --check: prints {"ok": true} with --json; returns the exit status (0).
  int CheckPassed() const;
};

// --check and --json both on the command line. Looked for in argv itself, so that an error of
// the flag parser is answered in JSON too.
bool WantsCheckJson(int argc, char** argv);
// Reports an error as the command line asks: "program: message" on stderr, or with --check
// --json the CheckResultJson object on stdout. Returns the exit status: 2 (ExitCode::kBadInput)
// for a ConfigError, else 1 (kFailure).
int ReportError(const std::string& program, int argc, char** argv, const std::exception& e);

}  // namespace wildfire
