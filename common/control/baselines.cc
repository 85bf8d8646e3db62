// The baseline controllers a reviewer asks for beside the paper's (control.kind):
//
// lawnmower  a fixed boustrophedon sweep, blind to the fire: UAV i of N sweeps the i-th of N
//            strips of the box in lanes one footprint (2 z tan theta1) wide, and its target
//            runs along that path and back at speed_mps, on a timetable of the step alone;
//            u = (target - p) + repulsion (eq. 22).
// border     a greedy border follower by potential fields, without the coverage gradient:
//            u = k_b (q* - p) in x, y toward the nearest border cell q* its camera sees,
//            (z_m - z) in z, + repulsion (eq. 22); seeing no border, -k_r (p - p_r).
// Both sense as the paper's controller does (Sense: zeta, local cost and gradient recorded), fly
// by the same dynamics (Integrate) and use only their own state, their FOV and their
// neighbours' poses: every mode runs them with the same messages.
#include <algorithm>
#include <cmath>

#include "control/controller.h"

namespace wildfire {
namespace {

// Where the sweep of one UAV's strip is at path length `at` (0 <= at <= its length).
Vec3 AlongPath(double x0, double lane_dx, int lanes, double y0, double height, double at,
               double z) {
  const double leg = height + lane_dx;  // up (or down) a lane, then across to the next
  const int lane = std::min(lanes - 1, static_cast<int>(at / leg));
  const double in = at - lane * leg;
  const double x = x0 + (lane + 0.5) * lane_dx;
  const bool up = lane % 2 == 0;
  if (in <= height || lane == lanes - 1) {
    const double d = std::min(in, height);
    return {x, up ? y0 + d : y0 + height - d, z};
  }
  return {x + (in - height), up ? y0 + height : y0, z};  // across, at the lane's end
}

}  // namespace

Vec3 LawnmowerTarget(const Scenario& s, const Camera& cam, int id, int step) {
  const auto& m = s.control.lawnmower;
  const double x1 = m.x1_m > 0 ? m.x1_m : s.field.size_x_m;
  const double y1 = m.y1_m > 0 ? m.y1_m : s.field.size_y_m;
  const int n = std::max(1, s.team.uavs);
  const double strip = (x1 - m.x0_m) / n;
  const double footprint = 2 * m.z_m * cam.tan1;
  const int lanes = std::max(1, static_cast<int>(std::ceil(strip / footprint - 1e-9)));
  const double lane_dx = strip / lanes;
  const double height = y1 - m.y0_m;
  const double length = lanes * height + (lanes - 1) * lane_dx;
  const double travelled = m.speed_mps * step * s.dt_s;
  double at = std::fmod(travelled, 2 * length);
  if (at > length) at = 2 * length - at;  // and back
  return AlongPath(m.x0_m + id * strip, lane_dx, lanes, m.y0_m, height, at, m.z_m);
}

bool NearestBorder(const Camera& cam, const FireView& view, const Vec3& p, Vec3* cell_centre) {
  const GridSpec& g = view.grid();
  const Fov f = FovOf(cam, p);
  // The cells whose centre lies in the FOV (edges belong to it), clipped to the grid.
  const int x0 = std::max(0, static_cast<int>(std::ceil(f.x0 / g.cell_m - 0.5)));
  const int x1 = std::min(g.nx - 1, static_cast<int>(std::floor(f.x1 / g.cell_m - 0.5)));
  const int y0 = std::max(0, static_cast<int>(std::ceil(f.y0 / g.cell_m - 0.5)));
  const int y1 = std::min(g.ny - 1, static_cast<int>(std::floor(f.y1 / g.cell_m - 0.5)));
  double best = INFINITY;
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      const double intensity = view.Intensity(ix, iy);
      if (intensity < cam.i_min || intensity >= cam.i_max) continue;
      const Vec3 c((ix + 0.5) * g.cell_m, (iy + 0.5) * g.cell_m, p.z());
      const double d = (c - p).squaredNorm();
      if (d < best) {  // strictly nearer: the first in row order wins a tie
        best = d;
        *cell_centre = c;
      }
    }
  return best < INFINITY;
}

UavState StepLawnmower(const Scenario& s, const Camera& cam, const UavState& self,
                       const std::vector<NeighborPose>& neighbors, const FireView& view) {
  const ControlConfig& c = s.control;
  UavState next = self;
  Sense(cam, view, self, neighbors, &next);
  const Vec3 target = LawnmowerTarget(s, cam, self.id, next.step);
  const Vec3 u = (target - self.p) + Repulsion(self.p, neighbors, c.safe_distance_m, c.nu, self.id);
  Integrate(s, u, &next);
  return next;
}

UavState StepBorder(const Scenario& s, const Camera& cam, const UavState& self,
                    const std::vector<NeighborPose>& neighbors, const FireView& view) {
  const ControlConfig& c = s.control;
  UavState next = self;
  Sense(cam, view, self, neighbors, &next);
  Vec3 u = Repulsion(self.p, neighbors, c.safe_distance_m, c.nu, self.id);
  Vec3 q;
  if (self.airborne && NearestBorder(cam, view, self.p, &q)) {
    u.x() += c.border.k_b * (q.x() - self.p.x());
    u.y() += c.border.k_b * (q.y() - self.p.y());
    u.z() += c.border.z_m - self.p.z();
  } else {
    const Vec3 goal(c.rendezvous.x(), c.rendezvous.y(), c.border.z_m);
    u -= (self.p - goal) * c.k_r;
  }
  Integrate(s, u, &next);
  return next;
}

}  // namespace wildfire
