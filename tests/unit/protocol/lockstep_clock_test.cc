#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "config/load_scenario.h"
#include "control/initial_team.h"
#include "protocol/fakes.h"
#include "protocol/lockstep/clock.h"

namespace wildfire {
namespace {

using testing::AgentSender;
using testing::FakeClockOutbox;
using testing::Join;
using testing::SmallScenario;
using testing::StateOf;
using testing::StationSender;
using testing::TestTimeouts;

// A clock over a fake transport, with helpers to play the agents and the station.
class LockstepClockTest : public ::testing::Test {
 protected:
  void Make(const Scenario& s, ProtocolTimeouts t = TestTimeouts()) {
    s_ = s;
    ValidateScenario(s_, "test");
    clock_ = std::make_unique<LockstepClock>(s_, std::vector<double>{}, t, &out_);
  }
  void MatchAgent(int id) {
    clock_->OnMatched(ClockEndpoint::kRadio, AgentSender(id).participant, true);
    clock_->OnMatched(ClockEndpoint::kTile, AgentSender(id).participant, true);
  }
  void ReadyStation(std::vector<int> heard, int held = -1, int recorded = -1, double now = 0) {
    clock_->OnMatched(ClockEndpoint::kTick, StationSender().participant, true);
    clock_->OnMatched(ClockEndpoint::kTile, StationSender().participant, true);
    StationMsg m;
    m.ready = true;
    for (int id : heard) m.heard.push_back({id, AgentSender(id).writer});
    m.held_batch = held;
    m.recorded_step = recorded;
    clock_->OnStation(m, StationSender(), now);
  }
  // Everyone joins and is ready; the clock starts at t = t0.
  void StartAll(double t0 = 0) {
    std::vector<int> ids;
    for (int i = 0; i < s_.team.uavs; ++i) {
      MatchAgent(i);
      clock_->OnState(Join(i), AgentSender(i), t0);
      ids.push_back(i);
    }
    ReadyStation(ids, -1, -1, t0);
    clock_->Poll(t0);
    ASSERT_EQ(clock_->run_state(), RunState::kRunning);
  }
  // Every member in `ids` answers step k + 1; the station keeps up.
  void Answer(const std::vector<int>& ids, double now) {
    for (int id : ids) clock_->OnState(StateOf(id, clock_->step() + 1), AgentSender(id), now);
  }
  void StationKeepsUp(double now) {
    std::vector<int> ids;
    for (int i = 0; i < s_.team.uavs; ++i) ids.push_back(i);
    StationMsg m;
    m.ready = true;
    for (int id : ids) m.heard.push_back({id, AgentSender(id).writer});
    m.heard.insert(m.heard.end(), extra_heard_.begin(), extra_heard_.end());
    m.held_batch = out_.last_tile_revision;
    m.recorded_step = clock_->step();
    clock_->OnStation(m, StationSender(), now);
  }
  bool LogHas(const std::vector<std::string>& log, const std::string& text) {
    return std::any_of(log.begin(), log.end(),
                       [&](const std::string& l) { return l.find(text) != std::string::npos; });
  }

  Scenario s_;
  FakeClockOutbox out_;
  std::unique_ptr<LockstepClock> clock_;
  std::vector<RosterEntry> extra_heard_;  // joins of other writers the fake station heard
};

TEST_F(LockstepClockTest, NothingIsPublishedBeforeEveryoneIsReady) {
  Make(SmallScenario());
  for (int i = 0; i < 3; ++i) clock_->OnState(Join(i), AgentSender(i), 0);
  MatchAgent(0);
  MatchAgent(1);
  clock_->Poll(0.1);
  EXPECT_EQ(clock_->run_state(), RunState::kStarting);
  MatchAgent(2);
  clock_->Poll(0.2);
  EXPECT_EQ(clock_->run_state(), RunState::kStarting) << "no station yet";
  ReadyStation({0, 1});
  clock_->Poll(0.3);
  EXPECT_EQ(clock_->run_state(), RunState::kStarting) << "the station has not heard uav 2";
  EXPECT_TRUE(out_.tiles.empty() && out_.ticks.empty() && out_.radios.empty());
  ReadyStation({0, 1, 2});
  clock_->Poll(0.4);
  ASSERT_EQ(clock_->run_state(), RunState::kRunning);
  ASSERT_EQ(out_.ticks.size(), 1u);
  EXPECT_EQ(out_.ticks[0].step, 0);
  EXPECT_EQ(out_.ticks[0].states.size(), 3u) << "tick 0 carries the start states";
  EXPECT_FALSE(out_.tiles.empty());
  EXPECT_EQ(out_.tiles[0].prev_batch, -1);
  for (int i = 0; i < 3; ++i) {
    const auto r = out_.RadiosTo(i);
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0].status, RadioStatus::kMember);
    EXPECT_EQ(r[0].owner, AgentSender(i).writer);
    ASSERT_TRUE(r[0].admit);
    EXPECT_EQ(r[0].admit->step, 0);
  }
}

