// The DDS transport of the protocol, both modes: each process's role
// (common/protocol/roles.h) sends through its link and is fed by it. A link
// owns the role's writers and readers; every sample comes in by one path
// (Inbound): taken, converted into a core message (convert.h), its sender
// checked, then delivered or dropped and counted in the link's one DropCount.
// What only the clock may send (ticks, tiles, radio) is accepted only from the
// clock's participant, a state of uav I only from a writer in partition uav_I
// (DdsNode::SpeaksFor).
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <vector>

#include "config/mode.h"
#include "dds/dds_node.h"
#include "model/coverage.h"
#include "protocol/roles.h"
#include "protocol/transport.h"
#include "protocol/view_assembler.h"

namespace wildfire {

// Counts the samples a link dropped, and remembers why the last one was;
// `forward`, when set, hears each drop too (the clock counts them in its ticks).
struct DropCount {
  uint64_t count = 0;
  std::string last;
  std::function<void(const std::string&)> forward;
  void Add(const std::string& why) {
    ++count;
    last = why;
    if (forward) forward(why);
  }
};

// The one inbound path: reader, conversion, sender check, delivery or the drop sink.
class Inbound {
 public:
  Inbound(const DdsNode& node, const Scenario& s, DropCount* drops);
  // Takes every sample of `reader` (of topic T), converts it to the topic's core
  // message (dds/topic_types.h), checks its sender by the topic's origin
  // (dds/topics.h) and hands it to `deliver(core, info)`; a malformed sample or
  // a foreign sender is counted in the drop sink, named by the row's `what`. A
  // state from a writer not yet discovered is ignored, not counted: its sender
  // cannot be checked yet (UDP delivers before discovery is told).
  template <Topic T, class Deliver>
  void Take(dds::DataReader* reader, Deliver deliver);

 private:
  // The topic's FromMsg (dds/convert.h), given what it checks against: the team's size,
  // the grid, or both.
  template <class Msg, class Core>
  bool Decode(const Msg& m, Core* out, std::string* why) const;
  // Whether the sender may send `core`; else *why names the sender's fault.
  template <class Core>
  bool Allowed(Origin origin, const dds::SampleInfo& info, const Core& core,
               std::string* why) const;

  const DdsNode& node_;
  int team_;
  GridSpec grid_;
  DropCount* drops_;
};

// What every link is to the session that drives it (dds/session.h).
class Link {
 public:
  virtual ~Link() = default;
  // Feeds the role it is attached to every sample and reader match that arrived.
  virtual void Drain(double now_s) = 0;
  // Waits (bounded) until the peers acknowledged what was sent.
  virtual void Flush(double timeout_s) = 0;
  // Whether every endpoint matched its peers; else *missing says which did not.
  virtual bool Discovered(std::string* missing) const = 0;
  ReaderWait& wait() { return wait_; }
  const DropCount& drops() const { return drops_; }

 protected:
  ReaderWait wait_;
  DropCount drops_;
};

class ClockLink : public Link, public ClockOutbox {
 public:
  ClockLink(DdsNode& node, const Scenario& s, Mode mode);
  // The clock the samples go to; it counts the link's drops in its ticks.
  void Attach(ClockRole* clock);
  void SendTile(const TileMsg& tile) override;
  void SendTick(const TickMsg& tick) override;
  void SendRadio(const RadioMsg& radio) override;
  void Drain(double now_s) override;
  void Flush(double timeout_s) override;
  bool Discovered(std::string* missing) const override;

 private:
  DdsNode& node_;
  GridSpec grid_;
  Inbound in_;
  ClockRole* clock_ = nullptr;
  dds::DataWriter* tick_writer_;
  dds::DataWriter* tile_writer_;
  std::vector<dds::DataWriter*> radio_writers_;  // by receiver
  dds::DataReader* state_reader_;
  dds::DataReader* station_reader_;
};

class AgentLink : public Link, public AgentOutbox {
 public:
  // Free running: ticks and the peers' states (wildfire/peer_state) in place
  // of the radio, and a best-effort state writer; `range_filter`: the peers'
  // states through the range filter (interest management, RangeFilterFactory).
  AgentLink(DdsNode& node, const Scenario& s, int id, Mode mode = Mode::kLockstep,
            bool range_filter = true);
  void Attach(AgentRole* agent, ViewAssembler* view);
  void SendState(const StateMsg& state) override;
  void Drain(double now_s) override;
  // Waits (bounded) until the clock and the station acknowledged every state sent.
  void Flush(double timeout_s) override;
  // The state writer matched two readers (the fire server's and the station's),
  // the radio or tick reader and the tile reader the fire server's writer.
  bool Discovered(std::string* missing) const override;
  // How the clock names this agent's state writer (Sender::writer).
  uint64_t self_writer() const;
  // How often the range filter was moved (each move is a discovery update).
  long filter_moves() const { return filter_moves_; }
  // The network lab's delay (network.delay_ms, wall seconds): every peer state
  // is handed to the agent this long after it arrived: a delay at the receiver,
  // for runs without the lab's delay stage (netlab/delay_stage.cc), which delays
  // the packets themselves.
  void SetNetworkDelay(double delay_s);
  // Free-running best-effort writes that failed (counted, not fatal).
  long write_failures() const { return write_failures_; }

 private:
  DdsNode& node_;
  Scenario s_;
  Inbound in_;
  AgentRole* agent_ = nullptr;
  ViewAssembler* view_ = nullptr;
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
};

class StationLink : public Link, public StationOutbox {
 public:
  StationLink(DdsNode& node, const Scenario& s, Mode mode = Mode::kLockstep);
  void Attach(StationRole* station, ViewAssembler* view);
  void SendStatus(const StationMsg& status) override;
  void Drain(double now_s) override;
  // Waits (bounded) until the clock acknowledged the last status.
  void Flush(double timeout_s) override;
  // The station writer matched the fire server's reader, and the tick and tile
  // readers its writers.
  bool Discovered(std::string* missing) const override;

 private:
  Inbound in_;
  StationRole* station_ = nullptr;
  ViewAssembler* view_ = nullptr;
  dds::DataWriter* status_writer_;
  dds::DataReader* tick_reader_;
  dds::DataReader* tile_reader_;
  dds::DataReader* state_reader_;
};

}  // namespace wildfire
