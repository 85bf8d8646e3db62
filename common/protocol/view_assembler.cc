#include "protocol/view_assembler.h"

#include <stdexcept>

namespace wildfire {
namespace {
// Whether version (epoch a, revision ra) is after (epoch b, revision rb).
bool After(int a, int ra, int b, int rb) { return a > b || (a == b && ra > rb); }
}  // namespace

ViewAssembler::ViewAssembler(const GridSpec& grid)
    : view_(grid), revision_(grid.tiles(), -1), epoch_(grid.tiles(), -1) {}

void ViewAssembler::Offer(TileMsg t) {
  if (frozen_) throw std::logic_error("ViewAssembler::Offer on a frozen view");
  auto& q = pending_[t.tile_id];
  const int held_epoch = q.empty() ? epoch_[t.tile_id] : q.back().epoch;
  const int held_rev = q.empty() ? revision_[t.tile_id] : q.back().revision;
  if (!After(t.epoch, t.revision, held_epoch, held_rev)) {
    if (q.empty()) pending_.erase(t.tile_id);
    return;  // a replay of a version already held
  }
  CountBatch(t);
  q.push_back(std::move(t));
}

void ViewAssembler::CountBatch(const TileMsg& t) {
  // A receiver that was there from the first batch (prev_batch -1) tracks the
  // chain; one that matched later starts from replayed versions of many
  // batches and can never vouch for all of them: it tracks nothing.
  if (chain_ == Chain::kUnknown) chain_ = t.prev_batch == -1 ? Chain::kTracked : Chain::kNone;
  if (chain_ == Chain::kNone || t.revision <= held_batch_) return;
  Batch& b = batches_[t.revision];
  b.expected = t.batch_tiles;
  b.prev = t.prev_batch;
  ++b.received;
  // Extend the chain while the next batch is complete and names its end as predecessor.
  for (auto it = batches_.begin(); it != batches_.end();) {
    if (it->second.received < it->second.expected || it->second.prev != held_batch_) break;
    held_batch_ = it->first;
    it = batches_.erase(it);
  }
}

bool ViewAssembler::Prepare(const FrameRef& f) {
  // Once a frame is complete, a later tile is always a newer version: the view stays that frame.
  if (f == prepared_) return true;
  if (frozen_) return false;
  if (After(view_.epoch(), view_.revision(), f.epoch, f.revision)) return false;
  for (auto it = pending_.begin(); it != pending_.end();) {
    auto& q = it->second;
    while (!q.empty()) {
      const TileMsg& t = q.front();
      if (After(t.epoch, t.revision, f.epoch, f.revision)) break;
      if (t.epoch == f.epoch) {
        view_.SetTile(t.tile_id, t.samples.data());
        revision_[t.tile_id] = t.revision;
        epoch_[t.tile_id] = t.epoch;
      }
      q.pop_front();
    }
    it = q.empty() ? pending_.erase(it) : std::next(it);
  }
  int in_epoch = 0, in_revision = 0;
  Count(f, &in_epoch, &in_revision);
  if (in_epoch != f.tiles_in_epoch || in_revision != f.tiles_in_revision) return false;
  view_.SetRevision(f.revision, f.epoch, f.decay_scale);
  prepared_ = f;
  return true;
}

bool ViewAssembler::PrepareIfComplete(const FrameRef& f) {
  if (f == prepared_) return true;
  if (frozen_) return false;
  if (After(view_.epoch(), view_.revision(), f.epoch, f.revision)) return false;
  // The version each tile would hold: the newest pending one not after the frame, else the applied
  // one.
  int in_epoch = 0, in_revision = 0;
  for (size_t i = 0; i < revision_.size(); ++i) {
    int e = epoch_[i], r = revision_[i];
    auto it = pending_.find(static_cast<int>(i));
    if (it != pending_.end())
      for (const TileMsg& t : it->second) {
        if (After(t.epoch, t.revision, f.epoch, f.revision)) break;
        e = t.epoch;
        r = t.revision;
      }
    if (e != f.epoch) continue;
    ++in_epoch;
    in_revision += r == f.revision;
  }
  if (in_epoch != f.tiles_in_epoch || in_revision != f.tiles_in_revision) return false;
  return Prepare(f);
}

void ViewAssembler::Count(const FrameRef& f, int* in_epoch, int* in_revision) const {
  for (size_t i = 0; i < revision_.size(); ++i) {
    if (epoch_[i] != f.epoch) continue;
    ++*in_epoch;
    *in_revision += revision_[i] == f.revision;
  }
}

std::string ViewAssembler::Missing(const FrameRef& f) const {
  int in_epoch = 0, in_revision = 0;
  Count(f, &in_epoch, &in_revision);
  size_t pending = 0;
  for (const auto& [id, q] : pending_) pending += q.size();
  return "frame " + std::to_string(f.revision) + ": holds " + std::to_string(in_epoch) + "/" +
         std::to_string(f.tiles_in_epoch) + " tiles of the epoch, " + std::to_string(in_revision) +
         "/" + std::to_string(f.tiles_in_revision) + " of the revision, " +
         std::to_string(pending) + " pending";
}

}  // namespace wildfire
