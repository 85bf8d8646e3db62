// What the team saw of the fire over a run, for the benchmark (docs/model.md section 7). At
// each camera frame (the first step that uses it, with the team's positions then):
// - the cells in Q are marked as having burned, and those whose centre lies in some UAV's FOV
//   (z > 0) as seen while burning;
// - each ignition's fire is followed by continuity: Q's 8-connected pieces inherit the
//   ignitions of the previous frame's burning cells they hold, and an ignition joins the piece
//   over its own cell at the first frame (at or after its time) where that cell is in Q. An
//   ignition is seen at the first frame where a covered cell of Q belongs to a piece that
//   carries it (two fires grown into one piece are seen together).
#pragma once

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#include "config/scenario.h"
#include "model/coverage.h"
#include "model/fire_view.h"

namespace wildfire {

class FireWatch {
 public:
  // At most kMaxIgnitions ignitions (config/scenario.h, the loader's limit): a cell's fires
  // are one bit mask.
  static_assert(kMaxIgnitions <= 64);

  FireWatch(const Scenario& s, const Camera& cam, const GridSpec& grid);

  // A new frame, first used at `step`, with the positions of the UAVs in the roster then.
  void OnFrame(int step, const FireView& view, const std::vector<Vec3>& alive);

  int fire_cells_ever() const { return ever_; }
  int never_covered() const { return ever_ - covered_; }
  // Per ignition (IgnitionsOf order): the simulated time it was first seen, -1 never.
  const std::vector<double>& seen_s() const { return seen_s_; }
  const std::vector<Ignition>& ignitions() const { return ignitions_; }

 private:
  static constexpr uint8_t kBurned = 1, kSeen = 2;  // mark_ per cell

  // Labels Q's pieces in `box` and carries the fires over to them (tags_).
  void Follow(double t, const CellBox& box, const FireView& view);
  void See(double t, const CellBox& box, const FireView& view, const Vec3& p);
  int Root(int i);
  void MarkBurned(int cell) {
    if (!(mark_[cell] & kBurned)) {
      mark_[cell] |= kBurned;
      ++ever_;
    }
  }

  Camera cam_;
  GridSpec grid_;
  double dt_s_, i_min_;
  std::vector<Ignition> ignitions_;
  std::vector<int> ignition_cell_;  // grid index of each ignition's cell
  std::vector<bool> joined_;        // the ignition has joined a piece of Q
  std::vector<double> seen_s_;
  uint64_t seen_bits_ = 0, all_bits_ = 0;
  // Per cell, zeroed by calloc: the kernel's zero pages, so that only the pages of the fire's
  // box are ever touched (a vector's zero fill faulted in 9 MB at every start: +0.1 s of system
  // time in the paper run).
  template <typename T>
  using Cells = std::unique_ptr<T[], decltype(&std::free)>;
  template <typename T>
  static Cells<T> ZeroCells(int n) {
    void* p = std::calloc(static_cast<size_t>(n), sizeof(T));
    if (!p) throw std::bad_alloc();
    return Cells<T>(static_cast<T*>(p), &std::free);
  }
  Cells<uint8_t> mark_;      // kBurned, kSeen
  Cells<uint64_t> tags_;     // the fires of the cell's piece of Q (0 outside Q)
  std::vector<int> parent_;  // union-find over the frame's box (-1: not in Q)
  std::vector<uint64_t> piece_;
  int ever_ = 0, covered_ = 0;
  uint32_t last_sets_ = 0;  // view.sets() at the last frame
};

}  // namespace wildfire
