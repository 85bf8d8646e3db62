#include "config/flags.h"

#include <gtest/gtest.h>

#include <fstream>

#include "config/load_scenario.h"

namespace wildfire {
namespace {

// Parses `args` (program name first) into a FlagSet built by `declare`; returns the error or "".
template <class Declare>
std::string ErrorOf(std::vector<std::string> args, Declare declare) {
  FlagSet f("prog", "test");
  declare(&f);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  try {
    f.Parse(static_cast<int>(argv.size()), argv.data());
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(FlagsTest, ScenarioFlagsOverrideTheFile) {
  const std::string path = ::testing::TempDir() + "/flags_test.yaml";
  std::ofstream(path) << "steps: 50\nseed: 3\n";
  ScenarioFlags sf;
  FlagSet f("prog", "test");
  sf.AddTo(&f);
  std::vector<std::string> args = {"prog", "--config",    path,     "--steps",
                                   "20",   "--loss=0.25", "--uavs", "4"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  ASSERT_TRUE(f.Parse(static_cast<int>(argv.size()), argv.data()));
  const Scenario s = sf.Resolve();
  EXPECT_EQ(s.steps, 20);
  EXPECT_EQ(s.seed, 3u);
  EXPECT_DOUBLE_EQ(s.comm.loss, 0.25);
  EXPECT_EQ(s.team.uavs, 4);
  EXPECT_FALSE(sf.dump_config);
}

TEST(FlagsTest, BadFlagsAreNamedWithTheRule) {
  ScenarioFlags sf;
  auto scenario = [&](FlagSet* f) { sf.AddTo(f); };
  EXPECT_EQ(ErrorOf({"p", "--loss", "2"}, scenario), "--loss = 2: must be in [0, 1]");
  EXPECT_EQ(ErrorOf({"p", "--uavs", "x"}, scenario), "--uavs = x: must be an integer in [1, 1000]");
  EXPECT_EQ(ErrorOf({"p", "--uavs", "0"}, scenario), "--uavs = 0: must be an integer in [1, 1000]");
  EXPECT_EQ(ErrorOf({"p", "--domain", "5"}, scenario), "unknown flag --domain (see --help)");
  EXPECT_EQ(ErrorOf({"p", "--steps"}, scenario), "--steps needs a value (K)");
  EXPECT_EQ(ErrorOf({"p", "--dump-config=1"}, scenario), "--dump-config takes no value");
  EXPECT_EQ(ErrorOf({"p", "stray"}, scenario), "unexpected argument 'stray' (see --help)");
  std::string mode = "a";
  auto choice = [&](FlagSet* f) { f->Choice("mode", &mode, {"a", "b"}, "the mode"); };
  EXPECT_EQ(ErrorOf({"p", "--mode", "c"}, choice), "--mode = c: must be one of a|b");
  EXPECT_EQ(ErrorOf({"p", "--mode", "b"}, choice), "");
  EXPECT_EQ(mode, "b");
  std::string name;
  auto str = [&](FlagSet* f) { f->String("name", &name, "N", "a name"); };
  EXPECT_EQ(ErrorOf({"p", "--name="}, str), "--name needs a non-empty value (N)");
}

TEST(FlagsTest, DefaultsStayRequiredAndHelpWork) {
  int domain = 7;
  double deadline = 1.5;
  FlagSet f("prog", "what it does");
  f.Int("domain", &domain, 0, 232, "D", "the domain");
  f.Double("deadline", &deadline, 0.001, 100, "S", "a deadline");
  std::vector<std::string> args = {"prog"};
  std::vector<char*> argv{args[0].data()};
  ASSERT_TRUE(f.Parse(1, argv.data()));
  EXPECT_EQ(domain, 7) << "an absent flag keeps the field's default";
  EXPECT_DOUBLE_EQ(deadline, 1.5);
  EXPECT_FALSE(f.Given("domain"));
  try {
    f.Require("domain");
    FAIL() << "a required flag that is absent must throw";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "--domain is required (see --help)");
  }
  std::vector<std::string> help = {"prog", "--help"};
  std::vector<char*> hv{help[0].data(), help[1].data()};
  EXPECT_FALSE(f.Parse(2, hv.data()));
  const std::string usage = f.Usage();
  EXPECT_NE(usage.find("--domain D"), std::string::npos) << usage;
  EXPECT_NE(usage.find("what it does"), std::string::npos);
}

}  // namespace
}  // namespace wildfire
