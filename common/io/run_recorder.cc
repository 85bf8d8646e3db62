#include "io/run_recorder.h"

namespace wildfire {

RunRecorder::RunRecorder(const std::string& dir, const Scenario& s, Mode mode)
    : s_(s),
      cam_(Camera::FromConfig(s.camera)),
      grid_(GridSpec::FromConfig(s.field)),
      watch_(s, cam_, grid_),
      writer_(dir, s, mode) {
  if (s.battery.enabled) battery_ = std::make_unique<BatteryBook>(s);
}

void RunRecorder::WriteHeard(int step, const std::vector<HeardRow>& rows) {
  if (step % s_.output.metrics_every == 0 || step == s_.steps) writer_.WriteHeard(step, rows);
}

void RunRecorder::Record(int step, const FireView& view, const std::vector<UavState>& alive,
                         const FreeRunningColumns* extra) {
  std::vector<Vec3> poses;
  poses.reserve(alive.size());
  for (const auto& u : alive) poses.push_back(u.p);
  if (view.revision() != stats_revision_ || view.epoch() != stats_epoch_) {
    stats_.Rebuild(cam_, view);  // once per published revision
    stats_revision_ = view.revision();
    stats_epoch_ = view.epoch();
    watch_.OnFrame(step, view, poses);
    summary_.fire_cells_ever = watch_.fire_cells_ever();
    summary_.fire_cells_never_covered = watch_.never_covered();
    summary_.ignitions_seen_s = watch_.seen_s();
  }
  TeamMetrics m = ComputeTeamMetrics(s_, cam_, grid_, stats_, poses);
  for (const auto& u : alive) {
    m.msgs_delivered += u.msgs_delivered;
    m.msgs_dropped += u.msgs_dropped;
  }
  summary_.AddStep(step, m, alive);
  if (battery_) battery_->AddStep(step, m, alive);
  if (step % s_.output.metrics_every == 0 || step == s_.steps)
    writer_.WriteMetrics(step, step * s_.dt_s, m, extra);
  writer_.WriteUavs(alive);
  if (s_.output.fire_every > 0 && (step % s_.output.fire_every == 0 || step == s_.steps))
    writer_.WriteFire(step, view);
  writer_.Flush();
  last_ = m;
}

void RunRecorder::Event(int step, const std::string& kind, int uav_id, const std::string& detail) {
  writer_.Event(step, kind, uav_id, detail);
}

void RunRecorder::Lost(int step, int uav_id, const std::string& detail) {
  summary_.AddLostAgent(step, uav_id);
  writer_.Event(step, "agent_lost", uav_id, detail);
}

void RunRecorder::Rejoined(int step, int uav_id, const std::string& detail) {
  summary_.AddRejoin(step, uav_id);
  writer_.Event(step, "agent_rejoined", uav_id, detail);
}

void RunRecorder::Finish(const nlohmann::ordered_json& extra) {
  nlohmann::ordered_json j = SummaryJson(summary_, s_);
  if (battery_) j["battery"] = battery_->Json();
  if (extra.is_object()) j.update(extra);
  writer_.WriteSummary(j);
}

}  // namespace wildfire
