#include "model/coverage.h"

#include <algorithm>
#include <vector>

#include "util/cpu.h"

namespace wildfire {
namespace coverage_internal {

namespace {

// One row of the area sums, in the scalar loop's order: a cell outside Q or on the
// saturated core is skipped, every other adds h phi ox and h^2 phi ox to its row's sums.
void SumRow(const AreaRows& a, int j, AreaSums* out, double* cost, double* gz) {
  const float* row = a.cells + static_cast<ptrdiff_t>(j) * a.stride;
  double c = 0.0, g = 0.0;
  for (int r = 0; r < a.nruns; ++r) {
    const double h = a.h[static_cast<size_t>(j) * a.nruns + r], hh = h * h;
    for (int i = a.runs[r]; i < a.runs[r + 1]; ++i) {
      const double I = static_cast<double>(row[i]) * a.scale;
      if (I < a.i_min) continue;
      out->sees = true;
      const double phi = a.kappa * (a.i_max - std::min(I, a.i_max));
      if (phi <= 0.0) continue;
      const double w = phi * a.ox[i];
      c += h * w;
      g += hh * w;
    }
  }
  *cost += c * a.oy[j];
  *gz += g * a.oy[j];
}

#ifdef WILDFIRE_X86_AVX
// Eight rows at a time, one row per lane (two AVX registers), each lane doing SumRow's
// operations on its row in the same order: IEEE double multiply, add and min, no fused
// multiply-add, so each row's sums have the same bits. A cell SumRow skips adds an exact
// +0 here (its weight is masked to 0 and every term is >= 0), so the loop has no branch.
// The rows' sums then join in row order, as in SumRow.
__attribute__((target("avx"))) AreaSums SumAreaAvx(const AreaRows& a) {
  AreaSums out;
  double cost = 0.0, gz = 0.0;
  const __m256d scale = _mm256_set1_pd(a.scale), i_min = _mm256_set1_pd(a.i_min),
                i_max = _mm256_set1_pd(a.i_max), kappa = _mm256_set1_pd(a.kappa);
  // The lanes past the last row read zeros (below I_min: they add +0 and see nothing)
  // and are left out when the rows' sums join.
  static thread_local std::vector<float> zeros;
  if (a.nrow % 8 && static_cast<int>(zeros.size()) < a.ncol) zeros.assign(a.ncol, 0.0f);
  for (int j = 0; j < a.nrow; j += 8) {
    const int lanes = std::min(8, a.nrow - j);
    const float* r[8];
    double hl[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    for (int k = 0; k < 8; ++k)
      r[k] = k < lanes ? a.cells + static_cast<ptrdiff_t>(j + k) * a.stride : zeros.data();
    __m256d c0 = _mm256_setzero_pd(), c1 = c0, g0 = c0, g1 = c0, seen = c0;
    for (int run = 0; run < a.nruns; ++run) {
      for (int k = 0; k < lanes; ++k) hl[k] = a.h[static_cast<size_t>(j + k) * a.nruns + run];
      const __m256d h0 = _mm256_loadu_pd(hl), h1 = _mm256_loadu_pd(hl + 4);
      const __m256d hh0 = _mm256_mul_pd(h0, h0), hh1 = _mm256_mul_pd(h1, h1);
      for (int i = a.runs[run]; i < a.runs[run + 1]; ++i) {
        const __m256d I0 =
            _mm256_mul_pd(_mm256_cvtps_pd(_mm_set_ps(r[3][i], r[2][i], r[1][i], r[0][i])), scale);
        const __m256d I1 =
            _mm256_mul_pd(_mm256_cvtps_pd(_mm_set_ps(r[7][i], r[6][i], r[5][i], r[4][i])), scale);
        const __m256d q0 = _mm256_cmp_pd(I0, i_min, _CMP_NLT_UQ);  // !(I < i_min)
        const __m256d q1 = _mm256_cmp_pd(I1, i_min, _CMP_NLT_UQ);
        seen = _mm256_or_pd(seen, _mm256_or_pd(q0, q1));
        const __m256d ox = _mm256_broadcast_sd(a.ox + i);
        const __m256d w0 = _mm256_mul_pd(
            _mm256_and_pd(q0, _mm256_mul_pd(kappa, _mm256_sub_pd(i_max, _mm256_min_pd(I0, i_max)))),
            ox);
        const __m256d w1 = _mm256_mul_pd(
            _mm256_and_pd(q1, _mm256_mul_pd(kappa, _mm256_sub_pd(i_max, _mm256_min_pd(I1, i_max)))),
            ox);
        c0 = _mm256_add_pd(c0, _mm256_mul_pd(h0, w0));
        c1 = _mm256_add_pd(c1, _mm256_mul_pd(h1, w1));
        g0 = _mm256_add_pd(g0, _mm256_mul_pd(hh0, w0));
        g1 = _mm256_add_pd(g1, _mm256_mul_pd(hh1, w1));
      }
    }
    double c[8], g[8];
    _mm256_storeu_pd(c, c0);
    _mm256_storeu_pd(c + 4, c1);
    _mm256_storeu_pd(g, g0);
    _mm256_storeu_pd(g + 4, g1);
    out.sees |= _mm256_movemask_pd(seen) != 0;
    for (int k = 0; k < lanes; ++k) {
      cost += c[k] * a.oy[j + k];
      gz += g[k] * a.oy[j + k];
    }
  }
  out.cost = cost;
  out.gz = gz;
  return out;
}
#endif

void NeedRow(const AreaRows& a, int j, uint8_t* need) {
  const float* row = a.cells + static_cast<ptrdiff_t>(j) * a.stride;
  for (int r = 0; r < a.nruns; ++r) {
    uint8_t any = 0;
    for (int i = a.runs[r]; i < a.runs[r + 1]; ++i) {
      const double I = static_cast<double>(row[i]) * a.scale;
      any |= !(I < a.i_min) & (I < a.i_max);
    }
    need[static_cast<size_t>(j) * a.nruns + r] = any;
  }
}

#ifdef WILDFIRE_X86_AVX
// NeedRow's test, four cells at a time (the same IEEE product and comparisons) over the
// whole row, counted as a prefix: a run needs h where the count grows across it. The runs
// are short when many neighbours' FOV edges cut the row, so one pass, not one per run.
__attribute__((target("avx"))) void NeedRowAvx(const AreaRows& a, int j, uint8_t* need) {
  const float* row = a.cells + static_cast<ptrdiff_t>(j) * a.stride;
  const __m256d scale = _mm256_set1_pd(a.scale), i_min = _mm256_set1_pd(a.i_min),
                i_max = _mm256_set1_pd(a.i_max);
  const int i0 = a.runs[0], i1 = a.runs[a.nruns];
  static thread_local std::vector<int> count;  // count[i - i0]: cells of [i0, i) with phi > 0
  count.resize(static_cast<size_t>(i1 - i0) + 1);
  int n = 0, i = i0;
  count[0] = 0;
  for (; i + 4 <= i1; i += 4) {
    const __m256d I = _mm256_mul_pd(_mm256_cvtps_pd(_mm_loadu_ps(row + i)), scale);
    const int bits = _mm256_movemask_pd(
        _mm256_and_pd(_mm256_cmp_pd(I, i_min, _CMP_NLT_UQ), _mm256_cmp_pd(I, i_max, _CMP_LT_OQ)));
    int* c = &count[i - i0 + 1];
    c[0] = n += bits & 1;
    c[1] = n += (bits >> 1) & 1;
    c[2] = n += (bits >> 2) & 1;
    c[3] = n += (bits >> 3) & 1;
  }
  for (; i < i1; ++i) {
    const double I = static_cast<double>(row[i]) * a.scale;
    count[i - i0 + 1] = n += !(I < a.i_min) & (I < a.i_max);
  }
  uint8_t* out = need + static_cast<size_t>(j) * a.nruns;
  for (int r = 0; r < a.nruns; ++r) out[r] = count[a.runs[r + 1] - i0] != count[a.runs[r] - i0];
}
#endif

}  // namespace

void RunsWithImportance(const AreaRows& a, uint8_t* need, bool vector) {
#ifdef WILDFIRE_X86_AVX
  if (vector && HaveVectorArea()) {
    for (int j = 0; j < a.nrow; ++j) NeedRowAvx(a, j, need);
    return;
  }
#endif
  (void)vector;
  for (int j = 0; j < a.nrow; ++j) NeedRow(a, j, need);
}

bool HaveVectorArea() { return CpuHasAvx(); }

AreaSums SumArea(const AreaRows& a, bool vector) {
#ifdef WILDFIRE_X86_AVX
  if (vector && HaveVectorArea()) return SumAreaAvx(a);
#endif
  (void)vector;
  AreaSums out;
  double cost = 0.0, gz = 0.0;
  for (int j = 0; j < a.nrow; ++j) SumRow(a, j, &out, &cost, &gz);
  out.cost = cost;
  out.gz = gz;
  return out;
}

}  // namespace coverage_internal
}  // namespace wildfire
