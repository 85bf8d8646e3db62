#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "config/load_scenario.h"
#include "io/run_recorder.h"
#include "protocol/fakes.h"
#include "protocol/lockstep/station.h"

namespace wildfire {
namespace {

using testing::AgentSender;
using testing::FakeStationOutbox;
using testing::SmallScenario;
using testing::StateOf;
using testing::TestTimeouts;

class LockstepStationTest : public ::testing::Test {
 protected:
  LockstepStationTest()
      : s_(SmallScenario(2, 20)),
        dir_(::testing::TempDir() + "/station_test_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name()),
        rec_(dir_, s_),
        view_(GridSpec::FromConfig(s_.field)),
        station_(s_, &rec_, &view_, &out_, TestTimeouts()) {
    ValidateScenario(s_, "test");
  }
  TickMsg Tick(int step, std::vector<int> roster, std::vector<int> admitted = {}) {
    TickMsg t;
    t.step = step;
    t.frame.revision = 0;
    for (int id : roster) t.roster.push_back({id, AgentSender(id).writer});
    for (int id : admitted) t.states.push_back(StateOf(id, step).state);
    t.done = step == s_.steps;
    return t;
  }
  std::string Events() {
    std::ifstream in(dir_ + "/events.csv");
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  int Rows() {
    std::ifstream in(dir_ + "/metrics.csv");
    int n = -1;
    for (std::string line; std::getline(in, line);) ++n;
    return n;
  }

  Scenario s_;
  std::string dir_;
  RunRecorder rec_;
  ViewAssembler view_;
  FakeStationOutbox out_;
  LockstepStation station_;
};

TEST_F(LockstepStationTest, RecordsAStepOnceItHoldsTheTickAndEveryOwnersState) {
  station_.OnTick(Tick(0, {0, 1}, {0, 1}), 0);
  station_.Poll(0);
  EXPECT_EQ(station_.recorded_step(), 0);
  station_.OnTick(Tick(1, {0, 1}), 0.1);
  station_.OnState(StateOf(0, 1), AgentSender(0), 0.1);
  StateMsg impostor = StateOf(1, 1);
  impostor.state.p = Vec3(9, 9, 9);
  station_.OnState(impostor, AgentSender(0), 0.1);  // uav 1 from uav 0's writer
  station_.Poll(0.1);
  EXPECT_EQ(station_.recorded_step(), 0) << "uav 1's own state has not arrived";
  station_.OnState(StateOf(1, 1), AgentSender(1), 0.2);
  station_.Poll(0.2);
  EXPECT_EQ(station_.recorded_step(), 1);
  EXPECT_EQ(station_.dropped(), 1u) << "the impostor's state was not used and is counted";
  std::ifstream uavs(dir_ + "/uavs.csv");
  std::string all((std::istreambuf_iterator<char>(uavs)), {});
  EXPECT_EQ(all.find(",9,9,9,"), std::string::npos);
}

TEST_F(LockstepStationTest, TheTicksStatesAreEnoughWhenAMemberDiesAfterItsStateReachedTheClock) {
  // uav 1 was killed just after its state of step 1 reached the clock: the
  // station never gets its own copy, and records the row from the tick.
  station_.OnTick(Tick(0, {0, 1}, {0, 1}), 0);
  station_.OnTick(Tick(1, {0, 1}, {0, 1}), 0.1);
  station_.OnTick(Tick(2, {0}, {0}), 1.2);
  station_.Poll(1.2);
  EXPECT_EQ(station_.recorded_step(), 2);
  EXPECT_EQ(Rows(), 3);
  const std::string ev = Events();
  EXPECT_NE(ev.find("2,agent_lost,1,"), std::string::npos) << ev;
}

TEST_F(LockstepStationTest, RosterChangesBecomeEventsAndLossesGetARecoveryFigure) {
  station_.OnTick(Tick(0, {0, 1}, {0, 1}), 0);
  station_.OnTick(Tick(1, {0}), 0);
  station_.OnState(StateOf(0, 1), AgentSender(0), 0);
  station_.OnTick(Tick(2, {0, 1}, {1}), 0);
  station_.OnState(StateOf(0, 2), AgentSender(0), 0);
  station_.Poll(0);
  EXPECT_EQ(station_.recorded_step(), 2);
  const std::string ev = Events();
  EXPECT_NE(ev.find("0,agent_joined,1,at start"), std::string::npos) << ev;
  EXPECT_NE(ev.find("1,agent_lost,1,"), std::string::npos) << ev;
  EXPECT_NE(ev.find("2,agent_rejoined,1,"), std::string::npos) << ev;
  ASSERT_EQ(rec_.summary().losses.size(), 1u);
  EXPECT_EQ(rec_.summary().losses[0].rejoined_step, 2);
  EXPECT_EQ(rec_.summary().losses[0].recovery_steps, 0) << "no fire: coverage never fell";
}

TEST_F(LockstepStationTest, AStepThatCannotBeCompletedFailsTheRunInsteadOfWaitingForever) {
  station_.OnTick(Tick(0, {0, 1}, {0}), 0);
  station_.Poll(0);
  station_.Poll(10);
  EXPECT_EQ(station_.run_state(), RunState::kStarting);
  station_.Poll(30.5);
  EXPECT_EQ(station_.run_state(), RunState::kFailed);
  EXPECT_NE(station_.Why().find("step 0"), std::string::npos);
  EXPECT_NE(Events().find("states_incomplete"), std::string::npos);
}

TEST_F(LockstepStationTest, ALateStationRecordsFromTheFirstStepItCanAssemble) {
  station_.OnTick(Tick(7, {0, 1}), 0);  // its states went by before it matched
  station_.OnTick(Tick(8, {0, 1}), 0);
  station_.OnState(StateOf(0, 8), AgentSender(0), 0);
  station_.OnState(StateOf(1, 8), AgentSender(1), 0);
  station_.Poll(0);
  EXPECT_EQ(station_.recorded_step(), 8);
  EXPECT_EQ(Rows(), 1);
  EXPECT_NE(Events().find("8,start,-1,seed 1; late station: steps before 8 not recorded"),
            std::string::npos)
      << Events();
}

TEST_F(LockstepStationTest, ReportsWhatItHoldsAndHeard) {
  station_.SetReady(true);
  StateMsg join;
  join.join = true;
  join.state.id = 1;
  station_.OnState(join, AgentSender(1), 0);
  station_.Poll(0);
  ASSERT_FALSE(out_.sent.empty());
  EXPECT_TRUE(out_.sent.back().ready);
  ASSERT_EQ(out_.sent.back().heard.size(), 1u);
  EXPECT_EQ(out_.sent.back().heard[0].id, 1);
  EXPECT_EQ(out_.sent.back().heard[0].owner, AgentSender(1).writer);
  EXPECT_EQ(out_.sent.back().recorded_step, -1);
  const size_t n = out_.sent.size();
  station_.Poll(0.5);
  EXPECT_EQ(out_.sent.size(), n) << "nothing changed";
  station_.Poll(1.1);
  EXPECT_EQ(out_.sent.size(), n + 1) << "a heartbeat every second";
}

}  // namespace
}  // namespace wildfire
