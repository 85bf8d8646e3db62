#include "config/flags.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "comm/link_model.h"
#include "config/load_scenario.h"
#include "util/exit_code.h"

namespace wildfire {
namespace {

std::string Num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

double ParseNumber(const std::string& flag, const std::string& v) {
  errno = 0;
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || errno != 0)
    throw ConfigError("--" + flag + " = " + v + ": must be a number", "--" + flag, v,
                      "must be a number");
  return d;
}

long long ParseInteger(const std::string& flag, const std::string& v, long long lo, long long hi) {
  errno = 0;
  char* end = nullptr;
  const long long n = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno != 0 || n < lo || n > hi) {
    const std::string rule =
        "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    throw ConfigError("--" + flag + " = " + v + ": " + rule, "--" + flag, v, rule);
  }
  return n;
}

double InRange(const std::string& flag, const std::string& v, double lo, double hi) {
  const double d = ParseNumber(flag, v);
  if (!(d >= lo && d <= hi)) {
    const std::string rule = "must be in [" + Num(lo) + ", " + Num(hi) + "]";
    throw ConfigError("--" + flag + " = " + v + ": " + rule, "--" + flag, v, rule);
  }
  return d;
}

}  // namespace

FlagSet::FlagSet(std::string program, std::string summary)
    : program_(std::move(program)), summary_(std::move(summary)) {
  Add({"help", "", "print this help and exit", false, nullptr});
}

void FlagSet::Add(Flag f) { flags_.push_back(std::move(f)); }

FlagSet::Flag* FlagSet::Find(const std::string& name) {
  for (Flag& f : flags_)
    if (f.name == name) return &f;
  return nullptr;
}

const FlagSet::Flag* FlagSet::Find(const std::string& name) const {
  return const_cast<FlagSet*>(this)->Find(name);
}

void FlagSet::Bool(const std::string& name, bool* target, const std::string& help) {
  Add({name, "", help, false, [target](const std::string&) { *target = true; }});
}

void FlagSet::Switch(const std::string& name, const std::string& help, std::function<void()> on) {
  Add({name, "", help, false, [on](const std::string&) { on(); }});
}

void FlagSet::Int(const std::string& name, int* target, long long lo, long long hi,
                  const std::string& arg, const std::string& help) {
  Add({name, arg, help, true,
       [=](const std::string& v) { *target = static_cast<int>(ParseInteger(name, v, lo, hi)); }});
}

void FlagSet::Int(const std::string& name, std::optional<int>* target, long long lo, long long hi,
                  const std::string& arg, const std::string& help) {
  Add({name, arg, help, true,
       [=](const std::string& v) { *target = static_cast<int>(ParseInteger(name, v, lo, hi)); }});
}

void FlagSet::Uint64(const std::string& name, std::optional<uint64_t>* target,
                     const std::string& arg, const std::string& help) {
  Add({name, arg, help, true, [=](const std::string& v) {
         *target = static_cast<uint64_t>(ParseInteger(name, v, 0, (1LL << 62)));
       }});
}

void FlagSet::Double(const std::string& name, double* target, double lo, double hi,
                     const std::string& arg, const std::string& help) {
  Add({name, arg, help, true, [=](const std::string& v) { *target = InRange(name, v, lo, hi); }});
}

void FlagSet::Double(const std::string& name, std::optional<double>* target, double lo, double hi,
                     const std::string& arg, const std::string& help) {
  Add({name, arg, help, true, [=](const std::string& v) { *target = InRange(name, v, lo, hi); }});
}

void FlagSet::String(const std::string& name, std::string* target, const std::string& arg,
                     const std::string& help) {
  Add({name, arg, help, true, [=](const std::string& v) {
         if (v.empty())
           throw ConfigError("--" + name + " needs a non-empty value (" + arg + ")", "--" + name);
         *target = v;
       }});
}

void FlagSet::Choice(const std::string& name, std::string* target,
                     const std::vector<std::string>& choices, const std::string& help) {
  ChoiceIndex(name, choices, help, [=](size_t i) { *target = choices[i]; });
}

void FlagSet::ChoiceIndex(const std::string& name, const std::vector<std::string>& names,
                          const std::string& help, std::function<void(size_t)> set) {
  std::string arg;
  for (const auto& c : names) arg += (arg.empty() ? "" : "|") + c;
  Add({name, arg, help, true, [=](const std::string& v) {
         for (size_t i = 0; i < names.size(); ++i)
           if (v == names[i]) {
             set(i);
             return;
           }
         throw ConfigError("--" + name + " = " + v + ": must be one of " + arg, "--" + name, v,
                           "must be one of " + arg);
       }});
}

