// Turns one step of the world (the published fire view and the alive UAVs'
// states) into the run directory's rows. Shared by wildfire_sim and the ground
// station, so both write the same numbers from the same inputs.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "config/mode.h"
#include "config/scenario.h"
#include "io/run_writer.h"
#include "metrics/battery_book.h"
#include "metrics/fire_watch.h"
#include "metrics/run_summary.h"
#include "metrics/team_metrics.h"
#include "protocol/row_sink.h"

namespace wildfire {

class RunRecorder : public RowSink {
 public:
  // Free running: the metrics rows carry the mode's columns.
  RunRecorder(const std::string& dir, const Scenario& s, Mode mode = Mode::kLockstep);

  // Records step k: metrics (every output.metrics_every steps and the last),
  // UAV rows, and a fire snapshot every output.fire_every steps.
  void Record(int step, const FireView& view, const std::vector<UavState>& alive,
              const FreeRunningColumns* extra) override;
  void WriteLinks(const std::vector<LinkRow>& rows) override { writer_.WriteLinks(rows); }
  void WriteHeard(int step, const std::vector<HeardRow>& rows) override;
  void Event(int step, const std::string& kind, int uav_id, const std::string& detail) override;
  void Lost(int step, int uav_id, const std::string& detail) override;
  void Rejoined(int step, int uav_id, const std::string& detail) override;
  // Writes summary.json: the run's figures, and the program's `extra` fields merged in.
  void Finish(const nlohmann::ordered_json& extra);

  const RunSummary& summary() const { return summary_; }
  // The metrics of the last recorded step.
  const TeamMetrics& last() const { return last_; }
  const std::string& dir() const { return writer_.dir(); }

 private:
  Scenario s_;
  Camera cam_;
  GridSpec grid_;
  FireWatch watch_;
  RunWriter writer_;
  RunSummary summary_;
  std::unique_ptr<BatteryBook> battery_;  // battery.enabled only
  FireStats stats_;
  TeamMetrics last_;
  int stats_revision_ = -2, stats_epoch_ = -1;
};

}  // namespace wildfire