TEST_F(LockstepClockTest, StartupTimeoutStartsWithTheReadyAndNamesTheMissing) {
  Make(SmallScenario());
  clock_->OnState(Join(0), AgentSender(0), 0);
  MatchAgent(0);
  clock_->OnState(Join(1), AgentSender(1), 0);  // joined, radio reader never matched
  clock_->OnMatched(ClockEndpoint::kTile, AgentSender(1).participant, true);
  ReadyStation({0, 1});
  clock_->Poll(0);
  clock_->Poll(29.9);
  EXPECT_EQ(clock_->run_state(), RunState::kStarting);
  clock_->Poll(30.0);
  ASSERT_EQ(clock_->run_state(), RunState::kRunning);
  EXPECT_EQ(clock_->Roster(), std::vector<int>{0});
  const auto log = clock_->TakeLog();
  EXPECT_TRUE(LogHas(log, "1 of 3 agents ready after 30 s")) << log[0];
  EXPECT_TRUE(LogHas(log, "uav 1: its reader of radio has not matched"));
  EXPECT_TRUE(LogHas(log, "uav 2: no join heard"));
  // The missing ones still get the frame, as pending joiners, and may join later.
  ASSERT_EQ(out_.RadiosTo(1).size(), 1u);
  EXPECT_EQ(out_.RadiosTo(1)[0].status, RadioStatus::kPending);
}

TEST_F(LockstepClockTest, NoReadyAgentFailsTheStartWithAReason) {
  Make(SmallScenario());
  ReadyStation({});
  clock_->Poll(0);
  clock_->Poll(31);
  EXPECT_EQ(clock_->run_state(), RunState::kFailed);
  EXPECT_NE(clock_->Why().find("uav 0: no join heard"), std::string::npos) << clock_->Why();
}

TEST_F(LockstepClockTest, AMemberThatMissesItsDeadlineIsDroppedExactlyOnce) {
  Make(SmallScenario());
  StartAll();
  out_.Clear();
  Answer({0, 2}, 0.1);
  EXPECT_LT(clock_->Poll(0.5), 1.0 + 1e-9) << "wakes at the deadline";
  EXPECT_EQ(clock_->step(), 0) << "still waiting for uav 1";
  clock_->Poll(1.0);
  EXPECT_EQ(clock_->step(), 1);
  EXPECT_EQ(clock_->Roster(), (std::vector<int>{0, 2}));
  int drops = 0;
  for (double t = 1.1; t < 5; t += 0.1) {
    Answer({0, 2}, t);
    StationKeepsUp(t);
    clock_->Poll(t);
  }
  for (const auto& r : out_.radios) drops += r.status == RadioStatus::kDropped;
  EXPECT_EQ(drops, 1);
  const auto log = clock_->TakeLog();
  EXPECT_EQ(std::count_if(
                log.begin(), log.end(),
                [](const std::string& l) { return l.find("dropped uav 1") != std::string::npos; }),
            1);
  EXPECT_GT(clock_->step(), 10);
}

