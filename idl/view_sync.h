// Rebuilds the published fire view from fire_tile samples in a DDS process.
// Tiles may arrive ahead of the tick that uses them (the fire server publishes
// revision k+1 while agents still compute step k), so they wait here until a
// tick names their revision; the tick says how many tiles define it, so the
// process knows when its view is complete.
#pragma once

#include <deque>
#include <map>
#include <string>
#include <vector>

#include "model/fire_view.h"
#include "wildfire.h"

namespace wildfire {

class ViewSync {
 public:
  explicit ViewSync(const GridSpec& grid);

  // Keeps a validated tile until a tick uses it (every version, in order: a reader
  // that lags the clock, like the ground station, still rebuilds each revision).
  void Offer(const msg::FireTile& tile);
  // Applies the tiles the tick's revision uses; true when the view is that revision.
  bool Prepare(const msg::Tick& tick);
  const FireView& view() const { return view_; }
  // Why the view is not ready for the tick (for diagnostics).
  std::string Missing(const msg::Tick& tick) const;

 private:
  FireView view_;
  std::map<int, std::deque<msg::FireTile>> pending_;
  std::vector<int> revision_, epoch_;  // of the applied sample per tile (-1: none)
};

}  // namespace wildfire
