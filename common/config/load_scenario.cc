#include "config/load_scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <vector>

#include "config/derived.h"
#include "control/battery.h"

namespace wildfire {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A number as a person writes it (12, 0.5, 1e+06).
std::string Short(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

// A numeric rule: lo < v < hi with open or closed ends.
struct Range {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;
  bool Holds(double v) const {
    if (!std::isfinite(v)) return false;
    if (lo_open ? !(v > lo) : !(v >= lo)) return false;
    if (hi_open ? !(v < hi) : !(v <= hi)) return false;
    return true;
  }
  std::string Describe() const {
    auto num = [](double x) { return x == kInf ? "inf" : x == -kInf ? "-inf" : Short(x); };
    if (lo == -kInf && hi == kInf) return "must be a finite number";
    if (hi == kInf) return std::string("must be ") + (lo_open ? "> " : ">= ") + num(lo);
    if (lo == -kInf) return std::string("must be ") + (hi_open ? "< " : "<= ") + num(hi);
    return "must be in " + std::string(lo_open ? "(" : "[") + num(lo) + ", " + num(hi) +
           (hi_open ? ")" : "]");
  }
};
Range Positive() { return {0, kInf, true, false}; }
Range NonNegative() { return {0, kInf, false, false}; }
Range Closed(double lo, double hi) { return {lo, hi, false, false}; }
Range Open(double lo, double hi) { return {lo, hi, true, true}; }
Range AtLeast(double lo) { return {lo, kInf, false, false}; }
Range Any() { return {}; }

std::string FormatDouble(double v) {
  // The shortest text that reads back as v (0.1, not 0.10000000000000001), with at
  // least the integer part's digits (20, not 2e+01).
  char buf[64];
  const double digits = std::fabs(v) >= 1 ? std::floor(std::log10(std::fabs(v))) + 1 : 1;
  for (int precision = static_cast<int>(std::min(17.0, digits)); precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v || v != v) break;
  }
  // Keep a decimal point or exponent so YAML readers see a float.
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

// The list-valued keys of flat numeric records (fire.ignitions, ...): every visitor sees
// them as rows of numbers under the fields' names, each field's default a missing one's value.
using Rows = std::vector<std::vector<double>>;
template <class T>
using RecordFields = std::vector<std::pair<std::string, double T::*>>;

template <class V, class T>
void VisitRecords(V& v, const std::string& key, std::vector<T>& list,
                  const RecordFields<T>& fields) {
  std::vector<std::string> names;
  std::vector<double> defaults;
  const T fresh{};
  for (const auto& [name, member] : fields) {
    names.push_back(name);
    defaults.push_back(fresh.*member);
  }
  Rows rows;
  for (const T& e : list) {
    rows.emplace_back();
    for (const auto& f : fields) rows.back().push_back(e.*(f.second));
  }
  v.Records(key, rows, names, defaults);
  list.clear();
  for (const auto& r : rows) {
    T e{};
    for (size_t i = 0; i < fields.size(); ++i) e.*(fields[i].second) = r[i];
    list.push_back(e);
  }
}

// The keys whose value is a list (the rest are scalars or maps).
bool ListKey(const std::string& key) {
  return key == "network.partitions" || key == "fire.ignitions" || key == "fire.wind_schedule" ||
         key == "fire.breaks";
}

// The fire's keys (VisitScenario's order).
template <class V>
void VisitFire(Scenario& s, V& v) {
  v.Double("fire.ros_mps", s.fire.ros_mps, NonNegative());
  v.String("fire.ros_raster", s.fire.ros_raster);
  v.Double("fire.wind_speed_mean", s.fire.wind_speed_mean, NonNegative());
  v.Double("fire.wind_speed_sd", s.fire.wind_speed_sd, NonNegative());
  v.Double("fire.wind_dir_mean_rad", s.fire.wind_dir_mean_rad, Closed(-2 * M_PI, 2 * M_PI));
  v.Double("fire.wind_dir_sd_rad", s.fire.wind_dir_sd_rad, NonNegative());
  v.Double("fire.decay_per_s", s.fire.decay_per_s, NonNegative());
  v.Double("fire.sigma_x_m", s.fire.sigma_x_m, Positive());
  v.Double("fire.sigma_y_m", s.fire.sigma_y_m, Positive());
  v.Double("fire.amplitude", s.fire.amplitude, Positive());
  v.Double("fire.truncate_sigmas", s.fire.truncate_sigmas, Closed(1, 6));
  v.Int("fire.publish_every", s.fire.publish_every, AtLeast(1));
  v.Double("fire.ignition.x_m", s.fire.ignition.x_m, Any());
  v.Double("fire.ignition.y_m", s.fire.ignition.y_m, Any());
  v.Int("fire.ignition.points", s.fire.ignition.points, Closed(1, 10000));
  v.Double("fire.ignition.radius_m", s.fire.ignition.radius_m, NonNegative());
  VisitRecords(v, "fire.ignitions", s.fire.ignitions,
               {{"x_m", &Ignition::x_m},
                {"y_m", &Ignition::y_m},
                {"t_s", &Ignition::t_s},
                {"points", &Ignition::points},
                {"radius_m", &Ignition::radius_m}});
  VisitRecords(v, "fire.wind_schedule", s.fire.wind_schedule,
               {{"t_s", &WindChange::t_s},
                {"speed_mean", &WindChange::speed_mean},
                {"dir_mean_rad", &WindChange::dir_mean_rad}});
  VisitRecords(v, "fire.breaks", s.fire.breaks,
               {{"x0_m", &Firebreak::x0_m},
                {"y0_m", &Firebreak::y0_m},
                {"x1_m", &Firebreak::x1_m},
                {"y1_m", &Firebreak::y1_m},
                {"width_m", &Firebreak::width_m}});
}

// The controllers' keys (VisitScenario's order).
template <class V>
void VisitControl(Scenario& s, V& v) {
  v.Double("control.rendezvous.x_m", s.control.rendezvous.x(), Any());
  v.Double("control.rendezvous.y_m", s.control.rendezvous.y(), Any());
  v.Double("control.rendezvous.z_m", s.control.rendezvous.z(), Any());
  v.Double("control.safe_distance_m", s.control.safe_distance_m, Positive());
  v.Double("control.k_s", s.control.k_s, NonNegative());
  v.Double("control.k_r", s.control.k_r, NonNegative());
  v.Double("control.k_d", s.control.k_d, NonNegative());
  v.Double("control.nu", s.control.nu, NonNegative());
  v.Double("control.max_speed_mps", s.control.max_speed_mps, Positive());
  v.Double("control.z_min_m", s.control.z_min_m, Positive());
  v.Double("control.z_max_m", s.control.z_max_m, Positive());
  v.Double("control.max_pd_step_m", s.control.max_pd_step_m, Positive());
  v.Double("control.max_pd_lead_m", s.control.max_pd_lead_m, Positive());
  v.Choice("control.kind", s.control.kind, {"paper", "lawnmower", "border"});
  v.Double("control.lawnmower.x0_m", s.control.lawnmower.x0_m, NonNegative());
  v.Double("control.lawnmower.y0_m", s.control.lawnmower.y0_m, NonNegative());
  v.Double("control.lawnmower.x1_m", s.control.lawnmower.x1_m, NonNegative());
  v.Double("control.lawnmower.y1_m", s.control.lawnmower.y1_m, NonNegative());
  v.Double("control.lawnmower.z_m", s.control.lawnmower.z_m, Positive());
  v.Double("control.lawnmower.speed_mps", s.control.lawnmower.speed_mps, Positive());
  v.Double("control.border.z_m", s.control.border.z_m, Positive());
  v.Double("control.border.k_b", s.control.border.k_b, NonNegative());
}

// Visits every field of a scenario with its key path and rule. Load, validate
// and dump all go through this one list, so they cannot disagree.
template <class V>
void VisitScenario(Scenario& s, V& v) {
  v.Uint("seed", s.seed);
  v.Int("steps", s.steps, AtLeast(1));
  v.Double("dt_s", s.dt_s, Open(0, 10));
  v.Double("field.size_x_m", s.field.size_x_m, Open(0, 1e5));
  v.Double("field.size_y_m", s.field.size_y_m, Open(0, 1e5));
  v.Double("field.cell_m", s.field.cell_m, Open(0, 1e3));
  v.Int("field.tile_cells", s.field.tile_cells, Closed(4, 256));
  VisitFire(s, v);
  v.Double("camera.focal_b", s.camera.focal_b, Positive());
  v.Double("camera.pixel_area_s1", s.camera.pixel_area_s1, Positive());
  v.Double("camera.theta1_deg", s.camera.theta1_deg, Open(0, 90));
  v.Double("camera.theta2_deg", s.camera.theta2_deg, Open(0, 90));
  v.Double("camera.i_min", s.camera.i_min, Positive());
  v.Double("camera.i_max", s.camera.i_max, Positive());
  v.Double("camera.kappa", s.camera.kappa, Positive());
  v.Double("camera.w", s.camera.w, Positive());
  v.Int("team.uavs", s.team.uavs, Closed(1, 1000));
  v.Double("team.start_x_m", s.team.start_x_m, Any());
  v.Double("team.start_y_m", s.team.start_y_m, Any());
  v.Double("team.start_radius_m", s.team.start_radius_m, NonNegative());
  v.Double("team.start_min_spacing_m", s.team.start_min_spacing_m, NonNegative());
  VisitControl(s, v);
  v.Double("comm.range_m", s.comm.range_m, Positive());
  v.Double("comm.loss", s.comm.loss, Closed(0, 1));
  v.Int("comm.delay_steps", s.comm.delay_steps, Closed(0, 1000));
  v.Double("comm.max_age_s", s.comm.max_age_s, Open(0, 1e6));
  v.Double("comm.beacon_period_s", s.comm.beacon_period_s, Closed(0, 1e6));
  v.Double("network.loss", s.network.loss, Closed(0, 1));
  v.Double("network.rate_kbit", s.network.rate_kbit, Closed(0, 1e7));
  v.Double("network.delay_ms", s.network.delay_ms, Closed(0, 10000));
  v.Double("network.jitter_ms", s.network.jitter_ms, Closed(0, 10000));
  v.Choice("network.scope", s.network.scope, {"agents", "all"});
  v.Partitions("network.partitions", s.network.partitions);
  v.Choice("network.radio.model", s.network.radio.model, {"fixed", "distance"});
  v.Double("network.radio.range_m", s.network.radio.range_m, NonNegative());
  v.Double("network.radio.loss_at_range", s.network.radio.loss_at_range, Closed(0, 1));
  v.Double("network.radio.exponent", s.network.radio.exponent, Positive());
  auto& ch = s.network.radio.channel;
  v.Choice("network.radio.channel.mac", ch.mac, {"none", "aloha", "csma"});
  v.Double("network.radio.channel.rate_mbps", ch.rate_mbps, Open(0, 1e5));
  v.Double("network.radio.channel.sense_range_m", ch.sense_range_m, NonNegative());
  v.Int("network.radio.channel.queue_packets", ch.queue_packets, Closed(1, kMaxQueuePackets));
  v.Int("network.radio.channel.beacon_bytes", ch.beacon_bytes, Closed(1, 65507));
  v.Double("network.radio.channel.preamble_us", ch.preamble_us, Closed(0, 1e6));
  v.Double("network.radio.channel.backoff_us", ch.backoff_us, Open(0, 1e6));
  v.Choice("network.radio.channel.carries", ch.carries, {"all", "user_data"});
  v.Int("output.metrics_every", s.output.metrics_every, AtLeast(1));
  v.Int("output.fire_every", s.output.fire_every, AtLeast(0));
  v.Bool("battery.enabled", s.battery.enabled);
  v.Double("battery.capacity_wh", s.battery.capacity_wh, Positive());
  v.Double("battery.hover_w", s.battery.hover_w, Positive());
  v.Double("battery.speed_w_per_mps2", s.battery.speed_w_per_mps2, NonNegative());
  v.Double("battery.climb_w_per_mps", s.battery.climb_w_per_mps, NonNegative());
  v.Double("battery.reserve_wh", s.battery.reserve_wh, NonNegative());
  v.Double("battery.charge_w", s.battery.charge_w, Positive());
  v.Int("battery.spares", s.battery.spares, Closed(0, 999));
  v.Bool("output.progress", s.output.progress);
  v.Bool("output.plots", s.output.plots);
}

// A YAML double-quoted scalar that loads back to exactly `s`: quotes and backslashes escaped,
// and every control character as \xHH (written raw, a newline folded into a space on loading:
// the dump of a fire.ros_raster holding one did not load back to itself; tests/fuzz/scenario_fuzz).
std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7f) {
      static const char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 15];
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// Reads overrides from a flattened YAML map.
class Loader {
 public:
  Loader(std::map<std::string, YAML::Node> flat, std::string source)
      : flat_(std::move(flat)), source_(std::move(source)) {}

