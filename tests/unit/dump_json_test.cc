// --dump-config --json and --check --json: the JSON dump carries every key of the YAML dump
// with the same value, and a ConfigError names its key, value and rule.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "config/flags.h"
#include "config/load_scenario.h"

namespace wildfire {
namespace {

using nlohmann::json;

// Flattens nested YAML maps into {dotted key: node}.
void FlattenYaml(const YAML::Node& n, const std::string& prefix,
                 std::map<std::string, YAML::Node>* out) {
  for (const auto& kv : n) {
    const std::string key = prefix + kv.first.Scalar();
    if (kv.second.IsMap())
      FlattenYaml(kv.second, key + ".", out);
    else
      (*out)[key] = kv.second;
  }
}

void FlattenJson(const json& j, const std::string& prefix, std::map<std::string, json>* out) {
  for (const auto& [k, v] : j.items()) {
    if (v.is_object())
      FlattenJson(v, prefix + k + ".", out);
    else
      (*out)[prefix + k] = v;
  }
}

// The YAML node's value read as the JSON value's type, compared exactly.
::testing::AssertionResult SameValue(const std::string& key, const YAML::Node& y, const json& j) {
  bool same = false;
  if (j.is_boolean())
    same = y.as<bool>() == j.get<bool>();
  else if (j.is_number_unsigned())
    same = y.as<uint64_t>() == j.get<uint64_t>();
  else if (j.is_number_integer())
    same = y.as<long long>() == j.get<long long>();
  else if (j.is_number_float())
    same = y.as<double>() == j.get<double>();  // exact: both round-trip the double
  else if (j.is_string())
    same = y.IsScalar() && y.Scalar() == j.get<std::string>();
  else if (j.is_array() && y.IsSequence() && y.size() == j.size()) {
    same = true;
    for (size_t i = 0; i < y.size(); ++i) {
      const YAML::Node& p = y[i];
      const json& q = j[i];
      same = same && p["from_s"].as<double>() == q["from_s"].get<double>() &&
             p["until_s"].as<double>() == q["until_s"].get<double>() &&
             p["groups"].as<std::vector<std::vector<int>>>() ==
                 q["groups"].get<std::vector<std::vector<int>>>();
    }
  }
  if (same) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << key << ": YAML " << YAML::Dump(y) << " vs JSON " << j;
}

void ExpectSameKeysAndValues(const Scenario& s) {
  std::map<std::string, YAML::Node> from_yaml;
  FlattenYaml(YAML::Load(DumpScenario(s)), "", &from_yaml);
  std::map<std::string, json> from_json;
  FlattenJson(json::parse(DumpScenarioJson(s)), "", &from_json);
  ASSERT_FALSE(from_yaml.empty());
  for (const auto& [key, node] : from_yaml) {
    auto it = from_json.find(key);
    ASSERT_NE(it, from_json.end()) << key << " is in the YAML dump but not in the JSON";
    EXPECT_TRUE(SameValue(key, node, it->second));
  }
  EXPECT_EQ(from_json.size(), from_yaml.size()) << "the JSON has keys the YAML dump lacks";
}

TEST(DumpJsonTest, EveryYamlKeyHasTheSameValueInTheJson) {
  ExpectSameKeysAndValues(DefaultScenario());
}

TEST(DumpJsonTest, RoundTripsAwkwardValues) {
  Scenario s = DefaultScenario();
  s.seed = (1ULL << 62) + 7;
  s.fire.wind_dir_mean_rad = 0.1 + 1e-13;
  s.fire.ros_raster = "some \"file\"\\.npy";
  s.comm.loss = 0.3;
  s.network.scope = "all";
  s.network.partitions = {{10.5, 20, {{0, 1}, {2, 3}}}, {30, 40.25, {{0}, {1, 2, 3}}}};
  s.output.plots = false;
  ExpectSameKeysAndValues(s);
}

TEST(DumpJsonTest, KeysInTheYamlDumpsOrder) {
  const json j = json::parse(DumpScenarioJson(DefaultScenario()));
  // json (std::map) sorts keys; ordered parsing keeps the document's order.
  const nlohmann::ordered_json o =
      nlohmann::ordered_json::parse(DumpScenarioJson(DefaultScenario()));
  std::vector<std::string> top;
  for (const auto& [k, v] : o.items()) top.push_back(k);
  ASSERT_GE(top.size(), 3u);
  EXPECT_EQ(top[0], "seed");
  EXPECT_EQ(top[1], "steps");
  EXPECT_EQ(j["team"]["uavs"].get<int>(), DefaultScenario().team.uavs);
}

ConfigError ErrorOf(const std::string& yaml) {
  try {
    LoadScenarioFromString(yaml, "test.yaml");
  } catch (const ConfigError& e) {
    return e;
  }
  return ConfigError("no error");
}

TEST(DumpJsonTest, ConfigErrorNamesItsKeyValueAndRule) {
  const ConfigError range = ErrorOf("comm:\n  loss: 1.5\n");
  EXPECT_EQ(range.key(), "comm.loss");
  EXPECT_EQ(range.value(), std::optional<std::string>("1.5"));
  EXPECT_EQ(range.rule(), "must be in [0, 1]");
  const ConfigError unknown = ErrorOf("comm:\n  lss: 0\n");
  EXPECT_EQ(unknown.key(), "comm.lss");
  EXPECT_FALSE(unknown.value());
  const ConfigError cross = ErrorOf("team:\n  uavs: 1000\n  start_min_spacing_m: 100\n");
  EXPECT_EQ(cross.key(), "team.uavs");
  EXPECT_EQ(cross.value(), std::optional<std::string>("1000"));
}

TEST(DumpJsonTest, CheckResultIsOneJsonObject) {
  EXPECT_EQ(CheckResultJson(nullptr), "{\"ok\":true}\n");
  const ConfigError e = ErrorOf("team:\n  uavs: 0\n");
  const json j = json::parse(CheckResultJson(&e));
  EXPECT_EQ(j["ok"], false);
  EXPECT_EQ(j["key"], "team.uavs");
  EXPECT_EQ(j["value"], "0");
  EXPECT_EQ(j["rule"], "must be in [1, 1000]");
  EXPECT_EQ(j["message"], e.what());
  const std::runtime_error other("disk full");
  const json k = json::parse(CheckResultJson(&other));
  EXPECT_EQ(k["ok"], false);
  EXPECT_TRUE(k["key"].is_null());
  EXPECT_EQ(k["message"], "disk full");
}

TEST(DumpJsonTest, JsonIsAModifierOfDumpOrCheckOnly) {
  ScenarioFlags sf;
  sf.json = true;
  EXPECT_THROW(sf.CheckJsonUse(false), ConfigError);
  EXPECT_NO_THROW(sf.CheckJsonUse(true));
  sf.dump_config = true;
  EXPECT_NO_THROW(sf.CheckJsonUse(false));
  EXPECT_EQ(sf.Dump(DefaultScenario()), DumpScenarioJson(DefaultScenario()));
  sf.json = false;
  EXPECT_EQ(sf.Dump(DefaultScenario()), DumpScenario(DefaultScenario()));
}

TEST(DumpJsonTest, ErrorsAreJsonOnlyUnderCheckAndJson) {
  std::vector<std::string> args = {"prog", "--bogus", "--json", "--check"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  EXPECT_TRUE(WantsCheckJson(4, argv.data()));
  EXPECT_FALSE(WantsCheckJson(3, argv.data()));  // --check not among them
  ::testing::internal::CaptureStdout();
  const int rc = ReportError("prog", 4, argv.data(), ConfigError("bad", "--bogus"));
  const json j = json::parse(::testing::internal::GetCapturedStdout());
  EXPECT_EQ(rc, 2);
  EXPECT_EQ(j["key"], "--bogus");
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(ReportError("prog", 3, argv.data(), std::runtime_error("io")), 1);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "prog: io\n");
}

}  // namespace
}  // namespace wildfire
