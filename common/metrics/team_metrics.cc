#include "metrics/team_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "util/cpu.h"

namespace wildfire {

#ifdef WILDFIRE_X86_AVX
namespace {

// A block's prefix sums, its rows one per lane, each lane doing the scalar loop's
// operations on its row in the same order (IEEE add, multiply and min, no fused
// multiply-add), so every sum has the scalar loop's bits. Counts are exact in doubles.
__attribute__((target("avx"))) void RebuildBlockAvx(const float* const* src, int width,
                                                    double scale, double i_min, double i_max,
                                                    double kappa, double* phi, int* fire,
                                                    int* border) {
  const __m256d vs = _mm256_set1_pd(scale), lo = _mm256_set1_pd(i_min), hi = _mm256_set1_pd(i_max),
                k = _mm256_set1_pd(kappa), one = _mm256_set1_pd(1.0);
  __m256d p0 = _mm256_setzero_pd(), p1 = p0, f0 = p0, f1 = p0, b0 = p0, b1 = p0;
  _mm256_storeu_pd(phi, p0);
  _mm256_storeu_pd(phi + 4, p0);
  for (int j = 0; j < 8; ++j) fire[j] = border[j] = 0;
  for (int i = 0; i < width; ++i) {
    const __m256d I0 =
        _mm256_mul_pd(_mm256_cvtps_pd(_mm_set_ps(src[3][i], src[2][i], src[1][i], src[0][i])), vs);
    const __m256d I1 =
        _mm256_mul_pd(_mm256_cvtps_pd(_mm_set_ps(src[7][i], src[6][i], src[5][i], src[4][i])), vs);
    const __m256d q0 = _mm256_cmp_pd(I0, lo, _CMP_GE_OQ), q1 = _mm256_cmp_pd(I1, lo, _CMP_GE_OQ);
    const __m256d e0 = _mm256_and_pd(q0, _mm256_cmp_pd(I0, hi, _CMP_LT_OQ));
    const __m256d e1 = _mm256_and_pd(q1, _mm256_cmp_pd(I1, hi, _CMP_LT_OQ));
    p0 = _mm256_add_pd(
        p0, _mm256_and_pd(q0, _mm256_mul_pd(k, _mm256_sub_pd(hi, _mm256_min_pd(I0, hi)))));
    p1 = _mm256_add_pd(
        p1, _mm256_and_pd(q1, _mm256_mul_pd(k, _mm256_sub_pd(hi, _mm256_min_pd(I1, hi)))));
    f0 = _mm256_add_pd(f0, _mm256_and_pd(q0, one));
    f1 = _mm256_add_pd(f1, _mm256_and_pd(q1, one));
    b0 = _mm256_add_pd(b0, _mm256_and_pd(e0, one));
    b1 = _mm256_add_pd(b1, _mm256_and_pd(e1, one));
    const size_t at = static_cast<size_t>(i + 1) * 8;
    _mm256_storeu_pd(phi + at, p0);
    _mm256_storeu_pd(phi + at + 4, p1);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(fire + at), _mm256_cvtpd_epi32(f0));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(fire + at + 4), _mm256_cvtpd_epi32(f1));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(border + at), _mm256_cvtpd_epi32(b0));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(border + at + 4), _mm256_cvtpd_epi32(b1));
  }
}

}  // namespace
#endif

// The scalar loop, one row after another: in Q when I >= I_min, on the border when
// also I < I_max, and the importance of Camera::Phi (branch-free).
void FireStats::RebuildBlock(const float* const* src, double scale, double i_min, double i_max,
                             double kappa, size_t base, bool vector) {
  double* phi = &phi_prefix_[base];
  int* fire = &fire_prefix_[base];
  int* border = &border_prefix_[base];
#ifdef WILDFIRE_X86_AVX
  if (vector && CpuHasAvx())
    return RebuildBlockAvx(src, width_, scale, i_min, i_max, kappa, phi, fire, border);
#endif
  (void)vector;
  for (int lane = 0; lane < kBlock; ++lane) {
    double p = 0.0;
    int f = 0, b = 0;
    phi[lane] = 0.0;
    fire[lane] = border[lane] = 0;
    for (int i = 0; i < width_; ++i) {
      const double I = static_cast<double>(src[lane][i]) * scale;
      const bool q = I >= i_min;
      p = p + (q ? kappa * (i_max - std::min(I, i_max)) : 0.0);
      f += q;
      b += q & (I < i_max);
      const size_t at = static_cast<size_t>(i + 1) * kBlock + lane;
      phi[at] = p;
      fire[at] = f;
      border[at] = b;
    }
  }
}

