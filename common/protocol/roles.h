// The three roles, as both modes implement them (lockstep/ and free_running/).
// A role is fed the messages it accepts as method calls, sends through its
// outbox (transport.h), and is driven by Poll(now), which returns when it wants
// to be polled again at the latest. The DDS processes (dds/session.h) and
// wildfire_sim drive every role through these interfaces alone.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "protocol/messages.h"
#include "protocol/transport.h"

namespace wildfire {

// Where a role's run stands.
enum class RunState {
  kStarting,   // joining, or waiting for the start
  kRunning,    // flying, recording, stepping the fire
  kDone,       // the run ended as it should
  kFailed,     // the run cannot go on (Why() says why)
  kRefused,    // an agent whose id another process flies
  kClockLost,  // heard no fire server for ProtocolTimeouts::clock_silence_s
};

class ProtocolRole {
 public:
  static constexpr double kNever = std::numeric_limits<double>::infinity();
  virtual ~ProtocolRole() = default;
  // Runs the protocol as far as the messages so far allow.
  virtual double Poll(double now_s) = 0;
  virtual RunState run_state() const = 0;
  // Why it stopped (kFailed, kRefused, kClockLost); else "" or what it waits for.
  virtual std::string Why() const = 0;
  // Lines for a person (start-up, drops, joins), oldest first.
  virtual std::vector<std::string> TakeLog() = 0;
  // Since when a starting role knows the run goes on without it, or a negative
  // value: a lockstep agent that hears the running clock call it pending, or
  // that has heard no radio for the whole start-up time. The secured start-up
  // watchdog (dds/discovery_watchdog.h) replaces a participant left out that
  // long: its own endpoints matched, but the far side never matched them.
  virtual double LeftOutSince() const { return -1; }
};

// The fire server's role: the fire, the frames, the start (and in lockstep the
// roster, the deadlines and the radio medium).
class ClockRole : public ProtocolRole {
 public:
  // An agent's state (or join).
  virtual void OnState(const StateMsg& m, const Sender& from, double now_s) = 0;
  // A station's report of what it holds.
  virtual void OnStation(const StationMsg& m, const Sender& from, double now_s) = 0;
  // The transport saw a reader of `participant` match (or unmatch) one of the clock's writers.
  virtual void OnMatched(ClockEndpoint endpoint, uint64_t participant, bool matched) = 0;
  // A sample the transport dropped (malformed, or from a foreign writer): counted in the ticks.
  virtual void CountDropped(const std::string& why) = 0;
  virtual int step() const = 0;
  virtual uint64_t dropped() const = 0;
  virtual const std::string& last_drop() const = 0;
  // Whether every station the clock waits for has recorded the last step (the
  // clock's process stays until then, so nothing is lost at shutdown).
  virtual bool StationsDone() const = 0;
};

// A UAV agent's role. Each mode's transport subscribes only to what its agents
// accept: a lockstep agent is fed radio, a free-running one ticks and peer
// states; the other events are never called (their defaults do nothing).
class AgentRole : public ProtocolRole {
 public:
  // Lockstep: what the medium delivered to this agent for step k.
  virtual void OnRadio(const RadioMsg&, double /*now_s*/) {}
  // Free running: a tick of the fire server (the start, each frame, the end).
  virtual void OnTick(const TickMsg&, double /*now_s*/) {}
  // Free running: a peer's state as it arrived; `age_s` is how old it was then [wall s].
  virtual void OnPeerState(const StateMsg&, double /*age_s*/, double /*now_s*/) {}
  virtual const UavState& state() const = 0;
  // One line on the agent's run for its log at the end ("" when there is nothing to say).
  virtual std::string Report() const { return ""; }
};

// The ground station's role: it hears every tick, tile and state and writes rows.
class StationRole : public ProtocolRole {
 public:
  // The transport: this station's readers have matched the clock's writers.
  virtual void SetReady(bool ready) = 0;
  virtual void OnTick(const TickMsg& tick, double now_s) = 0;
  virtual void OnState(const StateMsg& m, const Sender& from, double now_s) = 0;
  virtual int recorded_step() const = 0;
  // Wall seconds from the first recorded step to the last.
  virtual double recording_s() const = 0;
  // Samples the fire server says it dropped, and those the station itself did.
  virtual uint64_t clock_dropped() const = 0;
  virtual uint64_t dropped() const = 0;
  // Free running: the overruns the agents reported; -1 where the mode has none.
  virtual long overruns() const { return -1; }
};

}  // namespace wildfire