  void Double(const std::string& key, double& field, const Range& rule) {
    const YAML::Node* n = Take(key);
    if (!n) return;
    double v;
    if (!YAML::convert<double>::decode(*n, v) || IsBool(*n)) Fail(key, *n, "must be a number");
    if (!rule.Holds(v)) Fail(key, *n, rule.Describe());
    field = v;
  }
  void Int(const std::string& key, int& field, const Range& rule) {
    const YAML::Node* n = Take(key);
    if (!n) return;
    long long v;
    if (!YAML::convert<long long>::decode(*n, v) || IsBool(*n)) Fail(key, *n, "must be an integer");
    if (!rule.Holds(static_cast<double>(v)) || v > std::numeric_limits<int>::max() ||
        v < std::numeric_limits<int>::min())
      Fail(key, *n, rule.Describe());
    field = static_cast<int>(v);
  }
  void Uint(const std::string& key, uint64_t& field) {
    const YAML::Node* n = Take(key);
    if (!n) return;
    uint64_t v;
    const std::string text = n->Scalar();
    if (text.empty() || text[0] == '-' || !YAML::convert<uint64_t>::decode(*n, v))
      Fail(key, *n, "must be an integer in [0, 2^64)");
    field = v;
  }
  void Bool(const std::string& key, bool& field) {
    const YAML::Node* n = Take(key);
    if (!n) return;
    bool v;
    if (!IsBool(*n) || !YAML::convert<bool>::decode(*n, v)) Fail(key, *n, "must be true or false");
    field = v;
  }
  void String(const std::string& key, std::string& field) {
    const YAML::Node* n = Take(key);
    if (!n) return;
    field = n->Scalar();
  }
  void Choice(const std::string& key, std::string& field, const std::vector<std::string>& choices) {
    const YAML::Node* n = Take(key);
    if (!n) return;
    if (std::find(choices.begin(), choices.end(), n->Scalar()) == choices.end())
      Fail(key, *n, "must be one of " + Join(choices));
    field = n->Scalar();
  }
  // A list of maps of numbers under `names`; a name left out takes its default.
  void Records(const std::string& key, Rows& rows, const std::vector<std::string>& names,
               const std::vector<double>& defaults) {
    const YAML::Node* n = Take(key);
    if (!n) return;
    const std::string known = Join(names);
    if (!n->IsSequence()) Fail(key, *n, "must be a list of {" + known + "}");
    rows.clear();
    for (size_t i = 0; i < n->size(); ++i) {
      const YAML::Node& e = (*n)[i];
      const std::string at = key + "[" + std::to_string(i) + "]";
      if (!e.IsMap())
        throw ConfigError(source_ + ": " + at + ": must be a map {" + known + "}", at);
      std::vector<double> row = defaults;
      for (const auto& kv : e) {
        const std::string k = kv.first.Scalar();
        const auto it = std::find(names.begin(), names.end(), k);
        if (it == names.end())
          throw ConfigError(
              source_ + ": unknown key '" + at + "." + k + "' (known keys: " + known + ")",
              at + "." + k);
        double v;
        if (!kv.second.IsScalar() || !YAML::convert<double>::decode(kv.second, v) ||
            !std::isfinite(v) || IsBool(kv.second))
          throw ConfigError(source_ + ": " + at + "." + k + " = " +
                                (kv.second.IsScalar() ? kv.second.Scalar() : "?") +
                                ": must be a number",
                            at + "." + k);
        row[it - names.begin()] = v;
      }
      rows.push_back(row);
    }
  }
  // A list of {from_s, until_s, groups: [[ids], ...]}; the ids are checked by ValidateScenario.
  void Partitions(const std::string& key, std::vector<Partition>& field) {
    const YAML::Node* n = Take(key);
    if (!n) return;
    if (!n->IsSequence()) Fail(key, *n, "must be a list of {from_s, until_s, groups}");
    std::vector<Partition> out;
    for (size_t i = 0; i < n->size(); ++i) {
      const YAML::Node& e = (*n)[i];
      const std::string at = key + "[" + std::to_string(i) + "]";
      if (!e.IsMap())
        throw ConfigError(source_ + ": " + at + ": must be a map {from_s, until_s, groups}", at);
      Partition p;
      for (const auto& kv : e) {
        const std::string k = kv.first.Scalar();
        if (k == "from_s" || k == "until_s") {
          double v;
          if (!kv.second.IsScalar() || !YAML::convert<double>::decode(kv.second, v) ||
              !std::isfinite(v))
            throw ConfigError(source_ + ": " + at + "." + k + ": must be a number", at + "." + k);
          (k == "from_s" ? p.from_s : p.until_s) = v;
        } else if (k == "groups") {
          if (!kv.second.IsSequence())
            throw ConfigError(source_ + ": " + at + ".groups: must be a list of lists of UAV ids",
                              at + ".groups");
          for (const auto& g : kv.second) {
            if (!g.IsSequence())
              throw ConfigError(source_ + ": " + at + ".groups: must be a list of lists of UAV ids",
                                at + ".groups");
            std::vector<int> ids;
            for (const auto& id : g) {
              int v;
              if (!id.IsScalar() || !YAML::convert<int>::decode(id, v))
                throw ConfigError(source_ + ": " + at + ".groups: " +
                                      (id.IsScalar() ? id.Scalar() : "?") + ": must be a UAV id",
                                  at + ".groups");
              ids.push_back(v);
            }
            p.groups.push_back(ids);
          }
        } else {
          throw ConfigError(source_ + ": unknown key '" + at + "." + k +
                                "' (known keys: from_s, until_s, groups)",
                            at + "." + k);
        }
      }
      out.push_back(p);
    }
    field = out;
  }
  void CheckAllUsed() const {
    for (const auto& [key, node] : flat_) {
      if (!used_.count(key)) {
        throw ConfigError(source_ + ": unknown key '" + key + "'" + Suggest(key), key);
      }
    }
  }

