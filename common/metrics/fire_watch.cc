#include "metrics/fire_watch.h"

#include <algorithm>
#include <cmath>

namespace wildfire {
namespace {
constexpr uint8_t kBurned = 1, kSeen = 2;
}  // namespace

FireWatch::FireWatch(const Scenario& s, const Camera& cam, const GridSpec& grid)
    : cam_(cam),
      grid_(grid),
      dt_s_(s.dt_s),
      i_min_(s.camera.i_min),
      ignitions_(IgnitionsOf(s.fire)),
      seen_s_(ignitions_.size(), -1.0),
      unseen_(static_cast<int>(ignitions_.size())),
      mark_(static_cast<size_t>(grid.cells()), 0) {}

void FireWatch::Attribute(double t, double x, double y) {
  int best = -1;
  double best_d = INFINITY;
  for (size_t i = 0; i < ignitions_.size(); ++i) {
    const Ignition& g = ignitions_[i];
    if (g.t_s > t + 1e-9) continue;  // not lit yet
    const double d = (g.x_m - x) * (g.x_m - x) + (g.y_m - y) * (g.y_m - y);
    if (d < best_d) {  // strictly nearer: the first listed wins a tie
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  if (best >= 0 && seen_s_[best] < 0) {
    seen_s_[best] = t;
    --unseen_;
  }
}

void FireWatch::OnFrame(int step, const FireView& view, const std::vector<Vec3>& alive) {
  const CellBox& box = view.active_box();
  if (box.empty()) return;
  for (int iy = box.y0; iy <= box.y1; ++iy)
    for (int ix = box.x0; ix <= box.x1; ++ix) {
      uint8_t& m = mark_[grid_.Index(ix, iy)];
      if (!(m & kBurned) && view.Intensity(ix, iy) >= i_min_) {
        m |= kBurned;
        ++ever_;
      }
    }
  const double t = step * dt_s_, c = grid_.cell_m;
  for (const Vec3& p : alive) {
    if (p.z() <= 0) continue;
    const Fov f = FovOf(cam_, p);
    // The cells whose centre lies in the FOV (edges belong to it), clipped to the box.
    const int x0 = std::max(box.x0, static_cast<int>(std::ceil(f.x0 / c - 0.5)));
    const int x1 = std::min(box.x1, static_cast<int>(std::floor(f.x1 / c - 0.5)));
    const int y0 = std::max(box.y0, static_cast<int>(std::ceil(f.y0 / c - 0.5)));
    const int y1 = std::min(box.y1, static_cast<int>(std::floor(f.y1 / c - 0.5)));
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix) {
        if (view.Intensity(ix, iy) < i_min_) continue;
        uint8_t& m = mark_[grid_.Index(ix, iy)];
        if (!(m & kSeen)) {
          m |= kSeen;
          ++covered_;
        }
        if (unseen_ > 0) Attribute(t, (ix + 0.5) * c, (iy + 0.5) * c);
      }
  }
}

}  // namespace wildfire
