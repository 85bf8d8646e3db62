#include "model/fire_view.h"

#include <algorithm>

namespace wildfire {

FireView::FireView(const GridSpec& grid)
    : grid_(grid), cells_(grid.cells(), 0.0f), tile_set_at_(grid.tiles(), 0) {}

CellBox FireView::TileBox(int tile_id) const {
  const int t = grid_.tile_cells;
  const int tx = tile_id % grid_.tiles_x, ty = tile_id / grid_.tiles_x;
  return CellBox{tx * t, ty * t, std::min(grid_.nx, (tx + 1) * t) - 1,
                 std::min(grid_.ny, (ty + 1) * t) - 1};
}

void FireView::SetTile(int tile_id, const float* samples) {
  const CellBox b = TileBox(tile_id);
  const int t = grid_.tile_cells;
  bool nonzero = false;
  for (int j = b.y0; j <= b.y1; ++j) {
    const float* src = samples + (j - b.y0) * t;
    float* dst = &cells_[grid_.Index(b.x0, j)];
    for (int i = 0; i <= b.x1 - b.x0; ++i) {
      dst[i] = src[i];
      nonzero |= src[i] != 0.0f;
    }
  }
  if (nonzero) active_.Include(b);
  tile_set_at_[tile_id] = ++sets_;
}

void ExtractTile(const FireModel& fire, int tile_id, float* samples) {
  const GridSpec& g = fire.grid();
  const int t = g.tile_cells;
  const int tx = tile_id % g.tiles_x, ty = tile_id / g.tiles_x;
  std::fill(samples, samples + t * t, 0.0f);
  const auto& u = fire.undecayed();
  for (int j = ty * t; j < std::min(g.ny, (ty + 1) * t); ++j)
    for (int i = tx * t; i < std::min(g.nx, (tx + 1) * t); ++i)
      samples[(j - ty * t) * t + (i - tx * t)] = static_cast<float>(u[g.Index(i, j)]);
}

void PublishFire(FireModel& fire, FireView* view) {
  std::vector<float> buf(fire.grid().tile_cells * fire.grid().tile_cells);
  for (int tile : fire.TakeDirtyTiles()) {
    ExtractTile(fire, tile, buf.data());
    view->SetTile(tile, buf.data());
  }
  view->SetRevision(fire.step(), fire.epoch(), fire.DecayScale());
}

}  // namespace wildfire
