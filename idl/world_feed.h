// What an agent and the ground station receive from the fire server: ticks in
// step order and the fire view each tick names. Samples are validated; a tick
// from any writer but the first clock heard, or a tile from another
// participant than the clock's, or a malformed one, is dropped and counted.
#pragma once

#include <deque>
#include <string>

#include "dds_node.h"
#include "view_sync.h"

namespace wildfire {

class WorldFeed {
 public:
  // `tick_history`: also receive ticks published before this reader matched.
  WorldFeed(DdsNode& node, const Scenario& s, bool tick_history);

  // Takes every available sample.
  void Drain();
  // The oldest unprocessed tick (nullptr if none).
  const msg::Tick* Front() const { return ticks_.empty() ? nullptr : &ticks_.front(); }
  void Pop() { ticks_.pop_front(); }
  // The newest tick received (nullptr if none is queued).
  const msg::Tick* Back() const { return ticks_.empty() ? nullptr : &ticks_.back(); }
  // Applies the tiles the front tick uses; true when the view is ready for it.
  bool PrepareFront() { return sync_.Prepare(ticks_.front()); }
  std::string MissingFront() const { return sync_.Missing(ticks_.front()); }
  const FireView& view() const { return sync_.view(); }

  ReaderWait& wait() { return wait_; }
  uint64_t dropped() const { return dropped_; }
  const std::string& last_drop() const { return last_drop_; }

 private:
  void Drop(const std::string& why);
  Scenario s_;
  GridSpec grid_;
  dds::DataReader* tick_reader_;
  dds::DataReader* tile_reader_;
  ReaderWait wait_;
  ViewSync sync_;
  std::deque<msg::Tick> ticks_;
  bool have_clock_ = false;
  eprosima::fastrtps::rtps::GUID_t clock_;
  int last_queued_ = -1;
  uint64_t dropped_ = 0;
  std::string last_drop_;
};

}  // namespace wildfire