void FireStats::Rebuild(const Camera& cam, const FireView& view, bool vector) {
  box_ = view.active_box();
  width_ = 0;
  fire_cells_ = border_cells_ = 0;
  phi_sum_ = 0.0;
  if (box_.empty()) return;
  width_ = box_.x1 - box_.x0 + 1;
  const int rows = box_.y1 - box_.y0 + 1;
  const int blocks = (rows + kBlock - 1) / kBlock;
  // Every entry is written below, so no fill. The lanes past the last row read zeros.
  phi_prefix_.resize(static_cast<size_t>(blocks) * (width_ + 1) * kBlock);
  fire_prefix_.resize(phi_prefix_.size());
  border_prefix_.resize(phi_prefix_.size());
  if (rows % kBlock != 0 && zeros_.size() < static_cast<size_t>(width_))
    zeros_.resize(width_, 0.0f);
  const GridSpec& g = view.grid();
  for (int blk = 0; blk < blocks; ++blk) {
    const float* src[kBlock];
    for (int lane = 0; lane < kBlock; ++lane) {
      const int j = blk * kBlock + lane;
      src[lane] = j < rows ? &view.cells()[g.Index(box_.x0, box_.y0 + j)] : zeros_.data();
    }
    RebuildBlock(src, view.scale(), cam.i_min, cam.i_max, cam.kappa, At(blk * kBlock, 0), vector);
  }
  for (int j = 0; j < rows; ++j) {
    fire_cells_ += fire_prefix_[At(j, width_)];
    border_cells_ += border_prefix_[At(j, width_)];
    phi_sum_ += phi_prefix_[At(j, width_)];
  }
}

void FireStats::RowSums(int iy, int ix0, int ix1, double* phi, int* fire, int* border) const {
  *phi = 0;
  *fire = *border = 0;
  if (box_.empty() || iy < box_.y0 || iy > box_.y1) return;
  ix0 = std::max(ix0, box_.x0);
  ix1 = std::min(ix1, box_.x1);
  if (ix1 < ix0) return;
  const int j = iy - box_.y0;
  const size_t a = At(j, ix0 - box_.x0), b = At(j, ix1 - box_.x0 + 1);
  *phi = phi_prefix_[b] - phi_prefix_[a];
  *fire = fire_prefix_[b] - fire_prefix_[a];
  *border = border_prefix_[b] - border_prefix_[a];
}

