// Camera, coverage objective and its analytic gradient (paper eqs. 6-10, 17-18).
//
//   FOV  B_i = {q : |q_x - x_i| <= z_i tan theta1, |q_y - y_i| <= z_i tan theta2}
//   f(p_i, q) = a (b - z_i)^2,  a = S1 / b^2                         (eq. 6) [m^2/pixel]
//   phi(q) = kappa (I_max - min(I(q), I_max)) on Q = {I >= I_min}, else 0  (eq. 9)
//   h_N(q) = (sum_{j in N_q} f_j^{-1} + w^{-1})^{-1}
//   O = integral over Q of h_N phi dq                                  (eq. 10)
//   dO/dc_i = sum_k int_{Q cap l_k} (h_N - h_{N\i}) phi n_k dq          (eq. 18)
//   dO/dz_i = sum_k int_{Q cap l_k} (h_N - h_{N\i}) phi tan theta_k dq
//             + int_{Q cap B_i} 2 h_N^2 / (a (z_i - b)^3) phi dq
//
// The field is sampled per grid cell (intensity constant over a cell). Area
// integrals weight each cell by the area it shares with B_i; edge integrals
// walk the cells each edge crosses. N_q is decided at the centre of the part of
// the cell inside B_i (or of the edge piece). On an edge h_N is computed as
// 1/(1/h_{N\i} + 1/f_i), never by testing the edge point against B_i.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "config/scenario.h"
#include "model/grid.h"

namespace wildfire {

struct Camera {
  double a = 0, b = 0, tan1 = 0, tan2 = 0, i_min = 0, i_max = 0, kappa = 0, w = 0;

