// wildfire_sim: the whole world in one process (no DDS). See sim/world.h.
#include <csignal>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <string>

#include "config/cli.h"
#include "config/load_scenario.h"
#include "io/console.h"
#include "io/fire_inputs.h"
#include "io/run_recorder.h"
#include "sim/world.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

std::string DefaultOutDir() {
  char buf[64];
  const std::time_t t = std::time(nullptr);
  std::strftime(buf, sizeof buf, "runs/sim-%Y%m%d-%H%M%S", std::localtime(&t));
  return buf;
}

int Run(const wildfire::Scenario& s, const wildfire::CliOptions& o) {
  using namespace wildfire;
  const std::string warnings = ScenarioWarnings(s);
  if (!warnings.empty() && !o.quiet) std::fputs(warnings.c_str(), stderr);
  const auto t0 = std::chrono::steady_clock::now();
  World world(s, LoadRosGrid(s));
  RunRecorder rec(o.out_dir.empty() ? DefaultOutDir() : o.out_dir, s);
  rec.Event(0, "start", -1, "seed " + std::to_string(s.seed));
  ProgressLine progress(!o.quiet && s.output.progress);
  progress.Update(0, s.steps, rec.Record(0, world.view(), world.uavs()));
  while (world.step() < s.steps && !g_stop) {
    world.Step();
    progress.Update(world.step(), s.steps, rec.Record(world.step(), world.view(), world.uavs()));
  }
  progress.Done();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rec.Event(world.step(), g_stop ? "interrupted" : "finished", -1, "");
  char extra[160];
  std::snprintf(extra, sizeof extra, "{\"mode\": \"in-process\", \"wall_s\": %.3f, \"steps_per_s\": %.1f, \"completed\": %s}",
                wall, wall > 0 ? world.step() / wall : 0.0, g_stop ? "false" : "true");
  rec.Finish(extra);
  if (!o.quiet) PrintSummaryTable(stdout, rec.summary(), wall, rec.dir());
  if (!g_stop && s.output.plots) RenderPlots(rec.dir(), o.quiet);
  if (!o.quiet) std::printf("results in %s\n", rec.dir().c_str());
  return g_stop ? 130 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace wildfire;
  const std::set<std::string> flags = {"config", "out",   "uavs",        "steps", "seed", "loss",
                                       "quiet",  "no-plots", "dump-config", "help"};
  try {
    const CliOptions o = ParseCli(argc, argv, flags);
    if (o.help) {
      std::fputs(CliUsage("wildfire_sim", "Runs the paper's UAV team tracking a wildfire, all in one process (no DDS),\n"
                          "and writes the run directory (metrics.csv, uavs.csv, fire/*.npy, figures/).", flags).c_str(), stdout);
      return 0;
    }
    const Scenario s = ResolveScenario(o);
    if (o.dump_config) {
      std::fputs(DumpScenario(s).c_str(), stdout);
      return 0;
    }
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    return Run(s, o);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "wildfire_sim: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wildfire_sim: %s\n", e.what());
    return 1;
  }
}
