#include "metrics/fire_watch.h"

#include <algorithm>
#include <cmath>

namespace wildfire {
FireWatch::FireWatch(const Scenario& s, const Camera& cam, const GridSpec& grid)
    : cam_(cam),
      grid_(grid),
      dt_s_(s.dt_s),
      i_min_(s.camera.i_min),
      ignitions_(IgnitionsOf(s.fire)),
      joined_(ignitions_.size(), false),
      seen_s_(ignitions_.size(), -1.0),
      mark_(ZeroCells<uint8_t>(grid.cells())),
      tags_(ZeroCells<uint64_t>(grid.cells())) {
  all_bits_ = ignitions_.size() >= 64 ? ~uint64_t{0} : (uint64_t{1} << ignitions_.size()) - 1;
  for (const Ignition& g : ignitions_) {
    const int ix = std::clamp(static_cast<int>(std::floor(g.x_m / grid.cell_m)), 0, grid.nx - 1);
    const int iy = std::clamp(static_cast<int>(std::floor(g.y_m / grid.cell_m)), 0, grid.ny - 1);
    ignition_cell_.push_back(grid.Index(ix, iy));
  }
}

int FireWatch::Root(int i) {
  while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
  return i;
}

void FireWatch::Follow(double t, const CellBox& box, const FireView& view) {
  const int w = box.x1 - box.x0 + 1, h = box.y1 - box.y0 + 1;
  parent_.assign(static_cast<size_t>(w) * h, -1);
  piece_.assign(parent_.size(), 0);
  auto join = [&](int a, int b) {
    a = Root(a), b = Root(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  };
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      if (view.Intensity(box.x0 + i, box.y0 + j) < i_min_) continue;
      MarkBurned(grid_.Index(box.x0 + i, box.y0 + j));
      const int k = j * w + i;
      parent_[k] = k;
      if (i > 0 && parent_[k - 1] >= 0) join(k, k - 1);
      if (j == 0) continue;
      for (int di = -1; di <= 1; ++di)  // the row below: 8-connected
        if (i + di >= 0 && i + di < w && parent_[k - w + di] >= 0) join(k, k - w + di);
    }
  auto local = [&](int cell) {
    const int ix = cell % grid_.nx, iy = cell / grid_.nx;
    if (ix < box.x0 || ix > box.x1 || iy < box.y0 || iy > box.y1) return -1;
    return (iy - box.y0) * w + (ix - box.x0);
  };
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      if (parent_[j * w + i] >= 0)
        piece_[Root(j * w + i)] |= tags_[grid_.Index(box.x0 + i, box.y0 + j)];
  for (size_t g = 0; g < ignitions_.size(); ++g) {
    if (joined_[g] || ignitions_[g].t_s > t + 1e-9) continue;
    const int k = local(ignition_cell_[g]);
    if (k < 0 || parent_[k] < 0) continue;  // its cell is not burning yet
    piece_[Root(k)] |= uint64_t{1} << g;
    joined_[g] = true;
  }
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const int k = j * w + i;
      tags_[grid_.Index(box.x0 + i, box.y0 + j)] = parent_[k] >= 0 ? piece_[Root(k)] : 0;
    }
}

void FireWatch::See(double t, const CellBox& box, const FireView& view, const Vec3& p) {
  const Fov f = FovOf(cam_, p);
  const double c = grid_.cell_m;
  // The cells whose centre lies in the FOV (edges belong to it), clipped to the box.
  const int x0 = std::max(box.x0, static_cast<int>(std::ceil(f.x0 / c - 0.5)));
  const int x1 = std::min(box.x1, static_cast<int>(std::floor(f.x1 / c - 0.5)));
  const int y0 = std::max(box.y0, static_cast<int>(std::ceil(f.y0 / c - 0.5)));
  const int y1 = std::min(box.y1, static_cast<int>(std::floor(f.y1 / c - 0.5)));
  const bool following = seen_bits_ != all_bits_;
  // A cell not burned by now is not in Q (OnFrame marked this frame's Q first); a cell seen
  // before needs nothing more once the fires are no longer followed.
  const uint8_t skip = following ? 0 : kSeen;
  for (int iy = y0; iy <= y1; ++iy) {
    const uint8_t* row = mark_.get() + grid_.Index(0, iy);
    for (int ix = x0; ix <= x1; ++ix) {
      const uint8_t m = row[ix];
      if ((m & (kBurned | skip)) != kBurned) continue;
      if (view.Intensity(ix, iy) < i_min_) continue;
      const int cell = grid_.Index(ix, iy);
      if (!(m & kSeen)) {
        mark_[cell] |= kSeen;
        ++covered_;
      }
      if (!following) continue;
      uint64_t fresh = tags_[cell] & ~seen_bits_;
      if (!fresh) continue;
      seen_bits_ |= fresh;
      for (size_t g = 0; fresh; ++g, fresh >>= 1)
        if (fresh & 1) seen_s_[g] = t;
    }
  }
}

void FireWatch::OnFrame(int step, const FireView& view, const std::vector<Vec3>& alive) {
  const CellBox& box = view.active_box();
  if (box.empty()) return;
  const double t = step * dt_s_;
  // Once every ignition is seen nothing can change the times: the fires need not be followed
  // (the paper run's one ignition is seen within its first 20 s).
  if (seen_bits_ != all_bits_) {
    Follow(t, box, view);  // marks the burning cells too
  } else {
    // A cell enters Q only in a tile written since the last frame (elsewhere the scale only
    // decays); row by row over the raw samples (I = double(sample) * scale, as Intensity()).
    const double scale = view.scale();
    for (int tile = 0; tile < grid_.tiles(); ++tile) {
      if (view.tile_set_at(tile) <= last_sets_) continue;
      const CellBox b = view.TileBox(tile);
      for (int iy = b.y0; iy <= b.y1; ++iy) {
        const int at = grid_.Index(b.x0, iy), n = b.x1 - b.x0 + 1;
        const float* u = view.cells().data() + at;
        uint8_t* m = mark_.get() + at;
        for (int i = 0; i < n; ++i)
          if (!(m[i] & kBurned) && static_cast<double>(u[i]) * scale >= i_min_) {
            m[i] |= kBurned;
            ++ever_;
          }
      }
    }
  }
  last_sets_ = view.sets();
  for (const Vec3& p : alive)
    if (p.z() > 0) See(t, box, view, p);
}

}  // namespace wildfire
