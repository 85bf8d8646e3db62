// Rebuilds the published camera frames from tiles, as every receiver of the
// clock does (each agent process and the ground station; in-process, one for all).
// Tiles may arrive ahead of the tick that uses them (the clock publishes frame
// k + 1 while the agents compute step k), so each version waits here until a
// frame names its revision; the frame says how many tiles define it, so the
// receiver knows when its view is complete.
//
// A receiver present from the first batch also tracks the batch chain
// (TileMsg::batch_tiles, prev_batch): HeldBatch() is the last revision through
// which it holds every batch. The ground station reports it, and the clock
// never overwrites a tile version the station does not hold yet.
#pragma once

#include <deque>
#include <map>
#include <string>
#include <vector>

#include "model/fire_view.h"
#include "protocol/messages.h"

namespace wildfire {

class ViewAssembler {
 public:
  explicit ViewAssembler(const GridSpec& grid);

  // Keeps a tile version until a frame uses it (every version, in order, so a
  // receiver that lags the clock still rebuilds each frame); a replay of a
  // version already held is ignored. The tile must be valid for the grid.
  void Offer(TileMsg tile);
  // Applies the tiles the frame uses; true when the view is exactly that frame.
  // A frame older than the view's is refused (false).
  bool Prepare(const FrameRef& frame);
  // Prepare, but only if every tile of the frame is here: otherwise the view is
  // left as it was (the free-running mode shows the last complete frame).
  bool PrepareIfComplete(const FrameRef& frame);
  const FireView& view() const { return view_; }
  // Why the view is not ready for the frame (for diagnostics).
  std::string Missing(const FrameRef& frame) const;
  // The revision through which every tile batch is held (-1: none, or a late receiver).
  int HeldBatch() const { return held_batch_; }
  // Shared read-only by several threads (wildfire_sim's agents step in parallel
  // on one view): while frozen, Prepare and PrepareIfComplete change nothing and
  // are true only for the frame already prepared; Offer is a logic error.
  void Freeze(bool frozen) { frozen_ = frozen; }

 private:
  void CountBatch(const TileMsg& t);
  void Count(const FrameRef& frame, int* in_epoch, int* in_revision) const;

  FireView view_;
  FrameRef prepared_;                           // the last frame Prepare completed
  std::map<int, std::deque<TileMsg>> pending_;  // by tile id, in version order
  std::vector<int> revision_, epoch_;           // of the applied version per tile (-1: none)
  struct Batch {
    int expected = 0, received = 0, prev = -1;
  };
  std::map<int, Batch> batches_;  // by revision, not yet part of the held chain
  int held_batch_ = -1;
  enum class Chain { kUnknown, kTracked, kNone } chain_ = Chain::kUnknown;
  bool frozen_ = false;
};

}  // namespace wildfire
