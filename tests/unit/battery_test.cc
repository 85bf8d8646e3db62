#include "control/battery.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "config/load_scenario.h"
#include "control/controller.h"
#include "control/initial_team.h"
#include "test_views.h"

namespace wildfire {
namespace {

Scenario BatteryScenario() {
  Scenario s =
      LoadScenarioFromString("battery: {enabled: true, capacity_wh: 10, spares: 3}\n", "test.yaml");
  return s;
}

constexpr int kFlying = static_cast<int>(Phase::kFlying);
constexpr int kReturning = static_cast<int>(Phase::kReturning);
constexpr int kCharging = static_cast<int>(Phase::kCharging);
constexpr int kReady = static_cast<int>(Phase::kReady);

TEST(BatteryTest, DrawsHoverPlusSpeedSquaredPlusClimb) {
  const BatteryConfig b;
  EXPECT_DOUBLE_EQ(DrawW(b, Vec3(0, 0, 0)), 150);
  EXPECT_DOUBLE_EQ(DrawW(b, Vec3(6, 8, 0)), 150 + 0.5 * 100);
  EXPECT_DOUBLE_EQ(DrawW(b, Vec3(0, 0, 2)), 150 + 40 * 2);
  EXPECT_DOUBLE_EQ(DrawW(b, Vec3(0, 0, -2)), 150) << "descending draws the hover power";
}

TEST(BatteryTest, TheTeamStartsOnItsPadsFullWithTheSparesReady) {
  const Scenario s = BatteryScenario();
  const auto team = InitialTeam(s);
  ASSERT_EQ(team.size(), 10u);
  for (const auto& u : team) {
    EXPECT_EQ(u.p, PadOf(s, u.id));
    EXPECT_EQ(u.p.z(), 0.0);
    EXPECT_EQ(u.energy_wh, 10.0);
    EXPECT_EQ(u.phase, u.id >= 7 ? kReady : kFlying) << u.id;
  }
  // A 4 x 3 grid 12 m apart around (300, 300).
  EXPECT_EQ(PadOf(s, 0), Vec3(300 - 18, 300 - 12, 0));
  EXPECT_EQ(PadOf(s, 9), Vec3(300 - 6, 300 + 12, 0));
  EXPECT_NEAR(PadSpanM(s), std::hypot(36.0, 24.0), 1e-9);
}

TEST(BatteryTest, AFlyingUavTurnsHomeAtTheEnergyToGetThereAndThenFliesLevelLandsAndForgets) {
  const Scenario s = BatteryScenario();
  const Vec3 pad = PadOf(s, 0);
  UavState u;
  u.p = Vec3(400, 288, 60);  // 118 m east of its pad
  u.v = Vec3(10, 0, 0);
  u.airborne = u.has_pd = true;
  u.zeta = 1;
  const double home = EnergyHomeWh(s, u.p, pad);
  // (118 m level + 60 m down) at 10 m/s and 200 W.
  EXPECT_NEAR(home, (118 + 60) / 10.0 * 200 / 3600, 1e-12);
  u.energy_wh = home + 1.0 + 200 * 0.1 / 3600 + 1e-6;  // one step of cruise above the line
  UavState next = u;
  DrawAndDecide(s, pad, &next);
  EXPECT_EQ(next.phase, kFlying);
  EXPECT_NEAR(next.energy_wh, u.energy_wh - 200 * 0.1 / 3600, 1e-12);
  DrawAndDecide(s, pad, &next);
  EXPECT_EQ(next.phase, kReturning);
  // Home: level at 10 m/s, then down, then on the pad.
  int steps = 0;
  Vec3 last = next.p;
  while (next.phase == kReturning && steps < 1000) {
    ReturnHome(s, pad, {}, &next);
    ++steps;
    EXPECT_LE((next.p - last).norm(), 1.0 + 1e-9);
    if (std::hypot(next.p.x() - pad.x(), next.p.y() - pad.y()) > 1e-9) {
      EXPECT_EQ(next.p.z(), 60) << "level until over the pad";
    }
    last = next.p;
  }
  EXPECT_NEAR(steps, 118 + 60, 1) << "118 level steps, 60 down";
  EXPECT_EQ(next.phase, kCharging);
  EXPECT_EQ(next.p, pad);
  EXPECT_FALSE(next.airborne);
  EXPECT_FALSE(next.has_pd);
  EXPECT_EQ(next.zeta, 0);
  EXPECT_GT(next.energy_wh, 1.0 - 1e-3) << "it came home with its reserve";
}

TEST(BatteryTest, AReadyUavTakesOffWhenThePadsHoldMoreThanTheSparesLowestIdFirst) {
  const Scenario s = BatteryScenario();  // 3 spares
  UavState self;
  self.id = 8;
  self.phase = kReady;
  auto on_pad = [](int id, int phase) { return NeighborPose{id, Vec3(0, 0, 0), phase}; };
  // The three spares alone on the pads: nobody goes.
  EXPECT_FALSE(ShouldLaunch(s, self, {on_pad(7, kReady), on_pad(9, kReady)}));
  // UAV 2 landed: one too many down; 7 goes, not 8.
  EXPECT_FALSE(ShouldLaunch(s, self, {on_pad(7, kReady), on_pad(9, kReady), on_pad(2, kCharging)}));
  self.id = 7;
  EXPECT_TRUE(ShouldLaunch(s, self, {on_pad(8, kReady), on_pad(9, kReady), on_pad(2, kCharging)}));
  // Two landed: 7 and 8 go; 9 stays.
  self.id = 8;
  EXPECT_TRUE(ShouldLaunch(
      s, self, {on_pad(7, kReady), on_pad(9, kReady), on_pad(2, kCharging), on_pad(3, kCharging)}));
  self.id = 9;
  EXPECT_FALSE(ShouldLaunch(
      s, self, {on_pad(7, kReady), on_pad(8, kReady), on_pad(2, kCharging), on_pad(3, kCharging)}));
  // Flying and returning neighbours are not on the pads.
  EXPECT_FALSE(ShouldLaunch(
      s, self, {on_pad(7, kReady), on_pad(8, kReady), on_pad(2, kFlying), on_pad(3, kReturning)}));
}

// Two UAVs flying home to neighbouring pads (12 m apart, closer than the 30 m safe distance),
// side by side at one altitude, each hearing the other's state of the step before. Had each
// given way to the other, their repulsion would hold them about 23 m apart, hovering, until
// both ran dry (seen free running: min_energy_wh 0.013 Wh; wildfire_sim with 4 UAVs,
// capacity_wh 5.8: two UAVs hovered from step 740 to the run's end). The one nearer its pad
// has the right of way (the lower id on a tie): it flies straight home and lands; the other
// gives way, then follows, and both keep their reserve.
TEST(BatteryTest, TwoUavsFlyingHomeToNeighbouringPadsBothLandTheNearerFirst) {
  const Scenario s = BatteryScenario();
  for (const double lead_m : {0.0, 5.0}) {
    SCOPED_TRACE(lead_m);
    std::vector<UavState> u(2);
    for (int i = 0; i < 2; ++i) {
      u[i].id = i;
      u[i].phase = kReturning;
      u[i].airborne = true;
      u[i].energy_wh = 3.0;
      // 80 m north of its pad at 60 m; UAV 1 lead_m nearer home.
      u[i].p = PadOf(s, i) + Vec3(0, 80 - i * lead_m, 60);
    }
    ASSERT_LT((u[0].p - u[1].p).norm(), s.control.safe_distance_m);
    std::vector<int> landed(2, -1);
    for (int step = 0; step < 2000 && (landed[0] < 0 || landed[1] < 0); ++step) {
      std::vector<UavState> next(2);
      for (int i = 0; i < 2; ++i) {
        const UavState& other = u[1 - i];
        next[i] =
            StepWithBattery(s, u[i], PadOf(s, i), {NeighborPose{other.id, other.p, other.phase}},
                            [](const std::vector<NeighborPose>&) -> UavState {
                              ADD_FAILURE() << "a returning UAV does not fly the controller";
                              return UavState();
                            });
        if (next[i].phase == kCharging && landed[i] < 0) landed[i] = step;
      }
      u = next;
    }
    ASSERT_GE(landed[0], 0) << "UAV 0 never landed: at " << u[0].p.transpose();
    ASSERT_GE(landed[1], 0) << "UAV 1 never landed: at " << u[1].p.transpose();
    // The one with the right of way lands in the 80 + 60 steps of a straight flight home.
    const int first = lead_m > 0 ? 1 : 0;
    EXPECT_LE(landed[first], 80 + 60 + 1);
    EXPECT_LT(landed[first], landed[1 - first]);
    // The other waits for it at most the descent and a straight flight home (a give-way).
    EXPECT_LE(landed[1 - first], landed[first] + 80 + 60 + 60);
    for (const auto& v : u) EXPECT_GT(v.energy_wh, 3.0 - 1.0) << v.id;
  }
}

// The whole team, every UAV hearing every other at once, over a fire it never sees (it
// gathers at p_r): every UAV turns home before it runs dry; a UAV turning home sends one ready
// UAV up the next step (never two: the air never holds more than 7 flying). The team is short
// of 7 while every UAV down is still charging (the seven that started together run low
// together), and with a UAV ready for at most the step after a UAV turned home.
TEST(BatteryTest, ATeamKeepsSevenInTheAirBySwappingWithItsSpares) {
  Scenario s = BatteryScenario();
  const GridSpec grid = GridSpec::FromConfig(s.field);
  const FireView view = ViewOf(grid, [](int, int) { return 0.0f; });
  const Camera cam = Camera::FromConfig(s.camera);
  std::vector<UavState> team = InitialTeam(s);
  std::map<int, int> returns, launches;
  int landings = 0, short_steps = 0, short_with_ready = 0;
  double min_energy = 1e9;
  for (int k = 0; k < 6000; ++k) {
    std::vector<NeighborPose> all;
    for (const auto& u : team) all.push_back({u.id, u.p, u.phase});
    std::vector<UavState> next;
    int up = 0, ready = 0;
    for (const auto& u : team) {
      std::vector<NeighborPose> others;
      for (const auto& n : all)
        if (n.id != u.id) others.push_back(n);
      next.push_back(StepUav(s, cam, u, others, view));
      const UavState& v = next.back();
      returns[u.id] += u.phase == kFlying && v.phase == kReturning;
      launches[u.id] += u.phase == kReady && v.phase == kFlying;
      landings += u.phase == kReturning && v.phase == kCharging;
      up += v.phase == kFlying;
      ready += v.phase == kReady;
      min_energy = std::min(min_energy, v.energy_wh);
    }
    team = next;
    ASSERT_LE(up, 7) << "step " << k << ": more flying than team.uavs - spares";
    short_steps += up < 7;
    short_with_ready += up < 7 && ready > 0;
  }
  int total_returns = 0;
  for (const auto& [id, n] : returns) total_returns += n;
  EXPECT_GE(total_returns, 14) << "each of the first seven went home at least twice in 10 min";
  EXPECT_GE(landings, 14);
  EXPECT_LE(short_with_ready, total_returns) << "a ready UAV goes up the step after a return";
  EXPECT_GT(short_steps, 0) << "the seven that started together came home together";
  std::printf(
      "battery team: %d returns, %d landings, %d steps short of 7 flying (%d with a UAV "
      "ready)\n",
      total_returns, landings, short_steps, short_with_ready);
  for (int id = 7; id < 10; ++id) EXPECT_GE(launches[id], 1) << "spare " << id << " flew";
  EXPECT_GT(min_energy, 0.0) << "no UAV ran dry (detours to keep clear eat into the reserve)";
}

TEST(BatteryTest, DisabledTheStepIsTheControllersAlone) {
  Scenario s;  // the paper scenario
  const GridSpec grid = GridSpec::FromConfig(s.field);
  const FireView view =
      ViewOf(grid, [](int i, int j) { return i > 450 && j > 450 ? 50.0f : 0.0f; });
  const Camera cam = Camera::FromConfig(s.camera);
  UavState u = InitialTeam(s)[0];
  for (int k = 0; k < 200; ++k) {
    const UavState a = StepUav(s, cam, u, {}, view);
    const UavState b = StepController(s, cam, u, {}, view);
    ASSERT_EQ(a.p, b.p);
    ASSERT_EQ(a.energy_wh, 0.0);
    ASSERT_EQ(a.phase, kFlying);
    u = a;
  }
}

}  // namespace
}  // namespace wildfire
