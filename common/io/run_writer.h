// The run directory (README.md, "Run directory"):
//   config.yaml      the resolved scenario
//   metrics.csv      step,t_s,cost,cost_uncovered,fire_cells,border_cells,fire_covered_frac,
//                    border_covered_frac,phi_covered_frac,min_sep_m,pairs_below_d,agents_alive,
//                    comm_components,mean_alt_m,msgs_delivered,msgs_dropped
//   uavs.csv         step,uav_id,x_m,y_m,z_m,zeta,pd_x_m,pd_y_m,pd_z_m,neighbors,
//                    sensing_neighbors,vx_mps,vy_mps,vz_mps,local_cost
//   fire/<step>.npy  float32 intensity (row = y) of the view the step's metrics used
//   events.csv       step,kind,uav_id,detail
//   summary.json     the run's headline figures
//   battery.csv      step,uav_id,phase,energy_wh (battery.enabled only)
// The free-running mode adds four metrics columns (FreeRunningColumns) and
//   links.csv        receiver,sender,sent_in_range,heard,delivery_ratio,mean_age_s
//   heard.csv        step,receiver,sender,age_s
// Every row is flushed when written: a killed run keeps each completed step.
#pragma once

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/mode.h"
#include "config/scenario.h"
#include "metrics/run_summary.h"
#include "metrics/team_metrics.h"
#include "model/fire_view.h"
#include "types/run_rows.h"
#include "types/uav_state.h"

namespace wildfire {

// One output file, written through stdio: every write and flush is checked,
// and a failure (a full disk, a quota) throws at once, naming the file and the
// system's reason. Closed when it goes, also when a later file fails to open.
class OutFile {
 public:
  // Creates (truncates) `path` and writes `header` and a newline.
  OutFile(const std::string& path, const std::string& header);
  ~OutFile();
  OutFile(const OutFile&) = delete;
  OutFile& operator=(const OutFile&) = delete;
  void Write(const char* data, size_t n);
  void Write(const std::string& s) { Write(s.data(), s.size()); }
  void Flush();
  // Flushes and closes; throws if that fails (the last rows did not reach the disk).
  void Close();
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void Fail(int err) const;
  std::string path_;
  FILE* f_ = nullptr;
};

class RunWriter {
 public:
  // Creates `dir` (and fire/), writes config.yaml and the CSV headers;
  // Free running adds the mode's metrics columns and heard.csv.
  RunWriter(const std::string& dir, const Scenario& s, Mode mode = Mode::kLockstep);
  ~RunWriter();
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;

  void WriteMetrics(int step, double t_s, const TeamMetrics& m,
                    const FreeRunningColumns* extra = nullptr);
  void WriteLinks(const std::vector<LinkRow>& rows);
  // Free running: the links that delivered at `step` (heard.csv).
  void WriteHeard(int step, const std::vector<HeardRow>& rows);
  void WriteUavs(const std::vector<UavState>& uavs);
  void WriteFire(int step, const FireView& view);
  void Event(int step, const std::string& kind, int uav_id, const std::string& detail);
  // Writes summary.json (atomically: a reader never sees half a file).
  void WriteSummary(const nlohmann::ordered_json& summary);
  // Flushes every file (once per step); throws if a write failed.
  void Flush();
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  std::unique_ptr<OutFile> metrics_, uavs_, events_, heard_;  // heard_: free running
  std::unique_ptr<OutFile> battery_;                          // battery.enabled only
  std::vector<float> frame_;
  std::string line_;  // reused row buffer
};

// "step,t_s,..." header lines, exposed for tests and the README.
extern const char* const kMetricsHeader;
extern const char* const kFreeRunningColumns;  // ",heard_components,..."
extern const char* const kUavsHeader;
extern const char* const kBatteryHeader;

// The summary's JSON object (without the program's extras).
nlohmann::ordered_json SummaryJson(const RunSummary& sum, const Scenario& s);

}  // namespace wildfire
