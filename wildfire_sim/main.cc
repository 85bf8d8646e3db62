// wildfire_sim: the whole world in one process, no DDS (see sim/world.h).
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <string>

#include "config/flags.h"
#include "config/load_scenario.h"
#include "io/console.h"
#include "io/fire_inputs.h"
#include "io/run_recorder.h"
#include "plots.h"
#include "sim/world.h"
#include "util/exit_code.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

struct SimOptions {
  wildfire::ScenarioFlags scenario;
  std::string out_dir;
  bool quiet = false, no_plots = false;
};

std::string DefaultOutDir() {
  char buf[64];
  const std::time_t t = std::time(nullptr);
  std::strftime(buf, sizeof buf, "runs/sim-%Y%m%d-%H%M%S", std::localtime(&t));
  return buf;
}

wildfire::ExitCode Run(const wildfire::Scenario& s, const SimOptions& o) {
  using namespace wildfire;
  const std::string warnings = ScenarioWarnings(s);
  if (!warnings.empty() && !o.quiet) std::fputs(warnings.c_str(), stderr);
  const auto t0 = std::chrono::steady_clock::now();
  RunRecorder rec(o.out_dir.empty() ? DefaultOutDir() : o.out_dir, s);
  World world(s, LoadRosGrid(s), 2, &rec);
  ProgressLine progress(!o.quiet && s.output.progress);
  progress.Update(0, s.steps, rec.last());
  while (!world.finished() && !g_stop) {
    world.Step();
    progress.Update(world.step(), s.steps, rec.last());
  }
  world.Flush();
  progress.Done();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (g_stop) rec.Event(world.step(), "interrupted", -1, "");
  rec.Finish({{"mode", "in-process"},
              {"wall_s", std::round(wall * 1000) / 1000},
              {"steps_per_s", wall > 0 ? std::round(10 * world.step() / wall) / 10 : 0.0},
              {"completed", !g_stop}});
  if (!o.quiet) PrintSummaryTable(stdout, rec.summary(), wall, rec.dir());
  if (!g_stop && s.output.plots && !o.no_plots) RenderPlots(rec.dir(), o.quiet);
  if (!o.quiet) std::printf("results in %s\n", rec.dir().c_str());
  return g_stop ? ExitCode::kInterrupted : ExitCode::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace wildfire;
  // First thing: a stop that comes while the scenario loads still ends the run with its
  // summary ("completed": false), not by the default action with nothing written.
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  SimOptions o;
  FlagSet flags("wildfire_sim",
                "Runs the paper's UAV team tracking a wildfire, all in one process (no DDS),\n"
                "and writes the run directory (metrics.csv, uavs.csv, fire/*.npy, figures/).");
  o.scenario.AddTo(&flags);
  flags.String("out", &o.out_dir, "DIR", "run directory to write (default runs/sim-<time>)");
  flags.Bool("quiet", &o.quiet, "no progress line or summary table");
  flags.Bool("no-plots", &o.no_plots, "do not render figures at the end");
  bool check_only = false;
  flags.Bool("check", &check_only,
             "check every flag and the scenario, then exit (0, or 2 with the message) without "
             "running (--json: as one JSON object on stdout)");
  try {
    if (!flags.Parse(argc, argv)) {
      std::fputs(flags.Usage().c_str(), stdout);
      return 0;
    }
    o.scenario.CheckJsonUse(check_only);
    const Scenario s = o.scenario.Resolve();
    if (o.scenario.Dumps()) {
      std::fputs(o.scenario.Dump(s).c_str(), stdout);
      return 0;
    }
    if (check_only) return o.scenario.CheckPassed();
    return static_cast<int>(Run(s, o));
  } catch (const std::exception& e) {  // a ConfigError exits 2, any other 1 (--check --json: JSON)
    return ReportError("wildfire_sim", argc, argv, e);
  }
}
