#include "io/run_writer.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "config/load_scenario.h"
#include "control/battery.h"
#include "io/npy.h"

namespace wildfire {

const char* const kMetricsHeader =
    "step,t_s,cost,cost_uncovered,fire_cells,border_cells,fire_covered_frac,border_covered_frac,"
    "phi_covered_frac,min_sep_m,pairs_below_d,agents_alive,comm_components,mean_alt_m,"
    "msgs_delivered,msgs_dropped";
const char* const kFreeRunningColumns =
    ",heard_components,neighbor_age_mean_s,neighbor_age_max_s,overruns";
const char* const kUavsHeader =
    "step,uav_id,x_m,y_m,z_m,zeta,pd_x_m,pd_y_m,pd_z_m,neighbors,sensing_neighbors,vx_mps,vy_mps,"
    "vz_mps,local_cost";
const char* const kBatteryHeader = "step,uav_id,phase,energy_wh";

namespace {

void MakeDirs(const std::string& path) {
  std::string cur;
  for (size_t i = 0; i <= path.size(); ++i) {
    if (i == path.size() || path[i] == '/') {
      if (!cur.empty() && mkdir(cur.c_str(), 0755) != 0 && errno != EEXIST)
        throw std::runtime_error(cur + ": cannot create directory: " + std::strerror(errno));
    }
    if (i < path.size()) cur += path[i];
  }
}

}  // namespace

OutFile::OutFile(const std::string& path, const std::string& header) : path_(path) {
  f_ = std::fopen(path.c_str(), "w");
  if (!f_) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
  Write(header + "\n");
  Flush();
}

OutFile::~OutFile() {
  if (f_) std::fclose(f_);
}

void OutFile::Fail(int err) const {
  throw std::runtime_error(path_ + ": write failed: " + std::strerror(err));
}

void OutFile::Write(const char* data, size_t n) {
  if (std::fwrite(data, 1, n, f_) != n) Fail(errno);
}

void OutFile::Flush() {
  if (std::fflush(f_) != 0 || std::ferror(f_)) Fail(errno ? errno : EIO);
}

void OutFile::Close() {
  FILE* f = f_;
  f_ = nullptr;
  errno = 0;
  const bool bad = std::ferror(f) != 0;
  if (std::fclose(f) != 0 || bad) Fail(errno ? errno : EIO);
}

RunWriter::RunWriter(const std::string& dir, const Scenario& s, Mode mode) : dir_(dir) {
  const bool free_running = mode == Mode::kFreeRunning;
  MakeDirs(dir_ + "/fire");
  {
    std::ofstream cfg(dir_ + "/config.yaml");
    cfg << "# resolved scenario of this run (loads back with --config)\n" << DumpScenario(s);
    cfg.flush();
    if (!cfg)
      throw std::runtime_error(dir_ + "/config.yaml: write failed: " + std::strerror(errno));
  }
  metrics_ = std::make_unique<OutFile>(
      dir_ + "/metrics.csv",
      std::string(kMetricsHeader) + (free_running ? kFreeRunningColumns : ""));
  uavs_ = std::make_unique<OutFile>(dir_ + "/uavs.csv", kUavsHeader);
  events_ = std::make_unique<OutFile>(dir_ + "/events.csv", "step,kind,uav_id,detail");
  if (s.battery.enabled)
    battery_ = std::make_unique<OutFile>(dir_ + "/battery.csv", kBatteryHeader);
  if (free_running)
    heard_ = std::make_unique<OutFile>(dir_ + "/heard.csv", "step,receiver,sender,age_s");
}

RunWriter::~RunWriter() = default;

void RunWriter::WriteMetrics(int step, double t_s, const TeamMetrics& m,
                             const FreeRunningColumns* x) {
  char buf[512];
  int n = std::snprintf(
      buf, sizeof buf, "%d,%.6g,%.10g,%.10g,%d,%d,%.6f,%.6f,%.6f,%.6f,%d,%d,%d,%.6f,%ld,%ld", step,
      t_s, m.cost, m.cost_uncovered, m.fire_cells, m.border_cells, m.fire_covered_frac,
      m.border_covered_frac, m.phi_covered_frac, m.min_sep_m, m.pairs_below_d, m.agents_alive,
      m.comm_components, m.mean_alt_m, m.msgs_delivered, m.msgs_dropped);
  std::string row(buf, static_cast<size_t>(n));
  if (x) {
    n = std::snprintf(buf, sizeof buf, ",%d,%.6f,%.6f,%ld", x->heard_components,
                      x->neighbor_age_mean_s, x->neighbor_age_max_s, x->overruns);
    row.append(buf, static_cast<size_t>(n));
  }
  row.push_back('\n');
  metrics_->Write(row);
}

void RunWriter::WriteHeard(int step, const std::vector<HeardRow>& rows) {
  if (!heard_) throw std::logic_error("heard.csv is written by free-running runs only");
  char buf[96];
  std::string out;
  for (const HeardRow& r : rows) {
    const int n =
        std::snprintf(buf, sizeof buf, "%d,%d,%d,%.4f\n", step, r.receiver, r.sender, r.age_s);
    out.append(buf, static_cast<size_t>(n));
  }
  heard_->Write(out);
}

void RunWriter::WriteLinks(const std::vector<LinkRow>& rows) {
  const std::string path = dir_ + "/links.csv";
  OutFile f(path, "receiver,sender,sent_in_range,heard,delivery_ratio,mean_age_s");
  char buf[160];
  for (const LinkRow& r : rows) {
    const int n = std::snprintf(
        buf, sizeof buf, "%d,%d,%ld,%ld,%.6f,%.6f\n", r.receiver, r.sender, r.sent_in_range,
        r.heard, r.sent_in_range ? static_cast<double>(r.heard) / r.sent_in_range : 0.0,
        r.mean_age_s);
    f.Write(buf, static_cast<size_t>(n));
  }
  f.Close();
}

namespace {

// Appends v like printf's %.{precision}g (std::to_chars is several times faster).
void AppendG(std::string* out, double v, int precision) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, precision);
  out->append(buf, r.ptr);
  out->push_back(',');
}
void AppendInt(std::string* out, int v) {
  char buf[16];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, r.ptr);
  out->push_back(',');
}

}  // namespace

