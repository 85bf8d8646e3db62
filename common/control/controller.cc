#include "control/controller.h"

#include <algorithm>
#include <cmath>

#include "control/battery.h"

namespace wildfire {
namespace {

Vec3 Saturate(const Vec3& a, double max_norm) {
  const double n = a.norm();
  return n > max_norm ? Vec3(a * (max_norm / n)) : a;
}

}  // namespace

Vec3 Repulsion(const Vec3& p, const std::vector<NeighborPose>& neighbors, double d, double nu,
               int self_id) {
  Vec3 u = Vec3::Zero();
  for (const auto& n : neighbors) {
    Vec3 diff = p - n.p;
    double dist = diff.norm();
    if (dist >= d) continue;
    if (dist < 1e-6) {  // coincident: push apart along x, lower id to -x
      dist = 1e-6;
      diff = Vec3(self_id < n.id ? -dist : dist, 0.0, 0.0);
    }
    const double k = nu * (1.0 / dist - 1.0 / d) / (dist * dist * dist);
    u += diff * k;
  }
  return u;
}

void Integrate(const Scenario& s, const Vec3& u_raw, UavState* st) {
  const Vec3 u = Saturate(u_raw, s.control.max_speed_mps);
  Vec3 p = st->p + u * s.dt_s;
  if (p.z() >= s.control.z_min_m) st->airborne = true;
  p.z() = std::clamp(p.z(), st->airborne ? s.control.z_min_m : 0.0, s.control.z_max_m);
  p.x() = std::clamp(p.x(), 0.0, s.field.size_x_m);
  p.y() = std::clamp(p.y(), 0.0, s.field.size_y_m);
  st->v = (p - st->p) * (1.0 / s.dt_s);
  st->p = p;
}

CoverageResult Sense(const Camera& cam, const FireView& view, const UavState& self,
                     const std::vector<NeighborPose>& neighbors, UavState* next) {
  next->step = self.step + 1;
  next->neighbors = static_cast<int>(neighbors.size());
  CoverageResult cov;
  if (self.airborne) {
    std::vector<Vec3> poses;
    poses.reserve(neighbors.size());
    for (const auto& n : neighbors) poses.push_back(n.p);
    cov = EvaluateCoverage(cam, view, self.p, poses);
  }
  next->zeta = cov.sees_fire ? 1 : 0;
  next->sensing_neighbors = cov.sensing_neighbors;
  next->local_cost = cov.local_cost;
  next->grad = cov.grad;
  return cov;
}

UavState StepUav(const Scenario& s, const Camera& cam, const UavState& self,
                 const std::vector<NeighborPose>& neighbors, const FireView& view) {
  if (!s.battery.enabled) return StepController(s, cam, self, neighbors, view);
  return StepWithBattery(s, self, PadOf(s, self.id), neighbors,
                         [&](const std::vector<NeighborPose>& flying) {
                           return StepController(s, cam, self, flying, view);
                         });
}

UavState StepController(const Scenario& s, const Camera& cam, const UavState& self,
                        const std::vector<NeighborPose>& neighbors, const FireView& view) {
  if (s.control.kind == "lawnmower") return StepLawnmower(s, cam, self, neighbors, view);
  if (s.control.kind == "border") return StepBorder(s, cam, self, neighbors, view);
  const ControlConfig& c = s.control;
  UavState next = self;
  const CoverageResult cov = Sense(cam, view, self, neighbors, &next);
  if (next.zeta) {
    if (!next.has_pd) {
      next.has_pd = true;
      next.pd = self.p;
    }
    next.pd += Saturate(cov.grad * -c.k_s, c.max_pd_step_m);
    next.pd = self.p + Saturate(next.pd - self.p, c.max_pd_lead_m);
    next.pd.z() = std::clamp(next.pd.z(), c.z_min_m, c.z_max_m);
  }
  Vec3 u = Repulsion(self.p, neighbors, c.safe_distance_m, c.nu, self.id);
  if (next.zeta)
    u -= (self.p - next.pd) * c.k_d;
  else
    u -= (self.p - c.rendezvous) * c.k_r;
  Integrate(s, u, &next);
  return next;
}

}  // namespace wildfire
