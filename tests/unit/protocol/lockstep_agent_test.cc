#include <gtest/gtest.h>

#include "config/load_scenario.h"
#include "control/initial_team.h"
#include "protocol/fakes.h"
#include "protocol/lockstep/agent.h"

namespace wildfire {
namespace {

using testing::FakeAgentOutbox;
using testing::SmallScenario;
using testing::TestTimeouts;

constexpr uint64_t kSelf = 42, kOther = 43;

class LockstepAgentTest : public ::testing::Test {
 protected:
  LockstepAgentTest() : s_(SmallScenario()), view_(GridSpec::FromConfig(s_.field)) {
    ValidateScenario(s_, "test");
    agent_ = std::make_unique<LockstepAgent>(s_, 1, kSelf, TestTimeouts(), &view_, &out_);
    // An empty frame 0 (no tiles): every view is complete for it.
    frame_.revision = 0;
  }
  RadioMsg Radio(int step, RadioStatus status, uint64_t owner = kSelf) {
    RadioMsg r;
    r.receiver = 1;
    r.step = step;
    r.frame = frame_;
    r.status = status;
    r.owner = owner;
    return r;
  }
  int Joins() const {
    int n = 0;
    for (const auto& m : out_.sent) n += m.join;
    return n;
  }

  Scenario s_;
  ViewAssembler view_;
  FakeAgentOutbox out_;
  std::unique_ptr<LockstepAgent> agent_;
  FrameRef frame_;
};

TEST_F(LockstepAgentTest, RepeatsItsJoinThenFliesFromTheAdmittedStateAndAnswersEachRadio) {
  agent_->Poll(0);
  agent_->Poll(0.2);
  agent_->Poll(0.5);
  agent_->Poll(1.0);
  EXPECT_EQ(Joins(), 3) << "at 0, 0.5 and 1.0 s";
  RadioMsg r = Radio(0, RadioStatus::kMember);
  r.admit = InitialTeam(s_)[1];
  r.heard = {{0, Vec3(1, 2, 3)}, {2, Vec3(4, 5, 6)}};
  r.dropped = 1;
  agent_->OnRadio(r, 1.1);
  out_.sent.clear();
  agent_->Poll(1.1);
  EXPECT_EQ(agent_->run_state(), RunState::kRunning);
  ASSERT_EQ(out_.sent.size(), 1u);
  const StateMsg& m = out_.sent[0];
  EXPECT_FALSE(m.join);
  EXPECT_EQ(m.state.step, 1);
  EXPECT_EQ(m.state.neighbors, 2);
  EXPECT_EQ(m.state.msgs_delivered, 2);
  EXPECT_EQ(m.state.msgs_dropped, 1);
  EXPECT_EQ(m.view_revision, 0);
  // The clock repeats radio 0 (our answer was lost): the same state goes again. A
  // radio of a step it does not hold is ignored; radio 1 is answered.
  agent_->OnRadio(Radio(0, RadioStatus::kMember), 1.2);
  agent_->OnRadio(Radio(5, RadioStatus::kMember), 1.2);
  agent_->OnRadio(Radio(1, RadioStatus::kMember), 1.2);
  agent_->Poll(1.2);
  ASSERT_EQ(out_.sent.size(), 3u);
  EXPECT_EQ(out_.sent[1].state.step, 1);
  EXPECT_EQ(out_.sent[1].state.p, out_.sent[0].state.p);
  EXPECT_EQ(out_.sent[2].state.step, 2);
  // Nothing heard for a second: it says where it is (a clock that dropped it will answer so).
  agent_->Poll(1.9);
  EXPECT_EQ(out_.sent.size(), 3u);
  agent_->Poll(2.25);
  ASSERT_EQ(out_.sent.size(), 4u);
  EXPECT_EQ(out_.sent[3].state.step, 2);
  out_.sent.pop_back();
  // The last radio ends it.
  RadioMsg last = Radio(2, RadioStatus::kMember);
  last.done = true;
  agent_->OnRadio(last, 2.3);
  agent_->Poll(2.3);
  EXPECT_EQ(agent_->run_state(), RunState::kDone);
  EXPECT_EQ(out_.sent.size(), 3u);
}

// A fresh agent of scenario s, admitted at step 0 by radio r (the fixture's Radio(0, kMember)),
// given the radios of steps 1, 2, ... with these states heard: the state it sent after each.
std::vector<UavState> StatesAfter(const Scenario& s, RadioMsg r,
                                  const std::vector<std::vector<NeighborPose>>& heard_by_step) {
  ViewAssembler view(GridSpec::FromConfig(s.field));
  FakeAgentOutbox out;
  LockstepAgent agent(s, 1, kSelf, TestTimeouts(), &view, &out);
  agent.Poll(0);
  r.admit = InitialTeam(s)[1];
  agent.OnRadio(r, 0.1);
  agent.Poll(0.1);
  std::vector<UavState> sent;
  for (size_t k = 0; k < heard_by_step.size(); ++k) {
    RadioMsg m = r;
    m.admit.reset();
    m.step = static_cast<int>(k) + 1;
    m.heard = heard_by_step[k];
    agent.OnRadio(m, 0.1 * (m.step + 1));
    agent.Poll(0.1 * (m.step + 1));
    EXPECT_FALSE(out.sent.empty());
    sent.push_back(out.sent.empty() ? UavState() : out.sent.back().state);
    EXPECT_EQ(sent.back().step, m.step + 1);
  }
  return sent;
}

TEST_F(LockstepAgentTest, CountsEveryStateHeardAndFliesOnEachSendersNewest) {
  // The shared channel can hear a sender twice in one step (its queue drained): an older state
  // of uav 0 first, then its newer one. Both are delivered; the controller sees uav 0 once, at
  // its newer position, as an agent that heard only that one does.
  auto step_with = [&](const std::vector<NeighborPose>& heard) {
    return StatesAfter(s_, Radio(0, RadioStatus::kMember), {heard}).back();
  };
  const Vec3 own = InitialTeam(s_)[1].p;
  const NeighborPose older{0, own + Vec3(30, 0, 0)}, newer{0, own + Vec3(4, 0, 0)},
      other{2, own + Vec3(0, 6, 0)};
  const UavState twice = step_with({older, other, newer}), once = step_with({other, newer});
  const UavState stale = step_with({other, older});
  EXPECT_EQ(twice.step, 2);
  EXPECT_EQ(twice.msgs_delivered, 3);
  EXPECT_EQ(once.msgs_delivered, 2);
  EXPECT_EQ(twice.neighbors, once.neighbors);
  EXPECT_EQ(twice.p, once.p) << "the older state of uav 0 is not flown on";
  EXPECT_EQ(twice.v, once.v);
  EXPECT_NE(stale.v, once.v) << "the test's two states of uav 0 do move the controller apart";
}

// With a beacon period (comm.beacon_period_s) the agent flies on each neighbour's newest state
// while it is at most comm.max_age_s old, as a free-running agent does: heard at step 1 and
// never again, uav 0 is a neighbour through step 11 (1.0 s) and gone at step 12. Without one (the
// paper) a step flies on that step's arrivals alone.
TEST_F(LockstepAgentTest, WithABeaconPeriodFliesOnNeighboursHeardWithinMaxAge) {
  auto neighbours_by_step = [&](double beacon_period_s) {
    Scenario s = s_;
    s.comm.beacon_period_s = beacon_period_s;
    s.comm.max_age_s = 1.0;
    std::vector<std::vector<NeighborPose>> heard(14);
    heard[0] = {NeighborPose{0, InitialTeam(s)[1].p + Vec3(5, 0, 0)}};
    std::vector<int> used;  // the controller's neighbours after the radio of each step 1, 2, ...
    for (const UavState& u : StatesAfter(s, Radio(0, RadioStatus::kMember), heard))
      used.push_back(u.neighbors);
    return used;
  };
  const std::vector<int> beacon = neighbours_by_step(0.5);
  for (int step = 1; step <= 14; ++step)
    EXPECT_EQ(beacon[static_cast<size_t>(step - 1)], step <= 11 ? 1 : 0) << "step " << step;
  const std::vector<int> paper = neighbours_by_step(0);
  EXPECT_EQ(paper[0], 1);
  for (int step = 2; step <= 14; ++step) EXPECT_EQ(paper[static_cast<size_t>(step - 1)], 0);
}

TEST_F(LockstepAgentTest, WaitsForTheFramesTilesBeforeStepping) {
  frame_.revision = 0;
  frame_.tiles_in_revision = frame_.tiles_in_epoch = 1;
  RadioMsg r = Radio(0, RadioStatus::kMember);
  r.admit = InitialTeam(s_)[1];
  agent_->OnRadio(r, 0);
  const double wake = agent_->Poll(0);
  EXPECT_EQ(agent_->run_state(), RunState::kRunning);
  EXPECT_EQ(Joins(), 0) << "admitted before its first poll: no join needed";
  EXPECT_NE(agent_->Why().find("waiting for the fire view"), std::string::npos);
  // The frame's tile has not arrived: no state, but a word to the clock that it waits.
  ASSERT_EQ(out_.sent.size(), 1u);
  EXPECT_TRUE(out_.sent[0].waiting_view);
  EXPECT_FALSE(out_.sent[0].join);
  EXPECT_EQ(out_.sent[0].state.step, 0) << "its state of the radio's step";
  EXPECT_EQ(out_.sent[0].view_revision, 0) << "the frame it waits for";
  EXPECT_LE(wake, TestTimeouts().view_wait_notice_s + 1e-9) << "wakes to say it again";
  agent_->Poll(0.1);
  EXPECT_EQ(out_.sent.size(), 1u) << "not again before view_wait_notice_s";
  agent_->Poll(0.3);
  ASSERT_EQ(out_.sent.size(), 2u);
  EXPECT_TRUE(out_.sent[1].waiting_view) << "still waiting: said again";
  TileMsg t;
  t.tile_id = 5;
  t.batch_tiles = 1;
  t.samples.assign(64 * 64, 0.0f);
  view_.Offer(t);
  agent_->Poll(0.35);
  ASSERT_EQ(out_.sent.size(), 3u);
  EXPECT_FALSE(out_.sent[2].waiting_view);
  EXPECT_EQ(out_.sent[2].state.step, 1);
}

TEST_F(LockstepAgentTest, ADroppedAgentAsksToRejoinAndAPendingFrameCompletesItsJoin) {
  RadioMsg r = Radio(0, RadioStatus::kMember);
  r.admit = InitialTeam(s_)[1];
  agent_->OnRadio(r, 0);
  agent_->Poll(0);
  agent_->OnRadio(Radio(3, RadioStatus::kDropped), 2);
  out_.sent.clear();
  agent_->Poll(2);
  EXPECT_EQ(agent_->run_state(), RunState::kStarting);
  ASSERT_EQ(Joins(), 1);
  EXPECT_EQ(out_.sent.back().view_revision, -1);
  // A pending radio names frame 5; the (empty) view is complete for it: the next join says so.
  frame_.revision = 5;
  agent_->OnRadio(Radio(4, RadioStatus::kPending, 0), 2.1);
  agent_->Poll(2.1);
  ASSERT_EQ(Joins(), 2);
  EXPECT_EQ(out_.sent.back().view_revision, 5);
  // Readmitted at 10 from where the clock says it is.
  RadioMsg back = Radio(10, RadioStatus::kMember);
  back.admit = InitialTeam(s_)[1];
  back.admit->step = 10;
  back.admit->p = Vec3(7, 8, 30);
  agent_->OnRadio(back, 2.2);
  agent_->Poll(2.2);
  EXPECT_EQ(agent_->run_state(), RunState::kRunning);
  EXPECT_EQ(out_.sent.back().state.step, 11);
  EXPECT_NEAR(out_.sent.back().state.p.x(), 7, 1.0);
}

// What the secured start-up watchdog reads (ProtocolRole::LeftOutSince): a starting agent
// knows the run goes on without it once the running clock calls it pending, or once the
// whole start-up time (30 s here) passed with no radio at all; admitted, it is not left out.
TEST_F(LockstepAgentTest, SaysSinceWhenTheRunGoesOnWithoutIt) {
  agent_->Poll(5);
  EXPECT_DOUBLE_EQ(agent_->LeftOutSince(), 35)
      << "no radio yet: the start-up time after its first poll";
  agent_->OnRadio(Radio(3, RadioStatus::kPending, 0), 9);
  agent_->OnRadio(Radio(4, RadioStatus::kPending, 0), 9.5);
  agent_->Poll(9.5);
  EXPECT_DOUBLE_EQ(agent_->LeftOutSince(), 9) << "the first pending radio";
  RadioMsg r = Radio(5, RadioStatus::kMember);
  r.admit = InitialTeam(s_)[1];
  r.admit->step = 5;
  agent_->OnRadio(r, 10);
  agent_->Poll(10);
  ASSERT_EQ(agent_->run_state(), RunState::kRunning);
  EXPECT_LT(agent_->LeftOutSince(), 0);
  // Dropped, it rejoins: left out again only once the clock calls it pending.
  agent_->OnRadio(Radio(6, RadioStatus::kDropped), 20);
  agent_->Poll(20);
  ASSERT_EQ(agent_->run_state(), RunState::kStarting);
  EXPECT_LT(agent_->LeftOutSince(), 0);
  agent_->OnRadio(Radio(7, RadioStatus::kPending, 0), 21);
  EXPECT_DOUBLE_EQ(agent_->LeftOutSince(), 21);
}

TEST_F(LockstepAgentTest, AnIdFlownByAnotherProcessIsGivenUpAfterTheClaimTimeout) {
  agent_->Poll(0);
  agent_->OnRadio(Radio(7, RadioStatus::kMember, kOther), 0.1);
  agent_->Poll(5);
  EXPECT_EQ(agent_->run_state(), RunState::kStarting);
  agent_->OnRadio(Radio(8, RadioStatus::kMember, kOther), 10.0);
  agent_->Poll(10.2);
  EXPECT_EQ(agent_->run_state(), RunState::kRefused);
  EXPECT_NE(agent_->Why().find("flown by another process"), std::string::npos);
}

TEST_F(LockstepAgentTest, SilenceFromTheClockEndsIt) {
  RadioMsg r = Radio(0, RadioStatus::kMember);
  r.admit = InitialTeam(s_)[1];
  agent_->OnRadio(r, 0);
  agent_->Poll(0);
  agent_->Poll(59);
  EXPECT_EQ(agent_->run_state(), RunState::kRunning);
  agent_->Poll(60.5);
  EXPECT_EQ(agent_->run_state(), RunState::kClockLost);
}

}  // namespace
}  // namespace wildfire
