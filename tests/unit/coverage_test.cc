#include "model/coverage.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "model/fire_view.h"
#include "util/rng.h"

namespace wildfire {
namespace {

// A field given by a function of the cell centre.
struct FunctionField {
  GridSpec g;
  std::function<double(double, double)> intensity;
  std::vector<double> cells;
  FunctionField(double size_m, double cell_m, std::function<double(double, double)> f)
      : intensity(std::move(f)) {
    FieldConfig fc;
    fc.size_x_m = fc.size_y_m = size_m;
    fc.cell_m = cell_m;
    g = GridSpec::FromConfig(fc);
    cells.resize(g.cells());
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        cells[g.Index(i, j)] = intensity((i + 0.5) * cell_m, (j + 0.5) * cell_m);
  }
  const GridSpec& grid() const { return g; }
  double Intensity(int ix, int iy) const { return cells[g.Index(ix, iy)]; }
};

Camera TestCamera(double theta1_deg = 30, double theta2_deg = 45) {
  CameraConfig c;
  c.theta1_deg = theta1_deg;
  c.theta2_deg = theta2_deg;
  return Camera::FromConfig(c);
}

TEST(CoverageTest, OneUavOverUniformImportance) {
  const Camera cam = TestCamera();
  FunctionField field(200, 1.0, [](double, double) { return 50.0; });
  const Vec3 p{100.3, 99.6, 30.0};
  const CoverageResult r = EvaluateCoverage(cam, field, p, {});
  const double phi = cam.kappa * (cam.i_max - 50.0);
  const double f = cam.a * (cam.b - p.z()) * (cam.b - p.z());
  const double h = 1.0 / (1.0 / f + 1.0 / cam.w);
  const double wx = 2 * p.z() * std::tan(30 * M_PI / 180),
               wy = 2 * p.z() * std::tan(45 * M_PI / 180);
  EXPECT_TRUE(r.sees_fire);
  EXPECT_NEAR(r.local_cost, h * phi * wx * wy, 1e-9 * r.local_cost);
  // Uniform field: moving sideways changes nothing.
  EXPECT_NEAR(r.grad.x(), 0.0, 1e-12);
  EXPECT_NEAR(r.grad.y(), 0.0, 1e-12);
  // dO/dz by hand: four edges growing at tan(theta) plus the resolution term.
  const double edges = (h - cam.w) * phi * (2 * wy * cam.tan1 + 2 * wx * cam.tan2);
  const double area = 2 * h * h / (cam.a * std::pow(p.z() - cam.b, 3)) * phi * wx * wy;
  EXPECT_NEAR(r.grad.z(), edges + area, 1e-9 * std::fabs(edges + area));
  EXPECT_NEAR(r.grad_z_area, area, 1e-9 * area);
}

TEST(CoverageTest, TwoOverlappingFovs) {
  // 45-degree camera, FOV edges on cell boundaries: [20,60]x[30,70] and [40,80]x[30,70].
  const Camera cam = TestCamera(45, 45);
  FunctionField field(100, 1.0, [](double, double) { return 20.0; });
  const Vec3 p1{40, 50, 20}, p2{60, 50, 20};
  const double phi = cam.kappa * (cam.i_max - 20.0);
  const double f = cam.a * (cam.b - 20) * (cam.b - 20);
  const double h1 = 1 / (1 / f + 1 / cam.w), h12 = 1 / (2 / f + 1 / cam.w);
  const CoverageResult r1 = EvaluateCoverage(cam, field, p1, {p2});
  EXPECT_EQ(r1.sensing_neighbors, 1);
  EXPECT_NEAR(r1.local_cost, phi * (h1 * 800 + h12 * 800), 1e-9 * r1.local_cost);
  // Alone, the same UAV would count its whole FOV at h1.
  const CoverageResult alone = EvaluateCoverage(cam, field, p1, {});
  EXPECT_NEAR(alone.local_cost, phi * h1 * 1600, 1e-9 * alone.local_cost);
  // Moving right gains nothing at the right edge under UAV 2 (h12 - h1 instead of h1 - w).
  EXPECT_GT(r1.grad.x(), alone.grad.x());
}

TEST(CoverageTest, EveryOverlappingNeighbourCountsPast64) {
  // Neighbours stacked above the UAV: each FOV contains the UAV's whole FOV, so
  // h_N = 1 / (1/f_i + sum_k 1/f_k + 1/w) over all of B_i (edges on cell boundaries).
  const Camera cam = TestCamera(45, 45);
  FunctionField field(200, 1.0, [](double, double) { return 20.0; });
  const Vec3 p{100, 100, 20};
  const double phi = cam.kappa * (cam.i_max - 20.0);
  for (int n : {3, 64, 65, 130}) {
    std::vector<Vec3> nbrs;
    double inv = 1 / cam.F(p.z()) + 1 / cam.w;
    for (int k = 0; k < n; ++k) {
      nbrs.push_back(Vec3(100, 100, 40 + 0.5 * k));
      inv += 1 / cam.F(nbrs.back().z());
    }
    const CoverageResult r = EvaluateCoverage(cam, field, p, nbrs);
    EXPECT_EQ(r.sensing_neighbors, n);
    EXPECT_NEAR(r.local_cost, phi * 1600 / inv, 1e-9 * r.local_cost) << n << " neighbours";
  }
}

TEST(CoverageTest, NoFireMeansNoZetaAndNoGradient) {
  const Camera cam = TestCamera();
  FunctionField field(200, 1.0, [](double, double) { return 1.0; });  // below I_min
  const CoverageResult r = EvaluateCoverage(cam, field, {100, 100, 40}, {});
  EXPECT_FALSE(r.sees_fire);
  EXPECT_EQ(r.grad.x(), 0.0);
  EXPECT_EQ(r.grad.z(), 0.0);
}

// Exact objective of a smooth importance field, for finite differences:
// O' = integral of (h_N - w) phi over the union of FOVs (O minus a constant),
// computed on the arrangement of FOV edges with Gauss-Legendre quadrature.
double OracleObjective(const Camera& cam, const std::function<double(double, double)>& phi,
                       const std::vector<Vec3>& poses, double size) {
  std::vector<Fov> fovs;
  std::vector<double> xs{0, size}, ys{0, size};
  for (const auto& p : poses) {
    Fov F = FovOf(cam, p);
    fovs.push_back(F);
    xs.insert(xs.end(), {F.x0, F.x1});
    ys.insert(ys.end(), {F.y0, F.y1});
  }
  auto clean = [size](std::vector<double>& v) {
    for (auto& x : v) x = std::clamp(x, 0.0, size);
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  };
  clean(xs);
  clean(ys);
  static const double gx[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                               0.8611363115940526};
  static const double gw[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                               0.3478548451374538};
  double total = 0;
  for (size_t a = 0; a + 1 < xs.size(); ++a)
    for (size_t b = 0; b + 1 < ys.size(); ++b) {
      const double xm = 0.5 * (xs[a] + xs[a + 1]), ym = 0.5 * (ys[b] + ys[b + 1]);
      double inv = 1 / cam.w;
      bool any = false;
      for (size_t k = 0; k < fovs.size(); ++k)
        if (fovs[k].Contains(xm, ym)) {
          inv += 1 / cam.F(poses[k].z());
          any = true;
        }
      if (!any) continue;
      const double hw = 1 / inv - cam.w;
      // Pieces of at most 4 m, 4x4 Gauss points each.
      const int nx = std::max(1, static_cast<int>(std::ceil((xs[a + 1] - xs[a]) / 4)));
      const int ny = std::max(1, static_cast<int>(std::ceil((ys[b + 1] - ys[b]) / 4)));
      const double dx = (xs[a + 1] - xs[a]) / nx, dy = (ys[b + 1] - ys[b]) / ny;
      double integral = 0;
      for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j)
          for (int u = 0; u < 4; ++u)
            for (int v = 0; v < 4; ++v)
              integral +=
                  gw[u] * gw[v] *
                  phi(xs[a] + (i + 0.5 + 0.5 * gx[u]) * dx, ys[b] + (j + 0.5 + 0.5 * gx[v]) * dy);
      total += hw * integral * dx * dy / 4;
    }
  return total;
}

struct GradCase {
  std::vector<Vec3> poses;  // [0] is the UAV under test
};

// Checks a gradient against central differences per component with a 2% relative tolerance
// (floored at 5% of the gradient's norm so that near-zero components are judged fairly).
bool GradientMatches(const Vec3& g, const Vec3& fd, std::string* why) {
  const double norm = std::sqrt(fd.x() * fd.x() + fd.y() * fd.y() + fd.z() * fd.z());
  const double a[3] = {g.x(), g.y(), g.z()}, b[3] = {fd.x(), fd.y(), fd.z()};
  for (int k = 0; k < 3; ++k) {
    const double scale = std::max(std::fabs(b[k]), 0.05 * norm);
    if (std::fabs(a[k] - b[k]) > 0.02 * scale) {
      *why = "component " + std::to_string(k) + ": analytic " + std::to_string(a[k]) + " vs fd " +
             std::to_string(b[k]);
      return false;
    }
  }
  return true;
}

class GradientCheck : public ::testing::Test {
 protected:
  static constexpr double kSize = 200;
  const Camera cam_ = TestCamera();
  // A smooth intensity inside [I_min, I_max] everywhere: phi is smooth and Q is the plane.
  static double SmoothIntensity(double x, double y) {
    return 52.5 + 40 * std::sin(x / 37.0 + 0.3) * std::cos(y / 29.0 - 0.7) + 0.05 * (x - y);
  }
  // 0.125 m cells: the cell-sampled gradient's error is first order in the cell size
  // (measured: 2.6% at 0.25 m, 1.0% at 0.125 m on the worst, near-cancelling pose).
  const FunctionField field_{kSize, 0.125, SmoothIntensity};
  double Phi(double x, double y) const { return cam_.Phi(SmoothIntensity(x, y)); }