void RunWriter::WriteUavs(const std::vector<UavState>& uavs) {
  std::string& line = line_;
  line.clear();
  for (const auto& u : uavs) {
    const double nan = std::nan("");
    const Vec3 pd = u.has_pd ? u.pd : Vec3::Constant(nan);
    AppendInt(&line, u.step);
    AppendInt(&line, u.id);
    for (double v : {u.p.x(), u.p.y(), u.p.z()}) AppendG(&line, v, 10);
    AppendInt(&line, u.zeta);
    for (double v : {pd.x(), pd.y(), pd.z()}) AppendG(&line, v, 10);
    AppendInt(&line, u.neighbors);
    AppendInt(&line, u.sensing_neighbors);
    for (double v : {u.v.x(), u.v.y(), u.v.z(), u.local_cost}) AppendG(&line, v, 6);
    line.back() = '\n';
  }
  uavs_->Write(line);
  if (!battery_) return;
  line.clear();
  for (const auto& u : uavs) {
    AppendInt(&line, u.step);
    AppendInt(&line, u.id);
    line += PhaseName(u.phase);
    line += ',';
    AppendG(&line, u.energy_wh, 8);
    line.back() = '\n';
  }
  battery_->Write(line);
}

void RunWriter::WriteFire(int step, const FireView& view) {
  const GridSpec& g = view.grid();
  frame_.resize(g.cells());
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) frame_[g.Index(i, j)] = static_cast<float>(view.Intensity(i, j));
  WriteNpyFloat32(dir_ + "/fire/" + std::to_string(step) + ".npy", frame_.data(), g.ny, g.nx);
}

void RunWriter::Event(int step, const std::string& kind, int uav_id, const std::string& detail) {
  std::string clean = detail;
  for (char& c : clean)
    if (c == ',' || c == '\n') c = ';';
  events_->Write(std::to_string(step) + "," + kind + "," + std::to_string(uav_id) + "," + clean +
                 "\n");
  events_->Flush();
}

