#include "world_feed.h"

#include <cmath>

#include "convert.h"

namespace wildfire {

using eprosima::fastrtps::types::ReturnCode_t;

WorldFeed::WorldFeed(DdsNode& node, const Scenario& s, bool tick_history)
    : s_(s),
      grid_(GridSpec::FromConfig(s.field)),
      tick_reader_(node.TickReader(tick_history)),
      tile_reader_(node.TileReader()),
      sync_(grid_) {
  wait_.Add(tick_reader_);
  wait_.Add(tile_reader_);
}

void WorldFeed::Drop(const std::string& why) {
  ++dropped_;
  last_drop_ = why;
}

void WorldFeed::Drain() {
  dds::SampleInfo info;
  msg::Tick tick;
  while (tick_reader_->take_next_sample(&tick, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    const auto writer = info.sample_identity.writer_guid();
    if (!have_clock_) {
      have_clock_ = true;
      clock_ = writer;
    }
    if (writer != clock_) {
      Drop("tick from a second clock writer");
      continue;
    }
    if (!std::isfinite(tick.decay_scale()) || tick.decay_scale() <= 0 || tick.step() < 0 ||
        tick.revision() < 0 || tick.revision() > tick.step() ||
        tick.states().size() > static_cast<size_t>(s_.team.uavs)) {
      Drop("malformed tick");
      continue;
    }
    if (tick.step() <= last_queued_) continue;  // replayed history
    last_queued_ = tick.step();
    ticks_.push_back(tick);
  }
  msg::FireTile tile;
  // Tiles wait in the reader until the clock is known, so their origin can be checked.
  if (!have_clock_) return;
  while (tile_reader_->take_next_sample(&tile, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    if (info.sample_identity.writer_guid().guidPrefix != clock_.guidPrefix) {
      Drop("tile from a participant that is not the fire server");
      continue;
    }
    std::string why;
    if (!CheckTileMsg(tile, grid_, &why)) {
      Drop(why);
      continue;
    }
    sync_.Offer(tile);
  }
}

}  // namespace wildfire
