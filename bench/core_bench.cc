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

int main(int argc, char** argv) {
  using namespace wildfire;
  using Clock = std::chrono::steady_clock;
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
    Scenario s = sf.Resolve();
    const Camera cam = Camera::FromConfig(s.camera);
    auto secs = [](Clock::time_point a, Clock::time_point b) {
      return std::chrono::duration<double>(b - a).count();
    };

    // 0. The agents' half alone, on one thread and on two.
    double t_threads[3] = {0, 0, 0};
    for (int threads : {1, 2}) {
      World w(s, LoadRosGrid(s), threads);
      while (w.step() < s.steps) {
        const auto a = Clock::now();
        w.StepAgents();
        t_threads[threads] += secs(a, Clock::now());
        w.StepClock();
      }
    }

    // 1. The bare world, parts timed.
    double t_agents = 0, t_fire = 0, t_metrics = 0;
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
      t_agents += secs(a, b);
      t_fire += secs(b, c);
      t_metrics += secs(c, d);
    }
    const double t_world = secs(t0, Clock::now());

    // 2. The same scenario as wildfire_sim runs it, run directory included.
    const auto t1 = Clock::now();
    {
      RunRecorder rec(out_dir, s);
      World w(s, LoadRosGrid(s), 2, &rec);
      while (!w.finished()) w.Step();
      w.Flush();
      rec.Finish({});
    }
    const double t_full = secs(t1, Clock::now());

    const double k = s.steps;
    std::printf("in-process scenario: %d UAVs, %d steps, %g m cells\n", s.team.uavs, s.steps,
                s.field.cell_m);
    std::printf("  world + metrics (no output)  %8.3f s   %8.0f steps/s\n", t_world, k / t_world);
    std::printf("  as wildfire_sim (with output)%8.3f s   %8.0f steps/s\n", t_full, k / t_full);
    std::printf(
        "  clock (frame, tick, radio)   %8.1f us/step (%zu sources, %zu front points at the end)\n",
        1e6 * t_fire / k, world.fire().sources().size(), world.fire().front_points());
    std::printf("  agents and fire, 2 threads   %8.1f us/step (%.1f us/step/UAV with the fire)\n",
                1e6 * t_agents / k, 1e6 * t_agents / k / s.team.uavs);
    std::printf("  metrics                      %8.1f us/step\n", 1e6 * t_metrics / k);
    std::printf("  agents' half (+ fire), 1 thread %5.3f s; 2 threads %.3f s (%.2fx)\n",
                t_threads[1], t_threads[2], t_threads[1] / t_threads[2]);
    std::printf("  output (rows, npy)           %8.1f us/step\n", 1e6 * (t_full - t_world) / k);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wildfire_bench: %s\n", e.what());
    return 1;
  }
}