TEST_F(LockstepClockTest, AMemberWaitingForItsViewIsWaitedForUntilItStopsSayingSo) {
  ProtocolTimeouts t = TestTimeouts();
  t.view_wait_s = 3.0;
  Make(SmallScenario(), t);
  StartAll();
  auto waiting = [](int id, int step) {
    StateMsg m = StateOf(id, step);
    m.waiting_view = true;
    return m;
  };
  // Step 0 -> 1: uav 1 says it waits for its view every 0.25 s; it is not dropped at 1 s.
  Answer({0, 2}, 0.1);
  for (double now = 0.2; now < 2.0; now += 0.25) {
    clock_->OnState(waiting(1, 0), AgentSender(1), now);
    clock_->Poll(now);
  }
  clock_->Poll(2.0);
  EXPECT_EQ(clock_->step(), 0) << "uav 1 is alive, waiting for the network";
  EXPECT_EQ(clock_->Roster(), (std::vector<int>{0, 1, 2}));
  clock_->OnState(waiting(1, 0), StationSender(), 2.05);  // not the owner: no word for uav 1
  clock_->OnState(StateOf(1, 1), AgentSender(1), 2.1);
  StationKeepsUp(2.1);
  clock_->Poll(2.1);
  EXPECT_EQ(clock_->step(), 1) << "its answer came: on to step 1, nobody lost";
  EXPECT_EQ(clock_->Roster(), (std::vector<int>{0, 1, 2}));
  EXPECT_TRUE(LogHas(clock_->TakeLog(), "was waited for"));
  EXPECT_EQ(clock_->view_waits(), 1);
  // Step 1 -> 2: a word for the step before does not count; one that stops is dropped
  // deadline_s after its last notice.
  Answer({0, 2}, 2.2);
  clock_->OnState(waiting(1, 0), AgentSender(1), 2.2);
  clock_->Poll(3.15);
  EXPECT_EQ(clock_->step(), 2) << "a stale notice does not hold the clock";
  EXPECT_EQ(clock_->Roster(), (std::vector<int>{0, 2}));
  // Step 2 -> 3: uav 0 waits, says so once at 3.5, then nothing: dropped at 4.5.
  clock_->TakeLog();
  Answer({2}, 3.2);
  clock_->OnState(waiting(0, 2), AgentSender(0), 3.5);
  clock_->Poll(4.4);
  EXPECT_EQ(clock_->step(), 2);
  clock_->Poll(4.5);
  EXPECT_EQ(clock_->step(), 3);
  EXPECT_EQ(clock_->Roster(), (std::vector<int>{2}));
  EXPECT_TRUE(LogHas(clock_->TakeLog(), "it waited for its view"));
  // Step 3 -> 4: waiting is bounded: at view_wait_s after the tick it is dropped anyway.
  Make(SmallScenario(), t);
  StartAll();
  Answer({0, 2}, 0.1);
  for (double now = 0.2; now < 5.0; now += 0.25) {
    clock_->OnState(waiting(1, 0), AgentSender(1), now);
    clock_->Poll(now);
  }
  EXPECT_EQ(clock_->Roster(), (std::vector<int>{0, 2})) << "dropped at view_wait_s";
}

TEST_F(LockstepClockTest, ALateStateGetsItsRadioAgainAndADroppedMemberIsToldAgain) {
  Make(SmallScenario());
  StartAll();
  out_.Clear();
  Answer({0, 2}, 0.01);
  clock_->Poll(0.01);
  EXPECT_TRUE(out_.radios.empty());
  clock_->Poll(0.06);
  ASSERT_EQ(out_.RadiosTo(1).size(), 1u) << "uav 1's radio of step 0 went again";
  EXPECT_EQ(out_.RadiosTo(1)[0].step, 0);
  ASSERT_TRUE(out_.RadiosTo(1)[0].admit) << "the very same message";
  EXPECT_TRUE(out_.RadiosTo(0).empty()) << "uav 0 answered";
  clock_->Poll(0.08);
  EXPECT_EQ(out_.RadiosTo(1).size(), 1u) << "not before resend_s again";
  clock_->Poll(0.12);
  EXPECT_EQ(out_.RadiosTo(1).size(), 2u);
  clock_->Poll(1.0);  // uav 1 is dropped
  ASSERT_EQ(clock_->Roster(), (std::vector<int>{0, 2}));
  out_.Clear();
  // It did not hear the notice and sends its state of step 1: the clock tells it again.
  clock_->OnState(StateOf(1, 1), AgentSender(1), 1.1);
  ASSERT_EQ(out_.RadiosTo(1).size(), 1u);
  EXPECT_EQ(out_.RadiosTo(1)[0].status, RadioStatus::kDropped);
  EXPECT_EQ(out_.RadiosTo(1)[0].owner, AgentSender(1).writer);
  clock_->OnState(StateOf(1, 1), AgentSender(1), 1.12);
  EXPECT_EQ(out_.RadiosTo(1).size(), 1u) << "at most once per resend_s";
  clock_->OnState(StateOf(1, 1), StationSender(), 1.3);
  EXPECT_EQ(out_.RadiosTo(1).size(), 1u) << "only the writer that owned it is told";
}

