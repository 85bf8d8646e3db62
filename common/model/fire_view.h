// The fire as the cameras see it: the last published revision of the field,
// held as float32 tiles in undecayed units plus one decay scale,
//   I(ix, iy) = float(U(ix, iy)) * scale.
// The in-process world and every DDS process build their view through
// PublishTile()/SetTile() from the same float32 tile data, so an agent reads
// bit-identical intensities whichever way it runs.
#pragma once

#include <cstdint>
#include <vector>

#include "model/fire_model.h"
#include "model/grid.h"

namespace wildfire {

class FireView {
 public:
  explicit FireView(const GridSpec& grid);

  const GridSpec& grid() const { return grid_; }
  double Intensity(int ix, int iy) const {
    return static_cast<double>(cells_[grid_.Index(ix, iy)]) * scale_;
  }
  float Undecayed(int ix, int iy) const { return cells_[grid_.Index(ix, iy)]; }
  // Every cell's undecayed sample, row-major (row = y).
  const std::vector<float>& cells() const { return cells_; }

  // The cell box of tile `tile_id` (clipped to the grid).
  CellBox TileBox(int tile_id) const;
  // Writes a tile's samples (row-major, tile_cells x tile_cells, edge tiles padded).
  void SetTile(int tile_id, const float* samples);

  void SetRevision(int revision_step, int epoch, double scale) {
    revision_ = revision_step;
    epoch_ = epoch;
    scale_ = scale;
  }
  int revision() const { return revision_; }
  int epoch() const { return epoch_; }
  double scale() const { return scale_; }
  // Cells that hold non-zero samples (union of the boxes of tiles ever set non-zero).
  const CellBox& active_box() const { return active_; }
  // The number of SetTile() calls so far, and the count at which each tile was last set: a
  // reader that remembers sets() finds the tiles written since (between two writes of a tile
  // the scale only decays its intensities).
  uint32_t sets() const { return sets_; }
  uint32_t tile_set_at(int tile_id) const { return tile_set_at_[tile_id]; }

 private:
  GridSpec grid_;
  std::vector<float> cells_;
  double scale_ = 1.0;
  int revision_ = -1;
  int epoch_ = 0;
  CellBox active_;
  uint32_t sets_ = 0;
  std::vector<uint32_t> tile_set_at_;
};

// Converts the fire's current undecayed values of one tile into float32 samples.
void ExtractTile(const FireModel& fire, int tile_id, float* samples);

// Publishes the fire's dirty tiles and scale into `view` (the in-process camera frame).
void PublishFire(FireModel& fire, FireView* view);

}  // namespace wildfire