 private:
  static bool IsBool(const YAML::Node& n) {
    const std::string& s = n.Scalar();
    return s == "true" || s == "false" || s == "True" || s == "False" || s == "TRUE" ||
           s == "FALSE";
  }
  const YAML::Node* Take(const std::string& key) {
    known_.insert(key);
    auto it = flat_.find(key);
    if (it == flat_.end()) return nullptr;
    used_.insert(key);
    return &it->second;
  }
  static std::string Join(const std::vector<std::string>& v) {
    std::string out;
    for (const auto& x : v) out += (out.empty() ? "" : ", ") + x;
    return out;
  }
  [[noreturn]] void Fail(const std::string& key, const YAML::Node& n,
                         const std::string& rule) const {
    const std::string value = n.IsScalar() ? n.Scalar() : "<non-scalar>";
    throw ConfigError(source_ + ": " + key + " = " + value + ": " + rule, key, value, rule);
  }
  // Names the known key with the same last component, or the same parent, to help typos.
  std::string Suggest(const std::string& key) const {
    const std::string parent = key.substr(0, key.rfind('.') + 1);
    std::vector<std::string> siblings;
    for (const auto& k : known_) {
      if (k.compare(0, parent.size(), parent) == 0 &&
          k.find('.', parent.size()) == std::string::npos)
        siblings.push_back(k.substr(parent.size()));
    }
    if (siblings.empty()) return " (not a scenario key)";
    std::string out =
        " (known keys" +
        std::string(parent.empty() ? "" : " under '" + parent.substr(0, parent.size() - 1) + "'") +
        ": ";
    for (size_t i = 0; i < siblings.size(); ++i) out += (i ? ", " : "") + siblings[i];
    return out + ")";
  }

