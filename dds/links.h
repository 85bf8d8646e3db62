// The DDS transport of the lockstep protocol: each process's protocol object
// (common/protocol) sends through a link and is fed by it. A link owns the
// role's writers and readers, turns samples into core messages (convert.h),
// drops and counts the bad ones, and accepts what only the clock may send
// (ticks, tiles, radio) only from the clock's participant, and a state of uav
// I only from a writer in partition uav_I (DdsNode::SpeaksFor).
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "dds_node.h"
#include "model/coverage.h"
#include "protocol/agent_loop.h"
#include "protocol/free_running.h"
#include "protocol/station.h"
#include "protocol/transport.h"
#include "protocol/view_assembler.h"
#include "protocol/world_clock.h"

namespace wildfire {

// Counts the samples a link dropped, and remembers why the last one was.
struct DropCount {
  uint64_t count = 0;
  std::string last;
  void Add(const std::string& why) {
    ++count;
    last = why;
  }
};

class ClockLink : public ClockOutbox {
 public:
  ClockLink(DdsNode& node, const Scenario& s, bool free_running);
  void SendTile(const TileMsg& tile) override;
  void SendTick(const TickMsg& tick) override;
  void SendRadio(const RadioMsg& radio) override;
  // Feeds the clock every sample and reader match that arrived.
  void Drain(WorldClock* clock, double now_s) { DrainInto(clock, now_s); }
  void Drain(FreeRunningFire* fire, double now_s) { DrainInto(fire, now_s); }
  // Waits (bounded) until every matched reader acknowledged what was sent.
  void Flush(double timeout_s);
  ReaderWait& wait() { return wait_; }

 private:
  template <class Clock>
  void DrainInto(Clock* clock, double now_s);

  DdsNode& node_;
  Scenario s_;
  GridSpec grid_;
  dds::DataWriter* tick_writer_;
  dds::DataWriter* tile_writer_;
  std::vector<dds::DataWriter*> radio_writers_;  // by receiver
  dds::DataReader* state_reader_;
  dds::DataReader* station_reader_;
  ReaderWait wait_;
};

class AgentLink : public AgentOutbox {
 public:
  // `free_running`: ticks and the peers' states (wildfire/peer_state) in place
  // of the radio, and a best-effort state writer; `range_filter`: the peers'
  // states through the range filter (interest management, RangeFilterFactory).
  AgentLink(DdsNode& node, const Scenario& s, int id, bool free_running = false,
            bool range_filter = true);
  void SendState(const StateMsg& state) override;
  void Drain(AgentLoop* agent, ViewAssembler* view, double now_s);
  void Drain(FreeRunningAgent* agent, ViewAssembler* view, double now_s);
  // Waits (bounded) until the clock and the station acknowledged every state sent.
  void Flush(double timeout_s);
  // Whether every endpoint matched its peers: the state writer two readers (the
  // fire server's and the station's), the radio or tick reader and the tile
  // reader the fire server's writer. Else *missing says which did not.
  bool Discovered(std::string* missing) const;
  // How the clock names this agent's state writer (Sender::writer).
  uint64_t self_writer() const;
  ReaderWait& wait() { return wait_; }
  const DropCount& drops() const { return drops_; }
  // How often the range filter was moved (each move is a discovery update).
  long filter_moves() const { return filter_moves_; }
  // The network lab's delay (network.delay_ms, wall seconds): every peer state
  // is handed to the agent this long after it arrived. This kernel has no netem
  // and no nftables queue, so the delay is emulated here, at the receiver.
  void SetNetworkDelay(double delay_s);
  // Free-running best-effort writes that failed (counted, not fatal).
  long write_failures() const { return write_failures_; }

 private:
  DdsNode& node_;
  Scenario s_;
  GridSpec grid_;
  Camera cam_;
  dds::DataWriter* state_writer_;
  dds::DataReader* radio_reader_ = nullptr;
  dds::DataReader* tick_reader_ = nullptr;
  dds::DataReader* peer_reader_ = nullptr;
  dds::DataWriter* peer_writer_ = nullptr;
  dds::DataReader* tile_reader_;
  double filter_radius_m_;
  bool filtered_ = false;
  Vec3 filter_centre_ = Vec3::Zero();
  long filter_moves_ = 0;
  long write_failures_ = 0;
  double net_delay_s_ = 0;
  struct Delayed {
    double due_s, sent_s;
    StateMsg state;
  };
  std::deque<Delayed> delayed_;
  ReaderWait wait_;
  DropCount drops_;
  void DrainTiles(ViewAssembler* view);
};

class StationLink : public StationOutbox {
 public:
  StationLink(DdsNode& node, const Scenario& s, bool free_running = false);
  void SendStatus(const StationMsg& status) override;
  void Drain(Station* station, ViewAssembler* view, double now_s) {
    DrainInto(station, view, now_s);
  }
  void Drain(FreeRunningStation* station, ViewAssembler* view, double now_s) {
    DrainInto(station, view, now_s);
  }
  // Waits (bounded) until the clock acknowledged the last status.
  void Flush(double timeout_s);
  // Whether the station writer matched the fire server's reader and the tick and
  // tile readers its writers; else *missing says which did not.
  bool Discovered(std::string* missing) const;
  ReaderWait& wait() { return wait_; }
  const DropCount& drops() const { return drops_; }

 private:
  template <class S>
  void DrainInto(S* station, ViewAssembler* view, double now_s);

  DdsNode& node_;
  Scenario s_;
  GridSpec grid_;
  dds::DataWriter* status_writer_;
  dds::DataReader* tick_reader_;
  dds::DataReader* tile_reader_;
  dds::DataReader* state_reader_;
  ReaderWait wait_;
  DropCount drops_;
};

}  // namespace wildfire
