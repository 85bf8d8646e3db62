// The fire (docs/model.md section 2, paper eqs. 2-5).
//
// Front points move by eq. 4 with their own wind draw each step; a front point
// entering an unburned cell ignites it: the cell becomes a heat source at the
// point's position and a new front point is born there. A front point retires
// when its 3x3 neighbourhood has burned (or cannot) or it leaves the field.
//
// Harder fires (docs/model.md, section 2.5): several ignitions, each lit at its time
// (fire.ignitions; the front points of all are drawn at the start, in order, so the draws do
// not depend on when the others light); the wind's means changing on a schedule
// (fire.wind_schedule); cells that do not burn (fire.breaks): a front point does not enter
// one (it stays where it was for that step), and none ignites there.
//
// Intensity (eq. 5, with the amplitude A the paper omits):
//   I(q, t) = sum_i A / (2 pi sx sy) exp(-(dx^2/2sx^2 + dy^2/2sy^2)) e^{-lambda (t - t_i)}
// Every source decays at the same rate, so the field is kept in undecayed units
//   U(q) = sum_i A G_i(q) e^{lambda (t_i - t_ref)},   I(q, t) = U(q) e^{-lambda (t - t_ref)}
// and a step costs only the new sources' stamps (Gaussians cut at truncate_sigmas).
// t_ref is rebased (one pass over the burning box) before e^{lambda (t - t_ref)} grows large.
#pragma once

#include <cstdint>
#include <vector>

#include "config/scenario.h"
#include "model/grid.h"
#include "util/rng.h"

namespace wildfire {

struct FireSource {
  double x_m, y_m, t_s;
};

class FireModel {
 public:
  // `ros_grid` is R per cell (row = y), or empty for the uniform fire.ros_mps.
  FireModel(const Scenario& scenario, std::vector<double> ros_grid = {});

  // Advances the fire by one step of dt_s.
  void Step();

  int step() const { return step_; }
  double t_s() const { return step_ * dt_s_; }
  const GridSpec& grid() const { return grid_; }

  // The true intensity of a cell at the current time.
  double Intensity(int ix, int iy) const { return undecayed_[grid_.Index(ix, iy)] * DecayScale(); }
  // e^{-lambda (t - t_ref)}: multiplies undecayed() to give I.
  double DecayScale() const;
  const std::vector<double>& undecayed() const { return undecayed_; }
  // Increments whenever t_ref changes (every undecayed value is rescaled then).
  int epoch() const { return epoch_; }

  const std::vector<FireSource>& sources() const { return sources_; }
  size_t front_points() const { return front_.size(); }
  bool Burned(int ix, int iy) const { return burned_[grid_.Index(ix, iy)] != 0; }
  // A cell of a firebreak (fire.breaks): it never burns.
  bool Unburnable(int ix, int iy) const {
    return !unburnable_.empty() && unburnable_[grid_.Index(ix, iy)] != 0;
  }
  // Ignitions that have not lit yet.
  size_t pending_ignitions() const { return pending_.size(); }
  // The wind's means at simulated time t (the schedule's latest change at or before t).
  void WindMeans(double t, double* speed, double* dir_rad) const;
  // Cells that can hold non-zero intensity (the union of every stamp window).
  const CellBox& active_box() const { return active_; }

  // Tiles whose undecayed values changed since the last call.
  std::vector<int> TakeDirtyTiles();

  // The cells whose centres lie within truncate_sigmas of a source at (x, y).
  CellBox StampWindow(double x, double y) const;

 private:
  struct FrontPoint {
    double x, y;
  };
  struct Pending {
    double t_s;
    std::vector<FrontPoint> points;
  };
  void Light(const std::vector<FrontPoint>& points, double t);
  void MarkBreaks(const std::vector<Firebreak>& breaks);
  void Ignite(double x, double y, double t);
  void MarkDirty(const CellBox& box);
  void Rebase();
  bool Retired(const FrontPoint& p) const;

  GridSpec grid_;
  FireConfig cfg_;
  double dt_s_;
  int step_ = 0;
  double t_ref_s_ = 0.0;
  int epoch_ = 0;
  Rng rng_;
  std::vector<double> ros_;  // per cell, or empty: fire.ros_mps everywhere
  std::vector<double> undecayed_;
  std::vector<uint8_t> burned_;
  std::vector<uint8_t> dirty_;
  std::vector<uint8_t> unburnable_;  // per cell, or empty: no firebreak
  std::vector<Pending> pending_;     // ignitions still to light, in time order
  std::vector<FrontPoint> front_;
  std::vector<FireSource> sources_;
  CellBox active_;
  std::vector<double> gx_, gy_;  // stamp scratch
};

}  // namespace wildfire