  std::map<std::string, YAML::Node> flat_;
  std::string source_;
  std::set<std::string> used_;
  std::set<std::string> known_;
};

// Collects (key, rule) pairs for validation of a resolved scenario.
class Validator {
 public:
  explicit Validator(std::string source) : source_(std::move(source)) {}
  void Double(const std::string& key, double& v, const Range& rule) {
    if (!rule.Holds(v)) Fail(key, FormatDouble(v), rule.Describe());
  }
  void Int(const std::string& key, int& v, const Range& rule) {
    if (!rule.Holds(v)) Fail(key, std::to_string(v), rule.Describe());
  }
  void Uint(const std::string&, uint64_t&) {}
  void Bool(const std::string&, bool&) {}
  void String(const std::string&, std::string&) {}
  void Choice(const std::string& key, std::string& v, const std::vector<std::string>& choices) {
    if (std::find(choices.begin(), choices.end(), v) == choices.end())
      Fail(key, v, "is not a choice");
  }
  void Partitions(const std::string&, std::vector<Partition>&) {}  // checked against the team below
  void Records(const std::string&, Rows&, const std::vector<std::string>&,
               const std::vector<double>&) {}  // checked against the field below (CheckFire)
  [[noreturn]] void Fail(const std::string& key, const std::string& value,
                         const std::string& rule) const {
    throw ConfigError(source_ + ": " + key + " = " + value + ": " + rule, key, value, rule);
  }

