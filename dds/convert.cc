#include "dds/convert.h"

#include <algorithm>
#include <cmath>

#include "control/battery.h"

namespace wildfire {
namespace {

msg::Vec3m V(const Vec3& a) {
  msg::Vec3m m;
  m.x_m(a.x());
  m.y_m(a.y());
  m.z_m(a.z());
  return m;
}
constexpr uint8_t kMaxPhase = static_cast<uint8_t>(Phase::kReady);
Vec3 V(const msg::Vec3m& m) { return Vec3(m.x_m(), m.y_m(), m.z_m()); }
bool Finite(const msg::Vec3m& m) {
  return std::isfinite(m.x_m()) && std::isfinite(m.y_m()) && std::isfinite(m.z_m());
}

msg::UavState ToMsg(const UavState& u) {
  msg::UavState m;
  m.uav_id(static_cast<uint16_t>(u.id));
  m.step(u.step);
  m.p(V(u.p));
  m.v(V(u.v));
  m.pd(V(u.pd));
  m.has_pd(u.has_pd);
  m.airborne(u.airborne);
  m.zeta(static_cast<uint8_t>(u.zeta));
  m.neighbors(static_cast<uint16_t>(u.neighbors));
  m.sensing_neighbors(static_cast<uint16_t>(u.sensing_neighbors));
  m.local_cost(u.local_cost);
  m.grad(V(u.grad));
  m.msgs_delivered(static_cast<uint32_t>(u.msgs_delivered));
  m.msgs_dropped(static_cast<uint32_t>(u.msgs_dropped));
  m.phase(static_cast<uint8_t>(u.phase));
  m.energy_wh(u.energy_wh);
  return m;
}

bool FromMsg(const msg::UavState& m, int team_size, UavState* out, std::string* why) {
  const std::string who = "uav " + std::to_string(m.uav_id());
  if (m.uav_id() >= team_size) {
    *why = "uav_id " + std::to_string(m.uav_id()) + " outside the team [0, " +
           std::to_string(team_size) + ")";
    return false;
  }
  if (!Finite(m.p()) || !Finite(m.v()) || !Finite(m.pd()) || !Finite(m.grad()) ||
      !std::isfinite(m.local_cost()) || !std::isfinite(m.energy_wh())) {
    *why = "non-finite value from " + who;
    return false;
  }
  if (m.zeta() > 1 || m.step() < 0 || m.phase() > kMaxPhase) {
    *why = "zeta, step or phase out of range from " + who;
    return false;
  }
  UavState u;
  u.id = m.uav_id();
  u.step = m.step();
  u.p = V(m.p());
  u.v = V(m.v());
  u.pd = V(m.pd());
  u.has_pd = m.has_pd();
  u.airborne = m.airborne();
  u.zeta = m.zeta();
  u.neighbors = m.neighbors();
  u.sensing_neighbors = m.sensing_neighbors();
  u.local_cost = m.local_cost();
  u.grad = V(m.grad());
  u.msgs_delivered = static_cast<int>(m.msgs_delivered());
  u.msgs_dropped = static_cast<int>(m.msgs_dropped());
  u.phase = m.phase();
  u.energy_wh = m.energy_wh();
  *out = u;
  return true;
}

msg::FrameRef ToMsg(const FrameRef& f) {
  msg::FrameRef m;
  m.revision(f.revision);
  m.epoch(f.epoch);
  m.decay_scale(f.decay_scale);
  m.tiles_in_revision(static_cast<uint32_t>(f.tiles_in_revision));
  m.tiles_in_epoch(static_cast<uint32_t>(f.tiles_in_epoch));
  return m;
}

bool FromMsg(const msg::FrameRef& m, int step, const GridSpec& grid, FrameRef* out,
             std::string* why) {
  if (m.revision() < 0 || m.revision() > step || m.epoch() < 0 || !std::isfinite(m.decay_scale()) ||
      m.decay_scale() <= 0 || m.tiles_in_revision() > m.tiles_in_epoch() ||
      m.tiles_in_epoch() > static_cast<uint32_t>(grid.tiles())) {
    *why = "a malformed frame (revision " + std::to_string(m.revision()) + " at step " +
           std::to_string(step) + ")";
    return false;
  }
  out->revision = m.revision();
  out->epoch = m.epoch();
  out->decay_scale = m.decay_scale();
  out->tiles_in_revision = static_cast<int>(m.tiles_in_revision());
  out->tiles_in_epoch = static_cast<int>(m.tiles_in_epoch());
  return true;
}

}  // namespace

msg::StateSample ToMsg(const StateMsg& s) {
  msg::StateSample m;
  m.uav_id(static_cast<uint16_t>(s.state.id));
  m.state(ToMsg(s.state));
  m.view_revision(s.view_revision);
  m.join(s.join);
  m.waiting_view(s.waiting_view);
  m.fov_half_x_m(s.fov_half_x_m);
  m.fov_half_y_m(s.fov_half_y_m);
  for (const LinkStat& l : s.links) {
    msg::LinkStat x;
    x.sender(static_cast<uint16_t>(l.sender));
    x.heard(static_cast<uint32_t>(l.heard));
    x.latency_sum_s(l.latency_sum_s);
    x.age_s(l.age_s);
    m.links().push_back(x);
  }
  m.overruns(s.overruns);
  return m;
}

bool FromMsg(const msg::StateSample& m, int team_size, StateMsg* out, std::string* why) {
  if (m.uav_id() != m.state().uav_id()) {
    *why = "a state sample keyed " + std::to_string(m.uav_id()) + " holds uav " +
           std::to_string(m.state().uav_id());
    return false;
  }
  StateMsg s;
  if (!FromMsg(m.state(), team_size, &s.state, why)) return false;
  if (m.view_revision() < -1) {
    *why = "view_revision out of range from uav " + std::to_string(m.uav_id());
    return false;
  }
  s.view_revision = m.view_revision();
  s.join = m.join();
  s.waiting_view = m.waiting_view();
  if (s.join && s.waiting_view) {
    *why = "a state sample from uav " + std::to_string(m.uav_id()) + " both joins and waits";
    return false;
  }
  if (m.links().size() > static_cast<size_t>(team_size) || m.overruns() < 0) {
    *why = "a malformed link report from uav " + std::to_string(m.uav_id());
    return false;
  }
  for (const auto& l : m.links()) {
    if (l.sender() >= team_size || !std::isfinite(l.latency_sum_s()) || l.latency_sum_s() < 0 ||
        !std::isfinite(l.age_s()) || l.age_s() < -1) {
      *why = "a malformed link report from uav " + std::to_string(m.uav_id());
      return false;
    }
    s.links.push_back({l.sender(), static_cast<int>(l.heard()), l.latency_sum_s(), l.age_s()});
  }
  s.overruns = m.overruns();
  *out = std::move(s);
  return true;
}

msg::PeerState ToPeerMsg(const StateMsg& s) {
  msg::PeerState m;
  m.uav_id(static_cast<uint16_t>(s.state.id));
  m.step(s.state.step);
  m.p(V(s.state.p));
  m.phase(static_cast<uint8_t>(s.state.phase));
  return m;
}

bool FromMsg(const msg::PeerState& m, int team_size, StateMsg* out, std::string* why) {
  if (m.uav_id() >= team_size) {
    *why = "a peer state of uav_id " + std::to_string(m.uav_id()) + " outside the team [0, " +
           std::to_string(team_size) + ")";
    return false;
  }
  if (!Finite(m.p()) || m.step() < 0 || m.phase() > kMaxPhase) {
    *why = "a peer state with a non-finite position, a negative step or a bad phase from uav " +
           std::to_string(m.uav_id());
    return false;
  }
  StateMsg s;
  s.state.id = m.uav_id();
  s.state.step = m.step();
  s.state.p = V(m.p());
  s.state.phase = m.phase();
  *out = std::move(s);
  return true;
}

msg::Tick ToMsg(const TickMsg& t) {
  msg::Tick m;
  m.step(t.step);
  m.frame(ToMsg(t.frame));
  for (const RosterEntry& r : t.roster) {
    msg::RosterEntry e;
    e.uav_id(static_cast<uint16_t>(r.id));
    e.owner(r.owner);
    m.roster().push_back(e);
  }
  for (const UavState& u : t.states) m.states().push_back(ToMsg(u));
  m.done(t.done);
  m.dropped_samples(t.dropped_samples);
  return m;
}

bool FromMsg(const msg::Tick& m, int team_size, const GridSpec& grid, TickMsg* out,
             std::string* why) {
  TickMsg t;
  t.step = m.step();
  if (t.step < 0) {
    *why = "a tick with a negative step";
    return false;
  }
  if (!FromMsg(m.frame(), t.step, grid, &t.frame, why)) return false;
  if (m.roster().size() > static_cast<size_t>(team_size) || m.states().size() > m.roster().size()) {
    *why = "a tick with a roster larger than the team";
    return false;
  }
  int last = -1;
  for (const auto& e : m.roster()) {
    if (e.uav_id() >= team_size || static_cast<int>(e.uav_id()) <= last) {
      *why = "a tick whose roster is not distinct ascending ids of the team";
      return false;
    }
    last = e.uav_id();
    t.roster.push_back({static_cast<int>(e.uav_id()), e.owner()});
  }
  for (const auto& a : m.states()) {
    UavState u;
    if (!FromMsg(a, team_size, &u, why)) return false;
    bool member = false;
    for (const RosterEntry& r : t.roster) member |= r.id == u.id;
    if (!member || u.step != t.step) {
      *why = "a tick with a state of uav " + std::to_string(u.id) + " outside its roster or step";
      return false;
    }
    t.states.push_back(u);
  }
  t.done = m.done();
  t.dropped_samples = m.dropped_samples();
  *out = std::move(t);
  return true;
}

msg::Radio ToMsg(const RadioMsg& r) {
  msg::Radio m;
  m.receiver(static_cast<uint16_t>(r.receiver));
  m.step(r.step);
  m.frame(ToMsg(r.frame));
  m.status(static_cast<uint8_t>(r.status));
  m.owner(r.owner);
  m.done(r.done);
  if (r.admit) m.admit().push_back(ToMsg(*r.admit));
  for (const NeighborPose& n : r.heard) {
    msg::NeighborPose p;
    p.uav_id(static_cast<uint16_t>(n.id));
    p.p(V(n.p));
    p.phase(static_cast<uint8_t>(n.phase));
    m.heard().push_back(p);
  }
  m.dropped(static_cast<uint32_t>(r.dropped));
  return m;
}

bool FromMsg(const msg::Radio& m, int team_size, const GridSpec& grid, RadioMsg* out,
             std::string* why) {
  RadioMsg r;
  if (m.receiver() >= team_size || m.step() < 0 || m.status() > 2 ||
      m.heard().size() > static_cast<size_t>(team_size)) {
    *why = "a malformed radio sample for uav " + std::to_string(m.receiver());
    return false;
  }
  r.receiver = m.receiver();
  r.step = m.step();
  r.status = static_cast<RadioStatus>(m.status());
  // A drop notice names no frame.
  if (r.status != RadioStatus::kDropped && !FromMsg(m.frame(), r.step, grid, &r.frame, why))
    return false;
  r.owner = m.owner();
  r.done = m.done();
  if (!m.admit().empty()) {
    UavState u;
    if (!FromMsg(m.admit()[0], team_size, &u, why)) return false;
    if (u.id != r.receiver || u.step != r.step) {
      *why = "a radio sample admitting another uav or step";
      return false;
    }
    r.admit = u;
  }
  for (const auto& p : m.heard()) {
    if (p.uav_id() >= team_size || !Finite(p.p()) || p.phase() > kMaxPhase) {
      *why = "a radio sample with a bad neighbour";
      return false;
    }
    r.heard.push_back({static_cast<int>(p.uav_id()), V(p.p()), p.phase()});
  }
  // With the shared channel a step can settle every sender's queue at once (RadioMedium).
  const uint64_t most = static_cast<uint64_t>(team_size) * (kMaxQueuePackets + 1ULL);
  r.dropped = static_cast<int>(std::min<uint64_t>({m.dropped(), most, 0x7fffffffULL}));
  *out = std::move(r);
  return true;
}

msg::FireTile ToMsg(const TileMsg& t, const GridSpec& g) {
  msg::FireTile m;
  m.tile_id(static_cast<uint16_t>(t.tile_id));
  m.revision(t.revision);
  m.epoch(t.epoch);
  m.batch_tiles(static_cast<uint32_t>(t.batch_tiles));
  m.prev_batch(t.prev_batch);
  m.origin_x_m((t.tile_id % g.tiles_x) * g.tile_cells * g.cell_m);
  m.origin_y_m((t.tile_id / g.tiles_x) * g.tile_cells * g.cell_m);
  m.cell_m(g.cell_m);
  m.width(static_cast<uint16_t>(g.tile_cells));
  m.height(static_cast<uint16_t>(g.tile_cells));
  m.samples(t.samples);
  return m;
}

bool FromMsg(const msg::FireTile& t, const GridSpec& g, TileMsg* out, std::string* why) {
  const std::string tile = "tile " + std::to_string(t.tile_id());
  if (t.tile_id() >= g.tiles()) {
    *why = "tile_id " + std::to_string(t.tile_id()) + " outside [0, " + std::to_string(g.tiles()) +
           ")";
    return false;
  }
  const size_t n = static_cast<size_t>(g.tile_cells) * g.tile_cells;
  if (t.width() != g.tile_cells || t.height() != g.tile_cells || t.samples().size() != n) {
    *why = tile + " is " + std::to_string(t.width()) + "x" + std::to_string(t.height()) + " with " +
           std::to_string(t.samples().size()) + " samples; expected " +
           std::to_string(g.tile_cells) + "x" + std::to_string(g.tile_cells);
    return false;
  }
  if (t.cell_m() != g.cell_m ||
      t.origin_x_m() != (t.tile_id() % g.tiles_x) * g.tile_cells * g.cell_m ||
      t.origin_y_m() != (t.tile_id() / g.tiles_x) * g.tile_cells * g.cell_m) {
    *why = tile + " has the wrong origin or cell size";
    return false;
  }
  if (t.revision() < 0 || t.epoch() < 0 || t.prev_batch() < -1 || t.prev_batch() >= t.revision() ||
      t.batch_tiles() < 1 || t.batch_tiles() > static_cast<uint32_t>(g.tiles())) {
    *why = tile + " has a bad revision, epoch or batch";
    return false;
  }
  for (float v : t.samples())
    if (!std::isfinite(v) || v < 0) {
      *why = tile + " has a negative or non-finite sample";
      return false;
    }
  out->tile_id = t.tile_id();
  out->revision = t.revision();
  out->epoch = t.epoch();
  out->batch_tiles = static_cast<int>(t.batch_tiles());
  out->prev_batch = t.prev_batch();
  out->samples = t.samples();
  return true;
}

msg::StationStatus ToMsg(const StationMsg& s) {
  msg::StationStatus m;
  m.ready(s.ready);
  for (const RosterEntry& e : s.heard) {
    msg::RosterEntry r;
    r.uav_id(static_cast<uint16_t>(e.id));
    r.owner(e.owner);
    m.heard().push_back(r);
  }
  m.held_batch(s.held_batch);
  m.recorded_step(s.recorded_step);
  return m;
}

bool FromMsg(const msg::StationStatus& m, int team_size, StationMsg* out, std::string* why) {
  if (m.held_batch() < -1 || m.recorded_step() < -1 ||
      m.heard().size() > 8 * static_cast<size_t>(team_size)) {
    *why = "a malformed station status";
    return false;
  }
  StationMsg s;
  s.ready = m.ready();
  for (const auto& e : m.heard()) {
    if (e.uav_id() >= team_size) {
      *why = "a station status naming uav " + std::to_string(e.uav_id()) + " outside the team";
      return false;
    }
    s.heard.push_back({static_cast<int>(e.uav_id()), e.owner()});
  }
  s.held_batch = m.held_batch();
  s.recorded_step = m.recorded_step();
  *out = std::move(s);
  return true;
}

}  // namespace wildfire
