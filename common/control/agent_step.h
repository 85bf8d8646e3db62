// One agent's step as both the in-process world and a uav_agent process run it:
// the link model filters what the agent heard, then the controller steps.
#pragma once

#include <vector>

#include "comm/link_model.h"
#include "control/controller.h"

namespace wildfire {

// `heard` are the team's states of step k - delay (empty before the delay has
// passed), `self_then` the agent's own position at that step.
inline UavState AgentStep(const Scenario& s, const Camera& cam, const LinkModel& link,
                          const UavState& self, const Vec3& self_then,
                          const std::vector<UavState>& heard, const FireView& view) {
  int delivered = 0, dropped = 0;
  const std::vector<NeighborPose> nbrs = link.Receive(self.id, self_then, heard, &delivered, &dropped);
  UavState next = StepUav(s, cam, self, nbrs, view);
  next.msgs_delivered = delivered;
  next.msgs_dropped = dropped;
  return next;
}

}  // namespace wildfire
