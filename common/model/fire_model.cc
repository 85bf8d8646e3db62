#include "model/fire_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "model/spread.h"

namespace wildfire {
namespace {
// Rebase t_ref once e^{lambda (t - t_ref)} exceeds e^30: far from overflow of
// float32 tiles (e^88), and rare (every 3000 s at lambda = 0.01).
constexpr double kMaxDecayExponent = 30.0;
}  // namespace

FireModel::FireModel(const Scenario& s, std::vector<double> ros_grid)
    : grid_(GridSpec::FromConfig(s.field)),
      cfg_(s.fire),
      dt_s_(s.dt_s),
      rng_(s.seed, Stream::kFire),
      ros_(std::move(ros_grid)),
      undecayed_(grid_.cells(), 0.0),
      burned_(grid_.cells(), 0),
      dirty_(grid_.tiles(), 0) {
  // No raster: every cell spreads at fire.ros_mps, and no grid of it is held (8 MB that
  // were written and faulted in at every start of the paper run).
  if (!ros_.empty() && static_cast<int>(ros_.size()) != grid_.cells())
    throw std::invalid_argument("fire rate-of-spread grid has " + std::to_string(ros_.size()) +
                                " cells, the field has " + std::to_string(grid_.cells()));
  MarkBreaks(cfg_.breaks);
  // The ignitions: fire.ignitions, or the one fire.ignition at 0 s. Every one's points are
  // drawn now, in order; those due at 0 s light now, the others when their time comes.
  Rng ignition(s.seed, Stream::kIgnition);
  for (const Ignition& g : IgnitionsOf(cfg_)) {
    Pending lit{g.t_s, {}};
    for (int i = 0; i < static_cast<int>(g.points); ++i) {
      const double r = g.radius_m * std::sqrt(ignition.Uniform());
      const double a = 2.0 * M_PI * ignition.Uniform();
      lit.points.push_back({g.x_m + r * std::cos(a), g.y_m + r * std::sin(a)});
    }
    if (g.t_s <= 0)
      Light(lit.points, 0.0);
    else
      pending_.push_back(std::move(lit));
  }
  std::stable_sort(pending_.begin(), pending_.end(),
                   [](const Pending& a, const Pending& b) { return a.t_s < b.t_s; });
}

void FireModel::Light(const std::vector<FrontPoint>& points, double t) {
  for (const FrontPoint& p : points) {
    const int ix = grid_.CellX(p.x), iy = grid_.CellY(p.y);
    if (!grid_.Contains(ix, iy) || Unburnable(ix, iy)) continue;
    if (!burned_[grid_.Index(ix, iy)]) Ignite(p.x, p.y, t);
    front_.push_back(p);
  }
}

void FireModel::MarkBreaks(const std::vector<Firebreak>& breaks) {
  if (breaks.empty()) return;
  unburnable_.assign(grid_.cells(), 0);
  const double c = grid_.cell_m;
  for (const Firebreak& b : breaks) {
    const double half = 0.5 * b.width_m;
    const double dx = b.x1_m - b.x0_m, dy = b.y1_m - b.y0_m, len2 = dx * dx + dy * dy;
    const int x0 = std::max(0, static_cast<int>(std::floor((std::min(b.x0_m, b.x1_m) - half) / c)));
    const int x1 = std::min(grid_.nx - 1, static_cast<int>((std::max(b.x0_m, b.x1_m) + half) / c));
    const int y0 = std::max(0, static_cast<int>(std::floor((std::min(b.y0_m, b.y1_m) - half) / c)));
    const int y1 = std::min(grid_.ny - 1, static_cast<int>((std::max(b.y0_m, b.y1_m) + half) / c));
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix) {
        // The distance of the cell's centre to the segment.
        const double px = (ix + 0.5) * c - b.x0_m, py = (iy + 0.5) * c - b.y0_m;
        const double u = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0.0;
        const double ex = px - u * dx, ey = py - u * dy;
        if (ex * ex + ey * ey <= half * half) unburnable_[grid_.Index(ix, iy)] = 1;
      }
  }
}

void FireModel::WindMeans(double t, double* speed, double* dir_rad) const {
  *speed = cfg_.wind_speed_mean;
  *dir_rad = cfg_.wind_dir_mean_rad;
  for (const WindChange& w : cfg_.wind_schedule) {
    if (w.t_s > t) break;
    *speed = w.speed_mean;
    *dir_rad = w.dir_mean_rad;
  }
}

double FireModel::DecayScale() const { return std::exp(-cfg_.decay_per_s * (t_s() - t_ref_s_)); }

CellBox FireModel::StampWindow(double x, double y) const {
  const double c = grid_.cell_m;
  const double hx = cfg_.truncate_sigmas * cfg_.sigma_x_m;
  const double hy = cfg_.truncate_sigmas * cfg_.sigma_y_m;
  // Cell centres (i + 0.5) c within [x - hx, x + hx].
  CellBox b{static_cast<int>(std::ceil((x - hx) / c - 0.5)),
            static_cast<int>(std::ceil((y - hy) / c - 0.5)),
            static_cast<int>(std::floor((x + hx) / c - 0.5)),
            static_cast<int>(std::floor((y + hy) / c - 0.5))};
  return b.Intersect({0, 0, grid_.nx - 1, grid_.ny - 1});
}

