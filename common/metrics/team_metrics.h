// Global coverage cost and team metrics (the ground station's view), computed
// from the published fire view and the alive UAVs' positions at one step.
//
// Cells are counted by their centres: a cell is in Q when I >= I_min, on the
// border when I_min <= I < I_max, covered when its centre lies in some FOV.
//   cost           = sum_{Q} h_N(q) phi(q) cell^2         (eq. 10)
//   cost_uncovered = sum_{Q} w phi(q) cell^2              (no UAV anywhere)
// FireStats holds per-revision row prefix sums, so a step's metrics cost a
// sweep over the FOVs' row segments, not over the grid.
#pragma once

#include <cstdint>
#include <vector>

#include "config/scenario.h"
#include "model/coverage.h"
#include "model/fire_view.h"

namespace wildfire {

class FireStats {
 public:
  FireStats() = default;
  FireStats(const Camera& cam, const FireView& view) { Rebuild(cam, view); }
  // The sums of a new view, in the buffers of the last (no allocation once they are large
  // enough: the station rebuilds once per frame, about 1 MB of sums in the paper run).
  // `vector`: eight rows at a time where the CPU has AVX; false, the scalar loop (the
  // same bits: for tests).
  void Rebuild(const Camera& cam, const FireView& view, bool vector = true);

  int fire_cells() const { return fire_cells_; }
  int border_cells() const { return border_cells_; }
  double phi_sum() const { return phi_sum_; }
  const CellBox& box() const { return box_; }
  // Sums over cells [ix0, ix1] of row iy (clipped to the box).
  void RowSums(int iy, int ix0, int ix1, double* phi, int* fire, int* border) const;

 private:
  CellBox box_;
  // The prefix sums of row j at column c (c = 0: nothing yet): rows come in blocks of
  // kBlock, stored column by column, so that a block's rows are summed side by side.
  static constexpr int kBlock = 8;
  size_t At(int j, int c) const {
    return (static_cast<size_t>(j / kBlock) * (width_ + 1) + c) * kBlock + j % kBlock;
  }
  void RebuildBlock(const float* const* src, double scale, double i_min, double i_max, double kappa,
                    size_t base, bool vector);

  int width_ = 0;
  std::vector<double> phi_prefix_;
  std::vector<int> fire_prefix_, border_prefix_;
  std::vector<float> zeros_;  // the source of the lanes past the last row
  int fire_cells_ = 0, border_cells_ = 0;
  double phi_sum_ = 0.0;
};

struct TeamMetrics {
  double cost = 0, cost_uncovered = 0;
  int fire_cells = 0, border_cells = 0;
  double fire_covered_frac = 0, border_covered_frac = 0, phi_covered_frac = 0;
  double min_sep_m = 0;  // NaN with fewer than 2 UAVs
  int pairs_below_d = 0;
  int agents_alive = 0;
  int comm_components = 0;
  double mean_alt_m = 0;
  long msgs_delivered = 0, msgs_dropped = 0;
};

TeamMetrics ComputeTeamMetrics(const Scenario& s, const Camera& cam, const GridSpec& grid,
                               const FireStats& stats, const std::vector<Vec3>& alive);

}  // namespace wildfire
