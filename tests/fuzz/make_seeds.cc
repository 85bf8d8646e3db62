// Writes the seed corpora of the harnesses that take binary input (the rest are
// text, written by hand): valid samples of every DDS type as the wire carries
// them, tile and frame sequences, .npy files, packets. Run once by hand when a
// format changes; its output is committed under tests/fuzz/corpus/.
//
//   make_seeds DIR     writes DIR/<harness>/seed_*
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "config/load_scenario.h"
#include "dds/convert.h"
#include "io/npy.h"
#include "wildfirePubSubTypes.h"

namespace {

using namespace wildfire;
using Bytes = std::vector<uint8_t>;

void Write(const std::filesystem::path& dir, const std::string& name, const Bytes& b) {
  std::filesystem::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary)
      .write(reinterpret_cast<const char*>(b.data()), b.size());
}

template <class Type>
Bytes Sample(uint8_t kind, uint8_t team, typename Type::type m) {
  Type type;
  eprosima::fastrtps::rtps::SerializedPayload_t p(type.getSerializedSizeProvider(&m)());
  type.serialize(&m, &p);
  Bytes b = {kind, team};
  b.insert(b.end(), p.data, p.data + p.length);
  return b;
}

UavState State(int id, int step) {
  UavState u;
  u.id = id;
  u.step = step;
  u.p = Vec3(300 + 10 * id, 310, 40);
  u.v = Vec3(1, 0.5, 0);
  u.pd = Vec3(500, 500, 60);
  u.has_pd = true;
  u.airborne = true;
  u.zeta = 1;
  u.neighbors = 3;
  u.sensing_neighbors = 1;
  u.local_cost = 0.25;
  u.grad = Vec3(0.1, -0.2, 0.01);
  u.msgs_delivered = 40;
  u.msgs_dropped = 2;
  return u;
}

void DdsSamples(const std::filesystem::path& dir) {
  const Scenario s = DefaultScenario();
  const GridSpec g = GridSpec::FromConfig(s.field);
  const Camera cam = Camera::FromConfig(s.camera);
  FrameRef f;
  f.revision = 90;
  f.epoch = 1;
  f.decay_scale = 0.91;
  f.tiles_in_revision = 2;
  f.tiles_in_epoch = 5;
  TickMsg t;
  t.step = 95;
  t.frame = f;
  for (int i = 0; i < 3; ++i) {
    t.roster.push_back({i, 1000u + i});
    t.states.push_back(State(i, 95));
  }
  t.dropped_samples = 4;
  Write(dir, "seed_tick", Sample<msg::TickPubSubType>(0, 9, ToMsg(t)));
  RadioMsg r;
  r.receiver = 2;
  r.step = 95;
  r.frame = f;
  r.status = RadioStatus::kMember;
  r.owner = 1002;
  r.admit = State(2, 95);
  r.heard = {{0, Vec3(300, 310, 40)}, {1, Vec3(310, 310, 40)}};
  r.dropped = 1;
  Write(dir, "seed_radio", Sample<msg::RadioPubSubType>(1, 9, ToMsg(r)));
  r.status = RadioStatus::kDropped;
  r.admit.reset();
  Write(dir, "seed_radio_dropped", Sample<msg::RadioPubSubType>(1, 9, ToMsg(r)));
  TileMsg tile;
  tile.tile_id = 17;
  tile.revision = 90;
  tile.epoch = 1;
  tile.batch_tiles = 2;
  tile.prev_batch = 80;
  tile.samples.assign(static_cast<size_t>(g.tile_cells) * g.tile_cells, 0.0f);
  for (size_t i = 0; i < tile.samples.size(); i += 7) tile.samples[i] = 12.5f;
  Write(dir, "seed_tile", Sample<msg::FireTilePubSubType>(2, 9, ToMsg(tile, g)));
  StateMsg st;
  st.state = State(1, 96);
  st.view_revision = 90;
  st.links = {{0, 50, 1.25, 0.1}, {2, 48, 1.2, 0.2}};
  st.overruns = 3;
  SetFootprint(cam, &st);
  Write(dir, "seed_state", Sample<msg::StateSamplePubSubType>(3, 9, ToMsg(st)));
  st.join = true;
  st.links.clear();
  Write(dir, "seed_state_join", Sample<msg::StateSamplePubSubType>(3, 9, ToMsg(st)));
  Write(dir, "seed_peer", Sample<msg::PeerStatePubSubType>(4, 9, ToPeerMsg(st)));
  StationMsg sm;
  sm.ready = true;
  sm.heard = {{0, 1000}, {1, 1001}};
  sm.held_batch = 80;
  sm.recorded_step = 94;
  Write(dir, "seed_station", Sample<msg::StationStatusPubSubType>(5, 9, ToMsg(sm)));
  Bytes range = Sample<msg::PeerStatePubSubType>(6, 9, ToPeerMsg(st));
  Write(dir, "seed_range_filter", range);
  st.join = false;
  Write(dir, "seed_joins_filter", Sample<msg::StateSamplePubSubType>(7, 9, ToMsg(st)));
  const std::string params[] = {std::string("100.000\0"
                                            "200.000\0"
                                            "50.000\0"
                                            "160.000",
                                            31),
                                std::string("10", 2)};
  for (int i = 0; i < 2; ++i) {
    Bytes b = {8, 9};
    b.insert(b.end(), params[i].begin(), params[i].end());
    Write(dir, "seed_filter_params_" + std::to_string(i), b);
  }
}

