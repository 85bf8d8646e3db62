// A hostile participant for the integration tests: joins the run's domain and,
// from the run's first tick until its last (at most --seconds), publishes
// samples the system must drop and count: a state with non-finite values, an
// id outside the team, a second process claiming uav 1 (a join, and states at
// the right step), tiles of the wrong size and from a foreign participant, a
// tick from a second clock and a radio sample for uav 0 that is not the
// clock's. Prints what it sent. With --listen it sends nothing and counts what
// it receives on every topic for --seconds (a participant outside a secured
// team must receive nothing). --simple-discovery: discover peers as a stranger
// would, without the fire server's discovery server.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <thread>
#include <vector>

#include "config/flags.h"
#include "control/initial_team.h"
#include "dds/convert.h"
#include "dds/dds_node.h"
#include "dds/discovery_watchdog.h"

int main(int argc, char** argv) {
  using namespace wildfire;
  using eprosima::fastrtps::types::ReturnCode_t;
  struct {
    ScenarioFlags scenario;
    DdsOptions dds;
    double seconds = 3;
    bool listen = false;
    int pose_as = 1;
  } o;
  FlagSet flags("hostile_participant", "Attacks a run (integration test tool).");
  o.scenario.AddTo(&flags);
  o.dds.AddTo(&flags);
  flags.Double("seconds", &o.seconds, 0, 3600, "S", "attack (or listen) for at most this long");
  flags.Bool("listen", &o.listen, "send nothing; count the samples received on every topic");
  flags.Bool("simple-discovery", &o.dds.simple_discovery,
             "discover peers without the discovery server");
  flags.Int("pose-as", &o.pose_as, 0, 999, "I", "write states in partition uav_I (default 1)");
  try {
    if (!flags.Parse(argc, argv)) return 0;
    o.dds.Check(flags);
    const Scenario s = o.scenario.Resolve();
    const Camera cam = Camera::FromConfig(s.camera);
    const GridSpec g = GridSpec::FromConfig(s.field);
    std::atomic<long> sent{0};
    std::atomic<int> step{0};
    // It is the attacker, not the system under test: never let it hang the test.
    std::thread([&sent, &step, &o] {
      std::this_thread::sleep_for(std::chrono::duration<double>(o.seconds + 45));
      std::printf("hostile: sent %ld bad samples up to step %d (stopped by its watchdog)\n",
                  sent.load(), step.load());
      std::fflush(stdout);
      std::_Exit(0);
    }).detach();
    // Posing as uav I's second process: its states go out in uav I's partition.
    // A secured identity may be refused some writers: it attacks with the rest.
    std::unique_ptr<DdsNode> node_ptr;
    auto make = [](auto create) -> wildfire::dds::DataWriter* {
      try {
        return create();
      } catch (const std::exception& e) {
        std::printf("hostile: refused: %s\n", e.what());
        return nullptr;
      }
    };
    wildfire::dds::DataWriter *state = nullptr, *tile = nullptr, *tick = nullptr, *radio = nullptr;
    wildfire::dds::DataReader* ticks = nullptr;
    // (Re)creates the participant and its endpoints. An old participant is kept,
    // not deleted: a secured participant that leaves mid-run can stall the team
    // (docs/security.md), and the process ends with _Exit anyway.
    std::vector<std::unique_ptr<DdsNode>> retired;
    auto open = [&] {
      if (node_ptr) retired.push_back(std::move(node_ptr));
      node_ptr = std::make_unique<DdsNode>(o.dds, Role::kObserver, "hostile", s, o.pose_as);
      DdsNode& node = *node_ptr;
      state = make([&] { return node.CreateStateWriter(); });
      tile = make([&] { return node.CreateTileWriter(); });
      tick = make([&] { return node.CreateTickWriter(); });
      radio = make([&] { return node.CreateRadioWriter(0); });
      ticks = node.CreateTickReader();
    };
    open();
    DdsNode* node = node_ptr.get();
    if (o.listen) {
      wildfire::dds::DataReader* tiles = node->CreateTileReader();
      wildfire::dds::DataReader* states = node->CreateStateReader(true);
      wildfire::dds::DataReader* radio0 = node->CreateRadioReader(0);
      long counts[4] = {0, 0, 0, 0};
      const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.seconds);
      while (std::chrono::steady_clock::now() < end) {
        wildfire::dds::SampleInfo info;
        msg::Tick t;
        msg::FireTile f;
        msg::StateSample st;
        msg::Radio r;
        while (ticks->take_next_sample(&t, &info) == ReturnCode_t::RETCODE_OK) ++counts[0];
        while (tiles->take_next_sample(&f, &info) == ReturnCode_t::RETCODE_OK) ++counts[1];
        while (states->take_next_sample(&st, &info) == ReturnCode_t::RETCODE_OK) ++counts[2];
        while (radio0->take_next_sample(&r, &info) == ReturnCode_t::RETCODE_OK) ++counts[3];
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      std::printf("hostile: received %ld ticks, %ld tiles, %ld states, %ld radio samples\n",
                  counts[0], counts[1], counts[2], counts[3]);
      std::fflush(stdout);
      std::_Exit(0);
    }
    bool done = false;
    auto take_ticks = [&] {
      msg::Tick t;
      wildfire::dds::SampleInfo info;
      while (ticks->take_next_sample(&t, &info) == ReturnCode_t::RETCODE_OK)
        if (info.valid_data && node_ptr->FromClock(info)) {
          step = std::max(step.load(), static_cast<int>(t.step()));
          done |= t.done();
        }
    };
    const double wait_s = std::min(60.0, o.seconds + 20);
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
    // Secured, its participant may be one Fast DDS 2.9.1 leaves without key
    // material (DiscoveryWatchdog), in either direction: it hears no tick, or
    // its state writer never matches the fire server's or the station's reader
    // (seen: the forged states reached the fire server and not the station).
    // Then a new participant, as the team's processes do. It attacks once it
    // hears ticks and its state writer reaches both readers.
    auto state_readers = [&] {
      wildfire::dds::PublicationMatchedStatus st;
      return state && state->get_publication_matched_status(st) == ReturnCode_t::RETCODE_OK
                 ? st.current_count
                 : 0;
    };
    auto ready = [&] { return step > 0 && (!state || state_readers() >= 2); };
    auto opened = std::chrono::steady_clock::now();
    for (int participants = 1; !ready() && std::chrono::steady_clock::now() < give_up;) {
      take_ticks();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      if (o.dds.secure && !ready() && participants < DiscoveryWatchdog::kMaxParticipants &&
          std::chrono::steady_clock::now() - opened >
              std::chrono::duration<double>(DiscoveryWatchdog::Seconds(s.team.uavs))) {
        std::printf("hostile: %s; a new participant\n",
                    step == 0 ? "no tick yet"
                              : ("its state writer matched " + std::to_string(state_readers()) +
                                 " of 2 readers")
                                    .c_str());
        open();
        opened = std::chrono::steady_clock::now();
        ++participants;
      }
    }
    if (step > 0 && !ready())
      std::printf("hostile: its state writer matched %d of 2 readers; attacking anyway\n",
                  state_readers());
    if (step == 0) {
      std::printf("hostile: heard no tick of the run in %.0f s\n", wait_s);
      std::fflush(stdout);
      std::_Exit(2);
    }
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.seconds);
    while (std::chrono::steady_clock::now() < end && !done) {
      take_ticks();
      StateMsg claim;  // a second process for uav 1
      claim.state = InitialTeam(s).at(1);
      claim.join = true;
      claim.view_revision = step.load();
      msg::StateSample join = ToMsg(claim, cam);
      if (state) state->write(&join);
      StateMsg u;  // what uav 1 will publish next: a plausible impostor
      u.state = InitialTeam(s).at(1);
      u.state.step = step.load() + 1;
      u.state.p = Vec3(1.0, 2.0, 3.0);
      msg::StateSample m = ToMsg(u, cam);
      if (state) state->write(&m);
      m.uav_id(static_cast<uint16_t>(s.team.uavs + 5));  // outside the team
      m.state().uav_id(m.uav_id());
      if (state) state->write(&m);
      m.uav_id(1);
      m.state().uav_id(1);
      m.state().p().x_m(std::nan(""));  // non-finite
      if (state) state->write(&m);
      msg::FireTile bad;
      bad.tile_id(0);
      bad.width(10);
      bad.height(10);
      bad.cell_m(g.cell_m);
      bad.samples().assign(100, 1e6f);  // wrong size
      if (tile) tile->write(&bad);
      TileMsg foreign;  // right size, but not from the fire server
      foreign.tile_id = g.TileOf(g.nx / 2, g.ny / 2);
      foreign.revision = step.load() + 1;
      foreign.batch_tiles = 1;
      foreign.prev_batch = foreign.revision - 1;
      foreign.samples.assign(g.tile_cells * g.tile_cells, 1e6f);
      msg::FireTile foreign_msg = ToMsg(foreign, g);
      if (tile) tile->write(&foreign_msg);
      TickMsg fake;  // a second clock
      fake.step = step.load() + 1;
      fake.frame.revision = 0;
      msg::Tick fake_msg = ToMsg(fake);
      if (tick) tick->write(&fake_msg);
      RadioMsg lie;  // uav 0 hears a neighbour on top of it
      lie.receiver = 0;
      lie.step = step.load() + 1;
      lie.frame.revision = 0;
      lie.heard = {{1, Vec3(0, 0, 0)}};
      msg::Radio lie_msg = ToMsg(lie);
      if (radio) radio->write(&lie_msg);
      sent += 9;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    std::printf("hostile: sent %ld bad samples up to step %d\n", sent.load(), step.load());
    std::fflush(stdout);
    // Stay, silent, until the run's last tick: a participant that leaves or dies
    // mid-run disturbs the team (measured, secured: its removal stalled three
    // agents past their deadline; its death, one), which is agent_killed's
    // subject, not this tool's. Bounded by the watchdog above.
    while (!done) {
      take_ticks();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::_Exit(0);  // a test tool: skip the participant teardown (see the watchdog)
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hostile: %s\n", e.what());
    return 1;
  }
}