void FireModel::Ignite(double x, double y, double t) {
  const int ix = grid_.CellX(x), iy = grid_.CellY(y);
  burned_[grid_.Index(ix, iy)] = 1;
  sources_.push_back({x, y, t});
  const CellBox w = StampWindow(x, y);
  if (w.empty()) return;
  const double c = grid_.cell_m;
  const double sx = cfg_.sigma_x_m, sy = cfg_.sigma_y_m;
  const double amp =
      cfg_.amplitude / (2.0 * M_PI * sx * sy) * std::exp(cfg_.decay_per_s * (t - t_ref_s_));
  gx_.resize(w.x1 - w.x0 + 1);
  gy_.resize(w.y1 - w.y0 + 1);
  for (int i = w.x0; i <= w.x1; ++i) {
    const double d = (i + 0.5) * c - x;
    gx_[i - w.x0] = std::exp(-d * d / (2 * sx * sx));
  }
  for (int j = w.y0; j <= w.y1; ++j) {
    const double d = (j + 0.5) * c - y;
    gy_[j - w.y0] = amp * std::exp(-d * d / (2 * sy * sy));
  }
  const int n = w.x1 - w.x0 + 1;
  for (int j = w.y0; j <= w.y1; ++j) {
    double* row = &undecayed_[grid_.Index(w.x0, j)];
    const double gyj = gy_[j - w.y0];
    const double* gx = gx_.data();
    for (int i = 0; i < n; ++i) row[i] += gyj * gx[i];
  }
  active_.Include(w);
  MarkDirty(w);
}

void FireModel::MarkDirty(const CellBox& b) {
  const int t = grid_.tile_cells;
  for (int ty = b.y0 / t; ty <= b.y1 / t; ++ty)
    for (int tx = b.x0 / t; tx <= b.x1 / t; ++tx) dirty_[ty * grid_.tiles_x + tx] = 1;
}

void FireModel::Rebase() {
  const double factor = DecayScale();
  for (int j = active_.y0; j <= active_.y1; ++j)
    for (int i = active_.x0; i <= active_.x1; ++i) undecayed_[grid_.Index(i, j)] *= factor;
  t_ref_s_ = t_s();
  ++epoch_;
  MarkDirty(active_);
}

bool FireModel::Retired(const FrontPoint& p) const {
  const int ix = grid_.CellX(p.x), iy = grid_.CellY(p.y);
  if (!grid_.Contains(ix, iy)) return true;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int x = ix + dx, y = iy + dy;
      if (grid_.Contains(x, y) && !burned_[grid_.Index(x, y)] && !Unburnable(x, y)) return false;
    }
  return true;
}

void FireModel::Step() {
  ++step_;
  const double t = t_s();
  if (cfg_.decay_per_s * (t - t_ref_s_) > kMaxDecayExponent) Rebase();
  while (!pending_.empty() && pending_.front().t_s <= t + 1e-9) {  // ignitions due now
    Light(pending_.front().points, t);
    pending_.erase(pending_.begin());
  }
  double speed_mean, dir_mean;
  WindMeans(t, &speed_mean, &dir_mean);
  const size_t n = front_.size();
  for (size_t k = 0; k < n; ++k) {
    FrontPoint& p = front_[k];
    double n0, n1;
    rng_.Normal2(&n0, &n1);
    const double wind = std::max(0.0, speed_mean + cfg_.wind_speed_sd * n0);
    const double theta = dir_mean + cfg_.wind_dir_sd_rad * n1;
    const int ix = grid_.CellX(p.x), iy = grid_.CellY(p.y);
    const double c =
        SpreadOffsetRate(ros_.empty() ? cfg_.ros_mps : ros_[grid_.Index(ix, iy)], wind);
    const FrontPoint was = p;
    p.x += dt_s_ * c * std::sin(theta);
    p.y += dt_s_ * c * std::cos(theta);
    const int jx = grid_.CellX(p.x), jy = grid_.CellY(p.y);
    if (grid_.Contains(jx, jy) && Unburnable(jx, jy)) {
      p = was;  // a firebreak: the point does not enter it
      continue;
    }
    if (grid_.Contains(jx, jy) && !burned_[grid_.Index(jx, jy)]) {
      Ignite(p.x, p.y, t);
      front_.push_back({p.x, p.y});  // may reallocate: p is not used below
    }
  }
  size_t keep = 0;
  for (size_t k = 0; k < front_.size(); ++k)
    if (!Retired(front_[k])) front_[keep++] = front_[k];
  front_.resize(keep);
}

std::vector<int> FireModel::TakeDirtyTiles() {
  std::vector<int> out;
  for (int i = 0; i < grid_.tiles(); ++i)
    if (dirty_[i]) {
      out.push_back(i);
      dirty_[i] = 0;
    }
  return out;
}

}  // namespace wildfire
