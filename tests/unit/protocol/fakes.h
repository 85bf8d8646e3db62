// Fakes for the protocol tests: outboxes that keep what was sent, and a small scenario.
#pragma once

#include <vector>

#include "config/scenario.h"
#include "protocol/messages.h"
#include "protocol/timeouts.h"
#include "protocol/transport.h"

namespace wildfire::testing {

struct FakeClockOutbox : ClockOutbox {
  void SendTile(const TileMsg& t) override {
    tiles.push_back(t);
    last_tile_revision = t.revision;
  }
  void SendTick(const TickMsg& t) override { ticks.push_back(t); }
  void SendRadio(const RadioMsg& r) override { radios.push_back(r); }
  std::vector<RadioMsg> RadiosTo(int id) const {
    std::vector<RadioMsg> out;
    for (const auto& r : radios)
      if (r.receiver == id) out.push_back(r);
    return out;
  }
  void Clear() {
    tiles.clear();
    ticks.clear();
    radios.clear();
  }
  int last_tile_revision = -1;  // survives Clear()
  std::vector<TileMsg> tiles;
  std::vector<TickMsg> ticks;
  std::vector<RadioMsg> radios;
};

struct FakeAgentOutbox : AgentOutbox {
  void SendState(const StateMsg& m) override { sent.push_back(m); }
  std::vector<StateMsg> sent;
};

struct FakeStationOutbox : StationOutbox {
  void SendStatus(const StationMsg& m) override { sent.push_back(m); }
  std::vector<StationMsg> sent;
};

// A 256 m field (16 tiles of 64 cells at 1 m... here 4 x 4 tiles), 3 UAVs, 40 steps, a frame
// every 5.
inline Scenario SmallScenario(int uavs = 3, int steps = 40) {
  Scenario s;
  s.field.size_x_m = s.field.size_y_m = 256;
  s.fire.ignition.x_m = s.fire.ignition.y_m = 128;
  s.team.uavs = uavs;
  s.team.start_x_m = s.team.start_y_m = 100;
  s.control.rendezvous = Vec3(128, 128, 60);
  s.steps = steps;
  s.fire.publish_every = 5;
  return s;
}

inline ProtocolTimeouts TestTimeouts() {
  ProtocolTimeouts t;
  t.deadline_s = 1.0;
  t.startup_deadline_s = 10.0;
  t.startup_grace_steps = 0;
  t.startup_s = 30.0;
  t.station_timeout_s = 10.0;
  return t;
}

inline Sender AgentSender(int id) { return {100u + id, 1000u + id}; }
inline Sender StationSender() { return {77, 777}; }

inline StateMsg Join(int id, int view_revision = -1) {
  StateMsg m;
  m.state.id = id;
  m.join = true;
  m.view_revision = view_revision;
  return m;
}

inline StateMsg StateOf(int id, int step) {
  StateMsg m;
  m.state.id = id;
  m.state.step = step;
  m.state.p = Vec3(100 + 10 * id, 100, 20);
  return m;
}

}  // namespace wildfire::testing
