// A camera frame made by hand for the unit tests: every cell's intensity from a function.
#pragma once

#include <functional>
#include <vector>

#include "model/fire_view.h"

namespace wildfire {

inline FireView ViewOf(const GridSpec& grid, const std::function<float(int, int)>& intensity,
                       int revision = 0) {
  FireView v(grid);
  std::vector<float> tile(grid.tile_cells * grid.tile_cells);
  for (int t = 0; t < grid.tiles(); ++t) {
    const CellBox b = v.TileBox(t);
    for (int j = b.y0; j <= b.y1; ++j)
      for (int i = b.x0; i <= b.x1; ++i)
        tile[(j - b.y0) * grid.tile_cells + (i - b.x0)] = intensity(i, j);
    v.SetTile(t, tile.data());
  }
  v.SetRevision(revision, 0, 1.0);
  return v;
}

}  // namespace wildfire
