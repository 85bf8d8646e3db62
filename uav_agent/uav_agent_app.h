// One UAV agent process: the AgentLoop (lockstep) or the FreeRunningAgent
// (--realtime) over DDS. It hears the fire only through the tiles of the frame
// it is given (and reads them only under its FOV), and its team only through
// its radio: in lockstep what the fire server's medium delivered to it, free
// running the peers' own states, filtered by range and the seeded loss.
#pragma once

#include <memory>
#include <string>

#include "config/flags.h"
#include "dds_node.h"
#include "links.h"
#include "protocol/agent_loop.h"
#include "protocol/free_running.h"
#include "protocol/view_assembler.h"
#include "util/exit_code.h"

namespace wildfire {

struct AgentOptions {
  ScenarioFlags scenario;
  DdsOptions dds;
  ModeFlags mode;
  int id = -1;
  std::string interest = "range";  // free-running: range (the writer filters by comm range) or none
  bool quiet = false;

  void AddTo(FlagSet* flags);
};

class UavAgentApp {
 public:
  UavAgentApp(const Scenario& s, const AgentOptions& o);
  ExitCode Run();
  void Stop() { link_.wait().Stop(); }

 private:
  ExitCode RunLockstep();
  ExitCode RunFree();
  void Log(const std::string& line) const;

  Scenario s_;
  AgentOptions o_;
  DdsNode node_;
  AgentLink link_;
  ViewAssembler view_;
  std::unique_ptr<AgentLoop> lockstep_;
  std::unique_ptr<FreeRunningAgent> free_;
};

}  // namespace wildfire
