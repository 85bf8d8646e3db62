#include "comm/link_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "config/load_scenario.h"
#include "util/rng.h"

namespace wildfire {
namespace {
// The group of `id` in a partition, -1 if it is in none (it hears every side).
int GroupOf(const Partition& p, int id) {
  for (size_t g = 0; g < p.groups.size(); ++g)
    if (std::find(p.groups[g].begin(), p.groups[g].end(), id) != p.groups[g].end())
      return static_cast<int>(g);
  return -1;
}
}  // namespace

LinkModel::LinkModel(uint64_t seed, const CommConfig& comm)
    : seed_(seed), range_m_(comm.range_m), loss_(comm.loss), delay_steps_(comm.delay_steps) {}

LinkModel::LinkModel(const Scenario& s) : LinkModel(s.seed, s.comm) {
  if (RadioByDistance(s.network)) {
    distance_ = true;
    range_m_ = HearingRangeM(s);
    loss_ = s.network.loss;
    loss_at_range_ = s.network.radio.loss_at_range;
    exponent_ = s.network.radio.exponent;
  }
  dt_s_ = s.dt_s;
  partitions_ = s.network.partitions;
}

bool LinkModel::InRange(const Vec3& a, const Vec3& b) const {
  return (a - b).squaredNorm() <= range_m_ * range_m_;
}

double LinkModel::LossAt(double d) const {
  if (!distance_) return loss_;
  return loss_ + (loss_at_range_ - loss_) * std::pow(d / range_m_, exponent_);
}

bool LinkModel::Lost(int receiver, int sender, int step, double d) const {
  const double p = LossAt(d);
  if (p <= 0.0) return false;
  const uint64_t h =
      HashWords(seed_ ^ static_cast<uint64_t>(Stream::kLink) << 56, static_cast<uint64_t>(receiver),
                static_cast<uint64_t>(sender), static_cast<uint64_t>(step));
  return ToUnit(h) < p;
}

bool LinkModel::Cut(int receiver, int sender, int step) const {
  const double t = step * dt_s_;
  for (const Partition& p : partitions_) {
    if (t < p.from_s || t >= p.until_s) continue;
    const int a = GroupOf(p, receiver), b = GroupOf(p, sender);
    if (a >= 0 && b >= 0 && a != b) return true;
  }
  return false;
}

std::vector<NeighborPose> LinkModel::Receive(int receiver, const Vec3& self_then,
                                             const std::vector<UavState>& sent, int* delivered,
                                             int* dropped) const {
  std::vector<NeighborPose> out;
  for (const auto& s : sent) {
    if (s.id == receiver || !InRange(self_then, s.p)) continue;
    if (Cut(receiver, s.id, s.step) ||
        Lost(receiver, s.id, s.step, distance_ ? (self_then - s.p).norm() : 0.0)) {
      ++*dropped;
      continue;
    }
    ++*delivered;
    out.push_back({s.id, s.p, s.phase});
  }
  return out;
}

}  // namespace wildfire

namespace wildfire {

std::string RadioTableJson(const Scenario& s) {
  if (!RadioByDistance(s.network))
    throw ConfigError("--radio-table: network.radio.model is " + s.network.radio.model +
                          ", not distance: the lab's loss is network.loss at every distance",
                      "--radio-table");
  const LinkModel link(s);
  constexpr int kIntervals = 2000;
  const double step = link.range_m() / kIntervals;
  std::string out;
  char buf[96];
  std::snprintf(buf, sizeof buf, "{\"range_m\": %.17g, \"step_m\": %.17g, \"loss\": [",
                link.range_m(), step);
  out += buf;
  for (int k = 0; k <= kIntervals; ++k) {
    std::snprintf(buf, sizeof buf, "%s%.17g", k ? ", " : "", link.LossAt(k * step));
    out += buf;
  }
  return out + "]}\n";
}

}  // namespace wildfire
