// The free-running roles on the fake transport and a fake clock (the seconds
// passed to Poll): the start-up rule, the fire on the wall clock, an agent's
// overruns, the max age of what it heard, its link statistics, a lost clock,
// and the station's rows and links.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "config/load_scenario.h"
#include "control/initial_team.h"
#include "protocol/fakes.h"
#include "protocol/free_running/agent.h"
#include "protocol/free_running/clock.h"
#include "protocol/free_running/station.h"
#include "util/rng.h"

namespace wildfire {
namespace {

using testing::AgentSender;
using testing::FakeAgentOutbox;
using testing::FakeClockOutbox;
using testing::FakeStationOutbox;
using testing::Join;
using testing::SmallScenario;
using testing::StationSender;
using testing::TestTimeouts;

constexpr double kSpeed = 1.0;  // one simulated second per wall second: a period of dt_s

// What a station wrote, by kind.
struct FakeRows : RowSink {
  void Record(int step, const FireView&, const std::vector<UavState>& alive,
              const FreeRunningColumns* extra) override {
    steps.push_back(step);
    alive_at[step] = static_cast<int>(alive.size());
    for (const UavState& u : alive) {
      delivered_at[step] += u.msgs_delivered;
      dropped_at[step] += u.msgs_dropped;
    }
    if (extra) components_at[step] = extra->heard_components;
  }
  void WriteLinks(const std::vector<LinkRow>& rows) override { links = rows; }
  void WriteHeard(int step, const std::vector<HeardRow>& rows) override { heard_at[step] = rows; }
  void Event(int, const std::string& kind, int, const std::string&) override {
    events.push_back(kind);
  }
  void Lost(int, int id, const std::string&) override { lost.push_back(id); }
  void Rejoined(int, int, const std::string&) override {}
  std::vector<int> steps, lost;
  std::map<int, int> alive_at, components_at, delivered_at, dropped_at;
  std::map<int, std::vector<HeardRow>> heard_at;
  std::vector<LinkRow> links;
  std::vector<std::string> events;
};

class FreeRunningClockTest : public ::testing::Test {
 protected:
  FreeRunningClockTest() : s_(SmallScenario()) {
    ValidateScenario(s_, "test");
    clock_ = std::make_unique<FreeRunningClock>(s_, std::vector<double>(), TestTimeouts(), kSpeed,
                                                &out_);
  }
  // Every agent joined with its tick and tile readers matched (all but `skip`).
  void JoinAll(int skip = -1) {
    for (int id = 0; id < s_.team.uavs; ++id) {
      if (id == skip) continue;
      clock_->OnState(Join(id), AgentSender(id), 0);
      clock_->OnMatched(ClockEndpoint::kTick, AgentSender(id).participant, true);
      clock_->OnMatched(ClockEndpoint::kTile, AgentSender(id).participant, true);
    }
  }
  // A ready station whose readers matched and that heard these joins.
  void StationReady(std::vector<int> heard) {
    StationMsg st;
    st.ready = true;
    for (int id : heard) st.heard.push_back({id, AgentSender(id).writer});
    clock_->OnMatched(ClockEndpoint::kTick, StationSender().participant, true);
    clock_->OnMatched(ClockEndpoint::kTile, StationSender().participant, true);
    clock_->OnStation(st, StationSender(), 0);
  }