namespace {

int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// The cells whose centres lie in one UAV's field of view, and 1 / f of its height.
struct Span {
  int ix0, ix1, iy0, iy1;
  double inv_f;
};

std::vector<Span> FovSpans(const Camera& cam, const GridSpec& g, const std::vector<Vec3>& alive) {
  std::vector<Span> spans;
  for (const Vec3& p : alive) {
    if (p.z() <= 0) continue;
    const Fov F = FovOf(cam, p);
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
  return spans;
}

// What the team's fields of view cover, summed over the fire's rows.
struct Covered {
  double saved = 0.0, phi = 0.0;  // cost saved per unit cell area; importance covered
  long fire = 0, border = 0;      // cells
};

// A row's segments of constant N_q, between the cuts of the spans `ids` that cover it.
struct Segment {
  int a, b;
  double saved_per_phi;  // w - h_N
};

void SegmentsOf(const Camera& cam, const std::vector<Span>& spans, const std::vector<int>& ids,
                std::vector<int>* cuts, std::vector<Segment>* segments) {
  cuts->clear();
  for (int k : ids) {
    cuts->push_back(spans[k].ix0);
    cuts->push_back(spans[k].ix1 + 1);
  }
  std::sort(cuts->begin(), cuts->end());
  cuts->erase(std::unique(cuts->begin(), cuts->end()), cuts->end());
  segments->clear();
  for (size_t c = 0; c + 1 < cuts->size(); ++c) {
    const int a = (*cuts)[c], b = (*cuts)[c + 1] - 1;
    double inv = 1.0 / cam.w;
    bool covered = false;
    for (int k : ids)
      if (a >= spans[k].ix0 && a <= spans[k].ix1) {
        inv += spans[k].inv_f;
        covered = true;
      }
    if (covered) segments->push_back({a, b, cam.w - 1.0 / inv});
  }
}

// Sweeps each row's FOV segments; within a segment N_q is constant.
Covered Cover(const Camera& cam, const FireStats& stats, const std::vector<Span>& spans) {
  Covered c;
  const CellBox& box = stats.box();
  if (box.empty() || spans.empty()) return c;
  int y_lo = box.y1 + 1, y_hi = box.y0 - 1;
  for (const auto& sp : spans) {
    y_lo = std::min(y_lo, sp.iy0);
    y_hi = std::max(y_hi, sp.iy1);
  }
  y_lo = std::max(y_lo, box.y0);
  y_hi = std::min(y_hi, box.y1);
  // A row's segments depend only on which spans cover it, so consecutive rows covered
  // by the same spans share them.
  std::vector<int> cuts, ids, last_ids;
  std::vector<Segment> segments;
  bool have_segments = false;
  for (int iy = y_lo; iy <= y_hi; ++iy) {
    ids.clear();
    for (size_t k = 0; k < spans.size(); ++k)
      if (iy >= spans[k].iy0 && iy <= spans[k].iy1) ids.push_back(static_cast<int>(k));
    if (ids.empty()) continue;
    if (!have_segments || ids != last_ids) {
      SegmentsOf(cam, spans, ids, &cuts, &segments);
      last_ids.swap(ids);
      have_segments = true;
    }
    for (const Segment& sg : segments) {
      double phi;
      int fire, border;
      stats.RowSums(iy, sg.a, sg.b, &phi, &fire, &border);
      c.saved += sg.saved_per_phi * phi;
      c.phi += phi;
      c.fire += fire;
      c.border += border;
    }
  }
  return c;
}

// Separation, the communication graph's components, the mean altitude.
void AddGeometry(const Scenario& s, const std::vector<Vec3>& alive, TeamMetrics* m) {
  const int n = static_cast<int>(alive.size());
  m->min_sep_m = std::numeric_limits<double>::quiet_NaN();
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  const double d = s.control.safe_distance_m, r = s.comm.range_m;
  double alt = 0.0;
  for (int i = 0; i < n; ++i) {
    alt += alive[i].z();
    for (int j = i + 1; j < n; ++j) {
      const double dist = (alive[i] - alive[j]).norm();
      if (std::isnan(m->min_sep_m) || dist < m->min_sep_m) m->min_sep_m = dist;
      if (dist < d) ++m->pairs_below_d;
      if (dist <= r) parent[Find(parent, i)] = Find(parent, j);
    }
  }
  for (int i = 0; i < n; ++i) m->comm_components += Find(parent, i) == i;
  m->mean_alt_m = n ? alt / n : 0.0;
}

}  // namespace

TeamMetrics ComputeTeamMetrics(const Scenario& s, const Camera& cam, const GridSpec& g,
                               const FireStats& stats, const std::vector<Vec3>& alive) {
  TeamMetrics m;
  m.agents_alive = static_cast<int>(alive.size());
  m.fire_cells = stats.fire_cells();
  m.border_cells = stats.border_cells();
  const double area = g.cell_m * g.cell_m;
  m.cost_uncovered = cam.w * stats.phi_sum() * area;
  const Covered c = Cover(cam, stats, FovSpans(cam, g, alive));
  m.cost = m.cost_uncovered - c.saved * area;
  m.fire_covered_frac = m.fire_cells ? static_cast<double>(c.fire) / m.fire_cells : 0.0;
  m.border_covered_frac = m.border_cells ? static_cast<double>(c.border) / m.border_cells : 0.0;
  m.phi_covered_frac = stats.phi_sum() > 0 ? c.phi / stats.phi_sum() : 0.0;
  AddGeometry(s, alive, &m);
  return m;
}

}  // namespace wildfire
