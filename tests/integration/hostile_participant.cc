// A hostile participant for the integration tests: joins the run's domain and,
// from the run's first tick until its last (at most --seconds), publishes
// samples the system must drop and count: a state with non-finite values, an
// id outside the team, a second process claiming uav 1 (a join, and states at
// the right step), tiles of the wrong size and from a foreign participant, a
// tick from a second clock and a radio sample for uav 0 that is not the
// clock's; and, from a second participant of its own that writes CDR by hand,
// a state and a tick whose boolean bytes are 2 (no type's deserializer reads
// them: a process that let fastcdr's exception out of take() died of it). Prints
// what it sent. With --listen it sends nothing and counts what
// it receives on every topic for --seconds (a participant outside a secured
// team must receive nothing). --simple-discovery: discover peers as a stranger
// would, without the fire server's discovery server.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <memory>
#include <thread>
#include <vector>

#include "config/flags.h"
#include "control/initial_team.h"
#include "dds/convert.h"
#include "dds/dds_node.h"
#include "dds/discovery_watchdog.h"

namespace {

using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;
namespace dds = eprosima::fastdds::dds;

// Bytes sent under a real type's name: what a participant that writes CDR by hand can send.
class RawType final : public dds::TopicDataType {
 public:
  struct Sample {
    std::vector<uint8_t> bytes;  // the payload, encapsulation header first
    InstanceHandle_t key;
  };
  RawType(const std::string& name, uint32_t max_bytes) {
    setName(name.c_str());
    m_typeSize = max_bytes + 4;
    m_isGetKeyDefined = true;
  }
  bool serialize(void* data, SerializedPayload_t* p) override {
    const Sample& s = *static_cast<Sample*>(data);
    if (s.bytes.size() > p->max_size) return false;
    std::memcpy(p->data, s.bytes.data(), s.bytes.size());
    p->length = static_cast<uint32_t>(s.bytes.size());
    p->encapsulation = CDR_LE;
    return true;
  }
  bool deserialize(SerializedPayload_t*, void*) override { return false; }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<uint32_t>(static_cast<Sample*>(data)->bytes.size()); };
  }
  void* createData() override { return new Sample; }
  void deleteData(void* data) override { delete static_cast<Sample*>(data); }
  bool getKey(void* data, InstanceHandle_t* handle, bool) override {
    *handle = static_cast<Sample*>(data)->key;
    return true;
  }
};

// `m` serialized by its own type, with the byte where `flip` differs from `m` set to 2: a
// boolean that is neither false nor true. The key is `m`'s.
template <class Type>
RawType::Sample WithBadBoolean(typename Type::type m, typename Type::type flip) {
  Type type;
  auto bytes = [&type](typename Type::type& x) {
    SerializedPayload_t p(type.getSerializedSizeProvider(&x)());
    type.serialize(&x, &p);
    return std::vector<uint8_t>(p.data, p.data + p.length);
  };
  RawType::Sample s;
  s.bytes = bytes(m);
  const std::vector<uint8_t> other = bytes(flip);
  for (size_t i = 0; i < s.bytes.size() && i < other.size(); ++i)
    if (s.bytes[i] != other[i]) {
      s.bytes[i] = 2;
      break;
    }
  type.getKey(&m, &s.key);
  return s;
}

// A second participant, with the first one's QoS (discovery, transports), that writes raw
// bytes on `topic` under `type_name`, from a publisher in `partition` (empty: none).
struct RawWriter {
  dds::DomainParticipant* participant = nullptr;
  dds::DataWriter* writer = nullptr;
  RawWriter(dds::DataWriter* like, const std::string& topic, const std::string& type_name,
            const std::string& partition) {
    const dds::DomainParticipant* first = like->get_publisher()->get_participant();
    dds::DomainParticipantQos pq = first->get_qos();
    pq.name("hostile_raw");
    participant = dds::DomainParticipantFactory::get_instance()->create_participant(
        first->get_domain_id(), pq);
    if (!participant) throw std::runtime_error("cannot create the raw participant");
    dds::TypeSupport(new RawType(type_name, 1 << 16)).register_type(participant);
    dds::Topic* t = participant->create_topic(topic, type_name, dds::TOPIC_QOS_DEFAULT);
    dds::PublisherQos pub_q = dds::PUBLISHER_QOS_DEFAULT;
    if (!partition.empty()) pub_q.partition().push_back(partition.c_str());
    dds::Publisher* pub = participant->create_publisher(pub_q);
    dds::DataWriterQos wq;
    like->get_qos(wq);
    writer = t && pub ? pub->create_datawriter(t, wq) : nullptr;
    if (!writer) throw std::runtime_error("cannot create the raw writer on " + topic);
  }
};

}  // namespace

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
      state = make([&] { return node.Writer(Endpoint::kStateWriter); });
      tile = make([&] { return node.Writer(Endpoint::kTileWriter); });
      tick = make([&] { return node.Writer(Endpoint::kTickWriter); });
      radio = make([&] { return node.Writer(Endpoint::kRadioWriter, 0); });
      ticks = node.Reader(Endpoint::kTickReader);
    };
    std::unique_ptr<RawWriter> raw_state, raw_tick;
    open();
    DdsNode* node = node_ptr.get();
    if (o.listen) {
      wildfire::dds::DataReader* tiles = node->Reader(Endpoint::kTileReader);
      wildfire::dds::DataReader* states = node->Reader(Endpoint::kStateReader);
      wildfire::dds::DataReader* radio0 = node->Reader(Endpoint::kRadioReader, 0);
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
    // Unsecured only: a secured team admits no participant without an identity.
    if (!o.dds.secure && state && tick) {
      raw_state =
          std::make_unique<RawWriter>(state, "wildfire/uav_state", "wildfire::msg::StateSample",
                                      "uav_" + std::to_string(o.pose_as));
      raw_tick = std::make_unique<RawWriter>(tick, "wildfire/tick", "wildfire::msg::Tick", "");
    }
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.seconds);
    while (std::chrono::steady_clock::now() < end && !done) {
      take_ticks();
      StateMsg claim;  // a second process for uav 1
      claim.state = InitialTeam(s).at(1);
      claim.join = true;
      claim.view_revision = step.load();
      msg::StateSample join = ToMsg(claim);
      if (state) state->write(&join);
      StateMsg u;  // what uav 1 will publish next: a plausible impostor
      u.state = InitialTeam(s).at(1);
      u.state.step = step.load() + 1;
      u.state.p = Vec3(1.0, 2.0, 3.0);
      msg::StateSample m = ToMsg(u);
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
      if (raw_state) {  // a join whose `join` byte is 2; a tick whose `done` byte is 2
        msg::StateSample yes = ToMsg(claim), no = yes;
        no.join(false);
        RawType::Sample bad_state = WithBadBoolean<msg::StateSamplePubSubType>(yes, no);
        msg::Tick t = ToMsg(fake), t2 = t;
        t2.done(true);
        RawType::Sample bad_tick = WithBadBoolean<msg::TickPubSubType>(t, t2);
        raw_state->writer->write(&bad_state);
        raw_tick->writer->write(&bad_tick);
        sent += 2;
      }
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