  Scenario s_;
  FakeClockOutbox out_;
  std::unique_ptr<FreeRunningClock> clock_;
};

TEST_F(FreeRunningClockTest, StartsOnlyWhenEveryAgentAndAStationThatHeardThemAreReady) {
  JoinAll();
  clock_->Poll(0);
  EXPECT_EQ(clock_->run_state(), RunState::kStarting) << "no station yet";
  EXPECT_TRUE(out_.ticks.empty()) << "nothing is published before the start";
  StationReady({0, 1});
  clock_->Poll(0.1);
  EXPECT_EQ(clock_->run_state(), RunState::kStarting) << "the station has not heard uav 2";
  StationReady({0, 1, 2});
  clock_->Poll(0.2);
  ASSERT_EQ(clock_->run_state(), RunState::kRunning);
  ASSERT_EQ(out_.ticks.size(), 1u);
  EXPECT_EQ(out_.ticks[0].step, 0);
  EXPECT_FALSE(out_.tiles.empty()) << "frame 0 goes out with tick 0";
  EXPECT_EQ(out_.ticks[0].frame.revision, out_.last_tile_revision);
}

TEST_F(FreeRunningClockTest, StartsWithoutAMissingAgentAfterTheStartUpTimeAndNamesIt) {
  JoinAll(/*skip=*/2);
  StationReady({0, 1});
  const double wake = clock_->Poll(0);
  EXPECT_EQ(clock_->run_state(), RunState::kStarting);
  EXPECT_NEAR(wake, TestTimeouts().startup_poll_s, 1e-12) << "it checks again soon";
  clock_->Poll(TestTimeouts().startup_s - 0.01);
  EXPECT_EQ(clock_->run_state(), RunState::kStarting);
  clock_->Poll(TestTimeouts().startup_s);
  ASSERT_EQ(clock_->run_state(), RunState::kRunning);
  std::string log;
  for (const auto& line : clock_->TakeLog()) log += line + "\n";
  EXPECT_NE(log.find("uav 2: no join heard"), std::string::npos) << log;
}

TEST_F(FreeRunningClockTest, StepsTheFireOnTheWallClockAndCountsLateSteps) {
  JoinAll();
  StationReady({0, 1, 2});
  clock_->Poll(0);  // the start
  const double period = s_.dt_s / kSpeed;
  const double wake = clock_->Poll(0.5 * period);
  EXPECT_EQ(clock_->step(), 0);
  EXPECT_NEAR(wake, s_.fire.publish_every * period, 1e-9) << "it wakes for the next frame";
  clock_->Poll(5 * period + 1e-9);
  EXPECT_EQ(clock_->step(), 5);
  EXPECT_EQ(out_.ticks.back().step, 5) << "a tick with each frame";
  EXPECT_EQ(clock_->late_steps(), 0);
  clock_->Poll(17 * period + 1e-9);  // polled 12 steps late: 7 beyond a frame's worth
  EXPECT_EQ(clock_->step(), 17);
  EXPECT_EQ(clock_->late_steps(), 7);
  clock_->Poll(s_.steps * period + 1);
  EXPECT_EQ(clock_->run_state(), RunState::kDone);
  EXPECT_TRUE(out_.ticks.back().done);
  EXPECT_EQ(out_.ticks.back().step, s_.steps);
}

TEST_F(FreeRunningClockTest, CountsDroppedSamplesInItsTicks) {
  JoinAll();
  StationReady({0, 1, 2});
  clock_->Poll(0);
  clock_->CountDropped("a malformed state");
  clock_->CountDropped("a tile from a participant that is not the fire server");
  clock_->Poll(5 * s_.dt_s / kSpeed + 1e-9);
  EXPECT_EQ(out_.ticks.back().dropped_samples, 2u);
  EXPECT_EQ(clock_->last_drop(), "a tile from a participant that is not the fire server");
}

class FreeRunningAgentTest : public ::testing::Test {
 protected:
  FreeRunningAgentTest() : s_(SmallScenario()), view_(GridSpec::FromConfig(s_.field)) {
    ValidateScenario(s_, "test");
    agent_ = std::make_unique<FreeRunningAgent>(s_, 1, kSpeed, TestTimeouts(), &view_, &out_);
  }
  TickMsg Tick(int step, bool done = false) const {
    TickMsg t;
    t.step = step;
    t.frame.revision = 0;  // an empty frame: every view is complete for it
    t.done = done;
    return t;
  }
  StateMsg Peer(int id, Vec3 p, int step = 1) const {
    StateMsg m;
    m.state.id = id;
    m.state.p = p;
    m.state.step = step;
    return m;
  }
  // Flies from `t0` (its first tick), one step.
  void Start(double t0) {
    agent_->Poll(t0);
    agent_->OnTick(Tick(0), t0);
    out_.sent.clear();
    agent_->Poll(t0);
  }
  const StateMsg& LastSent() const { return out_.sent.back(); }

