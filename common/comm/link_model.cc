#include "comm/link_model.h"

#include "util/rng.h"

namespace wildfire {

bool LinkModel::InRange(const Vec3& a, const Vec3& b) const {
  return (a - b).squaredNorm() <= comm_.range_m * comm_.range_m;
}

bool LinkModel::Lost(int receiver, int sender, int step) const {
  if (comm_.loss <= 0.0) return false;
  const uint64_t h =
      HashWords(seed_ ^ static_cast<uint64_t>(Stream::kLink) << 56, static_cast<uint64_t>(receiver),
                static_cast<uint64_t>(sender), static_cast<uint64_t>(step));
  return ToUnit(h) < comm_.loss;
}

std::vector<NeighborPose> LinkModel::Receive(int receiver, const Vec3& self_then,
                                             const std::vector<UavState>& sent, int* delivered,
                                             int* dropped) const {
  std::vector<NeighborPose> out;
  for (const auto& s : sent) {
    if (s.id == receiver || !InRange(self_then, s.p)) continue;
    if (Lost(receiver, s.id, s.step)) {
      ++*dropped;
      continue;
    }
    ++*delivered;
    out.push_back({s.id, s.p});
  }
  return out;
}

}  // namespace wildfire