 private:
  std::string source_;
};

// Emits "key: value" lines in visiting order, nested by key path.
class Dumper {
 public:
  void Double(const std::string& key, double& v, const Range&) { Emit(key, FormatDouble(v)); }
  void Int(const std::string& key, int& v, const Range&) { Emit(key, std::to_string(v)); }
  void Uint(const std::string& key, uint64_t& v) { Emit(key, std::to_string(v)); }
  void Bool(const std::string& key, bool& v) { Emit(key, v ? "true" : "false"); }
  void String(const std::string& key, std::string& v) { Emit(key, Quote(v)); }
  void Choice(const std::string& key, std::string& v, const std::vector<std::string>&) {
    Emit(key, v);
  }
  void Partitions(const std::string& key, std::vector<Partition>& v) {
    std::string text = "[";
    for (size_t i = 0; i < v.size(); ++i) {
      text += std::string(i ? ", " : "") + "{from_s: " + FormatDouble(v[i].from_s) +
              ", until_s: " + FormatDouble(v[i].until_s) + ", groups: [";
      for (size_t g = 0; g < v[i].groups.size(); ++g) {
        text += std::string(g ? ", " : "") + "[";
        for (size_t k = 0; k < v[i].groups[g].size(); ++k)
          text += std::string(k ? ", " : "") + std::to_string(v[i].groups[g][k]);
        text += "]";
      }
      text += "]}";
    }
    Emit(key, text + "]");
  }
  void Records(const std::string& key, Rows& rows, const std::vector<std::string>& names,
               const std::vector<double>&) {
    std::string text = "[";
    for (size_t i = 0; i < rows.size(); ++i) {
      text += std::string(i ? ", " : "") + "{";
      for (size_t k = 0; k < names.size(); ++k)
        text += std::string(k ? ", " : "") + names[k] + ": " + FormatDouble(rows[i][k]);
      text += "}";
    }
    Emit(key, text + "]");
  }
  std::string Text() const { return out_.str(); }

 private:
  void Emit(const std::string& key, const std::string& value) {
    std::vector<std::string> parts;
    std::stringstream ss(key);
    for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
    // Open the maps that differ from the previous key's.
    size_t common = 0;
    while (common < open_.size() && common + 1 < parts.size() && open_[common] == parts[common])
      ++common;
    open_.resize(common);
    for (size_t i = common; i + 1 < parts.size(); ++i) {
      out_ << std::string(2 * i, ' ') << parts[i] << ":\n";
      open_.push_back(parts[i]);
    }
    out_ << std::string(2 * (parts.size() - 1), ' ') << parts.back() << ": " << value << "\n";
  }
  std::vector<std::string> open_;
  std::ostringstream out_;
};

// Builds the JSON object in visiting order, nested by key path (the YAML dump's twin).
class JsonDumper {
 public:
  void Double(const std::string& key, double& v, const Range&) { At(key) = v; }
  void Int(const std::string& key, int& v, const Range&) { At(key) = v; }
  void Uint(const std::string& key, uint64_t& v) { At(key) = v; }
  void Bool(const std::string& key, bool& v) { At(key) = v; }
  void String(const std::string& key, std::string& v) { At(key) = v; }
  void Choice(const std::string& key, std::string& v, const std::vector<std::string>&) {
    At(key) = v;
  }
  void Partitions(const std::string& key, std::vector<Partition>& v) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const Partition& p : v) {
      nlohmann::ordered_json e;
      e["from_s"] = p.from_s;
      e["until_s"] = p.until_s;
      e["groups"] = p.groups;
      list.push_back(e);
    }
    At(key) = list;
  }
  void Records(const std::string& key, Rows& rows, const std::vector<std::string>& names,
               const std::vector<double>&) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const auto& r : rows) {
      nlohmann::ordered_json e;
      for (size_t k = 0; k < names.size(); ++k) e[names[k]] = r[k];
      list.push_back(e);
    }
    At(key) = list;
  }
  std::string Text() const {
    return root_.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
  }

 private:
  nlohmann::ordered_json& At(const std::string& key) {
    nlohmann::ordered_json* node = &root_;
    std::stringstream ss(key);
    for (std::string p; std::getline(ss, p, '.');) node = &(*node)[p];
    return *node;
  }
  nlohmann::ordered_json root_ = nlohmann::ordered_json::object();
};

void Flatten(const YAML::Node& node, const std::string& prefix, const std::string& source,
             std::map<std::string, YAML::Node>* flat) {
  for (const auto& kv : node) {
    const std::string key = prefix + kv.first.Scalar();
    const YAML::Node& value = kv.second;
    if (value.IsMap() && ListKey(key)) {
      throw ConfigError(source + ": " + key + " = <map>: must be a list ([{...}, ...])", key,
                        "<map>", "must be a list");
    } else if (value.IsMap()) {
      Flatten(value, key + ".", source, flat);
    } else if (value.IsScalar()) {
      (*flat)[key] = value;
    } else if (value.IsNull()) {
      throw ConfigError(source + ": " + key + " has no value", key);
    } else if (ListKey(key)) {
      (*flat)[key] = value;
    } else {
      throw ConfigError(source + ": " + key + " = <sequence>: must be a scalar or a map", key,
                        "<sequence>", "must be a scalar or a map");
    }
  }
}

}  // namespace

