// Limited flight time (battery.*, off by default; docs/model.md, "Limited flight time").
//
// A UAV's phase and energy travel in its state (UavState::phase, energy_wh), so every mode
// steps them alike and a rejoining agent flies on from where the clock says it was:
//   flying     the controller (s.control.kind) flies it; it draws
//              P = hover_w + speed_w_per_mps2 |v_xy|^2 + climb_w_per_mps max(v_z, 0);
//              once energy_wh <= EnergyHomeWh(p) + reserve_wh it turns home;
//   returning  to its pad (its start position) at max_speed_mps, level until over the pad,
//              clear of the UAVs it gives way to by the repulsion of eq. 22, then straight
//              down; on the pad it lands (the controller's memory, p_d and the airborne flag,
//              is cleared: the next flight starts afresh). It gives way to every flying UAV
//              and to the returning ones with the right of way: nearer their pads
//              (horizontally) than it is to its own, the lower id on a tie. Pads are closer
//              than the safe distance, so two returning UAVs that gave way to each other
//              would hover apart until both ran dry;
//   charging   on the pad at charge_w until full;
//   ready      parked, full; it takes off when the UAVs it hears down or coming down
//              (returning, charging or ready, itself included) outnumber battery.spares and
//              fewer ready UAVs of lower id are heard than that excess: the lowest ids go
//              first, one per UAV down. A UAV flying home is heard once within range of the
//              pads, so its relief takes off before it lands.
// The controller hears every neighbour (its repulsion keeps a UAV taking off clear of the
// parked ones, as at the paper's start); a returning UAV gives way only to those in the air,
// and among the returning ones only to those with the right of way.
#pragma once

#include <algorithm>
#include <vector>

#include "config/scenario.h"
#include "types/uav_state.h"

namespace wildfire {

enum class Phase : int { kFlying = 0, kReturning = 1, kCharging = 2, kReady = 3 };
const char* PhaseName(int phase);

// The draw at velocity v [W].
double DrawW(const BatteryConfig& b, const Vec3& v);
// The energy to fly from p to `pad` at max_speed_mps, straight, with the draw of that speed [Wh].
double EnergyHomeWh(const Scenario& s, const Vec3& p, const Vec3& pad);
// The energy of the longest sortie the scenario needs: from the base (team start) up to the
// control band, to the farthest ignition and home [Wh]; the loader refuses a capacity below it
// plus the reserve.
double SortieWh(const Scenario& s);

// UAV id's pad: a square grid of team.start_min_spacing_m around (team.start_x_m,
// team.start_y_m), row-major from the low corner, on the ground. With the battery the team
// starts on its pads (InitialTeam): full, the spares parked ready.
Vec3 PadOf(const Scenario& s, int id);
// The largest distance between two pads [m]: the loader wants it within the radio's range,
// so that every UAV on a pad hears every other.
double PadSpanM(const Scenario& s);

// One step of a UAV with a battery. `fly` is the controller's step (flying only); `pad` is the
// UAV's start position.
template <class FlyFn>
UavState StepWithBattery(const Scenario& s, const UavState& self, const Vec3& pad,
                         const std::vector<NeighborPose>& neighbors, FlyFn fly);

// The parts StepWithBattery is made of (exposed for the tests).
// The neighbours a returning UAV at `p` (pad `pad`) gives way to: the flying ones, and the
// returning ones nearer their pads than it is to its own (the lower id on a tie), so that of
// any two returning UAVs exactly one gives way to the other.
std::vector<NeighborPose> GivesWayTo(const Scenario& s, int self_id, const Vec3& p, const Vec3& pad,
                                     const std::vector<NeighborPose>& neighbors);
void ReturnHome(const Scenario& s, const Vec3& pad, const std::vector<NeighborPose>& give_way_to,
                UavState* next);
bool ShouldLaunch(const Scenario& s, const UavState& self,
                  const std::vector<NeighborPose>& neighbors);
// Draws the step's energy and turns a flying UAV home when it must.
void DrawAndDecide(const Scenario& s, const Vec3& pad, UavState* next);

template <class FlyFn>
UavState StepWithBattery(const Scenario& s, const UavState& self, const Vec3& pad,
                         const std::vector<NeighborPose>& neighbors, FlyFn fly) {
  const BatteryConfig& b = s.battery;
  UavState next = self;
  switch (static_cast<Phase>(self.phase)) {
    case Phase::kFlying:
      next = fly(neighbors);
      DrawAndDecide(s, pad, &next);
      break;
    case Phase::kReturning:
      ReturnHome(s, pad, GivesWayTo(s, self.id, self.p, pad, neighbors), &next);
      next.neighbors = static_cast<int>(neighbors.size());
      break;
    case Phase::kCharging:
      next.step = self.step + 1;
      next.energy_wh = std::min(b.capacity_wh, self.energy_wh + b.charge_w * s.dt_s / 3600.0);
      if (next.energy_wh >= b.capacity_wh) next.phase = static_cast<int>(Phase::kReady);
      next.neighbors = static_cast<int>(neighbors.size());
      break;
    case Phase::kReady:
      next.step = self.step + 1;
      next.neighbors = static_cast<int>(neighbors.size());
      if (ShouldLaunch(s, self, neighbors)) next.phase = static_cast<int>(Phase::kFlying);
      break;
  }
  return next;
}

}  // namespace wildfire
