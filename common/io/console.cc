#include "io/console.h"

#include <unistd.h>

namespace wildfire {

ProgressLine::ProgressLine(bool enabled)
    : active_(enabled && isatty(STDERR_FILENO)),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void ProgressLine::Update(int step, int steps, const TeamMetrics& m) {
  if (!active_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(100) && step != steps) return;
  last_ = now;
  const double s = std::chrono::duration<double>(now - start_).count();
  std::fprintf(
      stderr, "\rstep %6d/%d  cost %.5g  border covered %5.1f%%  alive %d  %.0f steps/s   ", step,
      steps, m.cost, 100.0 * m.border_covered_frac, m.agents_alive, s > 0 ? step / s : 0.0);
  std::fflush(stderr);
}

void ProgressLine::Done() {
  if (active_) std::fprintf(stderr, "\n");
}

void PrintSummaryTable(FILE* out, const RunSummary& sum, double wall_s, const std::string& dir) {
  const double mean_cost = sum.rows ? sum.cost_sum / sum.rows : 0.0;
  const double mean_border = sum.rows ? sum.border_sum / sum.rows : 0.0;
  std::fprintf(out, "\n  %-34s %d\n", "steps", sum.last_step);
  std::fprintf(out, "  %-34s %.2f s (%.0f steps/s)\n", "wall time", wall_s,
               wall_s > 0 ? sum.last_step / wall_s : 0.0);
  std::fprintf(out, "  %-34s %.6g (mean %.6g)\n", "coverage cost, final", sum.final_cost,
               mean_cost);
  std::fprintf(out, "  %-34s %.1f%%", "border covered, mean", 100 * mean_border);
  if (sum.rows_from)
    std::fprintf(out, " (from step 1500: %.1f%%)", 100 * sum.border_sum_from / sum.rows_from);
  std::fprintf(out, "\n  %-34s %.1f m (after step 500: %.1f m)\n", "minimum separation",
               sum.min_sep_m, sum.min_sep_after_m);
  std::fprintf(out, "  %-34s %d\n", "all UAVs see fire from step", sum.all_see_fire_step);
  std::fprintf(out, "  %-34s", "altitude range");
  for (const auto& [step, r] : sum.altitude_at)
    if (step > 0) std::fprintf(out, "  @%d %.0f-%.0f m", step, r.min_m, r.max_m);
  std::fprintf(out, "\n  %-34s %zu", "agents lost", sum.losses.size());
  for (const auto& l : sum.losses) {
    std::fprintf(out, "  (uav %d at step %d", l.uav_id, l.step);
    if (l.rejoined_step >= 0) std::fprintf(out, ", rejoined at %d", l.rejoined_step);
    if (l.recovery_steps >= 0)
      std::fprintf(out, ", coverage back in %d steps)", l.recovery_steps);
    else
      std::fprintf(out, ", coverage not back)");
  }
  std::fprintf(out, "\n  %-34s %ld delivered, %ld dropped\n", "messages", sum.msgs_delivered,
               sum.msgs_dropped);
  std::fprintf(out, "  %-34s %s\n\n", "results", dir.c_str());
}

}  // namespace wildfire
