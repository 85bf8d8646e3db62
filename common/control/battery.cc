#include "control/battery.h"

#include <algorithm>
#include <cmath>

#include "control/controller.h"

namespace wildfire {
namespace {

Vec3 Horizontal(const Vec3& a) { return Vec3(a.x(), a.y(), 0.0); }

int PadColumns(int uavs) {
  return static_cast<int>(std::ceil(std::sqrt(static_cast<double>(uavs))));
}

// The draw of level flight at the top speed [W].
double CruiseW(const Scenario& s) {
  return DrawW(s.battery, Vec3(s.control.max_speed_mps, 0.0, 0.0));
}

// Landed: on the pad, at rest, the controller's memory cleared.
void Land(const Vec3& pad, UavState* u) {
  u->p = pad;
  u->v = Vec3::Zero();
  u->phase = static_cast<int>(Phase::kCharging);
  u->airborne = false;
  u->has_pd = false;
  u->pd = Vec3::Zero();
  u->zeta = 0;
  u->sensing_neighbors = 0;
  u->local_cost = 0.0;
  u->grad = Vec3::Zero();
}

}  // namespace

const char* PhaseName(int phase) {
  switch (static_cast<Phase>(phase)) {
    case Phase::kFlying:
      return "flying";
    case Phase::kReturning:
      return "returning";
    case Phase::kCharging:
      return "charging";
    case Phase::kReady:
      return "ready";
  }
  return "unknown";
}

double DrawW(const BatteryConfig& b, const Vec3& v) {
  const double vxy2 = v.x() * v.x() + v.y() * v.y();
  return b.hover_w + b.speed_w_per_mps2 * vxy2 + b.climb_w_per_mps * std::max(v.z(), 0.0);
}

double EnergyHomeWh(const Scenario& s, const Vec3& p, const Vec3& pad) {
  // Level to over the pad, then down: at most the cruise draw all the way (descending draws
  // the hover power, which is less).
  const double path_m = Horizontal(pad - p).norm() + std::max(p.z() - pad.z(), 0.0);
  return path_m / s.control.max_speed_mps * CruiseW(s) / 3600.0;
}

double SortieWh(const Scenario& s) {
  const double v = s.control.max_speed_mps;
  const double z = s.control.rendezvous.z();
  double far_m = 0;
  for (const Ignition& g : IgnitionsOf(s.fire))
    far_m = std::max(far_m, std::hypot(g.x_m - s.team.start_x_m, g.y_m - s.team.start_y_m));
  const double climb_wh = z / v * DrawW(s.battery, Vec3(0.0, 0.0, v)) / 3600.0;
  return climb_wh + 2.0 * far_m / v * CruiseW(s) / 3600.0 + z / v * CruiseW(s) / 3600.0;
}

Vec3 PadOf(const Scenario& s, int id) {
  const int cols = PadColumns(s.team.uavs);
  const int rows = (s.team.uavs + cols - 1) / cols;
  const double d = s.team.start_min_spacing_m;
  return Vec3(s.team.start_x_m + (id % cols - 0.5 * (cols - 1)) * d,
              s.team.start_y_m + (id / cols - 0.5 * (rows - 1)) * d, 0.0);
}

double PadSpanM(const Scenario& s) {
  const int cols = PadColumns(s.team.uavs);
  const int rows = (s.team.uavs + cols - 1) / cols;
  return std::hypot(cols - 1, rows - 1) * s.team.start_min_spacing_m;
}

std::vector<NeighborPose> GivesWayTo(const Scenario& s, int self_id, const Vec3& p, const Vec3& pad,
                                     const std::vector<NeighborPose>& neighbors) {
  const double mine = Horizontal(pad - p).norm();
  std::vector<NeighborPose> out;
  out.reserve(neighbors.size());
  for (const auto& n : neighbors) {
    if (n.phase == static_cast<int>(Phase::kFlying)) {
      out.push_back(n);
    } else if (n.phase == static_cast<int>(Phase::kReturning)) {
      const double theirs = Horizontal(PadOf(s, n.id) - n.p).norm();
      if (theirs < mine || (theirs == mine && n.id < self_id)) out.push_back(n);
    }
  }
  return out;
}

void ReturnHome(const Scenario& s, const Vec3& pad, const std::vector<NeighborPose>& give_way_to,
                UavState* next) {
  const double reach = s.control.max_speed_mps * s.dt_s;
  const Vec3 from = next->p;
  Vec3 p = from;
  const Vec3 level = Horizontal(pad - from);
  const double d = level.norm();
  if (d > reach) {
    // Level, home at full speed, and clear of the UAVs it gives way to (eq. 22 in the plane).
    const Vec3 rep =
        Horizontal(Repulsion(from, give_way_to, s.control.safe_distance_m, s.control.nu, next->id));
    Vec3 u = level * (s.control.max_speed_mps / d) + rep;
    const double n = u.norm();
    if (n > s.control.max_speed_mps) u *= s.control.max_speed_mps / n;
    p += u * s.dt_s;
    p.x() = std::clamp(p.x(), 0.0, s.field.size_x_m);
    p.y() = std::clamp(p.y(), 0.0, s.field.size_y_m);
  } else if (d > 0) {
    p.x() = pad.x();
    p.y() = pad.y();
  } else {
    p.z() = p.z() - pad.z() > reach ? p.z() - reach : pad.z();
  }
  ++next->step;
  next->v = (p - from) * (1.0 / s.dt_s);
  next->p = p;
  next->zeta = 0;
  next->local_cost = 0.0;
  next->grad = Vec3::Zero();
  next->sensing_neighbors = 0;
  next->energy_wh -= DrawW(s.battery, next->v) * s.dt_s / 3600.0;
  if (p == pad) Land(pad, next);
}

bool ShouldLaunch(const Scenario& s, const UavState& self,
                  const std::vector<NeighborPose>& neighbors) {
  int down = 1, ready_below = 0;  // on the pads or coming down, itself included
  for (const auto& n : neighbors) {
    if (n.phase == static_cast<int>(Phase::kFlying)) continue;
    ++down;
    if (n.phase == static_cast<int>(Phase::kReady) && n.id < self.id) ++ready_below;
  }
  return ready_below < down - s.battery.spares;
}

void DrawAndDecide(const Scenario& s, const Vec3& pad, UavState* next) {
  next->energy_wh -= DrawW(s.battery, next->v) * s.dt_s / 3600.0;
  if (next->energy_wh <= EnergyHomeWh(s, next->p, pad) + s.battery.reserve_wh)
    next->phase = static_cast<int>(Phase::kReturning);
}

}  // namespace wildfire
