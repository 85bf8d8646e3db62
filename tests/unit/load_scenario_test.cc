#include "config/load_scenario.h"

#include <gtest/gtest.h>

#include <fstream>

namespace wildfire {
namespace {

std::string ErrorOf(const std::string& yaml) {
  try {
    LoadScenarioFromString(yaml, "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(LoadScenarioTest, EmptyFileGivesTheDefault) {
  EXPECT_EQ(DumpScenario(LoadScenarioFromString("", "x")), DumpScenario(DefaultScenario()));
}

TEST(LoadScenarioTest, OverridesAnySubset) {
  const Scenario s = LoadScenarioFromString(
      "seed: 9\ncamera:\n  w: 0.07\ncontrol:\n  rendezvous:\n    z_m: 70\n", "x");
  EXPECT_EQ(s.seed, 9u);
  EXPECT_DOUBLE_EQ(s.camera.w, 0.07);
  EXPECT_DOUBLE_EQ(s.control.rendezvous.z(), 70);
  EXPECT_DOUBLE_EQ(s.control.rendezvous.x(), 500);
  EXPECT_EQ(s.steps, 6000);
}

TEST(LoadScenarioTest, DumpLoadsBackToTheSameConfig) {
  Scenario s = DefaultScenario();
  s.seed = 123456789012345ULL;
  s.fire.wind_dir_mean_rad = 0.1 + 1e-13;
  s.fire.ros_raster = "some \"file\".npy";
  s.output.plots = false;
  const std::string text = DumpScenario(s);
  const Scenario back = LoadScenarioFromString(text, "dump");
  EXPECT_EQ(DumpScenario(back), text);
  EXPECT_EQ(back.fire.wind_dir_mean_rad, s.fire.wind_dir_mean_rad);
  EXPECT_EQ(back.fire.ros_raster, s.fire.ros_raster);
}

TEST(LoadScenarioTest, PaperYamlEqualsTheEmbeddedDefault) {
  EXPECT_EQ(DumpScenario(LoadScenarioFile(WILDFIRE_PAPER_YAML)), DumpScenario(DefaultScenario()));
}

TEST(LoadScenarioTest, UnknownKeyNamesTheKeyAndItsSiblings) {
  const std::string e = ErrorOf("camera:\n  thetaa_deg: 30\n");
  EXPECT_NE(e.find("test.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'camera.thetaa_deg'"), std::string::npos) << e;
  EXPECT_NE(e.find("theta1_deg"), std::string::npos) << e;
  EXPECT_NE(ErrorOf("bogus: 1\n").find("unknown key 'bogus'"), std::string::npos);
}

TEST(LoadScenarioTest, WrongTypeNamesKeyValueAndRule) {
  EXPECT_EQ(ErrorOf("camera:\n  theta1_deg: abc\n"),
            "test.yaml: camera.theta1_deg = abc: must be a number");
  EXPECT_EQ(ErrorOf("steps: 2.5\n"), "test.yaml: steps = 2.5: must be an integer");
  EXPECT_EQ(ErrorOf("output:\n  plots: 3\n"), "test.yaml: output.plots = 3: must be true or false");
  EXPECT_EQ(ErrorOf("steps: true\n"), "test.yaml: steps = true: must be an integer");
  EXPECT_NE(ErrorOf("camera: 5\n").find("camera"), std::string::npos);
  EXPECT_NE(ErrorOf("camera:\n  w: [1, 2]\n").find("camera.w = <sequence>"), std::string::npos);
}

TEST(LoadScenarioTest, OutOfRangeNamesKeyValueAndRule) {
  EXPECT_EQ(ErrorOf("camera:\n  theta1_deg: -3\n"),
            "test.yaml: camera.theta1_deg = -3: must be in (0, 90)");
  EXPECT_EQ(ErrorOf("comm:\n  loss: 1.5\n"), "test.yaml: comm.loss = 1.5: must be in [0, 1]");
  EXPECT_EQ(ErrorOf("steps: 0\n"), "test.yaml: steps = 0: must be >= 1");
  EXPECT_EQ(ErrorOf("dt_s: .nan\n"), "test.yaml: dt_s = .nan: must be in (0, 10)");
  EXPECT_NE(ErrorOf("seed: -1\n").find("seed = -1"), std::string::npos);
}

TEST(LoadScenarioTest, CrossFieldRules) {
  EXPECT_NE(ErrorOf("camera:\n  w: 0.01\n").find("camera.w = 0.01"), std::string::npos);
  EXPECT_NE(ErrorOf("camera:\n  i_min: 200\n").find("must be < camera.i_max"), std::string::npos);
  EXPECT_NE(ErrorOf("control:\n  z_min_m: 5\n").find("control.z_min_m = 5"), std::string::npos);
  EXPECT_NE(ErrorOf("field:\n  cell_m: 3\n").find("must divide"), std::string::npos);
  // The start disc grows with the team; grown past the field's edge, the message says what to set.
  EXPECT_EQ(ErrorOf("team:\n  uavs: 500\n"), "");
  const std::string big = ErrorOf("team:\n  uavs: 1000\n");
  EXPECT_NE(big.find("team.uavs = 1000"), std::string::npos) << big;
  EXPECT_NE(big.find("radius 315 m"), std::string::npos) << big;
  EXPECT_NE(big.find("leaves the field"), std::string::npos) << big;
  EXPECT_EQ(ErrorOf("team:\n  uavs: 1000\n  start_x_m: 500\n  start_y_m: 500\n"), "");
  // A packet's delay is uniform in [delay - jitter, delay + jitter]: never negative.
  EXPECT_EQ(ErrorOf("network:\n  delay_ms: 40\n  jitter_ms: 10\n"), "");
  EXPECT_EQ(ErrorOf("network:\n  delay_ms: 10\n  jitter_ms: 10\n"), "");
  EXPECT_NE(ErrorOf("network:\n  delay_ms: 10\n  jitter_ms: 20\n")
                .find("network.jitter_ms = 20.0: must not exceed network.delay_ms"),
            std::string::npos);
}

TEST(LoadScenarioTest, RadioSection) {
  const std::string on = "network:\n  radio:\n    model: distance\n";
  EXPECT_EQ(ErrorOf(on + "    loss_at_range: 0.6\n    exponent: 2\n    range_m: 90\n"), "");
  EXPECT_EQ(ErrorOf(on + "    loss_at_range: 1.2\n"),
            "test.yaml: network.radio.loss_at_range = 1.2: must be in [0, 1]");
  EXPECT_EQ(ErrorOf(on + "    loss_at_range: -0.1\n"),
            "test.yaml: network.radio.loss_at_range = -0.1: must be in [0, 1]");
  EXPECT_EQ(ErrorOf(on + "    exponent: 0\n"),
            "test.yaml: network.radio.exponent = 0: must be > 0");
  EXPECT_NE(ErrorOf(on + "    range: 90\n").find("unknown key 'network.radio.range'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("network:\n  radio:\n    model: cone\n").find("network.radio.model = cone"),
            std::string::npos);
  // The network applies the loss under the distance radio: the agents' own loss must be off.
  EXPECT_NE(ErrorOf(on + "comm:\n  loss: 0.1\n").find("comm.loss = 0.1: must be 0 with"),
            std::string::npos);
  Scenario s = LoadScenarioFromString(on, "test.yaml");
  EXPECT_TRUE(RadioByDistance(s.network));
  EXPECT_EQ(HearingRangeM(s), s.comm.range_m);  // range_m 0: comm.range_m
  s.network.radio.range_m = 70;
  EXPECT_EQ(HearingRangeM(s), 70);
  s.network.radio.model = "fixed";
  EXPECT_EQ(HearingRangeM(s), s.comm.range_m);
}

TEST(LoadScenarioTest, ChannelSection) {
  const std::string ch = "network:\n  radio:\n    channel:\n";
  EXPECT_EQ(ErrorOf(ch + "      mac: csma\n      rate_mbps: 1\n      queue_packets: 5\n"), "");
  EXPECT_EQ(ErrorOf(ch + "      mac: tdma\n"),
            "test.yaml: network.radio.channel.mac = tdma: must be one of none, aloha, csma");
  EXPECT_EQ(ErrorOf(ch + "      rate_mbps: 0\n"),
            "test.yaml: network.radio.channel.rate_mbps = 0: must be in (0, 100000)");
  EXPECT_EQ(ErrorOf(ch + "      rate_mbps: -6\n"),
            "test.yaml: network.radio.channel.rate_mbps = -6: must be in (0, 100000)");
  EXPECT_EQ(ErrorOf(ch + "      queue_packets: 0\n"),
            "test.yaml: network.radio.channel.queue_packets = 0: must be in [1, 100000]");
  EXPECT_NE(ErrorOf(ch + "      slots: 3\n").find("unknown key 'network.radio.channel.slots'"),
            std::string::npos);
  EXPECT_FALSE(ChannelOn(DefaultScenario().network)) << "mac: none by default";
  EXPECT_TRUE(ChannelOn(LoadScenarioFromString(ch + "      mac: aloha\n", "test.yaml").network));
}

TEST(LoadScenarioTest, BeaconPeriod) {
  EXPECT_EQ(ErrorOf("comm:\n  beacon_period_s: 0.5\n"), "");
  EXPECT_NE(ErrorOf("comm:\n  beacon_period_s: 0.25\n").find("must be a whole number of steps"),
            std::string::npos);
  EXPECT_NE(ErrorOf("comm:\n  beacon_period_s: 0.05\n").find("must be a whole number of steps"),
            std::string::npos);
  EXPECT_NE(ErrorOf("comm:\n  beacon_period_s: 2\n").find("must not exceed comm.max_age_s"),
            std::string::npos);
  const Scenario s = LoadScenarioFromString("comm:\n  beacon_period_s: 0.5\n", "test.yaml");
  EXPECT_EQ(BeaconEverySteps(s), 5);
  EXPECT_EQ(BeaconEverySteps(DefaultScenario()), 1);
  // Each UAV beacons once a period, at its seeded phase: 100 UAVs spread over the 5 steps.
  std::vector<int> per_phase(5, 0);
  for (int id = 0; id < 100; ++id) {
    const int phase = BeaconPhase(s, id);
    ASSERT_GE(phase, 0);
    ASSERT_LT(phase, 5);
    ++per_phase[static_cast<size_t>(phase)];
    int beacons = 0;
    for (int k = 0; k < 50; ++k) beacons += IsBeaconStep(s, k, id);
    EXPECT_EQ(beacons, 10) << id;
  }
  for (int n : per_phase) EXPECT_GT(n, 8) << "the phases spread the team over the period";
  for (int k = 0; k < 7; ++k) EXPECT_TRUE(IsBeaconStep(DefaultScenario(), k, 3));
}

// Limited flight time (control/battery.h): the team's spares, the pads, the sortie.
TEST(LoadScenarioTest, BadBatteriesAreRefusedNamingTheKey) {
  EXPECT_NE(ErrorOf("battery: {enabled: true, capacity_wh: 4}\n").find("battery.capacity_wh"),
            std::string::npos)
      << ErrorOf("battery: {enabled: true, capacity_wh: 4}\n");
  EXPECT_NE(ErrorOf("battery: {enabled: true, capacity_wh: 4}\n").find("farthest ignition"),
            std::string::npos);
  EXPECT_NE(ErrorOf("battery: {enabled: true, spares: 10}\n").find("battery.spares"),
            std::string::npos);
  EXPECT_NE(ErrorOf("battery: {enabled: true}\nteam: {start_min_spacing_m: 40}\n")
                .find("team.start_min_spacing_m"),
            std::string::npos);
  EXPECT_NE(ErrorOf("battery: {capacity_wh: 0}\n").find("battery.capacity_wh"), std::string::npos);
  EXPECT_NE(ErrorOf("battery: {volts: 12}\n").find("battery.volts"), std::string::npos);
  // The same small battery, not enabled, is not checked against the fire.
  EXPECT_EQ(ErrorOf("battery: {capacity_wh: 4}\n"), "");
}

TEST(LoadScenarioTest, MissingAndUnparsableFiles) {
  try {
    LoadScenarioFile("/nonexistent/scenario.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/scenario.yaml: cannot open scenario file");
  }
  EXPECT_NE(ErrorOf("camera: [unclosed\n").find("test.yaml: not valid YAML"), std::string::npos);
  EXPECT_NE(ErrorOf("- 1\n- 2\n").find("top level must be a map"), std::string::npos);
}

std::string SetErrorOf(const std::string& yaml, const std::vector<KeyValue>& sets) {
  try {
    LoadScenarioFromString(yaml, "test.yaml", sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(LoadScenarioTest, SetOverridesTheFileKeyByKey) {
  const Scenario s = LoadScenarioFromString(
      "seed: 9\ncamera:\n  w: 0.07\n", "test.yaml",
      {{"seed", "3"},
       {"camera.w", "0.08"},
       {"network.radio", "{model: distance, exponent: 3}"},
       {"network.partitions", "[{from_s: 1, until_s: 2, groups: [[0], [1]]}]"},
       {"seed", "4"}});
  EXPECT_EQ(s.seed, 4u);  // the last --set of a key wins
  EXPECT_DOUBLE_EQ(s.camera.w, 0.08);
  EXPECT_EQ(s.network.radio.model, "distance");
  EXPECT_DOUBLE_EQ(s.network.radio.exponent, 3);
  ASSERT_EQ(s.network.partitions.size(), 1u);
  EXPECT_DOUBLE_EQ(s.network.partitions[0].until_s, 2);
  // A --set of every key of a dump gives the dump back: the same loader, the same rules.
  EXPECT_EQ(DumpScenario(LoadScenarioFromString("", "x", {{"steps", "6000"}})),
            DumpScenario(DefaultScenario()));
}

TEST(LoadScenarioTest, SetIsAsStrictAsTheFile) {
  EXPECT_NE(SetErrorOf("", {{"camera.thetaa_deg", "30"}}).find("unknown key 'camera.thetaa_deg'"),
            std::string::npos);
  EXPECT_EQ(SetErrorOf("", {{"camera.theta1_deg", "abc"}}),
            "test.yaml: camera.theta1_deg = abc: must be a number");
  EXPECT_NE(SetErrorOf("", {{"seed", ""}}).find("--set seed=: has no value"), std::string::npos);
  EXPECT_NE(SetErrorOf("", {{"seed", "[1"}}).find("--set seed=[1: not valid YAML"),
            std::string::npos);
  EXPECT_NE(SetErrorOf("", {{"camera.w", "[1, 2]"}}).find("must be a scalar or a map"),
            std::string::npos);
  EXPECT_EQ(ParseKeyValue("a.b=c=d"), (KeyValue{"a.b", "c=d"}));
  for (const char* bad : {"seed", "=3"}) {
    try {
      ParseKeyValue(bad);
      FAIL() << bad;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("must be KEY=VALUE"), std::string::npos) << e.what();
    }
  }
}

TEST(LoadScenarioTest, HarderFiresLoadDumpAndRefuse) {
  const Scenario s = LoadScenarioFromString(
      "fire:\n  ignitions: [{x_m: 300, y_m: 400, t_s: 0}, {x_m: 700, y_m: 600, t_s: 120, points: "
      "8}]\n"
      "  wind_schedule: [{t_s: 60, speed_mean: 8, dir_mean_rad: 1.5}]\n"
      "  breaks: [{x0_m: 0, y0_m: 650, x1_m: 1000, y1_m: 650, width_m: 12}]\n",
      "test.yaml");
  ASSERT_EQ(s.fire.ignitions.size(), 2u);
  EXPECT_EQ(s.fire.ignitions[1].t_s, 120);
  EXPECT_EQ(s.fire.ignitions[1].points, 8);
  EXPECT_EQ(s.fire.ignitions[0].points, 5) << "a field left out takes its default";
  EXPECT_EQ(s.fire.wind_schedule.at(0).speed_mean, 8);
  EXPECT_EQ(s.fire.breaks.at(0).width_m, 12);
  const std::string text = DumpScenario(s);
  EXPECT_EQ(DumpScenario(LoadScenarioFromString(text, "dump")), text) << "loads back";
  EXPECT_NE(text.find("ignitions: [{x_m: 300.0, y_m: 400.0, t_s: 0.0, points: 5.0, radius_m: 5.0}"),
            std::string::npos)
      << text;
  EXPECT_EQ(ErrorOf("fire:\n  ignitions: [{x_m: 1300, y_m: 400}]\n"),
            "test.yaml: fire.ignitions[0].x_m = 1300.0, 400.0: the ignition must lie inside the "
            "field");
  EXPECT_NE(ErrorOf("fire:\n  wind_schedule: [{t_s: 60}, {t_s: 30}]\n")
                .find("fire.wind_schedule[1].t_s = 30.0: must be later than the change before it"),
            std::string::npos);
  EXPECT_NE(ErrorOf("fire:\n  ignitions: [{x_m: 1, y_m: 1, points: 2.5}]\n")
                .find("fire.ignitions[0].points = 2.5: must be a whole number"),
            std::string::npos);
  std::string many = "fire:\n  ignitions: [";
  for (int i = 0; i < 65; ++i) many += std::string(i ? ", " : "") + "{x_m: 1, y_m: 1}";
  EXPECT_NE(ErrorOf(many + "]\n").find("fire.ignitions = 65 ignitions: at most 64 ignitions"),
            std::string::npos)
      << ErrorOf(many + "]\n");
  EXPECT_NE(
      ErrorOf("fire:\n  breaks: [{x0_m: 1, wide: 3}]\n").find("unknown key 'fire.breaks[0].wide'"),
      std::string::npos);
  EXPECT_NE(
      ErrorOf("fire:\n  ignitions: {x_m: 1}\n").find("fire.ignitions = <map>: must be a list"),
      std::string::npos);
  EXPECT_NE(ErrorOf("fire:\n  ignitions: 3\n").find("must be a list of {x_m, y_m, t_s"),
            std::string::npos);
}

}  // namespace
}  // namespace wildfire
