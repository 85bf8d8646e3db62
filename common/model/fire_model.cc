#include "model/fire_model.h"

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
  Rng ignition(s.seed, Stream::kIgnition);
  for (int i = 0; i < cfg_.ignition.points; ++i) {
    const double r = cfg_.ignition.radius_m * std::sqrt(ignition.Uniform());
    const double a = 2.0 * M_PI * ignition.Uniform();
    FrontPoint p{cfg_.ignition.x_m + r * std::cos(a), cfg_.ignition.y_m + r * std::sin(a)};
    const int ix = grid_.CellX(p.x), iy = grid_.CellY(p.y);
    if (!grid_.Contains(ix, iy)) continue;
    if (!burned_[grid_.Index(ix, iy)]) Ignite(p.x, p.y, 0.0);
    front_.push_back(p);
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
      if (grid_.Contains(x, y) && !burned_[grid_.Index(x, y)]) return false;
    }
  return true;
}

void FireModel::Step() {
  ++step_;
  const double t = t_s();
  if (cfg_.decay_per_s * (t - t_ref_s_) > kMaxDecayExponent) Rebase();
  const size_t n = front_.size();
  for (size_t k = 0; k < n; ++k) {
    FrontPoint& p = front_[k];
    double n0, n1;
    rng_.Normal2(&n0, &n1);
    const double wind = std::max(0.0, cfg_.wind_speed_mean + cfg_.wind_speed_sd * n0);
    const double theta = cfg_.wind_dir_mean_rad + cfg_.wind_dir_sd_rad * n1;
    const int ix = grid_.CellX(p.x), iy = grid_.CellY(p.y);
    const double c =
        SpreadOffsetRate(ros_.empty() ? cfg_.ros_mps : ros_[grid_.Index(ix, iy)], wind);
    p.x += dt_s_ * c * std::sin(theta);
    p.y += dt_s_ * c * std::cos(theta);
    const int jx = grid_.CellX(p.x), jy = grid_.CellY(p.y);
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
