// One UAV agent: hears the fire server's ticks, sees the fire only through the
// tiles of the revision a tick names (and reads them only under its FOV), hears
// its team only through the states the tick relays that pass the link model,
// runs the same AgentStep the in-process world runs and publishes its state.
#pragma once

#include <deque>
#include <string>
#include <vector>

#include "comm/link_model.h"
#include "config/cli.h"
#include "model/coverage.h"
#include "dds_node.h"
#include "world_feed.h"

namespace wildfire {

class UavAgentApp {
 public:
  UavAgentApp(const Scenario& s, const CliOptions& o);
  int Run();
  void Stop() { feed_.wait().Stop(); }

 private:
  void Publish(const UavState& u, int view_revision);
  void Log(const std::string& line) const;

  Scenario s_;
  CliOptions o_;
  Camera cam_;
  LinkModel link_;
  DdsNode node_;
  dds::DataWriter* state_writer_;
  WorldFeed feed_;
  UavState self_;
  bool joined_ = false;
  long view_waits_ = 0;
  // Team states of the last delay_steps + 1 ticks: (step, states).
  std::deque<std::pair<int, std::vector<UavState>>> heard_;
};

}  // namespace wildfire