TEST_F(LockstepClockTest, TheStartupDeadlineAppliesToTheFirstSteps) {
  ProtocolTimeouts t = TestTimeouts();
  t.startup_grace_steps = 3;
  Make(SmallScenario(), t);
  StartAll();
  Answer({0, 2}, 0.1);
  clock_->Poll(5.0);
  EXPECT_EQ(clock_->step(), 0) << "a slow first step is not a loss";
  clock_->Poll(10.0);
  EXPECT_EQ(clock_->Roster(), (std::vector<int>{0, 2}));
}

TEST_F(LockstepClockTest, WhenNobodyAnswersTheClockWaitsLongerBeforeDropping) {
  Make(SmallScenario());
  StartAll();
  clock_->Poll(1.5);
  EXPECT_EQ(clock_->step(), 0) << "a stalled machine: nobody answered";
  EXPECT_TRUE(LogHas(clock_->TakeLog(), "may have stalled"));
  clock_->Poll(11.0);
  EXPECT_TRUE(clock_->Roster().empty()) << "10 s later they are dropped after all";
  EXPECT_EQ(clock_->run_state(), RunState::kDone)
      << "with nobody to wait for, the clock runs to the end";
}

TEST_F(LockstepClockTest, LateDuplicateOutOfOrderAndForeignStates) {
  Make(SmallScenario());
  StartAll();
  const uint64_t before = clock_->dropped();
  clock_->OnState(StateOf(0, 0), AgentSender(0), 0.1);  // late (step 0)
  clock_->OnState(StateOf(0, 5), AgentSender(0), 0.1);  // from the future
  clock_->OnState(StateOf(1, 1), AgentSender(2), 0.1);  // uav 1 from uav 2's writer
  StateMsg bad = StateOf(7, 1);                         // outside the team
  clock_->OnState(bad, AgentSender(0), 0.1);
  EXPECT_EQ(clock_->dropped(), before + 3) << clock_->last_drop();
  StateMsg first = StateOf(0, 1);
  first.state.p = Vec3(1, 2, 3);
  clock_->OnState(first, AgentSender(0), 0.1);
  clock_->OnState(StateOf(0, 1), AgentSender(0), 0.1);  // a duplicate: the first counts
  Answer({1, 2}, 0.2);
  clock_->Poll(0.2);
  ASSERT_EQ(clock_->step(), 1);
  out_.Clear();
  Answer({0, 1, 2}, 0.3);
  StationKeepsUp(0.3);
  clock_->Poll(0.3);
  // Radio 2 of uav 1 hears uav 0 at the first position it sent.
  bool heard = false;
  for (const auto& r : out_.RadiosTo(1))
    for (const auto& n : r.heard)
      if (n.id == 0) heard = n.p == Vec3(1, 2, 3) || heard;
  EXPECT_FALSE(heard) << "(1, 2, 3) is 140 m from uav 1: out of range";
  EXPECT_EQ(clock_->dropped(), before + 3) << "a late or duplicate state is not a drop";
}

TEST_F(LockstepClockTest, JoinAfterTheStartEntersAtAFrameStepWithItsViewComplete) {
  Make(SmallScenario(3));
  for (int i = 0; i < 2; ++i) {
    MatchAgent(i);
    clock_->OnState(Join(i), AgentSender(i), 0);
  }
  ReadyStation({0, 1, 2});
  clock_->Poll(0);
  clock_->Poll(30);  // uav 2 is late
  ASSERT_EQ(clock_->Roster(), (std::vector<int>{0, 1}));
  MatchAgent(2);
  clock_->OnState(Join(2, -1), AgentSender(2), 30);  // joined, view not complete yet
  for (int k = 0; k < 7; ++k) {
    Answer({0, 1}, 30 + 0.01 * k);
    StationKeepsUp(30 + 0.01 * k);
    clock_->Poll(30 + 0.01 * k);
  }
  EXPECT_EQ(clock_->Roster(), (std::vector<int>{0, 1})) << "not without a complete view";
  clock_->OnState(Join(2, 5), AgentSender(2), 30.1);
  while (clock_->step() < 10) {
    Answer({0, 1}, 30.2);
    StationKeepsUp(30.2);
    clock_->Poll(30.2);
  }
  EXPECT_EQ(clock_->Roster(), (std::vector<int>{0, 1, 2})) << "admitted at the frame step 10";
  const TickMsg& tick = out_.ticks.back();
  EXPECT_EQ(tick.step, 10);
  ASSERT_EQ(tick.states.size(), 3u) << "every member's state of step 10";
  EXPECT_EQ(tick.states[2].id, 2);
  EXPECT_EQ(tick.states[2].step, 10);
  EXPECT_EQ(tick.states[2].p, InitialTeam(s_)[2].p) << "the joiner starts where the team starts";
  EXPECT_TRUE(LogHas(clock_->TakeLog(), "uav 2 joined at step 10"));
}