void FlagSet::Parsed(const std::string& name, const std::string& arg, const std::string& help,
                     std::function<void(const std::string&)> parse) {
  Add({name, arg, help, true, std::move(parse)});
}

bool FlagSet::Parse(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "-h") a = "--help";
    if (a.rfind("--", 0) != 0) throw ConfigError("unexpected argument '" + a + "' (see --help)");
    std::string name = a.substr(2), value;
    const size_t eq = name.find('=');
    const bool inline_value = eq != std::string::npos;
    if (inline_value) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    Flag* f = Find(name);
    if (!f) throw ConfigError("unknown flag --" + name + " (see --help)", "--" + name);
    if (name == "help") return false;
    if (f->takes_value && !inline_value) {
      if (i + 1 >= argc)
        throw ConfigError("--" + name + " needs a value (" + f->arg + ")", "--" + name);
      value = argv[++i];
    }
    if (!f->takes_value && inline_value)
      throw ConfigError("--" + name + " takes no value", "--" + name);
    f->set(value);
    f->given = true;
  }
  return true;
}

bool FlagSet::Given(const std::string& name) const {
  const Flag* f = Find(name);
  return f && f->given;
}

void FlagSet::Require(const std::string& name) const {
  if (!Given(name)) throw ConfigError("--" + name + " is required (see --help)", "--" + name);
}

std::string FlagSet::Usage() const {
  std::string out = "usage: " + program_ + " [flags]\n" + summary_ + "\n\nflags:\n";
  for (const Flag& f : flags_) {
    std::string left = "  --" + f.name + (f.takes_value ? " " + f.arg : "");
    left.resize(std::max<size_t>(left.size() + 2, 26), ' ');
    out += left + f.help + "\n";
  }
  return out;
}

void ScenarioFlags::AddTo(FlagSet* f) {
  f->String("config", &config, "FILE", "scenario YAML overriding the embedded paper scenario");
  f->Parsed("set", "KEY=VALUE",
            "one scenario key over --config (repeatable; VALUE in YAML: --set seed=3, --set "
            "network.radio={model: distance})",
            [this](const std::string& v) { sets.push_back(ParseKeyValue(v)); });
  f->Int("uavs", &uavs, 1, 1000, "N", "team size (team.uavs)");
  f->Int("steps", &steps, 1, 100000000, "K", "steps to run (steps)");
  f->Uint64("seed", &seed, "S", "scenario seed (seed)");
  f->Double("loss", &loss, 0, 1, "P", "link loss probability (comm.loss)");
  f->Bool("dump-config", &dump_config, "print the resolved scenario as YAML and exit");
  f->Bool("radio-table", &radio_table,
          "print the distance radio's loss p(d) from 0 m to its range, as JSON (the network "
          "lab's controller programs its bridge from it), and exit");
  f->Bool("json", &json,
          "with --dump-config: the scenario as JSON; with --check: the verdict as one JSON object "
          "on stdout ({\"ok\": true}, or the error's key, value, rule and message)");
}

void ScenarioFlags::CheckJsonUse(bool check) const {
  if (json && !dump_config && !check)
    throw ConfigError("--json takes effect only with --dump-config or --check", "--json");
}

std::string ScenarioFlags::Dump(const Scenario& s) const {
  if (radio_table) return RadioTableJson(s);
  return json ? DumpScenarioJson(s) : DumpScenario(s);
}

int ScenarioFlags::CheckPassed() const {
  if (json) std::fputs(CheckResultJson(nullptr).c_str(), stdout);
  return 0;
}

bool WantsCheckJson(int argc, char** argv) {
  bool check = false, json = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    check = check || a == "--check";
    json = json || a == "--json";
  }
  return check && json;
}

int ReportError(const std::string& program, int argc, char** argv, const std::exception& e) {
  if (WantsCheckJson(argc, argv))
    std::fputs(CheckResultJson(&e).c_str(), stdout);
  else
    std::fprintf(stderr, "%s: %s\n", program.c_str(), e.what());
  return static_cast<int>(dynamic_cast<const ConfigError*>(&e) ? ExitCode::kBadInput
                                                               : ExitCode::kFailure);
}

Scenario ScenarioFlags::Resolve() const {
  if (config.empty())
    return Override(sets.empty() ? DefaultScenario() : LoadScenarioFromString("", "--set", sets),
                    "command line");
  return Override(LoadScenarioFile(config, sets), config + " + command line");
}

Scenario ScenarioFlags::Override(Scenario s, const std::string& source) const {
  if (uavs) s.team.uavs = *uavs;
  if (steps) s.steps = *steps;
  if (seed) s.seed = *seed;
  if (loss) s.comm.loss = *loss;
  ValidateScenario(s, source);
  return s;
}

}  // namespace wildfire
