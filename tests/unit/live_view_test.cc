// The live view's sink and state, without a network: what a frame holds, when
// one is taken, what a stream is sent, and the flags' checks.
#include "live_view.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "config/load_scenario.h"

namespace wildfire {
namespace {

Scenario SmallScenario() {
  Scenario s;
  s.steps = 100;
  s.field.size_x_m = s.field.size_y_m = 128;
  s.field.tile_cells = 64;
  s.team.uavs = 3;
  s.output.plots = false;
  s.output.fire_every = 0;
  return s;
}

UavState Uav(int id, double x, double y, double z) {
  UavState u;
  u.id = id;
  u.p = Vec3(x, y, z);
  return u;
}

// The frame of the latest event a fresh cursor is sent, and that event's raster.
struct Sent {
  nlohmann::json frame, points, raster;
};
Sent Take(LiveState& live, LiveState::Cursor* c) {
  std::string ev;
  EXPECT_TRUE(live.Next(c, 0.0, &ev));
  EXPECT_EQ(ev.rfind("event: frame\ndata: ", 0), 0u) << ev.substr(0, 40);
  const nlohmann::json j =
      nlohmann::json::parse(ev.substr(std::string("event: frame\ndata: ").size()));
  return {j["frame"], j["points"], j.contains("raster") ? j["raster"] : nlohmann::json()};
}

class LiveSinkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char templ[] = "/tmp/live_view_test.XXXXXX";
    ASSERT_NE(mkdtemp(templ), nullptr);
    dir_ = templ;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string dir_;
};

TEST_F(LiveSinkTest, LockstepFrameHoldsTheTeamTheRadioNeighboursAndTheFire) {
  Scenario s = SmallScenario();
  s.comm.range_m = 50;
  RunRecorder rec(dir_, s);
  LiveState live;
  LiveSink sink(s, Mode::kLockstep, &rec, &live);
  FireView view(GridSpec::FromConfig(s.field));
  // Tile 0 (cells 0..63 x 0..63): cell (1, 2) in the border band, (3, 4) in the core.
  std::vector<float> tile(64 * 64, 0.0f);
  tile[2 * 64 + 1] = 50.0f;
  tile[4 * 64 + 3] = 500.0f;
  view.SetTile(0, tile.data());
  view.SetRevision(0, 0, 1.0);
  // 0 and 1 are 40 m apart (neighbours), 2 is 90 m from 1.
  sink.Record(1, view, {Uav(0, 10, 10, 20), Uav(1, 50, 10, 20), Uav(2, 50, 100, 20)}, nullptr);
  LiveState::Cursor c;
  const Sent got = Take(live, &c);
  EXPECT_EQ(got.frame["mode"], "lockstep");
  EXPECT_EQ(got.frame["step"], 1);
  EXPECT_EQ(got.frame["team"], 3);
  ASSERT_EQ(got.frame["uavs"].size(), 3u);
  EXPECT_EQ(got.frame["links"], nlohmann::json::parse("[[0,1]]"));
  // The FOV of UAV 0 at 20 m: half-widths z tan(30 deg) and z tan(45 deg).
  const auto fov = got.frame["uavs"][0]["fov"];
  EXPECT_NEAR(fov[0].get<double>(), 10 - 20 * std::tan(M_PI / 6), 1e-9);
  EXPECT_NEAR(fov[3].get<double>(), 10 + 20.0, 1e-9);
  // The raster: the active box is tile 0 (64 x 64 cells), one pixel a cell.
  ASSERT_FALSE(got.raster.is_null());
  EXPECT_EQ(got.raster["nx"], 64);
  EXPECT_EQ(got.raster["ny"], 64);
  EXPECT_EQ(got.raster["fire_box"], nlohmann::json::parse("[1.0,2.0,4.0,5.0]"));
  ASSERT_EQ(got.points.size(), 1u);
  EXPECT_EQ(got.points[0][0], 1);  // step
}

TEST_F(LiveSinkTest, RasterLevelsMarkTheBorderBandAndTheCore) {
  Scenario s = SmallScenario();
  RunRecorder rec(dir_, s);
  LiveState live;
  LiveSink sink(s, Mode::kLockstep, &rec, &live);
  FireView view(GridSpec::FromConfig(s.field));
  std::vector<float> tile(64 * 64, 0.0f);
  tile[0] = 4.0f;    // below I_min (5): no fire
  tile[1] = 5.0f;    // I_min: the band's first level
  tile[2] = 99.0f;   // just below I_max (100): the band's top
  tile[3] = 100.0f;  // I_max: the core
  view.SetTile(0, tile.data());
  view.SetRevision(0, 0, 1.0);
  sink.Record(0, view, {Uav(0, 10, 10, 20)}, nullptr);
  LiveState::Cursor c;
  const Sent got = Take(live, &c);
  const std::string b64 = got.raster["data"];
  // The first 4 pixels are the first 3 bytes of base64 groups: decode the first 8 characters.
  auto val = [](char ch) {
    const std::string a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    return static_cast<uint32_t>(a.find(ch));
  };
  std::vector<int> px;
  for (int g = 0; g < 2; ++g) {
    const uint32_t v = val(b64[4 * g]) << 18 | val(b64[4 * g + 1]) << 12 |
                       val(b64[4 * g + 2]) << 6 | val(b64[4 * g + 3]);
    px.push_back(v >> 16 & 255), px.push_back(v >> 8 & 255), px.push_back(v & 255);
  }
  EXPECT_EQ(px[0], 0);
  EXPECT_EQ(px[1], 1);
  EXPECT_GT(px[2], 240);
  EXPECT_LT(px[2], 255);
  EXPECT_EQ(px[3], 255);
}

TEST_F(LiveSinkTest, FramesAreThrottledButTheLastStepIsAlwaysSent) {
  Scenario s = SmallScenario();
  s.steps = 3;
  RunRecorder rec(dir_, s);
  LiveState live;
  LiveSink sink(s, Mode::kLockstep, &rec, &live);
  FireView view(GridSpec::FromConfig(s.field));
  LiveState::Cursor c;
  sink.Record(0, view, {Uav(0, 10, 10, 20)}, nullptr);
  EXPECT_EQ(Take(live, &c).frame["step"], 0);
  sink.Record(1, view, {Uav(0, 10, 10, 20)}, nullptr);  // well within the frame period
  std::string ev;
  EXPECT_TRUE(live.Next(&c, 0.0, &ev));
  EXPECT_EQ(ev, "") << "a frame 0 s after the last";
  sink.Record(3, view, {Uav(0, 10, 10, 20)}, nullptr);  // the last step
  const Sent last = Take(live, &c);
  EXPECT_EQ(last.frame["step"], 3);
  // Every metrics point is sent, frame or not, and the raster only once.
  EXPECT_EQ(last.points.size(), 2u);
  EXPECT_TRUE(last.raster.is_null());
  sink.End("done");
  EXPECT_EQ(Take(live, &c).frame["state"], "done");
  EXPECT_FALSE(live.Next(&c, 0.0, &ev)) << "the stream goes on after the run ended";
}

TEST_F(LiveSinkTest, FreeRunningLinksAreTheHeardPairsOfTheSameStepOnce) {
  Scenario s = SmallScenario();
  s.network.partitions.push_back({5.0, 8.0, {{0}, {1, 2}}});
  RunRecorder rec(dir_, s, Mode::kFreeRunning);
  LiveState live;
  LiveSink sink(s, Mode::kFreeRunning, &rec, &live);
  FireView view(GridSpec::FromConfig(s.field));
  FreeRunningColumns x;
  x.heard_components = 2;
  std::vector<UavState> team = {Uav(0, 10, 10, 20), Uav(1, 50, 10, 20), Uav(2, 90, 10, 20)};
  sink.Record(60, view, team, &x);  // t = 6 s: inside the cut
  std::string ev;
  LiveState::Cursor c;
  EXPECT_TRUE(live.Next(&c, 0.0, &ev));
  EXPECT_EQ(ev, "") << "the frame is sent before its step's heard links";
  sink.WriteHeard(60, {{1, 0, 0.1}, {0, 1, 0.2}, {2, 1, 0.1}});
  const Sent got = Take(live, &c);
  EXPECT_EQ(got.frame["mode"], "free-running");
  EXPECT_EQ(got.frame["links"], nlohmann::json::parse("[[0,1],[1,2]]"));
  EXPECT_EQ(got.frame["cut"], nlohmann::json::parse("[[0],[1,2]]"));
  EXPECT_EQ(got.frame["metrics"]["heard_components"], 2);
}

TEST_F(LiveSinkTest, LostAndRejoinedAgentsAreCountedAndListed) {
  Scenario s = SmallScenario();
  RunRecorder rec(dir_, s);
  LiveState live;
  LiveSink sink(s, Mode::kLockstep, &rec, &live);
  FireView view(GridSpec::FromConfig(s.field));
  sink.Lost(4, 2, "silent");
  sink.Rejoined(9, 2, "back");
  sink.Record(10, view, {Uav(0, 10, 10, 20)}, nullptr);
  LiveState::Cursor c;
  const Sent got = Take(live, &c);
  EXPECT_EQ(got.frame["lost"], 1);
  EXPECT_EQ(got.frame["rejoined"], 1);
  ASSERT_EQ(got.frame["events"].size(), 2u);
  EXPECT_EQ(got.frame["events"][0]["kind"], "agent_lost");
  EXPECT_EQ(got.frame["events"][1]["uav"], 2);
  EXPECT_EQ(got.frame["alive"], 1);
}

TEST(LiveFlagsTest, BindAndHoldNeedLiveAndABusyPortIsNamed) {
  {
    FlagSet f("t", "");
    LiveFlags live;
    live.AddTo(&f);
    const char* argv[] = {"t", "--live-hold"};
    ASSERT_TRUE(f.Parse(2, const_cast<char**>(argv)));
    EXPECT_THROW(live.Check(f), ConfigError);
  }
  // A port this test holds.
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(listen(fd, 1), 0);
  socklen_t len = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  const std::string port = std::to_string(ntohs(a.sin_port));
  FlagSet f("t", "");
  LiveFlags live;
  live.AddTo(&f);
  const char* argv[] = {"t", "--live", port.c_str()};
  ASSERT_TRUE(f.Parse(3, const_cast<char**>(argv)));
  try {
    live.Check(f);
    ADD_FAILURE() << "a port in use passed the check";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + port), std::string::npos) << e.what();
  }
  // And the server refuses it too (no SO_REUSEPORT sharing with the holder).
  LiveState state;
  EXPECT_THROW(LiveServer(live, &state), ConfigError);
  close(fd);
  LiveServer server(live, &state);  // free now
  EXPECT_EQ(server.url(), "http://127.0.0.1:" + port + "/");
}

}  // namespace
}  // namespace wildfire
