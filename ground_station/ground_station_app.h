// The ground station: hears every tick (the roster's states) and the fire
// view it names, and writes the same run directory as wildfire_sim through
// the same RunRecorder. Roster changes become events (joins, losses).
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <set>
#include <string>

#include "config/cli.h"
#include "dds_node.h"
#include "io/run_recorder.h"
#include "world_feed.h"

namespace wildfire {

class GroundStationApp {
 public:
  GroundStationApp(const Scenario& s, const CliOptions& o);
  int Run();
  // Safe from a signal handler.
  void Stop() {
    stop_ = true;
    if (WorldFeed* f = feed_ptr_.load()) f->wait().Stop();
  }

 private:
  void Finish(bool completed);

  Scenario s_;
  CliOptions o_;
  // (Re)creates the participant: on this loaded machine a new participant occasionally
  // never discovers the fire server; one that has heard no tick for 10 s is replaced.
  void Connect();
  std::unique_ptr<DdsNode> node_;
  std::unique_ptr<WorldFeed> feed_;
  std::atomic<WorldFeed*> feed_ptr_{nullptr};
  std::atomic<bool> stop_{false};
  RunRecorder rec_;
  std::set<int> roster_;
  std::set<int> lost_;
  int last_step_ = -1;
  uint64_t server_dropped_ = 0;
  double wall_s_ = 0;
  std::chrono::steady_clock::time_point view_wait_start_{};
  int view_wait_reports_ = 0;
};

}  // namespace wildfire
