// The view assembler (common/protocol/view_assembler) fed tiles of any size, in
// any order, replayed and overlapping, and frames that name any revision, as a
// receiver meets them from the wire (each tile through FromMsg first, as
// dds/links does). The input: 3 bytes of grid (nx, ny, tile_cells), then
// operations of 8 bytes each: offer a tile, prepare a frame, prepare it only if
// complete, or ask what is missing.
//
// What must hold:
//   - no fault, whatever the order; a tile FromMsg refuses never reaches the view;
//   - a frame prepared is the view's revision, epoch and scale, and the view never
//     goes back to an older frame;
//   - every cell holds 0 or a sample of a version offered for its own tile;
//   - PrepareIfComplete that says no leaves the view exactly as it was;
//   - HeldBatch never decreases.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include "dds/convert.h"
#include "invariant.h"
#include "protocol/view_assembler.h"

namespace {

[[noreturn]] void Bug(const std::string& what) {
  wildfire::fuzz::Broken("view_assembler_fuzz", what);
}

// A version's samples: one value that names the tile and the version.
float Fill(int tile, int epoch, int revision) {
  return static_cast<float>(1 + ((tile * 4 + epoch) * 256 + revision) % 4000000);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildfire;
  if (size < 3) return 0;
  FieldConfig field;
  field.cell_m = 1.0;
  field.size_x_m = 1 + data[0] % 96;
  field.size_y_m = 1 + data[1] % 96;
  field.tile_cells = 1 + data[2] % 40;
  const GridSpec grid = GridSpec::FromConfig(field);
  ViewAssembler view(grid);
  std::vector<std::set<float>> offered(grid.tiles());
  int last_epoch = -1, last_revision = -1, held = -1;
  for (size_t at = 3; at + 8 <= size; at += 8) {
    const uint8_t* op = data + at;
    msg::FireTile t;
    t.tile_id(static_cast<uint16_t>(op[1] % (grid.tiles() + 2)));
    t.revision(op[2]);
    t.epoch(op[3] % 4);
    FrameRef f;
    f.revision = op[2];
    f.epoch = op[3] % 4;
    f.decay_scale = std::ldexp(1.0, -(op[4] % 8));
    f.tiles_in_revision = op[5] % (grid.tiles() + 1);
    f.tiles_in_epoch = op[6] % (grid.tiles() + 1);
    switch (op[0] % 4) {
      case 0: {  // a tile, as the wire gives it
        t.batch_tiles(op[4] % (grid.tiles() + 2));
        t.prev_batch(static_cast<int8_t>(op[5]));
        const int side = op[6] % 8 == 0 ? op[7] % 50 : grid.tile_cells;
        t.width(static_cast<uint16_t>(side));
        t.height(static_cast<uint16_t>(op[7] % 16 == 1 ? side + 1 : side));
        t.cell_m(1.0);
        t.origin_x_m((t.tile_id() % std::max(1, grid.tiles_x)) * grid.tile_cells * 1.0);
        t.origin_y_m((t.tile_id() / std::max(1, grid.tiles_x)) * grid.tile_cells * 1.0);
        const float v = Fill(t.tile_id(), t.epoch(), t.revision());
        t.samples(std::vector<float>(static_cast<size_t>(t.width()) * t.height(), v));
        TileMsg tile;
        std::string why;
        if (!FromMsg(t, grid, &tile, &why)) break;
        offered[tile.tile_id].insert(v);
        view.Offer(std::move(tile));
        break;
      }
      case 1:
      case 2: {
        const std::vector<float> before = view.view().cells();
        const int rev = view.view().revision(), ep = view.view().epoch();
        const bool ok = op[0] % 4 == 1 ? view.Prepare(f) : view.PrepareIfComplete(f);
        if (ok) {
          const FireView& v = view.view();
          if (v.revision() != f.revision || v.epoch() != f.epoch || v.scale() != f.decay_scale)
            Bug("a prepared frame is not the view's");
          if (f.epoch < last_epoch || (f.epoch == last_epoch && f.revision < last_revision))
            Bug("the view went back to an older frame");
          last_epoch = f.epoch;
          last_revision = f.revision;
        } else if (op[0] % 4 == 2 && (view.view().cells() != before ||
                                      view.view().revision() != rev || view.view().epoch() != ep)) {
          Bug("PrepareIfComplete said no and changed the view");
        }
        break;
      }
      default:
        if (view.Missing(f).empty()) Bug("Missing() said nothing");
    }
    if (view.HeldBatch() < held) Bug("HeldBatch went back");
    held = view.HeldBatch();
  }
  // Every cell holds 0 or a sample of its own tile's offered versions.
  const FireView& v = view.view();
  for (int iy = 0; iy < grid.ny; ++iy)
    for (int ix = 0; ix < grid.nx; ++ix) {
      const float c = v.Undecayed(ix, iy);
      if (c != 0.0f && !offered[grid.TileOf(ix, iy)].count(c))
        Bug("a cell holds another tile's sample");
    }
  return 0;
}
