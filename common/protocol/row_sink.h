// Where a station's rows and events go: the run directory (RunRecorder), or
// a test's record of them. The protocol writes through this alone.
#pragma once

#include <string>
#include <vector>

#include "model/fire_view.h"
#include "types/run_rows.h"
#include "types/uav_state.h"

namespace wildfire {

class RowSink {
 public:
  virtual ~RowSink() = default;
  // Step k's rows from the published fire view and the alive UAVs' states;
  // `extra`: the free-running mode's columns (null in lockstep).
  virtual void Record(int step, const FireView& view, const std::vector<UavState>& alive,
                      const FreeRunningColumns* extra) = 0;
  virtual void WriteLinks(const std::vector<LinkRow>& rows) = 0;
  // Free running: the links that delivered at step k (written at the metrics rows' steps).
  virtual void WriteHeard(int step, const std::vector<HeardRow>& rows) = 0;
  virtual void Event(int step, const std::string& kind, int uav_id, const std::string& detail) = 0;
  virtual void Lost(int step, int uav_id, const std::string& detail) = 0;
  virtual void Rejoined(int step, int uav_id, const std::string& detail) = 0;
};

}  // namespace wildfire
