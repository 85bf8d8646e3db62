// The field's grid (docs/model.md section 1): row = y, column = x; cell (ix, iy)
// covers [ix*cell, (ix+1)*cell) x [iy*cell, (iy+1)*cell). Tiles of
// tile_cells x tile_cells cells are the unit of fire publication.
#pragma once

#include <algorithm>
#include <cmath>

#include "config/scenario.h"

namespace wildfire {

struct GridSpec {
  int nx = 0, ny = 0;
  double cell_m = 1.0;
  int tile_cells = 64;
  int tiles_x = 0, tiles_y = 0;

  static GridSpec FromConfig(const FieldConfig& f) {
    GridSpec g;
    g.nx = static_cast<int>(std::lround(f.size_x_m / f.cell_m));
    g.ny = static_cast<int>(std::lround(f.size_y_m / f.cell_m));
    g.cell_m = f.cell_m;
    g.tile_cells = f.tile_cells;
    g.tiles_x = (g.nx + g.tile_cells - 1) / g.tile_cells;
    g.tiles_y = (g.ny + g.tile_cells - 1) / g.tile_cells;
    return g;
  }
  int cells() const { return nx * ny; }
  int tiles() const { return tiles_x * tiles_y; }
  int Index(int ix, int iy) const { return iy * nx + ix; }
  bool Contains(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < nx && iy < ny; }
  double size_x_m() const { return nx * cell_m; }
  double size_y_m() const { return ny * cell_m; }
  int CellX(double x) const { return static_cast<int>(std::floor(x / cell_m)); }
  int CellY(double y) const { return static_cast<int>(std::floor(y / cell_m)); }
  int TileOf(int ix, int iy) const { return (iy / tile_cells) * tiles_x + ix / tile_cells; }
};

// An inclusive rectangle of cell indices; empty when x1 < x0 or y1 < y0.
struct CellBox {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  bool empty() const { return x1 < x0 || y1 < y0; }
  void Include(const CellBox& b) {
    if (b.empty()) return;
    if (empty()) {
      *this = b;
      return;
    }
    x0 = std::min(x0, b.x0);
    y0 = std::min(y0, b.y0);
    x1 = std::max(x1, b.x1);
    y1 = std::max(y1, b.y1);
  }
  CellBox Intersect(const CellBox& b) const {
    return {std::max(x0, b.x0), std::max(y0, b.y0), std::min(x1, b.x1), std::min(y1, b.y1)};
  }
};

}  // namespace wildfire
