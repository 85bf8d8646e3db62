#include "metrics/team_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace wildfire {

void FireStats::Rebuild(const Camera& cam, const FireView& view) {
  box_ = view.active_box();
  width_ = 0;
  fire_cells_ = border_cells_ = 0;
  phi_sum_ = 0.0;
  if (box_.empty()) return;
  width_ = box_.x1 - box_.x0 + 1;
  const int rows = box_.y1 - box_.y0 + 1;
  // Every entry is written below (each row's first is its 0), so no fill.
  phi_prefix_.resize(static_cast<size_t>(rows) * (width_ + 1));
  fire_prefix_.resize(phi_prefix_.size());
  border_prefix_.resize(phi_prefix_.size());
  const float* cells = &view.cells()[0];
  const GridSpec& g = view.grid();
  const double scale = view.scale(), i_min = cam.i_min, i_max = cam.i_max, kappa = cam.kappa;
  for (int j = 0; j < rows; ++j) {
    const size_t base = static_cast<size_t>(j) * (width_ + 1);
    const float* src = cells + g.Index(box_.x0, box_.y0 + j);
    double* phi_p = &phi_prefix_[base];
    int* fire_p = &fire_prefix_[base];
    int* border_p = &border_prefix_[base];
    phi_p[0] = 0.0;
    fire_p[0] = border_p[0] = 0;
    // Branch-free: in Q when I >= I_min, on the border when also I < I_max, and
    // the importance of Camera::Phi.
    for (int i = 0; i < width_; ++i) {
      const double I = static_cast<double>(src[i]) * scale;
      const bool q = I >= i_min;
      phi_p[i + 1] = phi_p[i] + (q ? kappa * (i_max - std::min(I, i_max)) : 0.0);
      fire_p[i + 1] = fire_p[i] + q;
      border_p[i + 1] = border_p[i] + (q & (I < i_max));
    }
    fire_cells_ += fire_p[width_];
    border_cells_ += border_p[width_];
    phi_sum_ += phi_p[width_];
  }
}

void FireStats::RowSums(int iy, int ix0, int ix1, double* phi, int* fire, int* border) const {
  *phi = 0;
  *fire = *border = 0;
  if (box_.empty() || iy < box_.y0 || iy > box_.y1) return;
  ix0 = std::max(ix0, box_.x0);
  ix1 = std::min(ix1, box_.x1);
  if (ix1 < ix0) return;
  const size_t base = static_cast<size_t>(iy - box_.y0) * (width_ + 1);
  const int a = ix0 - box_.x0, b = ix1 - box_.x0 + 1;
  *phi = phi_prefix_[base + b] - phi_prefix_[base + a];
  *fire = fire_prefix_[base + b] - fire_prefix_[base + a];
  *border = border_prefix_[base + b] - border_prefix_[base + a];
}

namespace {

int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

TeamMetrics ComputeTeamMetrics(const Scenario& s, const Camera& cam, const GridSpec& g,
                               const FireStats& stats, const std::vector<Vec3>& alive) {
  TeamMetrics m;
  const int n = static_cast<int>(alive.size());
  m.agents_alive = n;
  m.fire_cells = stats.fire_cells();
  m.border_cells = stats.border_cells();
  const double area = g.cell_m * g.cell_m;
  m.cost_uncovered = cam.w * stats.phi_sum() * area;

  // Coverage: sweep each row's FOV segments; within a segment N_q is constant.
  struct Span {
    int ix0, ix1, iy0, iy1;
    double inv_f;
  };
  std::vector<Span> spans;
  for (const Vec3& p : alive) {
    if (p.z() <= 0) continue;
    const Fov F = FovOf(cam, p);
    // Cells whose centres lie in F.
    Span sp{static_cast<int>(std::ceil(F.x0 / g.cell_m - 0.5)),
            static_cast<int>(std::floor(F.x1 / g.cell_m - 0.5)),
            static_cast<int>(std::ceil(F.y0 / g.cell_m - 0.5)),
            static_cast<int>(std::floor(F.y1 / g.cell_m - 0.5)), 1.0 / cam.F(p.z())};
    sp.ix0 = std::max(sp.ix0, 0);
    sp.iy0 = std::max(sp.iy0, 0);
    sp.ix1 = std::min(sp.ix1, g.nx - 1);
    sp.iy1 = std::min(sp.iy1, g.ny - 1);
    if (sp.ix1 >= sp.ix0 && sp.iy1 >= sp.iy0) spans.push_back(sp);
  }
  double saved = 0.0, phi_cov = 0.0;
  long fire_cov = 0, border_cov = 0;
  const CellBox& box = stats.box();
  if (!box.empty() && !spans.empty()) {
    int y_lo = box.y1 + 1, y_hi = box.y0 - 1;
    for (const auto& sp : spans) {
      y_lo = std::min(y_lo, sp.iy0);
      y_hi = std::max(y_hi, sp.iy1);
    }
    y_lo = std::max(y_lo, box.y0);
    y_hi = std::min(y_hi, box.y1);
    std::vector<int> cuts;
    std::vector<const Span*> row;
    for (int iy = y_lo; iy <= y_hi; ++iy) {
      row.clear();
      cuts.clear();
      for (const auto& sp : spans)
        if (iy >= sp.iy0 && iy <= sp.iy1) {
          row.push_back(&sp);
          cuts.push_back(sp.ix0);
          cuts.push_back(sp.ix1 + 1);
        }
      if (row.empty()) continue;
      std::sort(cuts.begin(), cuts.end());
      cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
      for (size_t c = 0; c + 1 < cuts.size(); ++c) {
        const int a = cuts[c], b = cuts[c + 1] - 1;
        double inv = 1.0 / cam.w;
        bool covered = false;
        for (const Span* sp : row)
          if (a >= sp->ix0 && a <= sp->ix1) {
            inv += sp->inv_f;
            covered = true;
          }
        if (!covered) continue;
        double phi;
        int fire, border;
        stats.RowSums(iy, a, b, &phi, &fire, &border);
        saved += (cam.w - 1.0 / inv) * phi;
        phi_cov += phi;
        fire_cov += fire;
        border_cov += border;
      }
    }
  }
  m.cost = m.cost_uncovered - saved * area;
  m.fire_covered_frac = m.fire_cells ? static_cast<double>(fire_cov) / m.fire_cells : 0.0;
  m.border_covered_frac = m.border_cells ? static_cast<double>(border_cov) / m.border_cells : 0.0;
  m.phi_covered_frac = stats.phi_sum() > 0 ? phi_cov / stats.phi_sum() : 0.0;

  // Separation, comm graph, altitude.
  m.min_sep_m = std::numeric_limits<double>::quiet_NaN();
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  const double d = s.control.safe_distance_m, r = s.comm.range_m;
  double alt = 0.0;
  for (int i = 0; i < n; ++i) {
    alt += alive[i].z();
    for (int j = i + 1; j < n; ++j) {
      const double dist = (alive[i] - alive[j]).norm();
      if (std::isnan(m.min_sep_m) || dist < m.min_sep_m) m.min_sep_m = dist;
      if (dist < d) ++m.pairs_below_d;
      if (dist <= r) parent[Find(parent, i)] = Find(parent, j);
    }
  }
  for (int i = 0; i < n; ++i) m.comm_components += Find(parent, i) == i;
  m.mean_alt_m = n ? alt / n : 0.0;
  return m;
}

}  // namespace wildfire
