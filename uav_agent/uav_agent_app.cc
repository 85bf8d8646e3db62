#include "uav_agent_app.h"

#include <cstdio>
#include <memory>

#include "protocol/free_running/agent.h"
#include "protocol/lockstep/agent.h"

namespace wildfire {

void AgentOptions::AddTo(FlagSet* f) {
  scenario.AddTo(f);
  dds.AddTo(f);
  mode.AddTo(f);
  timing.AddTo(f);
  f->Int("id", &id, 0, 999, "I", "this agent's UAV id in [0, team.uavs) (required)");
  f->Choice(
      "interest", &interest, {"range", "none"},
      "free-running mode: which peer states are sent to this agent: range (only those within "
      "comm.range_m plus a margin, filtered by the sender; the default) or none (every state)");
  f->String("peer-multicast", &dds.peer_multicast, "GROUP",
            "free-running mode over UDP on one host: this agent's peer-state reader also listens "
            "on the multicast group GROUP (239.255.0.0/16), so a peer sends each state once, to "
            "the group, not once per reader; the range filter is then applied by the reader "
            "(Fast DDS does not filter for a multicast reader)");
  f->Double("net-delay-ms", &net_delay_ms, 0, 10000, "MS",
            "free-running mode: hear each peer state this much later than it arrives (a fallback "
            "for a host whose lab cannot hold packets; run_swarm.sh --netns delays the packets "
            "themselves and does not pass it)");
  f->Bool("quiet", &quiet, "print only failures");
}

namespace {

SessionOptions SessionOptionsOf(const Scenario& s, const AgentOptions& o) {
  SessionOptions so = SessionOptions::Of("uav_agent " + std::to_string(o.id), Role::kAgent, o.dds,
                                         o.timing.Resolve(), s.team.uavs);
  so.uav_id = o.id;
  so.quiet = o.quiet;
  so.watchdog = true;
  return so;
}

Session<AgentRole, AgentLink>::Parts Build(DdsNode& node, const Scenario& s,
                                           const AgentOptions& o) {
  Session<AgentRole, AgentLink>::Parts p;
  p.link = std::make_unique<AgentLink>(node, s, o.id, o.mode.kind, o.interest == "range");
  p.link->SetNetworkDelay(o.net_delay_ms / 1000.0);
  p.view = std::make_unique<ViewAssembler>(GridSpec::FromConfig(s.field));
  if (o.mode.free_running())
    p.role = std::make_unique<FreeRunningAgent>(s, o.id, o.mode.speed, o.timing.Resolve(),
                                                p.view.get(), p.link.get());
  else
    p.role = std::make_unique<LockstepAgent>(s, o.id, p.link->self_writer(), o.timing.Resolve(),
                                             p.view.get(), p.link.get());
  p.link->Attach(p.role.get(), p.view.get());
  return p;
}

}  // namespace

UavAgentApp::UavAgentApp(const Scenario& s, const AgentOptions& o)
    : s_(s),
      o_(o),
      session_(s, SessionOptionsOf(s, o), [s, o](DdsNode& node) { return Build(node, s, o); }) {}

ExitCode UavAgentApp::Run() {
  const RunState state = session_.Run();
  AgentRole& agent = session_.role();
  AgentLink& link = session_.link();
  if (o_.mode.free_running())
    session_.Log(agent.Report() + "; range filter moved " + std::to_string(link.filter_moves()) +
                 " times; " + std::to_string(link.write_failures()) + " failed writes");
  if (link.drops().count)
    session_.Log("dropped " + std::to_string(link.drops().count) +
                 " bad samples (last: " + link.drops().last + ")");
  switch (state) {
    case RunState::kDone:
      // The station has the last state before the participant goes.
      if (!o_.mode.free_running()) link.Flush(o_.timing.Resolve().flush_s);
      return ExitCode::kOk;
    case RunState::kRefused:
      std::fprintf(stderr, "uav_agent %d: %s\n", o_.id, agent.Why().c_str());
      return ExitCode::kRefused;
    case RunState::kClockLost:
      std::fprintf(stderr, "uav_agent %d: %s\n", o_.id, agent.Why().c_str());
      return ExitCode::kClockLost;
    default:
      return ExitCode::kInterrupted;
  }
}

}  // namespace wildfire