TEST_F(LockstepClockTest, ARejoinFliesOnFromTheLastKnownStateAndASecondClaimIsHeld) {
  Make(SmallScenario(3));
  StartAll();
  // uav 1 flies a few steps, then goes silent at step 3.
  for (int k = 0; k < 3; ++k) {
    Answer({0, 1, 2}, 0.1 * k);
    clock_->Poll(0.1 * k);
  }
  ASSERT_EQ(clock_->step(), 3);
  // A second process claims uav 0, which is live: refused, held.
  const Sender impostor{555, 5555};
  clock_->OnMatched(ClockEndpoint::kRadio, impostor.participant, true);
  clock_->OnMatched(ClockEndpoint::kTile, impostor.participant, true);
  clock_->OnState(Join(0, 0), impostor, 0.3);
  EXPECT_TRUE(LogHas(clock_->TakeLog(), "refused a claim of uav 0: it is live"));
  Answer({0, 2}, 0.3);
  clock_->Poll(0.3);
  clock_->Poll(1.31);  // uav 1 misses step 4
  ASSERT_EQ(clock_->Roster(), (std::vector<int>{0, 2}));
  // uav 1's process restarts (a new writer) and rejoins at the next frame step.
  const Sender restarted{321, 3210};
  clock_->OnMatched(ClockEndpoint::kRadio, restarted.participant, true);
  clock_->OnMatched(ClockEndpoint::kTile, restarted.participant, true);
  clock_->OnState(Join(1, 0), restarted, 1.4);
  for (double t = 1.4; clock_->step() < 5; t += 0.01) {
    Answer({0, 2}, t);
    StationKeepsUp(t);
    clock_->Poll(t);
  }
  EXPECT_EQ(clock_->Roster(), (std::vector<int>{0, 2}))
      << "not before the station hears the new writer";
  extra_heard_.push_back({1, restarted.writer});
  for (double t = 1.6; clock_->step() < 10; t += 0.01) {
    Answer({0, 2}, t);
    StationKeepsUp(t);
    clock_->Poll(t);
    clock_->OnState(Join(0, 0), impostor, t);  // the impostor keeps asking
  }
  EXPECT_EQ(clock_->Roster(), (std::vector<int>{0, 1, 2}));
  const TickMsg& tick = out_.ticks.back();
  ASSERT_EQ(tick.states.size(), 3u);
  EXPECT_EQ(tick.states[1].id, 1);
  EXPECT_EQ(tick.states[1].p, StateOf(1, 3).state.p) << "where it was at its last state";
  EXPECT_EQ(tick.states[1].step, 10);
  EXPECT_EQ(tick.states[0].p, StateOf(0, 10).state.p) << "the others' as they sent them";
  for (const auto& r : tick.roster) {
    if (r.id == 1) {
      EXPECT_EQ(r.owner, restarted.writer);
    }
    if (r.id == 0) {
      EXPECT_EQ(r.owner, AgentSender(0).writer) << "the live owner keeps uav 0";
    }
  }
  EXPECT_TRUE(LogHas(clock_->TakeLog(), "uav 1 rejoined at step 10"));
}

TEST_F(LockstepClockTest, TilesWaitUntilTheStationHoldsThePreviousBatch) {
  Make(SmallScenario(1));
  StartAll();
  const int first_batch = out_.tiles.back().revision;
  for (int k = 0; k < 4; ++k) {
    Answer({0}, 0.01 * k);
    clock_->Poll(0.01 * k);
  }
  ASSERT_EQ(clock_->step(), 4);
  out_.Clear();
  Answer({0}, 0.05);
  clock_->Poll(0.05);  // the fire is at 5, a frame step, but the station holds nothing yet
  EXPECT_TRUE(out_.tiles.empty());
  EXPECT_EQ(clock_->step(), 4);
  StationMsg m;
  m.ready = true;
  m.heard = {{0, AgentSender(0).writer}};
  m.held_batch = first_batch;
  m.recorded_step = 4;
  clock_->OnStation(m, StationSender(), 0.06);
  clock_->Poll(0.06);
  EXPECT_FALSE(out_.tiles.empty());
  EXPECT_EQ(clock_->step(), 5);
  EXPECT_EQ(out_.tiles[0].prev_batch, first_batch);
  // A station that goes silent while the clock waits is no longer waited for.
  for (int k = 0; k < 5; ++k) {
    Answer({0}, 0.1);
    clock_->Poll(0.1);
  }
  EXPECT_EQ(clock_->step(), 9);
  clock_->Poll(5.0);
  EXPECT_EQ(clock_->step(), 9);
  clock_->Poll(10.07);
  EXPECT_EQ(clock_->step(), 10);
  EXPECT_TRUE(LogHas(clock_->TakeLog(), "no longer waiting for it"));
}