void RunWriter::Flush() {
  metrics_->Flush();
  uavs_->Flush();
  events_->Flush();
  if (heard_) heard_->Flush();
  if (battery_) battery_->Flush();
}

nlohmann::ordered_json SummaryJson(const RunSummary& sum, const Scenario& s) {
  nlohmann::ordered_json j;
  j["seed"] = s.seed;
  j["uavs"] = s.team.uavs;
  j["steps"] = sum.last_step;
  j["dt_s"] = s.dt_s;
  j["final_cost"] = sum.final_cost;
  j["mean_cost"] = sum.rows ? sum.cost_sum / sum.rows : 0.0;
  j["mean_border_covered_frac"] = sum.rows ? sum.border_sum / sum.rows : 0.0;
  j["mean_border_covered_frac_from_1500"] =
      sum.rows_from ? nlohmann::ordered_json(sum.border_sum_from / sum.rows_from)
                    : nlohmann::ordered_json();
  // Figures a run did not measure (one UAV has no separation; a short run no
  // "after step 500") are null, never a sentinel that would enter an average.
  auto measured = [](double v) {
    return v >= 0 ? nlohmann::ordered_json(v) : nlohmann::ordered_json();
  };
  j["min_sep_m"] = measured(sum.min_sep_m);
  j["min_sep_after_500_m"] = measured(sum.min_sep_after_m);
  j["safe_distance_m"] = s.control.safe_distance_m;
  j["all_see_fire_step"] = measured(sum.all_see_fire_step);
  j["msgs_delivered"] = sum.msgs_delivered;
  j["msgs_dropped"] = sum.msgs_dropped;
  // Neighbour states heard per UAV and simulated second (the radio's load as the team used it).
  j["msgs_delivered_per_uav_s"] =
      sum.uav_steps ? nlohmann::ordered_json(sum.msgs_delivered / (sum.uav_steps * s.dt_s))
                    : nlohmann::ordered_json();
  j["fire_cells_ever"] = sum.fire_cells_ever;
  j["fire_cells_never_covered"] = sum.fire_cells_never_covered;
  nlohmann::ordered_json seen = nlohmann::ordered_json::array();
  double all_seen = 0;
  for (double t : sum.ignitions_seen_s) {
    seen.push_back(t >= 0 ? nlohmann::ordered_json(t) : nlohmann::ordered_json());
    all_seen = (t < 0 || all_seen < 0) ? -1 : std::max(all_seen, t);
  }
  j["ignitions_seen_s"] = seen;
  j["all_ignitions_seen_s"] = seen.empty() ? nlohmann::ordered_json() : measured(all_seen);
  nlohmann::ordered_json alt = nlohmann::ordered_json::object();
  for (const auto& [step, r] : sum.altitude_at) alt[std::to_string(step)] = {r.min_m, r.max_m};
  j["altitude_range_m"] = alt;
  nlohmann::ordered_json lost = nlohmann::ordered_json::array();
  auto or_null = [](int v) {
    return v >= 0 ? nlohmann::ordered_json(v) : nlohmann::ordered_json();
  };
  for (const auto& l : sum.losses)
    lost.push_back({{"step", l.step},
                    {"uav_id", l.uav_id},
                    {"rejoined_step", or_null(l.rejoined_step)},
                    {"border_covered_before", l.border_before},
                    {"recovery_steps", or_null(l.recovery_steps)}});
  j["agents_lost"] = lost;
  // Losses at a glance: how many, and how many of them never came back.
  j["losses"] = sum.losses.size();
  j["losses_not_back"] = std::count_if(sum.losses.begin(), sum.losses.end(),
                                       [](const auto& l) { return l.rejoined_step < 0; });
  return j;
}

void RunWriter::WriteSummary(const nlohmann::ordered_json& j) {
  const std::string tmp = dir_ + "/summary.json.part";
  {
    std::ofstream out(tmp);
    out << j.dump(2) << "\n";
    out.flush();
    if (!out) throw std::runtime_error(tmp + ": write failed: " + std::strerror(errno));
  }
  const std::string path = dir_ + "/summary.json";
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
}

}  // namespace wildfire