  std::vector<GradCase> Cases() const {
    Rng rng(2024, Stream::kFire);
    std::vector<GradCase> cases;
    for (int c = 0; c < 24; ++c) {
      GradCase gc;
      gc.poses.push_back(
          {70 + 60 * rng.Uniform(), 70 + 60 * rng.Uniform(), 18 + 30 * rng.Uniform()});
      const int neighbours = c % 3;  // 0, 1 or 2 overlapping neighbours
      for (int n = 0; n < neighbours; ++n)
        gc.poses.push_back({gc.poses[0].x() + 50 * (rng.Uniform() - 0.5),
                            gc.poses[0].y() + 70 * (rng.Uniform() - 0.5), 15 + 35 * rng.Uniform()});
      cases.push_back(gc);
    }
    return cases;
  }
  Vec3 FiniteDifference(const GradCase& gc) const {
    const double h = 1e-3;
    auto phi = [this](double x, double y) { return Phi(x, y); };
    Vec3 fd;
    double* comp[3] = {&fd.x(), &fd.y(), &fd.z()};
    for (int k = 0; k < 3; ++k) {
      std::vector<Vec3> plus = gc.poses, minus = gc.poses;
      double* pp[3] = {&plus[0].x(), &plus[0].y(), &plus[0].z()};
      double* pm[3] = {&minus[0].x(), &minus[0].y(), &minus[0].z()};
      *pp[k] += h;
      *pm[k] -= h;
      *comp[k] =
          (OracleObjective(cam_, phi, plus, kSize) - OracleObjective(cam_, phi, minus, kSize)) /
          (2 * h);
    }
    return fd;
  }
  CoverageResult Analytic(const GradCase& gc, bool with_neighbours = true) const {
    std::vector<Vec3> nb(gc.poses.begin() + 1, gc.poses.end());
    return EvaluateCoverage(cam_, field_, gc.poses[0], with_neighbours ? nb : std::vector<Vec3>{});
  }
};

TEST_F(GradientCheck, AnalyticGradientMatchesFiniteDifferences) {
  int checked = 0, with_neighbours = 0;
  for (const auto& gc : Cases()) {
    const CoverageResult r = Analytic(gc);
    const Vec3 fd = FiniteDifference(gc);
    std::string why;
    EXPECT_TRUE(GradientMatches(r.grad, fd, &why)) << "pose " << checked << ": " << why;
    ++checked;
    with_neighbours += r.sensing_neighbors > 0;
  }
  EXPECT_GE(checked, 20);
  EXPECT_GE(with_neighbours, 10);
}

TEST_F(GradientCheck, WrongGradientsFailTheSameCheck) {
  int flipped_caught = 0, blind_caught = 0, neighbour_cases = 0;
  for (const auto& gc : Cases()) {
    const Vec3 fd = FiniteDifference(gc);
    std::string why;
    // The paper's sign typo taken literally: the resolution term with the wrong sign.
    CoverageResult r = Analytic(gc);
    Vec3 flipped = r.grad;
    flipped.z() -= 2 * r.grad_z_area;
    flipped_caught += !GradientMatches(flipped, fd, &why);
    // Ignoring the neighbours' FOVs (h_{N\i} taken as w everywhere).
    if (gc.poses.size() > 1 && r.sensing_neighbors > 0) {
      ++neighbour_cases;
      blind_caught += !GradientMatches(Analytic(gc, false).grad, fd, &why);
    }
  }
  // Each wrong gradient fails the check in most poses (so the check over all poses fails);
  // the flipped resolution term is small, and invisible, at the lowest altitudes.
  EXPECT_GT(flipped_caught, static_cast<int>(Cases().size()) / 2);
  EXPECT_GT(blind_caught, neighbour_cases / 2);
  EXPECT_GT(neighbour_cases, 0);
}

// A fire view of random patches: zeros, values below, at and above I_min and I_max, and a
// decay scale, so that every branch of the area and edge sums is met; over the whole
// field, or only in the tiles of a box (FOVs then leave, straddle and miss the fire).
FireView RandomView(Rng* rng, double scale, bool whole) {
  FieldConfig fc;
  fc.size_x_m = 300;
  fc.size_y_m = 260;
  fc.cell_m = 1.0;
  fc.tile_cells = 32;
  FireView v(GridSpec::FromConfig(fc));
  const GridSpec& g = v.grid();
  std::vector<float> tile(g.tile_cells * g.tile_cells);
  const float levels[] = {0.0f, 3.0f, 5.0f, 5.0001f, 40.0f, 99.9f, 100.0f, 180.0f};
  for (int t = 0; t < g.tiles(); ++t) {
    const int tx = t % g.tiles_x, ty = t / g.tiles_x;
    if (!whole && (tx < 3 || tx > 6 || ty < 2 || ty > 5)) continue;  // fire in a box only
    for (float& x : tile) {
      const double u = rng->Uniform();
      x = u < 0.3   ? 0.0f
          : u < 0.6 ? levels[static_cast<int>(8 * rng->Uniform())] / static_cast<float>(scale)
                    : static_cast<float>(150 * rng->Uniform());
    }
    v.SetTile(t, tile.data());
  }
  v.SetRevision(0, 0, scale);
  return v;
}

// The same view seen only through Intensity(): Evaluate's generic per-cell loop.
struct CellByCell {
  const FireView& v;
  const GridSpec& grid() const { return v.grid(); }
  double Intensity(int ix, int iy) const { return v.Intensity(ix, iy); }
};

void ExpectSameBits(const CoverageResult& a, const CoverageResult& b) {
  EXPECT_EQ(a.grad.x(), b.grad.x());
  EXPECT_EQ(a.grad.y(), b.grad.y());
  EXPECT_EQ(a.grad.z(), b.grad.z());
  EXPECT_EQ(a.grad_z_area, b.grad_z_area);
  EXPECT_EQ(a.local_cost, b.local_cost);
  EXPECT_EQ(a.sees_fire, b.sees_fire);
  EXPECT_EQ(a.sensing_neighbors, b.sensing_neighbors);
}

// FireView's row sums (eight rows side by side where the CPU has AVX) give the bits of
// the cell-by-cell loop, with 0 to 70 sensing neighbours and FOVs that leave the grid.
TEST(CoverageTest, RowSumsOfAFireViewEqualTheCellByCellLoopBitForBit) {
  Rng rng(7, Stream::kFire);
  const Camera cam = TestCamera();
  int cases = 0, seeing = 0, straddling = 0, missing = 0;
  for (const bool whole : {true, false}) {
    const double scale = whole ? 1.0 : 0.8187307530779818;
    const FireView view = RandomView(&rng, scale, whole);
    ASSERT_EQ(view.active_box().empty(), false);
    for (int c = 0; c < 60; ++c) {
      const Vec3 p{-20 + 340 * rng.Uniform(), -20 + 300 * rng.Uniform(), 15 + 80 * rng.Uniform()};
      std::vector<Vec3> nbrs;
      const int n = c == 0 ? 70 : c % 13;
      for (int k = 0; k < n; ++k)
        nbrs.push_back({p.x() + 120 * (rng.Uniform() - 0.5), p.y() + 120 * (rng.Uniform() - 0.5),
                        15 + 80 * rng.Uniform()});
      const CoverageResult rows = EvaluateCoverage(cam, view, p, nbrs);
      const CoverageResult cells = EvaluateCoverage(cam, CellByCell{view}, p, nbrs);
      ExpectSameBits(rows, cells);
      ++cases;
      seeing += cells.sees_fire && cells.local_cost > 0;
      const Fov B = FovOf(cam, p);
      const CellBox& box = view.active_box();
      straddling += !whole &&
                    (B.x0 < box.x0 || B.x1 > box.x1 + 1 || B.y0 < box.y0 || B.y1 > box.y1 + 1) &&
                    cells.local_cost > 0;
      missing += !whole && !cells.sees_fire;
    }
  }
  EXPECT_EQ(cases, 120);
  EXPECT_GT(seeing, 60);     // the comparison is over real sums, not empty FOVs
  EXPECT_GT(straddling, 5);  // FOVs partly outside the fire's box
  EXPECT_GT(missing, 3);     // and wholly outside it
}

// SumArea's AVX loop and its scalar loop agree bit for bit, and RunsWithImportance's
// two loops flag exactly the runs that hold a cell with I_min <= I < I_max (on a CPU
// without AVX both are the scalar loops, and the test says so).
TEST(CoverageTest, SumAreaVectorAndScalarLoopsAgree) {
  using coverage_internal::AreaRows;
  using coverage_internal::SumArea;
  if (!coverage_internal::HaveVectorArea()) GTEST_SKIP() << "this CPU has no AVX";
  Rng rng(11, Stream::kFire);
  for (int c = 0; c < 40; ++c) {
    const int ncol = 1 + static_cast<int>(90 * rng.Uniform());
    const int nrow = 1 + static_cast<int>(90 * rng.Uniform());
    const int stride = ncol + 3;
    std::vector<float> cells(static_cast<size_t>(stride) * nrow);
    for (float& x : cells) x = rng.Uniform() < 0.3 ? 0.0f : static_cast<float>(150 * rng.Uniform());
    std::vector<double> ox(ncol), oy(nrow);
    for (double& x : ox) x = rng.Uniform() < 0.9 ? 1.0 : rng.Uniform();
    for (double& y : oy) y = rng.Uniform() < 0.9 ? 1.0 : rng.Uniform();
    std::vector<int> runs{0};
    for (int i = 1; i < ncol; ++i)
      if (rng.Uniform() < 0.1) runs.push_back(i);
    const int nruns = static_cast<int>(runs.size());
    runs.push_back(ncol);
    std::vector<double> h(static_cast<size_t>(nruns) * nrow);
    for (double& x : h) x = 0.01 + rng.Uniform();
    AreaRows a;
    a.cells = cells.data();
    a.stride = stride;
    a.ncol = ncol;
    a.nrow = nrow;
    a.scale = 0.9 + 0.2 * rng.Uniform();
    a.i_min = 5;
    a.i_max = 100;
    a.kappa = 0.001;
    a.ox = ox.data();
    a.oy = oy.data();
    a.runs = runs.data();
    a.nruns = nruns;
    a.h = h.data();
    if (c % 4 == 0) {  // cells at I_min and I_max exactly
      a.scale = 1.0;
      for (float& x : cells)
        if (rng.Uniform() < 0.2) x = rng.Uniform() < 0.5 ? 5.0f : 100.0f;
    }
    std::vector<uint8_t> need_v(h.size()), need_s(h.size());
    coverage_internal::RunsWithImportance(a, need_v.data(), true);
    coverage_internal::RunsWithImportance(a, need_s.data(), false);
    int needed = 0;
    for (int j = 0; j < nrow; ++j)
      for (int r = 0; r < nruns; ++r) {
        bool any = false;
        for (int i = runs[r]; i < runs[r + 1]; ++i) {
          const double I =
              static_cast<double>(cells[static_cast<size_t>(j) * stride + i]) * a.scale;
          any |= I >= a.i_min && I < a.i_max;
        }
        const size_t at = static_cast<size_t>(j) * nruns + r;
        EXPECT_EQ(need_v[at], any) << "case " << c << " row " << j << " run " << r;
        EXPECT_EQ(need_s[at], any) << "case " << c << " row " << j << " run " << r;
        needed += any;
      }
    EXPECT_GT(needed, 0);
    const auto v = SumArea(a, true), s = SumArea(a, false);
    EXPECT_EQ(v.cost, s.cost) << "case " << c;
    EXPECT_EQ(v.gz, s.gz) << "case " << c;
    EXPECT_EQ(v.sees, s.sees) << "case " << c;
    EXPECT_GT(s.cost, 0.0);
  }
}

// The masks of the columns (or rows) a FOV's midpoints fall in, by runs and flips, are
// the sets the direct test gives (lo <= mid <= hi), for every mask type: bounds on a
// midpoint exactly, repeated midpoints, empty and inverted ranges, a NaN bound.
template <class Mask>
void CheckMidpointMasks(size_t nb, uint64_t seed) {
  Rng rng(seed, Stream::kFire);
  for (int c = 0; c < 30; ++c) {
    const int n = 1 + static_cast<int>(80 * rng.Uniform());
    std::vector<double> mid(n);
    double x = 100 * rng.Uniform();
    for (double& m : mid) m = x += rng.Uniform() < 0.2 ? 0.0 : rng.Uniform();
    std::vector<double> lo(nb), hi(nb);
    for (size_t k = 0; k < nb; ++k) {
      const double u = rng.Uniform();
      lo[k] = u < 0.2 ? mid[static_cast<size_t>(n * rng.Uniform())] : x * 1.2 * rng.Uniform() - 5;
      hi[k] =
          u > 0.8 ? mid[static_cast<size_t>(n * rng.Uniform())] : lo[k] + 40 * rng.Uniform() - 5;
      if (rng.Uniform() < 0.03) (rng.Uniform() < 0.5 ? lo[k] : hi[k]) = std::nan("");
    }
    std::vector<Mask> masks;
    coverage_internal::MidpointMasks(
        mid.data(), n, nb, [&](size_t k) { return lo[k]; }, [&](size_t k) { return hi[k]; },
        &masks);
    int set = 0;
    for (int i = 0; i < n; ++i) {
      std::vector<bool> got(nb, false);
      masks[i].ForEach([&](size_t k) { got[k] = true; });
      for (size_t k = 0; k < nb; ++k) {
        const bool want = mid[i] >= lo[k] && mid[i] <= hi[k];
        EXPECT_EQ(got[k], want) << "case " << c << " index " << i << " neighbour " << k;
        set += want;
      }
    }
    EXPECT_GT(set, 0) << "case " << c;
  }
}

TEST(CoverageTest, MidpointMasksEqualTheDirectTest) {
  CheckMidpointMasks<coverage_internal::WordMask>(40, 21);
  CheckMidpointMasks<coverage_internal::WordMask>(64, 22);
  CheckMidpointMasks<coverage_internal::FixedMask>(150, 23);
  CheckMidpointMasks<coverage_internal::VectorMask>(1100, 24);
}

}  // namespace
}  // namespace wildfire