Scenario DefaultScenario() { return Scenario{}; }

namespace {

// The field's grid, the camera and the altitude band.
void CheckGeometry(const Scenario& s, Validator& v) {
  const double cells_x = s.field.size_x_m / s.field.cell_m;
  const double cells_y = s.field.size_y_m / s.field.cell_m;
  if (std::fabs(cells_x - std::round(cells_x)) > 1e-9 ||
      std::fabs(cells_y - std::round(cells_y)) > 1e-9)
    v.Fail("field.cell_m", FormatDouble(s.field.cell_m),
           "must divide field.size_x_m and field.size_y_m");
  if (cells_x * cells_y > 1e8)
    v.Fail("field.cell_m", FormatDouble(s.field.cell_m), "gives more than 1e8 cells");
  if (s.camera.i_min >= s.camera.i_max)
    v.Fail("camera.i_min", FormatDouble(s.camera.i_min), "must be < camera.i_max");
  if (s.control.z_min_m <= s.camera.focal_b)
    v.Fail("control.z_min_m", FormatDouble(s.control.z_min_m),
           "must be > camera.focal_b (f = a (b - z)^2 must not vanish)");
  if (s.control.z_max_m <= s.control.z_min_m)
    v.Fail("control.z_max_m", FormatDouble(s.control.z_max_m), "must be > control.z_min_m");
  const double a = s.camera.pixel_area_s1 / (s.camera.focal_b * s.camera.focal_b);
  const double f_top =
      a * (s.camera.focal_b - s.control.z_max_m) * (s.camera.focal_b - s.control.z_max_m);
  if (s.camera.w <= f_top)
    v.Fail(
        "camera.w", FormatDouble(s.camera.w),
        "must be > f(z_max) = " + FormatDouble(f_top) + " so that covering a point always helps");
}

// The ignitions, the wind's schedule and the firebreaks.
void CheckFire(const Scenario& s, Validator& v) {
  const auto at = [](const char* key, size_t i, const char* field) {
    return std::string(key) + "[" + std::to_string(i) + "]." + field;
  };
  if (s.fire.ignitions.size() > static_cast<size_t>(kMaxIgnitions))
    v.Fail("fire.ignitions", std::to_string(s.fire.ignitions.size()) + " ignitions",
           "at most " + std::to_string(kMaxIgnitions) + " ignitions");
  for (size_t i = 0; i < s.fire.ignitions.size(); ++i) {
    const Ignition& g = s.fire.ignitions[i];
    if (g.x_m < 0 || g.x_m > s.field.size_x_m || g.y_m < 0 || g.y_m > s.field.size_y_m)
      v.Fail(at("fire.ignitions", i, "x_m"), FormatDouble(g.x_m) + ", " + FormatDouble(g.y_m),
             "the ignition must lie inside the field");
    if (g.t_s < 0) v.Fail(at("fire.ignitions", i, "t_s"), FormatDouble(g.t_s), "must be >= 0");
    if (g.points != std::floor(g.points) || g.points < 1 || g.points > 10000)
      v.Fail(at("fire.ignitions", i, "points"), FormatDouble(g.points),
             "must be a whole number in [1, 10000]");
    if (g.radius_m < 0)
      v.Fail(at("fire.ignitions", i, "radius_m"), FormatDouble(g.radius_m), "must be >= 0");
  }
  for (size_t i = 0; i < s.fire.wind_schedule.size(); ++i) {
    const WindChange& w = s.fire.wind_schedule[i];
    if (w.t_s < 0 || (i > 0 && w.t_s <= s.fire.wind_schedule[i - 1].t_s))
      v.Fail(at("fire.wind_schedule", i, "t_s"), FormatDouble(w.t_s),
             i ? "must be later than the change before it (the schedule in time order)"
               : "must be >= 0");
    if (w.speed_mean < 0)
      v.Fail(at("fire.wind_schedule", i, "speed_mean"), FormatDouble(w.speed_mean), "must be >= 0");
    if (std::fabs(w.dir_mean_rad) > 2 * M_PI)
      v.Fail(at("fire.wind_schedule", i, "dir_mean_rad"), FormatDouble(w.dir_mean_rad),
             "must be in [-2 pi, 2 pi]");
  }
  for (size_t i = 0; i < s.fire.breaks.size(); ++i)
    if (s.fire.breaks[i].width_m <= 0)
      v.Fail(at("fire.breaks", i, "width_m"), FormatDouble(s.fire.breaks[i].width_m),
             "must be > 0");
}

// The baseline controllers' box, altitudes and speed.
void CheckBaselines(const Scenario& s, Validator& v) {
  const auto& m = s.control.lawnmower;
  const double x1 = m.x1_m > 0 ? m.x1_m : s.field.size_x_m;
  const double y1 = m.y1_m > 0 ? m.y1_m : s.field.size_y_m;
  if (x1 > s.field.size_x_m || x1 <= m.x0_m)
    v.Fail("control.lawnmower.x1_m", FormatDouble(m.x1_m),
           "must be in (control.lawnmower.x0_m, field.size_x_m] (0: the field's edge)");
  if (y1 > s.field.size_y_m || y1 <= m.y0_m)
    v.Fail("control.lawnmower.y1_m", FormatDouble(m.y1_m),
           "must be in (control.lawnmower.y0_m, field.size_y_m] (0: the field's edge)");
  const auto in_band = [&](const char* key, double z) {
    if (z < s.control.z_min_m || z > s.control.z_max_m)
      v.Fail(key, FormatDouble(z), "must be in [control.z_min_m, control.z_max_m]");
  };
  in_band("control.lawnmower.z_m", m.z_m);
  in_band("control.border.z_m", s.control.border.z_m);
  if (m.speed_mps > s.control.max_speed_mps)
    v.Fail("control.lawnmower.speed_mps", FormatDouble(m.speed_mps),
           "must be <= control.max_speed_mps (the UAVs could not keep to the timetable)");
}

// Where the fire starts, the team gathers and starts: over the field.
void CheckPlaces(const Scenario& s, Validator& v) {
  auto inside = [&](double x, double y) {
    return x >= 0 && x <= s.field.size_x_m && y >= 0 && y <= s.field.size_y_m;
  };
  if (!inside(s.fire.ignition.x_m, s.fire.ignition.y_m))
    v.Fail("fire.ignition.x_m", FormatDouble(s.fire.ignition.x_m),
           "ignition must lie inside the field");
  if (!inside(s.control.rendezvous.x(), s.control.rendezvous.y()))
    v.Fail("control.rendezvous.x_m", FormatDouble(s.control.rendezvous.x()),
           "rendezvous must lie over the field");
  if (s.control.rendezvous.z() < s.control.z_min_m || s.control.rendezvous.z() > s.control.z_max_m)
    v.Fail("control.rendezvous.z_m", FormatDouble(s.control.rendezvous.z()),
           "must be in [control.z_min_m, control.z_max_m]");
  if (!inside(s.team.start_x_m, s.team.start_y_m))
    v.Fail("team.start_x_m", FormatDouble(s.team.start_x_m),
           "team start must lie inside the field");
  CheckBaselines(s, v);
  CheckFire(s, v);
}

// The radio, the beacons and the network lab's delay and partitions.
void CheckComm(const Scenario& s, Validator& v) {
  if (s.network.jitter_ms > s.network.delay_ms)
    v.Fail(
        "network.jitter_ms", FormatDouble(s.network.jitter_ms),
        "must not exceed network.delay_ms (a packet's delay is uniform in [delay - jitter, delay + "
        "jitter])");
  if (s.comm.beacon_period_s > 0) {
    const double k = std::round(s.comm.beacon_period_s / s.dt_s);
    if (k < 1 || std::fabs(k * s.dt_s - s.comm.beacon_period_s) > 1e-9 * s.comm.beacon_period_s)
      v.Fail("comm.beacon_period_s", FormatDouble(s.comm.beacon_period_s),
             "must be a whole number of steps (dt_s = " + FormatDouble(s.dt_s) + ")");
    if (s.comm.beacon_period_s > s.comm.max_age_s)
      v.Fail("comm.beacon_period_s", FormatDouble(s.comm.beacon_period_s),
             "must not exceed comm.max_age_s = " + FormatDouble(s.comm.max_age_s) +
                 " (a neighbour's state would expire before its next beacon)");
  }
  if (RadioByDistance(s.network) && s.comm.loss > 0)
    v.Fail("comm.loss", FormatDouble(s.comm.loss),
           "must be 0 with network.radio.model distance (the network applies the loss: "
           "network.loss at 0 m, network.radio.loss_at_range at the range)");
  for (size_t i = 0; i < s.network.partitions.size(); ++i) {
    const Partition& p = s.network.partitions[i];
    const std::string key = "network.partitions[" + std::to_string(i) + "]";
    if (!(p.from_s >= 0 && p.until_s > p.from_s))
      v.Fail(key + ".until_s", FormatDouble(p.until_s), "must be > from_s >= 0");
    if (p.groups.size() < 2)
      v.Fail(key + ".groups", std::to_string(p.groups.size()) + " groups",
             "must name at least 2 groups");
    std::set<int> seen;
    for (const auto& g : p.groups)
      for (int id : g) {
        if (id < 0 || id >= s.team.uavs)
          v.Fail(key + ".groups", std::to_string(id), "must be a UAV id in [0, team.uavs)");
        if (!seen.insert(id).second)
          v.Fail(key + ".groups", std::to_string(id), "is in two groups");
      }
  }
}

// The start disc grows with the team (control/initial_team.h); grown, it must fit the field.
void CheckStartDisc(const Scenario& s, Validator& v) {
  const double r = StartDiscRadius(s.team);
  if (r > s.team.start_radius_m &&
      (s.team.start_x_m - r < 0 || s.team.start_x_m + r > s.field.size_x_m ||
       s.team.start_y_m - r < 0 || s.team.start_y_m + r > s.field.size_y_m))
    v.Fail("team.uavs", std::to_string(s.team.uavs),
           "UAVs team.start_min_spacing_m = " + Short(s.team.start_min_spacing_m) +
               " m apart need a start disc of radius " + Short(std::ceil(r)) +
               " m around (team.start_x_m, team.start_y_m), which leaves the field: move the start "
               "point that far from every edge or lower team.start_min_spacing_m");
}

// Limited flight time: spares of the team, pads within hearing of each other and inside the
// field, and a battery that can fly the longest sortie.
void CheckBattery(const Scenario& s, Validator& v) {
  const BatteryConfig& b = s.battery;
  if (!b.enabled) return;
  if (b.spares >= s.team.uavs)
    v.Fail("battery.spares", std::to_string(b.spares),
           "must be below team.uavs (the spares are of the team)");
  if (s.team.start_min_spacing_m <= 0)
    v.Fail("team.start_min_spacing_m", FormatDouble(s.team.start_min_spacing_m),
           "must be > 0 with the battery (the pads are that far apart)");
  if (PadSpanM(s) > HearingRangeM(s))
    v.Fail("team.start_min_spacing_m", FormatDouble(s.team.start_min_spacing_m),
           "puts the pads " + Short(PadSpanM(s)) + " m apart, beyond the radio's range " +
               Short(HearingRangeM(s)) + " m: the UAVs on the pads must hear each other");
  for (int id : {0, s.team.uavs - 1}) {
    const Vec3 pad = PadOf(s, id);
    if (pad.x() < 0 || pad.y() < 0 || pad.x() > s.field.size_x_m || pad.y() > s.field.size_y_m)
      v.Fail("team.start_x_m", FormatDouble(s.team.start_x_m),
             "puts the pads of the battery off the field");
  }
  const double need = SortieWh(s) + b.reserve_wh;
  if (b.capacity_wh <= need)
    v.Fail("battery.capacity_wh", FormatDouble(b.capacity_wh),
           "cannot fly from the base to the farthest ignition and back: that needs " + Short(need) +
               " Wh with battery.reserve_wh");
}

}  // namespace

