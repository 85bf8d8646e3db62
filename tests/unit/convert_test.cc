// The DDS layer's conversions (every field round-trips; every rejection
// rejects), its content filters (evaluated on real serialized samples, hostile
// parameters refused), and the .npy writer and reader.
#include "dds/convert.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fastdds/dds/core/StackAllocatedSequence.hpp>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "dds/range_filter.h"
#include "io/npy.h"
#include "wildfire.h"
#include "wildfirePubSubTypes.h"

namespace wildfire {
namespace {

using eprosima::fastrtps::types::ReturnCode_t;
// Filter parameters as Fast DDS hands them to a factory.
using Params = eprosima::fastdds::dds::StackAllocatedSequence<const char*, 8>;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kTeam = 10;

GridSpec Grid() {
  FieldConfig f;
  return GridSpec::FromConfig(f);
}

UavState SomeState(int id, int step) {
  UavState u;
  u.id = id;
  u.step = step;
  u.p = Vec3(1.5, -2.25, 40.125);
  u.v = Vec3(0.5, 0.25, -0.75);
  u.zeta = 1;
  u.has_pd = true;
  u.pd = Vec3(100.0, 200.0, 30.0);
  u.airborne = true;
  u.neighbors = 4;
  u.sensing_neighbors = 2;
  u.local_cost = 0.0625;
  u.grad = Vec3(-1e-3, 2e-3, 3e-4);
  u.msgs_delivered = 7;
  u.msgs_dropped = 3;
  u.phase = 2;  // charging
  u.energy_wh = 7.25;
  return u;
}

void ExpectSame(const UavState& a, const UavState& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.p, b.p);
  EXPECT_EQ(a.v, b.v);
  EXPECT_EQ(a.zeta, b.zeta);
  EXPECT_EQ(a.has_pd, b.has_pd);
  EXPECT_EQ(a.pd, b.pd);
  EXPECT_EQ(a.airborne, b.airborne);
  EXPECT_EQ(a.neighbors, b.neighbors);
  EXPECT_EQ(a.sensing_neighbors, b.sensing_neighbors);
  EXPECT_EQ(a.local_cost, b.local_cost);
  EXPECT_EQ(a.grad, b.grad);
  EXPECT_EQ(a.msgs_delivered, b.msgs_delivered);
  EXPECT_EQ(a.msgs_dropped, b.msgs_dropped);
  EXPECT_EQ(a.phase, b.phase);
  EXPECT_EQ(a.energy_wh, b.energy_wh);
}

StateMsg SomeStateMsg() {
  StateMsg s;
  s.state = SomeState(3, 120);
  s.view_revision = 110;
  s.join = true;
  s.links = {{1, 50, 2.5, 0.1}, {4, 20, 1.0, -1.0}};
  s.overruns = 6;
  return s;
}

TEST(ConvertTest, StateRoundTripsEveryField) {
  const StateMsg in = SomeStateMsg();
  StateMsg out;
  std::string why;
  ASSERT_TRUE(FromMsg(ToMsg(in), kTeam, &out, &why)) << why;
  ExpectSame(in.state, out.state);
  EXPECT_EQ(out.view_revision, 110);
  EXPECT_TRUE(out.join);
  ASSERT_EQ(out.links.size(), 2u);
  EXPECT_EQ(out.links[1].sender, 4);
  EXPECT_EQ(out.links[1].heard, 20);
  EXPECT_EQ(out.links[1].latency_sum_s, 1.0);
  EXPECT_EQ(out.links[1].age_s, -1.0);
  EXPECT_EQ(out.overruns, 6);
  EXPECT_FALSE(out.waiting_view);
  StateMsg waiting = in;
  waiting.join = false;
  waiting.waiting_view = true;
  ASSERT_TRUE(FromMsg(ToMsg(waiting), kTeam, &out, &why)) << why;
  EXPECT_TRUE(out.waiting_view);
  EXPECT_FALSE(out.join);
}

TEST(ConvertTest, StateCarriesTheFootprintTheAgentSet) {
  const Camera cam = Camera::FromConfig(CameraConfig{});
  StateMsg s = SomeStateMsg();
  EXPECT_EQ(ToMsg(s).fov_half_x_m(), 0.0);  // conversion computes nothing
  SetFootprint(cam, &s);
  const Fov f = FovOf(cam, s.state.p);
  EXPECT_GT(s.fov_half_x_m, 0.0);
  EXPECT_DOUBLE_EQ(s.fov_half_x_m, 0.5 * (f.x1 - f.x0));
  EXPECT_DOUBLE_EQ(s.fov_half_y_m, 0.5 * (f.y1 - f.y0));
  const msg::StateSample m = ToMsg(s);
  EXPECT_EQ(m.fov_half_x_m(), s.fov_half_x_m);
  EXPECT_EQ(m.fov_half_y_m(), s.fov_half_y_m);
}

TEST(ConvertTest, StateRejections) {
  auto refused = [&](msg::StateSample m, const std::string& expect) {
    StateMsg out;
    std::string why;
    EXPECT_FALSE(FromMsg(m, kTeam, &out, &why)) << expect;
    EXPECT_NE(why.find(expect), std::string::npos) << why;
  };
  msg::StateSample m = ToMsg(SomeStateMsg());
  msg::StateSample bad = m;
  bad.uav_id(4);  // the key says 4, the state 3
  refused(bad, "keyed 4 holds uav 3");
  bad = m;
  bad.uav_id(kTeam);
  bad.state().uav_id(kTeam);
  refused(bad, "outside the team");
  bad = m;
  bad.state().p().y_m(kNaN);
  refused(bad, "non-finite value");
  bad = m;
  bad.state().local_cost(std::numeric_limits<double>::infinity());
  refused(bad, "non-finite value");
  bad = m;
  bad.state().zeta(2);
  refused(bad, "zeta, step or phase out of range");
  bad = m;
  bad.state().step(-1);
  refused(bad, "zeta, step or phase out of range");
  bad = m;
  bad.state().phase(4);  // no such phase
  refused(bad, "zeta, step or phase out of range");
  bad = m;
  bad.state().energy_wh(kNaN);
  refused(bad, "non-finite value");
  bad = m;
  bad.view_revision(-2);
  refused(bad, "view_revision out of range");
  bad = m;
  bad.waiting_view(true);  // m is a join
  refused(bad, "both joins and waits");
  bad = m;
  bad.links()[0].sender(kTeam);
  refused(bad, "malformed link report");
  bad = m;
  bad.links()[0].latency_sum_s(-1);
  refused(bad, "malformed link report");
  bad = m;
  bad.overruns(-1);
  refused(bad, "malformed link report");
  bad = m;
  bad.links().resize(kTeam + 1);
  refused(bad, "malformed link report");
}

TEST(ConvertTest, PeerStateRoundTripAndRejections) {
  const StateMsg in = SomeStateMsg();
  StateMsg out;
  std::string why;
  ASSERT_TRUE(FromMsg(ToPeerMsg(in), kTeam, &out, &why)) << why;
  EXPECT_EQ(out.state.id, 3);
  EXPECT_EQ(out.state.step, 120);
  EXPECT_EQ(out.state.p, in.state.p);
  EXPECT_EQ(out.state.phase, 2) << "a peer hears whether it is flying (the spares' rule)";
  EXPECT_FALSE(out.join);
  msg::PeerState bad = ToPeerMsg(in);
  bad.uav_id(kTeam);
  EXPECT_FALSE(FromMsg(bad, kTeam, &out, &why));
  EXPECT_NE(why.find("outside the team"), std::string::npos) << why;
  bad = ToPeerMsg(in);
  bad.p().z_m(kNaN);
  EXPECT_FALSE(FromMsg(bad, kTeam, &out, &why));
  bad = ToPeerMsg(in);
  bad.step(-5);
  EXPECT_FALSE(FromMsg(bad, kTeam, &out, &why));
  bad = ToPeerMsg(in);
  bad.phase(9);
  EXPECT_FALSE(FromMsg(bad, kTeam, &out, &why));
  EXPECT_NE(why.find("bad phase"), std::string::npos) << why;
}

TickMsg SomeTick() {
  TickMsg t;
  t.step = 200;
  t.frame = {190, 2, 0.875, 3, 12};
  t.roster = {{1, 111}, {3, 333}, {7, 777}};
  t.states = {SomeState(3, 200)};
  t.done = true;
  t.dropped_samples = 42;
  return t;
}

TEST(ConvertTest, TickRoundTripsEveryField) {
  const TickMsg in = SomeTick();
  TickMsg out;
  std::string why;
  ASSERT_TRUE(FromMsg(ToMsg(in), kTeam, Grid(), &out, &why)) << why;
  EXPECT_EQ(out.step, 200);
  EXPECT_EQ(out.frame, in.frame);
  ASSERT_EQ(out.roster.size(), 3u);
  EXPECT_EQ(out.roster[2].id, 7);
  EXPECT_EQ(out.roster[2].owner, 777u);
  ASSERT_EQ(out.states.size(), 1u);
  ExpectSame(in.states[0], out.states[0]);
  EXPECT_TRUE(out.done);
  EXPECT_EQ(out.dropped_samples, 42u);
}

TEST(ConvertTest, TickRejections) {
  auto refused = [](const TickMsg& t, const std::string& expect) {
    TickMsg out;
    std::string why;
    EXPECT_FALSE(FromMsg(ToMsg(t), kTeam, Grid(), &out, &why)) << expect;
    EXPECT_NE(why.find(expect), std::string::npos) << why;
  };
  TickMsg t = SomeTick();
  t.step = -1;
  refused(t, "negative step");
  t = SomeTick();
  t.frame.revision = 201;  // newer than the step
  refused(t, "malformed frame");
  t = SomeTick();
  t.frame.decay_scale = 0;
  refused(t, "malformed frame");
  t = SomeTick();
  t.frame.tiles_in_revision = 13;  // more than the epoch's
  refused(t, "malformed frame");
  t = SomeTick();
  t.roster = {{3, 1}, {1, 2}};  // not ascending
  refused(t, "not distinct ascending");
  t = SomeTick();
  t.roster = {{1, 1}, {1, 2}};  // not distinct
  refused(t, "not distinct ascending");
  t = SomeTick();
  t.roster.clear();
  for (int i = 0; i <= kTeam; ++i) t.roster.push_back({i, 1});
  refused(t, "roster larger than the team");
  t = SomeTick();
  t.states = {SomeState(5, 200)};  // not in the roster
  refused(t, "outside its roster or step");
  t = SomeTick();
  t.states = {SomeState(3, 199)};  // another step
  refused(t, "outside its roster or step");
}

TEST(ConvertTest, RadioRoundTripAndRejections) {
  RadioMsg in;
  in.receiver = 2;
  in.step = 50;
  in.frame = {40, 0, 0.5, 2, 4};
  in.status = RadioStatus::kMember;
  in.owner = 987654321;
  in.done = false;
  in.admit = SomeState(2, 50);
  in.heard = {{1, Vec3(1, 2, 3), 0}, {4, Vec3(4, 5, 6), 3}};
  in.dropped = 3;
  RadioMsg out;
  std::string why;
  ASSERT_TRUE(FromMsg(ToMsg(in), kTeam, Grid(), &out, &why)) << why;
  EXPECT_EQ(out.receiver, 2);
  EXPECT_EQ(out.step, 50);
  EXPECT_EQ(out.frame, in.frame);
  EXPECT_EQ(out.status, RadioStatus::kMember);
  EXPECT_EQ(out.owner, in.owner);
  ASSERT_TRUE(out.admit.has_value());
  ExpectSame(*in.admit, *out.admit);
  ASSERT_EQ(out.heard.size(), 2u);
  EXPECT_EQ(out.heard[1].id, 4);
  EXPECT_EQ(out.heard[1].p, Vec3(4, 5, 6));
  EXPECT_EQ(out.heard[1].phase, 3);
  EXPECT_EQ(out.dropped, 3);
  RadioMsg queued = in;
  queued.dropped = 7 * kTeam;  // the channel settled several steps of queued beacons at once
  ASSERT_TRUE(FromMsg(ToMsg(queued), kTeam, Grid(), &out, &why)) << why;
  EXPECT_EQ(out.dropped, 7 * kTeam);
  msg::Radio hostile = ToMsg(in);
  hostile.dropped(0xffffffffu);
  ASSERT_TRUE(FromMsg(hostile, kTeam, Grid(), &out, &why)) << why;
  EXPECT_EQ(out.dropped, kTeam * (kMaxQueuePackets + 1)) << "no more than every queue holds";

  RadioMsg bad = in;
  bad.heard[0].p.x() = kNaN;
  EXPECT_FALSE(FromMsg(ToMsg(bad), kTeam, Grid(), &out, &why));
  EXPECT_NE(why.find("bad neighbour"), std::string::npos) << why;
  bad = in;
  bad.heard[0].id = kTeam;
  EXPECT_FALSE(FromMsg(ToMsg(bad), kTeam, Grid(), &out, &why));
  bad = in;
  bad.heard[0].phase = 4;
  EXPECT_FALSE(FromMsg(ToMsg(bad), kTeam, Grid(), &out, &why));
  bad = in;
  bad.admit = SomeState(3, 50);  // admits another uav
  EXPECT_FALSE(FromMsg(ToMsg(bad), kTeam, Grid(), &out, &why));
  EXPECT_NE(why.find("admitting another uav"), std::string::npos) << why;
  bad = in;
  bad.receiver = kTeam;
  EXPECT_FALSE(FromMsg(ToMsg(bad), kTeam, Grid(), &out, &why));
  msg::Radio raw = ToMsg(in);
  raw.status(3);  // no such status
  EXPECT_FALSE(FromMsg(raw, kTeam, Grid(), &out, &why));
}

TEST(ConvertTest, TileRoundTripAndRejections) {
  const GridSpec g = Grid();
  TileMsg in;
  in.tile_id = g.tiles() - 1;
  in.revision = 30;
  in.epoch = 1;
  in.batch_tiles = 4;
  in.prev_batch = 20;
  in.samples.assign(static_cast<size_t>(g.tile_cells) * g.tile_cells, 0.0f);
  in.samples[5] = 0.25f;
  in.samples.back() = 3.5f;
  TileMsg out;
  std::string why;
  ASSERT_TRUE(FromMsg(ToMsg(in, g), g, &out, &why)) << why;
  EXPECT_EQ(out.tile_id, in.tile_id);
  EXPECT_EQ(out.revision, 30);
  EXPECT_EQ(out.epoch, 1);
  EXPECT_EQ(out.batch_tiles, 4);
  EXPECT_EQ(out.prev_batch, 20);
  EXPECT_EQ(out.samples, in.samples);

  auto refused = [&](msg::FireTile m, const std::string& expect) {
    EXPECT_FALSE(FromMsg(m, g, &out, &why)) << expect;
    EXPECT_NE(why.find(expect), std::string::npos) << why;
  };
  msg::FireTile m = ToMsg(in, g);
  msg::FireTile bad = m;
  bad.tile_id(static_cast<uint16_t>(g.tiles()));
  refused(bad, "outside [0, ");
  bad = m;
  bad.samples().pop_back();
  refused(bad, "expected");
  bad = m;
  bad.width(10);
  refused(bad, "expected");
  bad = m;
  bad.origin_x_m(bad.origin_x_m() + 1);
  refused(bad, "wrong origin or cell size");
  bad = m;
  bad.samples()[7] = -1.0f;
  refused(bad, "negative or non-finite sample");
  bad = m;
  bad.samples()[7] = std::numeric_limits<float>::quiet_NaN();
  refused(bad, "negative or non-finite sample");
  bad = m;
  bad.prev_batch(30);  // not before its own revision
  refused(bad, "bad revision, epoch or batch");
}

TEST(ConvertTest, StationRoundTrip) {
  StationMsg in;
  in.ready = true;
  in.heard = {{0, 10}, {9, 90}};
  in.held_batch = 1000;
  in.recorded_step = 999;
  StationMsg out;
  std::string why;
  ASSERT_TRUE(FromMsg(ToMsg(in), kTeam, &out, &why)) << why;
  EXPECT_TRUE(out.ready);
  ASSERT_EQ(out.heard.size(), 2u);
  EXPECT_EQ(out.heard[1].id, 9);
  EXPECT_EQ(out.heard[1].owner, 90u);
  EXPECT_EQ(out.held_batch, 1000);
  EXPECT_EQ(out.recorded_step, 999);
}

// A sample as its writer serializes it (the payload a content filter sees).
template <class Type, class Msg>
eprosima::fastrtps::rtps::SerializedPayload_t Serialize(Msg m) {
  Type type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  EXPECT_TRUE(type.serialize(&m, &payload));
  return payload;
}

TEST(RangeFilterTest, PassesWithinTheRadiusOnly) {
  RangeFilterFactory f;
  dds::IContentFilter* filter = nullptr;
  const auto params = RangeFilterFactory::Parameters(Vec3(100, 100, 50), 125);
  Params seq;
  seq.length(params.size());
  for (size_t i = 0; i < params.size(); ++i) seq[i] = params[i].c_str();
  ASSERT_EQ(f.create_content_filter(RangeFilterFactory::kClassName, "wildfire::msg::PeerState",
                                    nullptr, RangeFilterFactory::kExpression, seq, filter),
            ReturnCode_t::RETCODE_OK);
  ASSERT_NE(filter, nullptr);
  auto passes = [&](const Vec3& p) {
    StateMsg s;
    s.state = SomeState(1, 10);
    s.state.p = p;
    const auto payload = Serialize<msg::PeerStatePubSubType>(ToPeerMsg(s));
    return filter->evaluate(payload, dds::IContentFilter::FilterSampleInfo(), {});
  };
  EXPECT_TRUE(passes(Vec3(100, 100, 50)));
  EXPECT_TRUE(passes(Vec3(224, 100, 50)));
  EXPECT_FALSE(passes(Vec3(226, 100, 50)));
  EXPECT_FALSE(passes(Vec3(100, 100, 50 + 200)));
  EXPECT_FALSE(passes(Vec3(kNaN, 100, 50)));
  // A payload that does not parse passes no filter.
  eprosima::fastrtps::rtps::SerializedPayload_t junk(8);
  junk.length = 3;
  EXPECT_FALSE(filter->evaluate(junk, dds::IContentFilter::FilterSampleInfo(), {}));
  EXPECT_EQ(f.delete_content_filter(RangeFilterFactory::kClassName, filter),
            ReturnCode_t::RETCODE_OK);
}

// An update of the parameters changes the filter in place: Fast DDS evaluates the instance it
// holds on other threads while it asks the factory for the update (range_filter.cc).
TEST(RangeFilterTest, AnUpdateChangesTheSameInstance) {
  RangeFilterFactory f;
  dds::IContentFilter* filter = nullptr;
  auto create = [&](const Vec3& c, double r) {
    const std::vector<std::string> p = RangeFilterFactory::Parameters(c, r);
    Params seq;
    seq.length(p.size());
    for (size_t i = 0; i < p.size(); ++i) seq[i] = p[i].c_str();
    return f.create_content_filter(RangeFilterFactory::kClassName, "wildfire::msg::PeerState",
                                   nullptr, RangeFilterFactory::kExpression, seq, filter);
  };
  ASSERT_EQ(create(Vec3(0, 0, 0), 10), ReturnCode_t::RETCODE_OK);
  // The instance a thread of Fast DDS may be evaluating while the update comes.
  dds::IContentFilter* const held = filter;
  auto passes = [&](const Vec3& p) {
    StateMsg s;
    s.state = SomeState(1, 10);
    s.state.p = p;
    return held->evaluate(Serialize<msg::PeerStatePubSubType>(ToPeerMsg(s)),
                          dds::IContentFilter::FilterSampleInfo(), {});
  };
  EXPECT_TRUE(passes(Vec3(5, 0, 0)));
  EXPECT_FALSE(passes(Vec3(105, 0, 0)));
  ASSERT_EQ(create(Vec3(100, 0, 0), 10), ReturnCode_t::RETCODE_OK);
  // (A delete and a new can return the same address; under AddressSanitizer, whose quarantine
  // keeps freed memory apart, they do not, and `held` would be freed memory.)
  EXPECT_EQ(filter, held) << "the update made a new instance (the old one may be in use)";
  EXPECT_FALSE(passes(Vec3(5, 0, 0)));
  EXPECT_TRUE(passes(Vec3(105, 0, 0)));
  EXPECT_EQ(f.delete_content_filter(RangeFilterFactory::kClassName, filter),
            ReturnCode_t::RETCODE_OK);
}

TEST(RangeFilterTest, RefusesHostileParameters) {
  RangeFilterFactory f;
  auto create = [&](std::vector<const char*> p, const char* type = "wildfire::msg::PeerState") {
    Params seq;
    seq.length(p.size());
    for (size_t i = 0; i < p.size(); ++i) seq[i] = p[i];
    dds::IContentFilter* filter = nullptr;
    const ReturnCode_t rc = f.create_content_filter(RangeFilterFactory::kClassName, type, nullptr,
                                                    RangeFilterFactory::kExpression, seq, filter);
    if (filter) f.delete_content_filter(RangeFilterFactory::kClassName, filter);
    return rc == ReturnCode_t::RETCODE_OK;
  };
  EXPECT_TRUE(create({"1", "2", "3", "4"}));
  EXPECT_FALSE(create({"1", "2", "3"}));
  EXPECT_FALSE(create({"1", "2", "3", "4", "5"}));
  EXPECT_FALSE(create({"1", "2", "x", "4"}));
  EXPECT_FALSE(create({"1", "2", "3", "-4"}));
  EXPECT_FALSE(create({"1", "2", "3", "nan"}));
  EXPECT_FALSE(create({"1", "2", "3", "inf"}));
  EXPECT_FALSE(create({"1", "2", "3", ""}));
  EXPECT_FALSE(create({"1", "2", "3", "4"}, "wildfire::msg::StateSample"));
}

// The joins filter passes the joins and what the reader must count as bad, and takes
// away only honest states (the lockstep station and the free-running fire server).
TEST(RangeFilterTest, JoinsFilterPassesJoinsAndBadSamples) {
  RangeFilterFactory f;
  auto create = [&](std::vector<const char*> p) {
    Params seq;
    seq.length(p.size());
    for (size_t i = 0; i < p.size(); ++i) seq[i] = p[i];
    dds::IContentFilter* filter = nullptr;
    if (f.create_content_filter(RangeFilterFactory::kJoinsClassName, "wildfire::msg::StateSample",
                                nullptr, RangeFilterFactory::kJoinsExpression, seq,
                                filter) != ReturnCode_t::RETCODE_OK)
      return static_cast<dds::IContentFilter*>(nullptr);
    return filter;
  };
  for (auto bad : std::vector<std::vector<const char*>>{
           {}, {"0"}, {"-3"}, {"2.5"}, {"1001"}, {"nan"}, {"ten"}, {"10", "10"}})
    EXPECT_EQ(create(bad), nullptr) << (bad.empty() ? "no parameter" : bad[0]);
  dds::IContentFilter* filter = create({"10"});
  ASSERT_NE(filter, nullptr);
  auto passes = [&](const StateMsg& m) {
    return filter->evaluate(Serialize<msg::StateSamplePubSubType>(ToMsg(m)),
                            dds::IContentFilter::FilterSampleInfo(), {});
  };
  StateMsg s = SomeStateMsg();
  s.join = true;
  EXPECT_TRUE(passes(s));
  s.join = false;
  EXPECT_FALSE(passes(s));  // an honest state: the tick carries it
  StateMsg outside = s;     // an id outside the team of 10
  outside.state.id = 12;
  EXPECT_TRUE(passes(outside));
  StateMsg nonfinite = s;
  nonfinite.state.p.x() = kNaN;
  EXPECT_TRUE(passes(nonfinite));
  eprosima::fastrtps::rtps::SerializedPayload_t junk(8);  // does not parse
  junk.length = 3;
  EXPECT_TRUE(filter->evaluate(junk, dds::IContentFilter::FilterSampleInfo(), {}));
  EXPECT_EQ(f.delete_content_filter(RangeFilterFactory::kJoinsClassName, filter),
            ReturnCode_t::RETCODE_OK);
}

TEST(NpyTest, RoundTripAndHeader) {
  const std::string path = ::testing::TempDir() + "/convert_test.npy";
  const std::vector<float> data = {0.0f, 1.5f, -2.25f, 1e6f, 3.0f, 4.0f};
  WriteNpyFloat32(path, data.data(), 2, 3);
  std::ifstream f(path, std::ios::binary);
  std::string head(10, '\0');
  f.read(&head[0], 10);
  EXPECT_EQ(head.substr(0, 6), "\x93NUMPY");
  EXPECT_EQ(head[6], 1);  // format version 1.0
  const NpyArray a = ReadNpy2D(path);
  EXPECT_EQ(a.rows, 2);
  EXPECT_EQ(a.cols, 3);
  ASSERT_EQ(a.data.size(), 6u);
  for (size_t i = 0; i < data.size(); ++i) EXPECT_EQ(a.data[i], data[i]);
  std::remove(path.c_str());
}

TEST(NpyTest, ReadErrorsNameThePath) {
  const std::string missing = ::testing::TempDir() + "/no_such_file.npy";
  try {
    ReadNpy2D(missing);
    FAIL() << "read a missing file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  const std::string cut = ::testing::TempDir() + "/truncated.npy";
  const std::vector<float> data(100, 1.0f);
  WriteNpyFloat32(cut, data.data(), 10, 10);
  {
    std::ifstream in(cut, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream out(cut, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() - 40));
  }
  EXPECT_THROW(ReadNpy2D(cut), std::runtime_error);
  std::remove(cut.c_str());
}

}  // namespace
}  // namespace wildfire
