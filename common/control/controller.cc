#include "control/controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "util/rng.h"

namespace wildfire {
namespace {

Vec3 Add(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Vec3 Sub(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 Scale(const Vec3& a, double k) { return {a.x * k, a.y * k, a.z * k}; }
double Norm(const Vec3& a) { return std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z); }
Vec3 Saturate(const Vec3& a, double max_norm) {
  const double n = Norm(a);
  return n > max_norm ? Scale(a, max_norm / n) : a;
}

}  // namespace

std::vector<UavState> InitialTeam(const Scenario& s) {
  Rng rng(s.seed, Stream::kTeamStart);
  std::vector<UavState> team;
  const double min2 = s.team.start_min_spacing_m * s.team.start_min_spacing_m;
  long attempts = 0;
  while (static_cast<int>(team.size()) < s.team.uavs) {
    if (++attempts > 10000000)
      throw std::runtime_error("cannot place " + std::to_string(s.team.uavs) + " UAVs " +
                               std::to_string(s.team.start_min_spacing_m) + " m apart in team.start_radius_m");
    const double r = s.team.start_radius_m * std::sqrt(rng.Uniform());
    const double a = 2.0 * M_PI * rng.Uniform();
    Vec3 p{s.team.start_x_m + r * std::cos(a), s.team.start_y_m + r * std::sin(a), 0.0};
    p.x = std::clamp(p.x, 0.0, s.field.size_x_m);
    p.y = std::clamp(p.y, 0.0, s.field.size_y_m);
    bool ok = true;
    for (const auto& u : team) {
      const double dx = u.p.x - p.x, dy = u.p.y - p.y;
      if (dx * dx + dy * dy < min2) ok = false;
    }
    if (!ok) continue;  // validation leaves room, so this ends quickly
    UavState u;
    u.id = static_cast<int>(team.size());
    u.p = p;
    team.push_back(u);
  }
  return team;
}

Vec3 Repulsion(const Vec3& p, const std::vector<NeighborPose>& neighbors, double d, double nu,
               int self_id) {
  Vec3 u;
  for (const auto& n : neighbors) {
    Vec3 diff = Sub(p, n.p);
    double dist = Norm(diff);
    if (dist >= d) continue;
    if (dist < 1e-6) {  // coincident: push apart along x, lower id to -x
      diff = {self_id < n.id ? -1.0 : 1.0, 0.0, 0.0};
      dist = 1e-6;
      diff = Scale(diff, dist);
    }
    const double k = nu * (1.0 / dist - 1.0 / d) / (dist * dist * dist);
    u = Add(u, Scale(diff, k));
  }
  return u;
}

void Integrate(const Scenario& s, const Vec3& u_raw, UavState* st) {
  const Vec3 u = Saturate(u_raw, s.control.max_speed_mps);
  Vec3 p = Add(st->p, Scale(u, s.dt_s));
  if (p.z >= s.control.z_min_m) st->airborne = true;
  if (st->airborne)
    p.z = std::clamp(p.z, s.control.z_min_m, s.control.z_max_m);
  else
    p.z = std::clamp(p.z, 0.0, s.control.z_max_m);
  p.x = std::clamp(p.x, 0.0, s.field.size_x_m);
  p.y = std::clamp(p.y, 0.0, s.field.size_y_m);
  st->v = Scale(Sub(p, st->p), 1.0 / s.dt_s);
  st->p = p;
}

UavState StepUav(const Scenario& s, const Camera& cam, const UavState& self,
                 const std::vector<NeighborPose>& neighbors, const FireView& view) {
  const ControlConfig& c = s.control;
  UavState next = self;
  next.step = self.step + 1;
  next.neighbors = static_cast<int>(neighbors.size());
  CoverageResult cov;
  if (self.airborne) {
    std::vector<Vec3> poses;
    poses.reserve(neighbors.size());
    for (const auto& n : neighbors) poses.push_back(n.p);
    cov = EvaluateCoverage(cam, view, self.p, poses);
  }
  next.zeta = cov.sees_fire ? 1 : 0;
  next.sensing_neighbors = cov.sensing_neighbors;
  next.local_cost = cov.local_cost;
  next.grad = cov.grad;
  if (next.zeta) {
    if (!next.has_pd) {
      next.has_pd = true;
      next.pd = self.p;
    }
    next.pd = Add(next.pd, Saturate(Scale(cov.grad, -c.k_s), c.max_pd_step_m));
    next.pd = Add(self.p, Saturate(Sub(next.pd, self.p), c.max_pd_lead_m));
    next.pd.z = std::clamp(next.pd.z, c.z_min_m, c.z_max_m);
  }
  Vec3 u = Repulsion(self.p, neighbors, c.safe_distance_m, c.nu, self.id);
  if (next.zeta)
    u = Sub(u, Scale(Sub(self.p, next.pd), c.k_d));
  else
    u = Sub(u, Scale(Sub(self.p, c.rendezvous), c.k_r));
  Integrate(s, u, &next);
  return next;
}

}  // namespace wildfire