void ValidateScenario(const Scenario& scenario, const std::string& source) {
  Scenario s = scenario;
  Validator v(source);
  VisitScenario(s, v);
  CheckGeometry(s, v);
  CheckPlaces(s, v);
  CheckComm(s, v);
  CheckStartDisc(s, v);
  CheckBattery(s, v);
}

std::string ScenarioWarnings(const Scenario& s) {
  std::ostringstream out;
  const double t1 = std::tan(s.camera.theta1_deg * M_PI / 180);
  const double t2 = std::tan(s.camera.theta2_deg * M_PI / 180);
  const double zsum = s.comm.range_m / std::sqrt(t1 * t1 + t2 * t2);
  if (2 * s.control.z_max_m > zsum)
    out << "warning: comm.range_m = " << s.comm.range_m
        << " cannot guarantee that UAVs with overlapping FOVs hear each other above z_i + z_j = "
        << zsum << " m (eq. 15); control.z_max_m = " << s.control.z_max_m << "\n";
  return out.str();
}

namespace {

// Each --set over the file's keys: a map is its sub-keys, anything else the key's value.
void ApplySets(const std::vector<KeyValue>& sets, const std::string& source,
               std::map<std::string, YAML::Node>* flat) {
  for (const auto& [key, text] : sets) {
    YAML::Node value;
    try {
      value = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw ConfigError("--set " + key + "=" + text + ": not valid YAML: " + e.what(), key, text,
                        "must be valid YAML");
    }
    if (value.IsNull())
      throw ConfigError("--set " + key + "=" + text + ": has no value", key, text, "has no value");
    if (value.IsMap()) {
      Flatten(value, key + ".", source, flat);
    } else {
      YAML::Node wrapper;
      wrapper[key] = value;  // the same rule for lists as in a file
      Flatten(wrapper, "", source, flat);
    }
  }
}

}  // namespace

