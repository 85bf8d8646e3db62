// One agent of the free-running mode, on its own clock. It starts flying when
// it hears its first tick, from its start position (a restarted agent starts
// anew: nobody holds its state in this mode). Each step its view is the last
// complete frame; its neighbours are the latest states it heard from each
// sender, each filtered once on arrival by the comm range (the sender's
// position in the sample against its own) and the seeded loss of (seed,
// receiver, sender, the sender's step), and used while younger than
// comm.max_age_s. A loop that starts more than a period late is an overrun:
// counted (and reported in its state), not absorbed. With a shared channel
// (network.radio.channel.mac aloha or csma: the lab's medium) a step's state goes out
// at a seeded offset within its period, u = unit(hash(seed, channel, step, id)) as the
// clock's software channel draws it: agents that step together would otherwise all
// transmit at the same instant, every period, and collide.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "comm/link_model.h"
#include "config/scenario.h"
#include "model/coverage.h"
#include "protocol/messages.h"
#include "protocol/roles.h"
#include "protocol/timeouts.h"
#include "protocol/transport.h"
#include "protocol/view_assembler.h"

namespace wildfire {

class FreeRunningAgent : public AgentRole {
 public:
  FreeRunningAgent(const Scenario& s, int id, double speed, const ProtocolTimeouts& t,
                   ViewAssembler* view, AgentOutbox* out);
  void OnTick(const TickMsg& tick, double now_s) override;
  void OnPeerState(const StateMsg& m, double age_s, double now_s) override;
  // Runs the loop; returns when it wants to be polled next (its next period).
  double Poll(double now_s) override;

  RunState run_state() const override { return state_; }
  std::string Why() const override;
  std::vector<std::string> TakeLog() override { return {}; }
  std::string Report() const override;
  const UavState& state() const override { return self_; }
  long overruns() const { return overruns_; }
  long steps() const { return steps_; }
  // Loops its schedule called for that it did not run: an overrun runs one late
  // loop for every period it spans. steps() + skipped() is the loops due.
  long skipped() const { return skipped_; }
  // Peer states received, and those that passed the range filter and the loss.
  long received() const { return received_; }
  long heard() const { return heard_total_; }

 private:
  struct Heard {
    UavState state;
    double arrived_s = 0;  // monotonic, wall
    double age_s = 0;      // its age on arrival, wall
  };
  void Step(double now_s);
  void SendPending();

  Scenario s_;
  Camera cam_;
  int id_;
  double speed_, period_s_;
  ProtocolTimeouts t_;
  ViewAssembler* view_;
  AgentOutbox* out_;
  LinkModel link_;
  RunState state_ = RunState::kStarting;
  UavState self_;
  FrameRef frame_;  // the newest frame announced
  bool done_ = false;
  bool beacon_offsets_ = false;  // a shared channel: states at their offsets
  bool has_pending_ = false;
  StateMsg pending_;
  double send_at_s_ = 0;
  double next_join_s_ = 0, next_step_s_ = 0, last_tick_s_ = -1, first_poll_s_ = -1;
  std::map<int, Heard> latest_;
  std::map<int, LinkStat> links_;
  long overruns_ = 0, skipped_ = 0, steps_ = 0, received_ = 0, heard_total_ = 0;
};

}  // namespace wildfire