TEST_F(LockstepClockTest, TheClockNeverRunsFurtherAheadThanTheStationWindow) {
  ProtocolTimeouts t = TestTimeouts();
  t.station_window_steps = 4;
  Scenario s = SmallScenario(1);
  s.fire.publish_every = 1000;
  Make(s, t);
  StartAll();
  for (int k = 0; k < 10; ++k) {
    Answer({0}, 0.01 * k);
    clock_->Poll(0.01 * k);
  }
  EXPECT_EQ(clock_->step(), 3) << "at most 4 steps ahead of recorded step -1";
}

TEST_F(LockstepClockTest, APacedClockHoldsEachTickUntilItIsDue) {
  Scenario s = SmallScenario(2, 10);
  s.fire.publish_every = 1000;
  Make(s);
  clock_->SetPace(2.0);  // 2 simulated s a wall s: tick k at k dt / 2 = 0.05 k s after the start
  const double t0 = 100.0;
  StartAll(t0);  // tick 0
  double now = t0;
  for (int k = 1; k <= 5; ++k) {
    Answer({0, 1}, now);
    StationKeepsUp(now);
    const double due = t0 + s_.dt_s * k / 2.0;
    EXPECT_DOUBLE_EQ(clock_->Poll(now), due) << "tick " << k << " is due then, not before";
    EXPECT_EQ(clock_->step(), k - 1);
    now = due - 1e-6;
    clock_->Poll(now);
    EXPECT_EQ(clock_->step(), k - 1) << "a microsecond early";
    now = due;
    clock_->Poll(now);
    ASSERT_EQ(clock_->step(), k) << "on time";
    EXPECT_EQ(out_.ticks.back().step, k);
  }
}

TEST_F(LockstepClockTest, TheLastTickSaysDoneAndNothingFollows) {
  Make(SmallScenario(2, 6));
  StartAll();
  for (int k = 0; k < 20; ++k) {
    Answer({0, 1}, 0.01 * k);
    StationKeepsUp(0.01 * k);
    clock_->Poll(0.01 * k);
  }
  EXPECT_EQ(clock_->run_state(), RunState::kDone);
  EXPECT_EQ(clock_->step(), 6);
  EXPECT_TRUE(out_.ticks.back().done);
  EXPECT_EQ(out_.ticks.back().step, 6);
  for (const auto& r : out_.radios) {
    if (r.step == 6) {
      EXPECT_TRUE(r.done);
    }
  }
  const size_t sent = out_.ticks.size();
  clock_->Poll(1);
  EXPECT_EQ(out_.ticks.size(), sent);
}

TEST_F(LockstepClockTest, AnEpochChangeRepublishesTheActiveTiles) {
  Scenario s = SmallScenario(1, 60);
  s.fire.decay_per_s = 20;  // e^{lambda t} passes e^30 after 1.5 s: a rebase at step 16
  Make(s);
  StartAll();
  std::set<int> epoch_tiles;
  for (int k = 0; k < 25; ++k) {
    Answer({0}, 0.01 * k);
    StationKeepsUp(0.01 * k);
    clock_->Poll(0.01 * k);
  }
  for (const auto& t : out_.tiles)
    if (t.epoch == 1) epoch_tiles.insert(t.tile_id);
  ASSERT_FALSE(epoch_tiles.empty());
  const TickMsg& tick = out_.ticks.back();
  EXPECT_EQ(tick.frame.epoch, 1);
  EXPECT_EQ(tick.frame.tiles_in_epoch, static_cast<int>(epoch_tiles.size()))
      << "the new epoch's support is what was republished";
  EXPECT_EQ(out_.tiles.front().epoch, 0);
}

}  // namespace
}  // namespace wildfire