  Scenario s_;
  ViewAssembler view_;
  FakeAgentOutbox out_;
  std::unique_ptr<FreeRunningAgent> agent_;
};

TEST_F(FreeRunningAgentTest, JoinsUntilItsFirstTickThenFliesFromItsStartOncePerPeriod) {
  agent_->Poll(0);
  agent_->Poll(0.6);
  ASSERT_EQ(out_.sent.size(), 2u);
  EXPECT_TRUE(out_.sent[0].join && out_.sent[1].join);
  EXPECT_EQ(agent_->run_state(), RunState::kStarting);
  agent_->OnTick(Tick(0), 1.0);
  EXPECT_EQ(agent_->run_state(), RunState::kRunning);
  EXPECT_EQ(agent_->state().p, InitialTeam(s_)[1].p) << "a free-running agent starts anew";
  out_.sent.clear();
  const double period = s_.dt_s / kSpeed;
  double wake = agent_->Poll(1.0);
  EXPECT_EQ(out_.sent.size(), 1u) << "its first step at once";
  EXPECT_NEAR(wake, 1.0 + period, 1e-9);
  agent_->Poll(1.0 + 0.5 * period);
  EXPECT_EQ(out_.sent.size(), 1u) << "not before its period";
  agent_->Poll(1.0 + period);
  EXPECT_EQ(out_.sent.size(), 2u);
  EXPECT_EQ(agent_->steps(), 2);
  EXPECT_EQ(agent_->overruns(), 0);
  EXPECT_EQ(agent_->skipped(), 0);
}

TEST_F(FreeRunningAgentTest, ALoopMoreThanAPeriodLateIsCountedAndNotCaughtUp) {
  Start(0);
  const double period = s_.dt_s / kSpeed;
  agent_->Poll(period);        // on time
  agent_->Poll(4.5 * period);  // due at 2 periods: 2.5 late
  EXPECT_EQ(agent_->overruns(), 1);
  EXPECT_EQ(agent_->steps(), 3) << "one step for the late loop, not a burst of the missed ones";
  EXPECT_EQ(agent_->skipped(), 2) << "due at 2, 3 and 4 periods, one of them run";
  EXPECT_NE(agent_->Report().find("; 2 loops due not run"), std::string::npos) << agent_->Report();
  EXPECT_EQ(LastSent().overruns, 1) << "reported in its state";
  const double wake = agent_->Poll(4.6 * period);
  EXPECT_NEAR(wake, 5.5 * period, 1e-9) << "the schedule starts again from the late loop";
}

TEST_F(FreeRunningAgentTest, UsesAPeerStateOnlyWhileYoungerThanMaxAgeAndReportsTheLink) {
  Start(0);
  const Vec3 near = agent_->state().p + Vec3(10, 0, 0);
  const double period = s_.dt_s / kSpeed;
  // Peer 0's state arrives 0.2 s old; peer 2 is out of range.
  agent_->OnPeerState(Peer(0, near), 0.2, period);
  agent_->OnPeerState(Peer(2, agent_->state().p + Vec3(s_.comm.range_m + 50, 0, 0)), 0.0, period);
  EXPECT_EQ(agent_->received(), 2);
  EXPECT_EQ(agent_->heard(), 1) << "the out-of-range state is received, not heard";
  agent_->Poll(period);
  EXPECT_EQ(LastSent().state.msgs_delivered, 1) << "peer 0 is a neighbour";
  ASSERT_EQ(LastSent().links.size(), 1u);
  const LinkStat& l = LastSent().links[0];
  EXPECT_EQ(l.sender, 0);
  EXPECT_EQ(l.heard, 1);
  EXPECT_NEAR(l.latency_sum_s, 0.2 * kSpeed, 1e-9);
  EXPECT_NEAR(l.age_s, 0.2 * kSpeed, 1e-9) << "its age on arrival plus the time since";
  // Later than max_age_s after it was sent, the same state is no longer used.
  const double late = period + s_.comm.max_age_s / kSpeed;
  agent_->Poll(late);
  EXPECT_EQ(LastSent().state.msgs_delivered, 0) << "a state older than comm.max_age_s";
  EXPECT_GT(LastSent().links[0].age_s, s_.comm.max_age_s);
}

TEST_F(FreeRunningAgentTest, SendsItsStateToItsPeersOnlyOnBeaconSteps) {
  EXPECT_TRUE([&] {
    Start(0);
    return LastSent().beacon;
  }()) << "every step by default (the paper)";
  s_.comm.beacon_period_s = 3 * s_.dt_s;  // every third step
  ValidateScenario(s_, "test");
  agent_ = std::make_unique<FreeRunningAgent>(s_, 1, kSpeed, TestTimeouts(), &view_, &out_);
  Start(0);
  const double period = s_.dt_s / kSpeed;
  for (int k = 1; k <= 6; ++k) agent_->Poll(k * period);
  ASSERT_EQ(out_.sent.size(), 7u) << "telemetry every step";
  // Its beacon steps: every third, at its seeded phase in the period.
  const int phase = BeaconPhase(s_, 1);
  int beacons = 0;
  for (const StateMsg& m : out_.sent) {
    EXPECT_EQ(m.beacon, (m.state.step + phase) % 3 == 0) << "step " << m.state.step;
    beacons += m.beacon;
  }
  EXPECT_GE(beacons, 2);
  EXPECT_LE(beacons, 3);
}

TEST_F(FreeRunningAgentTest, OnASharedChannelSendsEachStateAtItsSeededOffsetInThePeriod) {
  s_.network.radio.channel.mac = "aloha";
  ValidateScenario(s_, "test");
  agent_ = std::make_unique<FreeRunningAgent>(s_, 1, kSpeed, TestTimeouts(), &view_, &out_);
  const double period = s_.dt_s / kSpeed;
  agent_->Poll(0);
  agent_->OnTick(Tick(0), 0);
  out_.sent.clear();
  std::vector<double> at;  // when each state went out
  double now = 0;
  for (int polls = 0; polls < 200 && at.size() < 5; ++polls) {
    const size_t before = out_.sent.size();
    const double wake = agent_->Poll(now);
    if (out_.sent.size() > before) at.push_back(now);
    ASSERT_GT(wake, now) << "a wake-up in the past";
    now = wake;
  }
  ASSERT_EQ(at.size(), 5u);
  EXPECT_EQ(agent_->steps(), 5);
  for (size_t k = 0; k < at.size(); ++k) {
    const int step = out_.sent[k].state.step;
    const double u = ToUnit(HashWords(s_.seed, static_cast<uint64_t>(Stream::kChannel),
                                      static_cast<uint64_t>(step), 1));
    EXPECT_NEAR(at[k], k * period + u * period, 1e-9) << "state of step " << step;
  }
}

TEST_F(FreeRunningAgentTest, IgnoresItsOwnStateJoinsAndStatesBeforeItFlies) {
  agent_->OnPeerState(Peer(0, Vec3(100, 100, 60)), 0, 0);
  EXPECT_EQ(agent_->received(), 0) << "not flying yet";
  Start(0);
  agent_->OnPeerState(Peer(1, agent_->state().p), 0, 0);
  StateMsg join = Join(0);
  agent_->OnPeerState(join, 0, 0);
  EXPECT_EQ(agent_->received(), 0);
}

TEST_F(FreeRunningAgentTest, StopsWhenTheClockIsSilentBeforeAndAfterTheStart) {
  const ProtocolTimeouts t = TestTimeouts();
  agent_->Poll(0);
  agent_->Poll(t.ClockSilenceSeconds(false, s_.team.uavs) - 0.01);
  EXPECT_EQ(agent_->run_state(), RunState::kStarting) << "the clock may wait for slow peers";
  agent_->Poll(t.ClockSilenceSeconds(false, s_.team.uavs) + 0.01);
  EXPECT_EQ(agent_->run_state(), RunState::kClockLost);
  EXPECT_FALSE(agent_->Why().empty());

  FreeRunningAgent flying(s_, 0, kSpeed, t, &view_, &out_);
  flying.Poll(0);
  flying.OnTick(Tick(0), 0);
  flying.Poll(t.clock_silence_s - 0.01);
  EXPECT_EQ(flying.run_state(), RunState::kRunning);
  flying.Poll(t.clock_silence_s + 0.01);
  EXPECT_EQ(flying.run_state(), RunState::kClockLost);
}

TEST_F(FreeRunningAgentTest, IsDoneAtTheLastTick) {
  Start(0);
  agent_->OnTick(Tick(s_.steps, /*done=*/true), 0.05);
  agent_->Poll(0.05);
  EXPECT_EQ(agent_->run_state(), RunState::kDone);
}

class FreeRunningStationTest : public ::testing::Test {
 protected:
  FreeRunningStationTest() : s_(SmallScenario()), view_(GridSpec::FromConfig(s_.field)) {
    ValidateScenario(s_, "test");
    station_ =
        std::make_unique<FreeRunningStation>(s_, kSpeed, &rows_, &view_, &out_, TestTimeouts());
  }
  TickMsg Tick(int step, bool done = false) const {
    TickMsg t;
    t.step = step;
    t.frame.revision = 0;
    t.done = done;
    return t;
  }
  StateMsg State(int id, Vec3 p, std::vector<LinkStat> links = {}) const {
    StateMsg m;
    m.state.id = id;
    m.state.p = p;
    m.links = std::move(links);
    return m;
  }

