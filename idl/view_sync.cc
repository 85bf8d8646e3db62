#include "view_sync.h"

namespace wildfire {

ViewSync::ViewSync(const GridSpec& grid)
    : view_(grid), revision_(grid.tiles(), -1), epoch_(grid.tiles(), -1) {}

void ViewSync::Offer(const msg::FireTile& t) {
  auto& q = pending_[t.tile_id()];
  if (!q.empty() && (q.back().epoch() > t.epoch() ||
                     (q.back().epoch() == t.epoch() && q.back().revision() >= t.revision())))
    return;  // a replay of a version already held
  q.push_back(t);
}

bool ViewSync::Prepare(const msg::Tick& tick) {
  for (auto it = pending_.begin(); it != pending_.end();) {
    auto& q = it->second;
    while (!q.empty()) {
      const msg::FireTile& t = q.front();
      if (t.epoch() > tick.epoch() || (t.epoch() == tick.epoch() && t.revision() > tick.revision())) break;
      if (t.epoch() == tick.epoch()) {
        view_.SetTile(t.tile_id(), t.samples().data());
        revision_[t.tile_id()] = t.revision();
        epoch_[t.tile_id()] = t.epoch();
      }
      q.pop_front();
    }
    it = q.empty() ? pending_.erase(it) : std::next(it);
  }
  uint32_t in_epoch = 0, in_revision = 0;
  for (size_t i = 0; i < revision_.size(); ++i) {
    if (epoch_[i] != tick.epoch()) continue;
    ++in_epoch;
    in_revision += revision_[i] == tick.revision();
  }
  if (in_epoch != tick.tiles_in_epoch() || in_revision != tick.tiles_in_revision()) return false;
  view_.SetRevision(tick.revision(), tick.epoch(), tick.decay_scale());
  return true;
}

}  // namespace wildfire

namespace wildfire {

std::string ViewSync::Missing(const msg::Tick& tick) const {
  uint32_t in_epoch = 0, in_revision = 0;
  for (size_t i = 0; i < revision_.size(); ++i) {
    if (epoch_[i] != tick.epoch()) continue;
    ++in_epoch;
    in_revision += revision_[i] == tick.revision();
  }
  size_t pending = 0;
  for (const auto& [id, q] : pending_) pending += q.size();
  return "tick " + std::to_string(tick.step()) + " (revision " + std::to_string(tick.revision()) + "): holds " +
         std::to_string(in_epoch) + "/" + std::to_string(tick.tiles_in_epoch()) + " tiles of the epoch, " +
         std::to_string(in_revision) + "/" + std::to_string(tick.tiles_in_revision()) + " of the revision, " +
         std::to_string(pending) + " pending";
}

}  // namespace wildfire
