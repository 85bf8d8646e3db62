#include "sim/world.h"

#include "control/agent_step.h"

namespace wildfire {

World::World(const Scenario& s, std::vector<double> ros_grid, int threads)
    : s_(s),
      cam_(Camera::FromConfig(s.camera)),
      fire_(s, std::move(ros_grid)),
      view_(fire_.grid()),
      link_(s.seed, s.comm),
      uavs_(InitialTeam(s)),
      pool_(threads) {
  PublishFire(fire_, &view_);
  history_.push_back(uavs_);
}

void World::StepAgents() {
  const int k = step();
  const int delay = link_.delay_steps();
  // history_.front() holds the states of step k - delay once k >= delay.
  const bool heard = k - delay >= 0;
  const std::vector<UavState>& sent = history_.front();
  std::vector<UavState>& next = next_;
  next.resize(uavs_.size());
  static const std::vector<UavState> kNothing;
  const std::vector<UavState>& heard_now = heard ? sent : kNothing;
  pool_.Run(static_cast<int>(uavs_.size()), [&](int i) {
    next[i] = AgentStep(s_, cam_, link_, uavs_[i], sent[i].p, heard_now, view_);
  });
}

void World::StepFire() {
  fire_.Step();
  if (fire_.step() % s_.fire.publish_every == 0) PublishFire(fire_, &view_);
  uavs_.swap(next_);
  history_.push_back(uavs_);
  if (static_cast<int>(history_.size()) > link_.delay_steps() + 1) history_.pop_front();
}

}  // namespace wildfire
