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
  f->Double("net-delay-ms", &net_delay_ms, 0, 10000, "MS",
            "free-running mode, network lab: hear each peer state this much later than it "
            "arrives (run_swarm.sh --netns passes network.delay_ms)");
  f->Bool("quiet", &quiet, "print only failures");
}

UavAgentApp::UavAgentApp(const Scenario& s, const AgentOptions& o)
    : s_(s), o_(o), watchdog_(o.dds.secure, s.team.uavs) {
  Connect();
}

void UavAgentApp::Connect() {
  std::lock_guard<std::mutex> lock(connection_mutex_);
  lockstep_.reset();
  free_.reset();
  link_.reset();  // before the node it refers to
  node_.reset();
  node_ = std::make_unique<DdsNode>(o_.dds, Role::kAgent, "uav_agent_" + std::to_string(o_.id), s_,
                                    o_.id);
  link_ = std::make_unique<AgentLink>(*node_, s_, o_.id, o_.mode.realtime, o_.interest == "range");
  link_->SetNetworkDelay(o_.net_delay_ms / 1000.0);
  view_ = std::make_unique<ViewAssembler>(GridSpec::FromConfig(s_.field));
  if (o_.mode.realtime)
    free_ = std::make_unique<FreeRunningAgent>(s_, o_.id, o_.mode.speed, ProtocolTimeouts{},
                                               view_.get(), link_.get());
  else
    lockstep_ = std::make_unique<AgentLoop>(s_, o_.id, link_->self_writer(), ProtocolTimeouts{},
                                            view_.get(), link_.get());
  if (stop_requested_) link_->wait().Stop();
  watchdog_.Connected(NowSeconds());
}

void UavAgentApp::Stop() {
  stop_requested_ = true;
  std::lock_guard<std::mutex> lock(connection_mutex_);
  if (link_) link_->wait().Stop();
}

void UavAgentApp::MaybeReconnect(bool joining) {
  std::string missing;
  const double now = NowSeconds();
  if (!watchdog_.Stuck(
          now, joining, [&](std::string* m) { return link_->Discovered(m); }, &missing))
    return;
  std::fprintf(stderr,
               "uav_agent %d: secured discovery incomplete after %.0f s (%s); a new participant "
               "(%d of at most %d)\n",
               o_.id, watchdog_.age_s(now), missing.c_str(), watchdog_.participants() + 1,
               DiscoveryWatchdog::kMaxParticipants);
  Connect();
}

void UavAgentApp::Log(const std::string& line) const {
  if (!o_.quiet) std::fprintf(stderr, "uav_agent %d: %s\n", o_.id, line.c_str());
}

ExitCode UavAgentApp::Run() {
  const ExitCode rc = lockstep_ ? RunLockstep() : RunFree();
  if (link_->drops().count)
    Log("dropped " + std::to_string(link_->drops().count) +
        " bad samples (last: " + link_->drops().last + ")");
  return rc;
}

ExitCode UavAgentApp::RunLockstep() {
  while (!link_->wait().stopped()) {
    AgentLoop& agent = *lockstep_;
    const double now = NowSeconds();
    link_->Drain(&agent, view_.get(), now);
    const double wake = agent.Poll(now);
    for (const auto& line : agent.TakeLog()) Log(line);
    if (agent.status() != AgentLoop::Status::kJoining &&
        agent.status() != AgentLoop::Status::kFlying)
      break;
    MaybeReconnect(agent.status() == AgentLoop::Status::kJoining);
    link_->wait().Wait(std::min(wake - NowSeconds(), 1.0));
  }
  AgentLoop& agent = *lockstep_;
  switch (agent.status()) {
    case AgentLoop::Status::kDone:
      link_->Flush(5.0);  // the station has the last state before the participant goes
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
  while (!link_->wait().stopped()) {
    FreeRunningAgent& agent = *free_;
    const double now = NowSeconds();
    link_->Drain(&agent, view_.get(), now);
    const double wake = agent.Poll(now);
    if (agent.status() != FreeRunningAgent::Status::kJoining &&
        agent.status() != FreeRunningAgent::Status::kFlying)
      break;
    MaybeReconnect(agent.status() == FreeRunningAgent::Status::kJoining);
    link_->wait().Wait(std::min(wake - NowSeconds(), 1.0));
  }
  FreeRunningAgent& agent = *free_;
  Log(std::to_string(agent.steps()) + " steps, " + std::to_string(agent.overruns()) +
      " overruns; heard " + std::to_string(agent.heard()) + " of " +
      std::to_string(agent.received()) + " peer states received (" +
      std::to_string(agent.steps() ? static_cast<double>(agent.received()) / agent.steps() : 0.0) +
      " a step); range filter moved " + std::to_string(link_->filter_moves()) + " times; " +
      std::to_string(link_->write_failures()) + " failed writes");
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