KeyValue ParseKeyValue(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set " + text + ": must be KEY=VALUE (a scenario key, e.g. seed=3)",
                      "--set", text, "must be KEY=VALUE");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

Scenario LoadScenarioFromString(const std::string& yaml_text, const std::string& source,
                                const std::vector<KeyValue>& sets) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": not valid YAML: " + e.what());
  }
  Scenario s = DefaultScenario();
  if (root.IsNull() && sets.empty()) {
    ValidateScenario(s, source);
    return s;
  }
  if (!root.IsNull() && !root.IsMap())
    throw ConfigError(source + ": the top level must be a map of scenario keys");
  std::map<std::string, YAML::Node> flat;
  if (!root.IsNull()) Flatten(root, "", source, &flat);
  ApplySets(sets, source, &flat);
  Loader loader(std::move(flat), source);
  VisitScenario(s, loader);
  loader.CheckAllUsed();
  ValidateScenario(s, source);
  return s;
}

Scenario LoadScenarioFile(const std::string& path, const std::vector<KeyValue>& sets) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open scenario file");
  std::stringstream buf;
  buf << in.rdbuf();
  return LoadScenarioFromString(buf.str(), sets.empty() ? path : path + " + --set", sets);
}

std::string DumpScenario(const Scenario& scenario) {
  Scenario s = scenario;
  Dumper d;
  VisitScenario(s, d);
  return d.Text();
}

std::string DumpScenarioJson(const Scenario& scenario) {
  Scenario s = scenario;
  JsonDumper d;
  VisitScenario(s, d);
  return d.Text();
}

std::string CheckResultJson(const std::exception* error) {
  nlohmann::ordered_json j;
  j["ok"] = error == nullptr;
  if (error) {
    const auto* c = dynamic_cast<const ConfigError*>(error);
    j["key"] = c && !c->key().empty() ? nlohmann::ordered_json(c->key()) : nullptr;
    j["value"] = c && c->value() ? nlohmann::ordered_json(*c->value()) : nullptr;
    j["rule"] = c && !c->rule().empty() ? nlohmann::ordered_json(c->rule()) : nullptr;
    j["message"] = error->what();
  }
  return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

}  // namespace wildfire
