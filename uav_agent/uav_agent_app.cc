#include "uav_agent_app.h"

#include <cstdio>

#include "process_main.h"

namespace wildfire {

void AgentOptions::AddTo(FlagSet* f) {
  scenario.AddTo(f);
  dds.AddTo(f);
  mode.AddTo(f);
  f->Int("id", &id, 0, 999, "I", "this agent's UAV id in [0, team.uavs) (required)");
  f->Choice(
      "interest", &interest, {"range", "none"},
      "free-running mode: which peer states are sent to this agent: range (only those within "
      "comm.range_m plus a margin, filtered by the sender; the default) or none (every state)");
  f->Bool("quiet", &quiet, "print only failures");
}

UavAgentApp::UavAgentApp(const Scenario& s, const AgentOptions& o)
    : s_(s),
      o_(o),
      node_(o.dds, Role::kAgent, "uav_agent_" + std::to_string(o.id), s, o.id),
      link_(node_, s, o.id, o.mode.realtime, o.interest == "range"),
      view_(GridSpec::FromConfig(s.field)) {
  if (o.mode.realtime)
    free_ = std::make_unique<FreeRunningAgent>(s, o.id, o.mode.speed, ProtocolTimeouts{}, &view_,
                                               &link_);
  else
    lockstep_ = std::make_unique<AgentLoop>(s, o.id, link_.self_writer(), ProtocolTimeouts{},
                                            &view_, &link_);
}

void UavAgentApp::Log(const std::string& line) const {
  if (!o_.quiet) std::fprintf(stderr, "uav_agent %d: %s\n", o_.id, line.c_str());
}

ExitCode UavAgentApp::Run() {
  const ExitCode rc = lockstep_ ? RunLockstep() : RunFree();
  if (link_.drops().count)
    Log("dropped " + std::to_string(link_.drops().count) +
        " bad samples (last: " + link_.drops().last + ")");
  return rc;
}

ExitCode UavAgentApp::RunLockstep() {
  AgentLoop& agent = *lockstep_;
  while (!link_.wait().stopped()) {
    const double now = NowSeconds();
    link_.Drain(&agent, &view_, now);
    const double wake = agent.Poll(now);
    for (const auto& line : agent.TakeLog()) Log(line);
    if (agent.status() != AgentLoop::Status::kJoining &&
        agent.status() != AgentLoop::Status::kFlying)
      break;
    link_.wait().Wait(std::min(wake - NowSeconds(), 1.0));
  }
  switch (agent.status()) {
    case AgentLoop::Status::kDone:
      link_.Flush(5.0);  // the station has the last state before the participant goes
      return ExitCode::kOk;
    case AgentLoop::Status::kRefused:
      std::fprintf(stderr, "uav_agent %d: %s\n", o_.id, agent.Why().c_str());
      return ExitCode::kRefused;
    case AgentLoop::Status::kClockLost:
      std::fprintf(stderr, "uav_agent %d: %s\n", o_.id, agent.Why().c_str());
      return ExitCode::kClockLost;
    default:
      return ExitCode::kInterrupted;
  }
}

ExitCode UavAgentApp::RunFree() {
  FreeRunningAgent& agent = *free_;
  while (!link_.wait().stopped()) {
    const double now = NowSeconds();
    link_.Drain(&agent, &view_, now);
    const double wake = agent.Poll(now);
    if (agent.status() != FreeRunningAgent::Status::kJoining &&
        agent.status() != FreeRunningAgent::Status::kFlying)
      break;
    link_.wait().Wait(std::min(wake - NowSeconds(), 1.0));
  }
  Log(std::to_string(agent.steps()) + " steps, " + std::to_string(agent.overruns()) +
      " overruns; heard " + std::to_string(agent.heard()) + " of " +
      std::to_string(agent.received()) + " peer states received (" +
      std::to_string(agent.steps() ? static_cast<double>(agent.received()) / agent.steps() : 0.0) +
      " a step); range filter moved " + std::to_string(link_.filter_moves()) + " times; " +
      std::to_string(link_.write_failures()) + " failed writes");
  switch (agent.status()) {
    case FreeRunningAgent::Status::kDone:
      return ExitCode::kOk;
    case FreeRunningAgent::Status::kClockLost:
      std::fprintf(stderr, "uav_agent %d: heard no fire server for a while\n", o_.id);
      return ExitCode::kClockLost;
    default:
      return ExitCode::kInterrupted;
  }
}

}  // namespace wildfire
