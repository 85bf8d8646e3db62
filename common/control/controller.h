// One UAV's control step (paper section IV, eqs. 16-24).
//
// Upper level (eq. 19): p_d(k+1) = p_d(k) - k_s dO/dp_i, p_d starting at the
//   UAV's position when it first sees fire. The per-step change of p_d is
//   saturated at max_pd_step_m and p_d is kept within max_pd_lead_m of p_i
//   (a leash the paper leaves implicit: the lower level must be able to follow).
// Lower level (eqs. 20-24):
//   u_i = sum_{j: |p_j - p_i| < d} nu (1/|p_j - p_i| - 1/d) / |p_j - p_i|^3 (p_i - p_j)
//         - (1 - zeta_i) k_r (p_i - p_r) - zeta_i k_d (p_i - p_d),
//   zeta_i = 1 while Q(t) cap B_i is non-empty.
// Dynamics (eq. 16, saturated): p(k+1) = p(k) + dt u, |u| <= max_speed_mps,
//   z kept in [z_min_m, z_max_m] once airborne (z >= z_min_m reached), x, y in the field.
//   The camera works once airborne (below z_min the objective is undefined at z = b).
#pragma once

#include <vector>

#include "config/scenario.h"
#include "model/coverage.h"
#include "model/fire_view.h"
#include "types/uav_state.h"

namespace wildfire {

// The repulsive velocity from neighbours closer than d (eq. 22).
Vec3 Repulsion(const Vec3& p, const std::vector<NeighborPose>& neighbors, double d, double nu,
               int self_id);

// Saturates u to max_speed and integrates one step; applies altitude and field limits.
void Integrate(const Scenario& s, const Vec3& u, UavState* state);

// What a UAV's camera and radio tell it at step k, into its state of k + 1: the step, the
// neighbour count, zeta, the sensing neighbours, its local cost and the gradient (eq. 18; zero
// on the ground). Every controller records them alike.
CoverageResult Sense(const Camera& cam, const FireView& view, const UavState& self,
                     const std::vector<NeighborPose>& neighbors, UavState* next);

// The whole step k -> k+1 of one UAV: its inputs are its own state at k, the
// neighbour poses that passed the link model for step k, and the published
// fire view at step k (read only under its FOV). Returns its state at k+1. The controller is
// s.control.kind's: the paper's (above), or a baseline (common/control/baselines.h); with
// battery.enabled, it flies only while the battery allows (common/control/battery.h).
UavState StepUav(const Scenario& s, const Camera& cam, const UavState& self,
                 const std::vector<NeighborPose>& neighbors, const FireView& view);
// The controller's step alone (no battery).
UavState StepController(const Scenario& s, const Camera& cam, const UavState& self,
                        const std::vector<NeighborPose>& neighbors, const FireView& view);

// The baselines, with StepUav's inputs and output.
UavState StepLawnmower(const Scenario& s, const Camera& cam, const UavState& self,
                       const std::vector<NeighborPose>& neighbors, const FireView& view);
UavState StepBorder(const Scenario& s, const Camera& cam, const UavState& self,
                    const std::vector<NeighborPose>& neighbors, const FireView& view);
// The lawnmower's target of UAV `id` (of s.team.uavs) at step `step`: a point of its strip's
// path on the timetable (ping-pong along the path at speed_mps).
Vec3 LawnmowerTarget(const Scenario& s, const Camera& cam, int id, int step);
// The centre of the border cell (I_min <= I < I_max) nearest to p among the cells whose centre
// the FOV at p covers; false when it covers none.
bool NearestBorder(const Camera& cam, const FireView& view, const Vec3& p, Vec3* cell_centre);

}  // namespace wildfire
