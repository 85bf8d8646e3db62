// One UAV agent process: the LockstepAgent (lockstep) or the FreeRunningAgent
// (--realtime) in a Session over DDS. It hears the fire only through the tiles
// of the frame it is given (and reads them only under its FOV), and its team
// only through its radio: in lockstep what the fire server's medium delivered
// to it, free running the peers' own states, filtered by range and the seeded loss.
#pragma once

#include <string>

#include "config/flags.h"
#include "config/mode_flags.h"
#include "dds/dds_node.h"
#include "dds/links.h"
#include "dds/session.h"
#include "protocol/timing_flags.h"
#include "util/exit_code.h"

namespace wildfire {

struct AgentOptions {
  ScenarioFlags scenario;
  DdsOptions dds;
  ModeFlags mode;
  TimingFlags timing;
  int id = -1;
  std::string interest = "range";  // free-running: range (the writer filters by comm range) or none
  double net_delay_ms = 0;         // the network lab's delay, applied to peer states on arrival
  bool quiet = false;
  void AddTo(FlagSet* flags);
};

class UavAgentApp {
 public:
  UavAgentApp(const Scenario& s, const AgentOptions& o);
  ExitCode Run();
  // Safe from another thread (the signal thread), also while reconnecting.
  void Stop() { session_.Stop(); }

 private:
  Scenario s_;
  AgentOptions o_;
  Session<AgentRole, AgentLink> session_;
};

}  // namespace wildfire
