// One UAV agent process: the AgentLoop (lockstep) or the FreeRunningAgent
// (--realtime) over DDS. It hears the fire only through the tiles of the frame
// it is given (and reads them only under its FOV), and its team only through
// its radio: in lockstep what the fire server's medium delivered to it, free
// running the peers' own states, filtered by range and the seeded loss.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>

#include "config/flags.h"
#include "dds_node.h"
#include "discovery_watchdog.h"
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
  std::string interest = "range";
  double net_delay_ms = 0;  // the network lab's delay, applied to peer states on arrival  //
                            // free-running: range (the writer filters by comm range) or none
  bool quiet = false;

  void AddTo(FlagSet* flags);
};

class UavAgentApp {
 public:
  UavAgentApp(const Scenario& s, const AgentOptions& o);
  ExitCode Run();
  // Safe from another thread (the signal thread), also while reconnecting.
  void Stop();

 private:
  ExitCode RunLockstep();
  ExitCode RunFree();
  // The DDS side and the protocol objects on it, made anew.
  void Connect();
  // While joining, secured: a participant whose discovery is stuck is replaced
  // (DiscoveryWatchdog).
  void MaybeReconnect(bool joining);
  void Log(const std::string& line) const;

  Scenario s_;
  AgentOptions o_;
  std::mutex connection_mutex_;  // guards link_ against Stop() while it is replaced
  std::atomic<bool> stop_requested_{false};
  std::unique_ptr<DdsNode> node_;
  std::unique_ptr<AgentLink> link_;
  std::unique_ptr<ViewAssembler> view_;
  std::unique_ptr<AgentLoop> lockstep_;
  std::unique_ptr<FreeRunningAgent> free_;
  DiscoveryWatchdog watchdog_;
};

}  // namespace wildfire
