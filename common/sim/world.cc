#include "sim/world.h"

#include <stdexcept>

namespace wildfire {
namespace {
// In-process senders: agent i is writer and participant i + 1; the station is one more.
Sender AgentSender(int id) {
  return {static_cast<uint64_t>(id) + 1, static_cast<uint64_t>(id) + 1};
}
constexpr Sender kStationSender{1u << 30, 1u << 30};
}  // namespace

// The clock's and the station's outboxes: messages go straight to their readers.
class World::Wire : public ClockOutbox, public StationOutbox {
 public:
  explicit Wire(World* w) : w_(w) {}
  void SendTile(const TileMsg& tile) override { w_->view_.Offer(tile); }
  void SendTick(const TickMsg& tick) override {
    w_->frame_ = tick.frame;
    w_->station_.OnTick(tick, 0);
  }
  void SendRadio(const RadioMsg& radio) override {
    if (radio.receiver >= 0 && radio.receiver < static_cast<int>(w_->agents_.size()))
      w_->agents_[radio.receiver]->OnRadio(radio, 0);
  }
  void SendStatus(const StationMsg& status) override {
    w_->clock_.OnStation(status, kStationSender, 0);
  }

 private:
  World* w_;
};

// An agent's outbox: its states wait here until the world delivers them in id order.
class World::Slot : public AgentOutbox {
 public:
  void SendState(const StateMsg& state) override { sent.push_back(state); }
  std::vector<StateMsg> sent;
};

World::World(const Scenario& s, std::vector<double> ros_grid, int threads, RunRecorder* rec)
    : s_(s),
      view_(GridSpec::FromConfig(s.field)),
      wire_(std::make_unique<Wire>(this)),
      clock_(s, std::move(ros_grid), t_, wire_.get()),
      station_(s, rec, &view_, wire_.get(), t_),
      pool_(threads) {
  clock_.SetCallerStepsFire(true);  // StepAgents steps it beside the agents
  for (int i = 0; i < s.team.uavs; ++i) {
    slots_.push_back(std::make_unique<Slot>());
    agents_.push_back(std::make_unique<LockstepAgent>(s, i, AgentSender(i).writer, t_, &view_,
                                                      slots_.back().get()));
  }
  // Every reader is matched from the start in memory.
  for (ClockEndpoint e : {ClockEndpoint::kTick, ClockEndpoint::kTile, ClockEndpoint::kRadio}) {
    for (int i = 0; i < s.team.uavs; ++i) clock_.OnMatched(e, AgentSender(i).participant, true);
    clock_.OnMatched(e, kStationSender.participant, true);
  }
  station_.SetReady(true);
  for (auto& a : agents_) a->Poll(0);  // the joins
  Deliver();
  station_.Poll(0);
  clock_.Poll(0);  // the start: frame 0, tick 0, the radios
  if (clock_.run_state() != RunState::kRunning && clock_.run_state() != RunState::kDone)
    throw std::logic_error("in-process world did not start: " + clock_.Why());
  Settle();
}

World::~World() = default;

void World::Deliver() {
  for (size_t i = 0; i < slots_.size(); ++i) {
    for (const StateMsg& m : slots_[i]->sent) {
      clock_.OnState(m, AgentSender(static_cast<int>(i)), 0);
      station_.OnState(m, AgentSender(static_cast<int>(i)), 0);
    }
    slots_[i]->sent.clear();
  }
}

void World::StepAgents() {
  // Assemble the frame once, here, so the agents and the station only read it from
  // their threads. The station records the current step (the clock's last tick) beside
  // the agents' controller steps: it reads the same frame, its own messages and
  // nothing an agent writes, and its status only updates the clock's record of it.
  // So does the fire's step to k + 1 (the clock's own, as the fire server steps it while
  // the members compute). The station, the costliest task (metrics and the run
  // directory), starts first, then the fire.
  view_.Prepare(frame_);
  view_.Freeze(true);
  pool_.Run(static_cast<int>(agents_.size()) + 2, [&](int i) {
    if (i == 0)
      station_.Poll(0);
    else if (i == 1)
      clock_.StepFire();
    else
      agents_[i - 2]->Poll(0);
  });
  view_.Freeze(false);
}

void World::StepClock() {
  Deliver();
  clock_.Poll(0);
  Settle();
}

void World::Flush() { station_.Poll(0); }  // Settle prepared the view of its tick

// The new step's view and team, read off the frame and the agents.
void World::Settle() {
  view_.Prepare(frame_);
  uavs_.clear();
  for (const auto& a : agents_)
    if (a->run_state() == RunState::kRunning) uavs_.push_back(a->state());
}

}  // namespace wildfire