  static Camera FromConfig(const CameraConfig& c) {
    Camera cam;
    cam.b = c.focal_b;
    cam.a = c.pixel_area_s1 / (c.focal_b * c.focal_b);
    cam.tan1 = std::tan(c.theta1_deg * M_PI / 180.0);
    cam.tan2 = std::tan(c.theta2_deg * M_PI / 180.0);
    cam.i_min = c.i_min;
    cam.i_max = c.i_max;
    cam.kappa = c.kappa;
    cam.w = c.w;
    return cam;
  }
  // Area per pixel at altitude z (eq. 6).
  double F(double z) const { return a * (b - z) * (b - z); }
  // Importance (eq. 9); 0 outside Q and on the saturated core.
  double Phi(double intensity) const {
    return intensity < i_min ? 0.0 : kappa * (i_max - std::min(intensity, i_max));
  }
};

// An axis-aligned FOV rectangle on the ground; edges belong to it.
struct Fov {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  bool Contains(double x, double y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
  bool Overlaps(const Fov& o) const { return x0 <= o.x1 && o.x0 <= x1 && y0 <= o.y1 && o.y0 <= y1; }
};

inline Fov FovOf(const Camera& cam, const Vec3& p) {
  const double z = std::max(0.0, p.z());
  const double hx = z * cam.tan1, hy = z * cam.tan2;
  return {p.x() - hx, p.x() + hx, p.y() - hy, p.y() + hy};
}

struct CoverageResult {
  Vec3 grad = Vec3::Zero();  // dO/dx, dO/dy, dO/dz (eq. 18)
  double grad_z_area = 0.0;  // the resolution term of dO/dz (part of grad.z)
  double local_cost = 0.0;   // integral over Q cap B_i of h_N phi
  bool sees_fire = false;    // Q cap B_i is non-empty (zeta, eq. 24)
  int sensing_neighbors = 0;
};

namespace coverage_internal {

// The area sums of Evaluate over a field held as float rows (FireView): cell (i, j) of
// the rows summed is cells[j * stride + i], its intensity float(cell) * scale. Columns
// come in runs over which the sensing neighbours' masks agree: run r is columns
// [runs[r], runs[r + 1]), and h[j * nruns + r] is h_N on run r of row j.
struct AreaRows {
  const float* cells = nullptr;
  ptrdiff_t stride = 0;
  int ncol = 0;  // columns from cells (runs[nruns] <= ncol): sizes the vector loop's padding rows
  int nrow = 0;
  double scale = 1, i_min = 0, i_max = 0, kappa = 0;
  const double* ox = nullptr;  // per column: the length shared with B_i
  const double* oy = nullptr;  // per row
  const int* runs = nullptr;
  int nruns = 0;
  const double* h = nullptr;
};
struct AreaSums {
  double cost = 0, gz = 0;  // sum over rows of oy * (sum over the row of h phi ox, h^2 phi ox)
  bool sees = false;        // some cell has I >= I_min
};
// The same bits either way: `vector` uses eight rows at a time where the CPU has AVX.
AreaSums SumArea(const AreaRows& a, bool vector = true);
// need[j * nruns + r] = 1 where run r of row j holds a cell with phi > 0
// (I_min <= I < I_max), else 0: the only places where the sums use h (a.h is not read).
void RunsWithImportance(const AreaRows& a, uint8_t* need, bool vector = true);
// Whether SumArea(a, true) runs the AVX loop on this CPU.
bool HaveVectorArea();

// A field whose cells are float rows with one scale, zero outside a box (FireView: cells(),
// scale(), active_box()).
template <class Field, class = void>
struct HasFloatRows : std::false_type {};
template <class Field>
struct HasFloatRows<Field, std::void_t<decltype(std::declval<const Field&>().cells().data()),
                                       decltype(std::declval<const Field&>().scale()),
                                       decltype(std::declval<const Field&>().active_box())>>
    : std::is_same<std::decay_t<decltype(*std::declval<const Field&>().cells().data())>, float> {};

// A sensing neighbour: its FOV and 1/f at its altitude.
struct Nb {
  Fov fov;
  double inv_f;
};

// Sets of sensing neighbours as bit masks: one 64-bit word when the UAV has at
// most 64 sensing neighbours (the common case, kept branch-light), else words in
// place (up to 1024) or a vector of words. All give the same sums in the same
// order (ascending k).
struct WordMask {
  uint64_t w = 0;
  explicit WordMask(size_t) {}
  void Set(size_t k) { w |= uint64_t{1} << k; }
  WordMask operator&(const WordMask& o) const {
    WordMask m(0);
    m.w = w & o.w;
    return m;
  }
  void Flip(size_t k) { w ^= uint64_t{1} << k; }
  void SetAnd(const WordMask& a, const WordMask& b) { w = a.w & b.w; }
  void SetXor(const WordMask& a, const WordMask& b) { w = a.w ^ b.w; }
  bool operator!=(const WordMask& o) const { return w != o.w; }
  template <class Fn>
  void ForEach(Fn fn) const {
    for (uint64_t m = w; m; m &= m - 1) fn(static_cast<size_t>(__builtin_ctzll(m)));
  }
};
// Up to 1024 sensing neighbours (a team of at most 1000) in place, with no allocation
// per mask: the masks of every column and row of the FOV are built on each step.
struct FixedMask {
  static constexpr size_t kWords = 16;
  uint64_t w[kWords];
  uint32_t n = 0;  // words in use
  explicit FixedMask(size_t bits) : n(static_cast<uint32_t>((bits + 63) / 64)) {
    for (uint32_t i = 0; i < n; ++i) w[i] = 0;
  }
  void Set(size_t k) { w[k / 64] |= uint64_t{1} << (k % 64); }
  void Flip(size_t k) { w[k / 64] ^= uint64_t{1} << (k % 64); }
  FixedMask operator&(const FixedMask& o) const {
    FixedMask m(0);
    m.SetAnd(*this, o);
    return m;
  }
  void SetAnd(const FixedMask& a, const FixedMask& b) {
    n = a.n;
    for (uint32_t i = 0; i < n; ++i) w[i] = a.w[i] & b.w[i];
  }
  void SetXor(const FixedMask& a, const FixedMask& b) {
    n = a.n;
    for (uint32_t i = 0; i < n; ++i) w[i] = a.w[i] ^ b.w[i];
  }
  bool operator!=(const FixedMask& o) const {
    if (n != o.n) return true;
    for (uint32_t i = 0; i < n; ++i)
      if (w[i] != o.w[i]) return true;
    return false;
  }
  template <class Fn>
  void ForEach(Fn fn) const {
    for (uint32_t i = 0; i < n; ++i)
      for (uint64_t m = w[i]; m; m &= m - 1) fn(64 * i + static_cast<size_t>(__builtin_ctzll(m)));
  }
};
struct VectorMask {
  std::vector<uint64_t> w;
  explicit VectorMask(size_t bits) : w((bits + 63) / 64, 0) {}
  void Set(size_t k) { w[k / 64] |= uint64_t{1} << (k % 64); }
  VectorMask operator&(const VectorMask& o) const {
    VectorMask m(0);
    m.w.resize(w.size());
    for (size_t i = 0; i < w.size(); ++i) m.w[i] = w[i] & o.w[i];
    return m;
  }
  void Flip(size_t k) { w[k / 64] ^= uint64_t{1} << (k % 64); }
  void SetAnd(const VectorMask& a, const VectorMask& b) {  // no allocation once sized
    w.resize(a.w.size());
    for (size_t i = 0; i < w.size(); ++i) w[i] = a.w[i] & b.w[i];
  }
  void SetXor(const VectorMask& a, const VectorMask& b) {
    w.resize(a.w.size());
    for (size_t i = 0; i < w.size(); ++i) w[i] = a.w[i] ^ b.w[i];
  }
  bool operator!=(const VectorMask& o) const { return w != o.w; }
  template <class Fn>
  void ForEach(Fn fn) const {
    for (size_t i = 0; i < w.size(); ++i)
      for (uint64_t m = w[i]; m; m &= m - 1) fn(64 * i + static_cast<size_t>(__builtin_ctzll(m)));
  }
};

// masks[i] = the neighbours k whose FOV holds mid[i] on one axis (lo(k) <= mid[i] <= hi(k)),
// for i < n, with mid nondecreasing (the midpoints of a FOV's columns or rows). So each
// neighbour's indices are one run [a, b), found by bisection, and a mask is the one before
// it with the bits flipped of the runs that start or end there: n + 2 |nb| mask operations
// instead of n |nb| tests, and the same sets as the tests (a NaN bound holds no index).
template <class Mask, class Lo, class Hi>
void MidpointMasks(const double* mid, int n, size_t nb, Lo lo, Hi hi, std::vector<Mask>* masks) {
  static thread_local std::vector<Mask> flips;
  flips.assign(n + 1, Mask(nb));
  for (size_t k = 0; k < nb; ++k) {
    const double l = lo(k), h = hi(k);
    const int a = static_cast<int>(
        std::partition_point(mid, mid + n, [l](double m) { return !(m >= l); }) - mid);
    const int b = static_cast<int>(
        std::partition_point(mid, mid + n, [h](double m) { return m <= h; }) - mid);
    if (a < b) {
      flips[a].Flip(k);
      flips[b].Flip(k);
    }
  }
  if (masks->size() < static_cast<size_t>(n)) masks->resize(n, Mask(nb));
  Mask none(nb);
  for (int i = 0; i < n; ++i) (*masks)[i].SetXor(i == 0 ? none : (*masks)[i - 1], flips[i]);
}

// The cells of the grid that B_i meets: columns ix0 .. ix0 + ncol - 1, rows iy0 .. .
struct Window {
  int ix0, iy0, ncol, nrow;
};

// What Evaluate keeps per thread (a UAV's step evaluates once; no allocation once
// large enough): per column and row the length shared with B_i (ox, oy) and which
// sensing neighbours' FOVs contain its midpoint (colmask, rowmask), and the area
// sums' runs and tables.
template <class Mask>
struct Scratch {
  std::vector<double> ox, oy, mid, hs, run_h;
  std::vector<Mask> colmask, rowmask;
  std::vector<int> runs, run_group;
  std::vector<uint8_t> need;
  Mask cur{0}, last{0};  // last: the mask h_last was computed for
};

// 1/w plus the 1/f of every neighbour in `mask`, in ascending k.
template <class Mask>
double InvSum(double inv_w, const std::vector<Nb>& nb, const Mask& mask) {
  double s = inv_w;
  mask.ForEach([&](size_t k) { s += nb[k].inv_f; });
  return s;
}

// ox, oy and the column and row masks of the window.
template <class Mask>
void AxisMasks(const GridSpec& g, const Fov& B, const Window& w, const std::vector<Nb>& nb,
               Scratch<Mask>* s) {
  const double c = g.cell_m;
  s->ox.resize(w.ncol);
  s->oy.resize(w.nrow);
  s->mid.resize(std::max(w.ncol, w.nrow));
  for (int i = 0; i < w.ncol; ++i) {
    const double lo = std::max(B.x0, (w.ix0 + i) * c), hi = std::min(B.x1, (w.ix0 + i + 1) * c);
    s->ox[i] = std::max(0.0, hi - lo);
    s->mid[i] = 0.5 * (lo + hi);
  }
  MidpointMasks(
      s->mid.data(), w.ncol, nb.size(), [&](size_t k) { return nb[k].fov.x0; },
      [&](size_t k) { return nb[k].fov.x1; }, &s->colmask);
  for (int j = 0; j < w.nrow; ++j) {
    const double lo = std::max(B.y0, (w.iy0 + j) * c), hi = std::min(B.y1, (w.iy0 + j + 1) * c);
    s->oy[j] = std::max(0.0, hi - lo);
    s->mid[j] = 0.5 * (lo + hi);
  }
  MidpointMasks(
      s->mid.data(), w.nrow, nb.size(), [&](size_t k) { return nb[k].fov.y0; },
      [&](size_t k) { return nb[k].fov.y1; }, &s->rowmask);
}

// The table of h_N per run of columns whose masks agree and row of a.nrow rows from
// r0 (the same value as per cell, from the same mask): computed again only where the
// mask changes, and kept for the next rows while the row mask stays the same. With
// many sensing neighbours (a table of h costing more than a pass over the cells), only
// where a cell of the run has phi > 0: elsewhere every term is +0 and h is not used.
template <class Mask>
void RunTable(const AreaRows& a, int r0, int width, double inv_w, double inv_fi,
              const std::vector<Nb>& nb, Scratch<Mask>* s) {
  const int rows = a.nrow, nruns = a.nruns;
  int groups = 1;
  for (int j = 1; j < rows; ++j) groups += s->rowmask[r0 + j] != s->rowmask[r0 + j - 1];
  s->need.resize(s->hs.size());
  if (static_cast<double>(groups) * nruns * nb.size() > 2.0 * rows * width)
    RunsWithImportance(a, s->need.data());
  else
    std::fill(s->need.begin(), s->need.end(), uint8_t{1});
  s->run_group.assign(nruns, -1);
  s->run_h.resize(nruns);
  int group = -1;
  bool have_last = false;
  double h_last = 0.0;
  for (int j = 0; j < rows; ++j) {
    if (j == 0 || s->rowmask[r0 + j] != s->rowmask[r0 + j - 1]) ++group;
    double* hj = &s->hs[static_cast<size_t>(j) * nruns];
    const uint8_t* nj = &s->need[static_cast<size_t>(j) * nruns];
    for (int r = 0; r < nruns; ++r) {
      if (!nj[r]) {
        hj[r] = 0.0;
        continue;
      }
      if (s->run_group[r] != group) {
        s->cur.SetAnd(s->colmask[s->runs[r]], s->rowmask[r0 + j]);
        if (!have_last || s->cur != s->last) {
          h_last = 1.0 / (InvSum(inv_w, nb, s->cur) + inv_fi);
          std::swap(s->cur, s->last);
          have_last = true;
        }
        s->run_h[r] = h_last;
        s->run_group[r] = group;
      }
      hj[r] = s->run_h[r];
    }
  }
}

// The area terms (local cost, the resolution part of dO/dz) over a field of float
// rows, by SumArea. Only the cells inside the view's active box: every other holds
// 0 < I_min, which the loop would skip (a row of them adds an exact +0 to the sums).
template <class Mask, class Field>
AreaSums AreaOfRows(const Camera& cam, const Field& field, const Window& w, double inv_w,
                    double inv_fi, const std::vector<Nb>& nb, Scratch<Mask>* s) {
  const GridSpec& g = field.grid();
  const CellBox mine{w.ix0, w.iy0, w.ix0 + w.ncol - 1, w.iy0 + w.nrow - 1};
  const CellBox act =
      cam.i_min > 0 ? field.active_box().Intersect(mine) : mine;  // (I_min <= 0: zeros count)
  if (act.empty()) return {};
  const int c0 = act.x0 - w.ix0, c1 = act.x1 - w.ix0, r0 = act.y0 - w.iy0;
  s->runs.clear();
  for (int i = c0; i <= c1; ++i)
    if (i == c0 || s->colmask[i] != s->colmask[i - 1]) s->runs.push_back(i);
  const int nruns = static_cast<int>(s->runs.size());
  s->runs.push_back(c1 + 1);
  AreaRows a;
  a.cells = field.cells().data() + g.Index(w.ix0, act.y0);
  a.stride = g.nx;
  a.ncol = w.ncol;
  a.nrow = act.y1 - act.y0 + 1;
  a.scale = field.scale();
  a.i_min = cam.i_min;
  a.i_max = cam.i_max;
  a.kappa = cam.kappa;
  a.ox = s->ox.data();
  a.oy = s->oy.data() + r0;
  a.runs = s->runs.data();
  a.nruns = nruns;
  s->hs.resize(static_cast<size_t>(nruns) * a.nrow);
  RunTable(a, r0, c1 - c0 + 1, inv_w, inv_fi, nb, s);
  a.h = s->hs.data();
  return SumArea(a);
}

// The same sums over any field, cell by cell.
template <class Mask, class Field>
AreaSums AreaOfCells(const Camera& cam, const Field& field, const Window& w, double inv_w,
                     double inv_fi, const std::vector<Nb>& nb, const Scratch<Mask>& s) {
  AreaSums sums;
  for (int j = 0; j < w.nrow; ++j) {
    const int iy = w.iy0 + j;
    double row_cost = 0.0, row_gz = 0.0;
    bool have_mask = false;
    Mask last_mask(nb.size());
    double h = 0.0;
    for (int i = 0; i < w.ncol; ++i) {
      const double I = field.Intensity(w.ix0 + i, iy);
      if (I < cam.i_min) continue;
      sums.sees = true;
      const double phi = cam.Phi(I);
      if (phi <= 0.0) continue;
      const Mask mask = s.colmask[i] & s.rowmask[j];
      if (!have_mask || mask != last_mask) {
        h = 1.0 / (InvSum(inv_w, nb, mask) + inv_fi);
        last_mask = mask;
        have_mask = true;
      }
      const double wphi = phi * s.ox[i];
      row_cost += h * wphi;
      row_gz += h * h * wphi;
    }
    sums.cost += row_cost * s.oy[j];
    sums.gz += row_gz * s.oy[j];
  }
  return sums;
}

// The edge terms: (h_N - h_{N\i}) phi along each edge of B_i, added to out->grad
// (whose z starts from the area part, out->grad_z_area).
template <class Mask, class Field>
void AddEdgeTerms(const Camera& cam, const Field& field, const Fov& B, const Window& w,
                  double inv_w, double inv_fi, const std::vector<Nb>& nb, const Scratch<Mask>& s,
                  CoverageResult* out) {
  const GridSpec& g = field.grid();
  double gx = 0.0, gy = 0.0, gz = out->grad_z_area;
  // The sum along one edge of (h_N - h_{N\i}) phi times each cell's length on it, over its
  // n cells; h_N - h_{N\i} computed again only where the neighbour mask changes.
  auto edge_sum = [&](const Mask& emask, int n, auto intensity, const std::vector<Mask>& masks,
                      const std::vector<double>& len) {
    double sum = 0.0, dh = 0.0;
    bool have_mask = false;
    Mask last_mask(nb.size());
    for (int t = 0; t < n; ++t) {
      const double phi = cam.Phi(intensity(t));
      if (phi <= 0.0) continue;
      const Mask mask = emask & masks[t];
      if (!have_mask || mask != last_mask) {
        const double inv_wo = InvSum(inv_w, nb, mask);
        dh = 1.0 / (inv_wo + inv_fi) - 1.0 / inv_wo;
        last_mask = mask;
        have_mask = true;
      }
      sum += dh * phi * len[t];
    }
    return sum;
  };
  auto edge_x = [&](double x, double sign) {  // a vertical edge at x, normal (sign, 0)
    const int ix = g.CellX(x);
    if (ix < 0 || ix >= g.nx) return;
    Mask emask(nb.size());
    for (size_t k = 0; k < nb.size(); ++k)
      if (x >= nb[k].fov.x0 && x <= nb[k].fov.x1) emask.Set(k);
    const double sum = edge_sum(
        emask, w.nrow, [&](int j) { return field.Intensity(ix, w.iy0 + j); }, s.rowmask, s.oy);
    gx += sign * sum;
    gz += cam.tan1 * sum;
  };
  auto edge_y = [&](double y, double sign) {  // a horizontal edge at y, normal (0, sign)
    const int iy = g.CellY(y);
    if (iy < 0 || iy >= g.ny) return;
    Mask emask(nb.size());
    for (size_t k = 0; k < nb.size(); ++k)
      if (y >= nb[k].fov.y0 && y <= nb[k].fov.y1) emask.Set(k);
    const double sum = edge_sum(
        emask, w.ncol, [&](int i) { return field.Intensity(w.ix0 + i, iy); }, s.colmask, s.ox);
    gy += sign * sum;
    gz += cam.tan2 * sum;
  };
  edge_x(B.x1, +1.0);
  edge_x(B.x0, -1.0);
  edge_y(B.y1, +1.0);
  edge_y(B.y0, -1.0);
  out->grad = Vec3(gx, gy, gz);
}

template <class Mask, class Field>
void Evaluate(const Camera& cam, const Field& field, const Vec3& p, const Fov& B,
              const std::vector<Nb>& nb, CoverageResult* out) {
  const GridSpec& g = field.grid();
  const int ix0 = std::max(0, g.CellX(B.x0)), ix1 = std::min(g.nx - 1, g.CellX(B.x1));
  const int iy0 = std::max(0, g.CellY(B.y0)), iy1 = std::min(g.ny - 1, g.CellY(B.y1));
  if (ix1 < ix0 || iy1 < iy0) return;
  const Window w{ix0, iy0, ix1 - ix0 + 1, iy1 - iy0 + 1};
  const double inv_w = 1.0 / cam.w;
  const double inv_fi = 1.0 / cam.F(p.z());
  static thread_local Scratch<Mask> s;
  AxisMasks(g, B, w, nb, &s);
  AreaSums area;
  if constexpr (HasFloatRows<Field>::value)
    area = AreaOfRows(cam, field, w, inv_w, inv_fi, nb, &s);
  else
    area = AreaOfCells(cam, field, w, inv_w, inv_fi, nb, s);
  out->sees_fire = area.sees;
  out->local_cost = area.cost;
  const double zb = p.z() - cam.b;
  const double dvol = 2.0 / (cam.a * zb * zb * zb);
  out->grad_z_area = dvol * area.gz;
  AddEdgeTerms(cam, field, B, w, inv_w, inv_fi, nb, s, out);
}

}  // namespace coverage_internal

// Evaluates UAV i's view of the objective from what it knows: the camera
// samples under B_i (`field.Intensity(ix, iy)` for cells meeting B_i) and the
// poses of the physical neighbours it received (any number). `Field` has
// grid() and Intensity(ix, iy).
template <class Field>
CoverageResult EvaluateCoverage(const Camera& cam, const Field& field, const Vec3& p,
                                const std::vector<Vec3>& neighbors) {
  using namespace coverage_internal;
  CoverageResult out;
  const Fov B = FovOf(cam, p);
  static thread_local std::vector<Nb> nb;  // sensing neighbours: FOVs that overlap B_i
  nb.clear();
  for (const Vec3& q : neighbors) {
    const Fov F = FovOf(cam, q);
    if (F.Overlaps(B)) nb.push_back({F, 1.0 / cam.F(q.z())});
  }
  out.sensing_neighbors = static_cast<int>(nb.size());
  if (nb.size() <= 64)
    Evaluate<WordMask>(cam, field, p, B, nb, &out);
  else if (nb.size() <= 64 * FixedMask::kWords)
    Evaluate<FixedMask>(cam, field, p, B, nb, &out);
  else
    Evaluate<VectorMask>(cam, field, p, B, nb, &out);
  return out;
}

}  // namespace wildfire
