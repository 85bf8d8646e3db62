// Times the in-process paper scenario and its parts: the clock (frame, tick, radio),
// the agents with the fire beside them, the metrics, and the run-directory output.
// Usage: wildfire_bench [--config FILE] [--steps K] [--uavs N]
#include <chrono>
#include <cstdio>

#include "config/flags.h"
#include "config/load_scenario.h"
#include "io/fire_inputs.h"
#include "io/run_recorder.h"
#include "metrics/team_metrics.h"
#include "sim/world.h"

namespace {

using namespace wildfire;
using Clock = std::chrono::steady_clock;

double Secs(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// The agents' half alone (the fire beside them) on `threads` threads [s].
double AgentsHalf(const Scenario& s, int threads) {
  double t = 0;
  World w(s, LoadRosGrid(s), threads);
  while (w.step() < s.steps) {
    const auto a = Clock::now();
    w.StepAgents();
    t += Secs(a, Clock::now());
    w.StepClock();
  }
  return t;
}

// The bare world with the metrics, its parts timed [s].
struct WorldTimes {
  double world = 0, agents = 0, fire = 0, metrics = 0;
  size_t sources = 0, front_points = 0;  // of the fire at the end
};

WorldTimes TimeWorld(const Scenario& s, const Camera& cam) {
  WorldTimes t;
  const auto t0 = Clock::now();
  World world(s, LoadRosGrid(s));
  FireStats stats;
  int rev = -1;
  std::vector<Vec3> poses;
  while (world.step() < s.steps) {
    const auto a = Clock::now();
    world.StepAgents();
    const auto b = Clock::now();
    world.StepClock();
    const auto c = Clock::now();
    if (world.view().revision() != rev) {
      stats = FireStats(cam, world.view());
      rev = world.view().revision();
    }
    poses.clear();
    for (const auto& u : world.uavs()) poses.push_back(u.p);
    volatile double sink = ComputeTeamMetrics(s, cam, world.view().grid(), stats, poses).cost;
    (void)sink;
    const auto d = Clock::now();
    t.agents += Secs(a, b);
    t.fire += Secs(b, c);
    t.metrics += Secs(c, d);
  }
  t.world = Secs(t0, Clock::now());
  t.sources = world.fire().sources().size();
  t.front_points = world.fire().front_points();
  return t;
}

// The scenario as wildfire_sim runs it, run directory included [s].
double TimeFull(const Scenario& s, const std::string& out_dir) {
  const auto t1 = Clock::now();
  RunRecorder rec(out_dir, s);
  World w(s, LoadRosGrid(s), 2, &rec);
  while (!w.finished()) w.Step();
  w.Flush();
  rec.Finish({});
  return Secs(t1, Clock::now());
}

}  // namespace

int main(int argc, char** argv) {
  try {
    ScenarioFlags sf;
    std::string out_dir = "/tmp/wildfire_bench_run";
    FlagSet flags("wildfire_bench", "Times the in-process scenario and its parts.");
    sf.AddTo(&flags);
    flags.String("out", &out_dir, "DIR", "run directory of the timed full run");
    if (!flags.Parse(argc, argv)) {
      std::fputs(flags.Usage().c_str(), stdout);
      return 0;
    }
    const Scenario s = sf.Resolve();
    const double one_thread = AgentsHalf(s, 1), two_threads = AgentsHalf(s, 2);
    const WorldTimes t = TimeWorld(s, Camera::FromConfig(s.camera));
    const double t_full = TimeFull(s, out_dir);
    const double k = s.steps;
    std::printf("in-process scenario: %d UAVs, %d steps, %g m cells\n", s.team.uavs, s.steps,
                s.field.cell_m);
    std::printf("  world + metrics (no output)  %8.3f s   %8.0f steps/s\n", t.world, k / t.world);
    std::printf("  as wildfire_sim (with output)%8.3f s   %8.0f steps/s\n", t_full, k / t_full);
    std::printf(
        "  clock (frame, tick, radio)   %8.1f us/step (%zu sources, %zu front points at the end)\n",
        1e6 * t.fire / k, t.sources, t.front_points);
    std::printf("  agents and fire, 2 threads   %8.1f us/step (%.1f us/step/UAV with the fire)\n",
                1e6 * t.agents / k, 1e6 * t.agents / k / s.team.uavs);
    std::printf("  metrics                      %8.1f us/step\n", 1e6 * t.metrics / k);
    std::printf("  agents' half (+ fire), 1 thread %5.3f s; 2 threads %.3f s (%.2fx)\n", one_thread,
                two_threads, one_thread / two_threads);
    std::printf("  output (rows, npy)           %8.1f us/step\n", 1e6 * (t_full - t.world) / k);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wildfire_bench: %s\n", e.what());
    return 1;
  }
}