  Scenario s_;
  ViewAssembler view_;
  FakeRows rows_;
  FakeStationOutbox out_;
  std::unique_ptr<FreeRunningStation> station_;
};

TEST_F(FreeRunningStationTest, WritesARowEachPeriodOnItsOwnClockAndTheLinksAtTheEnd) {
  station_->SetReady(true);
  station_->OnState(Join(0), AgentSender(0), 0);
  station_->Poll(0);
  ASSERT_FALSE(out_.sent.empty());
  EXPECT_TRUE(out_.sent.back().ready);
  ASSERT_EQ(out_.sent.back().heard.size(), 1u) << "it reports the joins it heard";
  station_->OnTick(Tick(0), 1.0);
  EXPECT_EQ(station_->run_state(), RunState::kRunning);
  LinkStat heard_1;
  heard_1.sender = 1;
  heard_1.heard = 4;
  heard_1.latency_sum_s = 0.4;
  heard_1.age_s = 0.1;
  station_->OnState(State(0, Vec3(100, 100, 60), {heard_1}), AgentSender(0), 1.0);
  station_->OnState(State(1, Vec3(110, 100, 60)), AgentSender(1), 1.0);
  station_->OnState(State(0, Vec3(101, 100, 60), {heard_1}), AgentSender(0), 1.0);
  const double period = s_.dt_s / kSpeed;
  station_->Poll(1.0);
  station_->Poll(1.0 + 3 * period + 1e-9);
  EXPECT_EQ(rows_.steps, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(rows_.alive_at[3], 2);
  EXPECT_EQ(rows_.components_at[3], 1) << "uav 0 heard uav 1: one component";
  ASSERT_EQ(rows_.heard_at[3].size(), 1u) << "the link that delivered, for heard.csv";
  EXPECT_EQ(rows_.heard_at[3][0].receiver, 0);
  EXPECT_EQ(rows_.heard_at[3][0].sender, 1);
  EXPECT_NEAR(rows_.heard_at[3][0].age_s, 0.1, 1e-12);
  station_->OnTick(Tick(s_.steps, /*done=*/true), 1.5);
  station_->Poll(1.5);
  EXPECT_EQ(station_->run_state(), RunState::kDone);
  EXPECT_EQ(rows_.steps.back(), s_.steps) << "at the end, every row up to the last step";
  // Links: (0 heard 1) as uav 0 reports it; (0, 1) also had 1 state sent in range.
  ASSERT_FALSE(rows_.links.empty());
  const LinkRow& l = rows_.links[0];
  EXPECT_EQ(l.receiver, 0);
  EXPECT_EQ(l.sender, 1);
  EXPECT_EQ(l.heard, 4);
  EXPECT_NEAR(l.mean_age_s, 0.1, 1e-12);
  EXPECT_EQ(l.sent_in_range, 1);
  EXPECT_EQ(rows_.events.back(), "finished");
}

TEST_F(FreeRunningStationTest, CountsMessagesAsLockstepDoesDueWithinRangeHeardOrNot) {
  station_->OnTick(Tick(0), 0);
  station_->Poll(0);
  // uav 1 sends 5 states while uav 0 is within range; uav 0 says it heard 3 of them.
  station_->OnState(State(0, Vec3(100, 100, 60)), AgentSender(0), 0);
  for (int k = 0; k < 5; ++k) station_->OnState(State(1, Vec3(150, 100, 60)), AgentSender(1), 0);
  LinkStat from_1;
  from_1.sender = 1;
  from_1.heard = 3;
  from_1.age_s = 0.1;
  station_->OnState(State(0, Vec3(100, 100, 60), {from_1}), AgentSender(0), 0);
  const double period = s_.dt_s / kSpeed;
  station_->Poll(period + 1e-9);
  const int row = rows_.steps.back();
  EXPECT_EQ(rows_.delivered_at[row], 3);
  // uav 0 missed 2 of uav 1's 5; uav 1 reports hearing nothing of uav 0's state
  // sent while it was in range: 1 more.
  EXPECT_EQ(rows_.dropped_at[row], 2 + 1) << "due within range and not heard: lost on the way";
  // The next row counts only what is new: uav 1 sent 2 more, uav 0 heard both.
  for (int k = 0; k < 2; ++k) station_->OnState(State(1, Vec3(150, 100, 60)), AgentSender(1), 0.15);
  from_1.heard = 5;
  station_->OnState(State(0, Vec3(100, 100, 60), {from_1}), AgentSender(0), 0.15);
  station_->Poll(2 * period + 1e-9);
  const int next = rows_.steps.back();
  ASSERT_GT(next, row);
  EXPECT_EQ(rows_.delivered_at[next], 2);
  EXPECT_EQ(rows_.dropped_at[next], 0 + 1) << "uav 0 heard both; uav 1 again none of uav 0's";
}

TEST_F(FreeRunningStationTest, CountsAsDueOnlyTheStatesSentOnBeaconSteps) {
  s_.comm.beacon_period_s = 2 * s_.dt_s;
  ValidateScenario(s_, "test");
  station_ =
      std::make_unique<FreeRunningStation>(s_, kSpeed, &rows_, &view_, &out_, TestTimeouts());
  station_->OnTick(Tick(0), 0);
  station_->Poll(0);
  station_->OnState(State(0, Vec3(100, 100, 60)), AgentSender(0), 0);
  // uav 1's telemetry of steps 1 to 6: three of them are its beacons (every second step, at
  // its phase).
  for (int step = 1; step <= 6; ++step) {
    StateMsg m = State(1, Vec3(150, 100, 60));
    m.state.step = step;
    station_->OnState(m, AgentSender(1), 0);
  }
  LinkStat from_1;
  from_1.sender = 1;
  from_1.heard = 2;
  from_1.age_s = 0.1;
  station_->OnState(State(0, Vec3(100, 100, 60), {from_1}), AgentSender(0), 0);
  station_->Poll(s_.dt_s / kSpeed + 1e-9);
  const int row = rows_.steps.back();
  EXPECT_EQ(rows_.delivered_at[row], 2);
  // 3 beacons due, 2 heard: 1 lost; and uav 0's second state (of step 0), if a beacon, uav 1
  // did not hear.
  EXPECT_EQ(rows_.dropped_at[row], 1 + (IsBeaconStep(s_, 0, 0) ? 1 : 0))
      << "the other three steps' telemetry was not due";
}

TEST_F(FreeRunningStationTest, AnAgentUnheardForTooLongIsLost) {
  station_->OnTick(Tick(0), 0);
  station_->OnState(State(0, Vec3(100, 100, 60)), AgentSender(0), 0);
  station_->OnState(State(1, Vec3(110, 100, 60)), AgentSender(1), 0);
  station_->Poll(0);
  const double alive_s = std::max(s_.comm.max_age_s, 5 * s_.dt_s) / kSpeed;
  for (double t = 0.1; t < alive_s + 0.5; t += 0.1) {
    station_->OnState(State(0, Vec3(100, 100, 60)), AgentSender(0), t);
    station_->OnTick(Tick(static_cast<int>(t * 10)), t);
    station_->Poll(t);
  }
  EXPECT_EQ(rows_.lost, std::vector<int>{1});
}

TEST_F(FreeRunningStationTest, StopsWhenTheClockIsSilent) {
  const ProtocolTimeouts t = TestTimeouts();
  station_->Poll(0);
  station_->Poll(t.ClockSilenceSeconds(false, s_.team.uavs) - 0.01);
  EXPECT_EQ(station_->run_state(), RunState::kStarting);
  station_->OnTick(Tick(0), 100);
  station_->Poll(100 + t.clock_silence_s - 0.01);
  EXPECT_EQ(station_->run_state(), RunState::kRunning);
  station_->Poll(100 + t.clock_silence_s + 0.01);
  EXPECT_EQ(station_->run_state(), RunState::kClockLost);
  EXPECT_NE(station_->Why().find("heard no fire server"), std::string::npos);
  EXPECT_EQ(rows_.events.back(), "server_lost");
}

}  // namespace
}  // namespace wildfire