void ViewAssembler(const std::filesystem::path& dir) {
  // A 48 x 40 grid of 16-cell tiles: two batches, frames after each, a replay, a late tile.
  Bytes b = {48, 40, 16};
  auto op = [&b](std::vector<uint8_t> o) { b.insert(b.end(), o.begin(), o.end()); };
  op({0, 0, 10, 0, 2, 0xff, 1, 0});  // tile 0, rev 10, epoch 0, batch of 2, first batch
  op({0, 1, 10, 0, 2, 0xff, 1, 0});  // tile 1
  op({1, 0, 10, 0, 0, 2, 2, 0});     // frame rev 10: 2 in revision, 2 in epoch
  op({0, 4, 20, 0, 1, 10, 1, 0});    // tile 4, rev 20, after batch 10
  op({0, 4, 20, 0, 1, 10, 1, 0});    // its replay
  op({2, 0, 20, 0, 1, 1, 3, 0});     // complete-only frame rev 20
  op({3, 0, 30, 0, 0, 1, 3, 0});     // what is missing for rev 30
  op({0, 5, 30, 1, 1, 20, 1, 0});    // a new epoch
  op({1, 0, 30, 1, 0, 1, 1, 0});
  Write(dir, "seed_batches", b);
}

void Npy(const std::filesystem::path& dir) {
  const std::string tmp = (dir / "tmp.npy").string();
  std::filesystem::create_directories(dir);
  std::vector<float> v(32);
  for (size_t i = 0; i < v.size(); ++i) v[i] = 0.5f * static_cast<float>(i);
  WriteNpyFloat32(tmp, v.data(), 4, 8);
  std::filesystem::rename(tmp, dir / "seed_f4_4x8.npy");
  // float64, as numpy.save writes it
  std::string h = "{'descr': '<f8', 'fortran_order': False, 'shape': (4, 8), }";
  h.append(64 - (10 + h.size() + 1) % 64, ' ');
  h += '\n';
  Bytes b = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0, static_cast<uint8_t>(h.size()), 0};
  b.insert(b.end(), h.begin(), h.end());
  for (int i = 0; i < 32; ++i) {
    const double d = 2.0;
    const auto* p = reinterpret_cast<const uint8_t*>(&d);
    b.insert(b.end(), p, p + 8);
  }
  Write(dir, "seed_f8_4x8.npy", b);
}

void Packets(const std::filesystem::path& dir) {
  // delay 40 ms, jitter 25%, a hold of 20; UDP-sized headers to two destinations, a release.
  Bytes b = {40, 25, 20};
  const uint8_t ip[20] = {0x45, 0, 0,   60, 0, 0,   0x40, 0,  64, 17,
                          0,    0, 198, 18, 7, 128, 198,  18, 7,  129};
  for (int k = 0; k < 6; ++k) {
    b.insert(b.end(), {1, static_cast<uint8_t>(10 * k), 20});  // a packet of 20 bytes
    b.insert(b.end(), ip, ip + 20);
    b.back() = static_cast<uint8_t>(129 + k % 2);
  }
  b.insert(b.end(), {0, 255, 0});  // a release, 25 ms on
  Write(dir, "seed_two_links", b);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds DIR\n");
    return 2;
  }
  const std::filesystem::path dir(argv[1]);
  DdsSamples(dir / "dds_samples_fuzz");
  ViewAssembler(dir / "view_assembler_fuzz");
  Npy(dir / "npy_fuzz");
  Packets(dir / "delay_packet_fuzz");
  std::printf("make_seeds: wrote %s\n", dir.c_str());
  return 0;
}
