#include "dds/dds_node.h"

#include <arpa/inet.h>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPFinder.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/utils/md5.h>
#include <unistd.h>

#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <map>
#include <stdexcept>

#include "config/load_scenario.h"
#include "dds/checked_type.h"
#include "dds/security.h"
#include "model/grid.h"

#ifndef WILDFIRE_QOS_XML
#define WILDFIRE_QOS_XML "qos.xml"
#endif

namespace wildfire {

using eprosima::fastrtps::types::ReturnCode_t;
namespace rtps = eprosima::fastrtps::rtps;

namespace {
// The participant lease (see DdsNode::DdsNode).
constexpr int32_t kLeaseSeconds = 600;

// Path of the QoS profile file: $WILDFIRE_QOS_XML, else the one next to the sources.
std::string QosProfilePath() {
  const char* env = std::getenv("WILDFIRE_QOS_XML");
  return env && *env ? env : WILDFIRE_QOS_XML;
}

// Keyed topics hold 10 instances unless told: size every history from the scenario.
template <class Qos>
void SizeResources(Qos* q, int instances) {
  q->resource_limits().max_instances = instances;
  q->resource_limits().max_samples_per_instance = std::max(1, q->history().depth);
  q->resource_limits().max_samples = instances * q->resource_limits().max_samples_per_instance;
}

bool ValidIPv4(const std::string& a) {
  in_addr out;
  return inet_pton(AF_INET, a.c_str(), &out) == 1;
}

uint64_t Fnv(const uint8_t* data, size_t n, uint64_t h = 1469598103934665603ULL) {
  for (size_t i = 0; i < n; ++i) h = (h ^ data[i]) * 1099511628211ULL;
  return h;
}

// The shared-memory segment each participant sends from: the clock sends every
// tile and radio sample; the others send one small state per step.
uint32_t SegmentBytes(Role role) { return role == Role::kClock ? 8u << 20 : 2u << 20; }

// The shared-memory locator of a port on this host, as Fast DDS 2.9 writes it
// (SHMLocator::create_locator): 'U', then the host id, an MD5 fold of the
// host's IPv4 addresses (Host::compute_id). Both are internal to Fast DDS; the
// discovery server on shared memory needs the locator before it exists.
rtps::Locator_t ShmLocator(uint32_t port) {
  eprosima::fastdds::rtps::LocatorList addresses;
  rtps::IPFinder::getIP4Address(&addresses);
  uint16_t host = 0;
  if (addresses.size() > 0) {
    MD5 md5;
    for (const auto& l : addresses) md5.update(l.address, sizeof(l.address));
    md5.finalize();
    for (size_t i = 0; i < sizeof(md5.digest); i += 2)
      host ^=
          static_cast<uint16_t>((static_cast<uint16_t>(md5.digest[i]) << 8) | md5.digest[i + 1]);
  } else {
    reinterpret_cast<uint8_t*>(&host)[0] = 127;
    reinterpret_cast<uint8_t*>(&host)[1] = 1;
  }
  rtps::Locator_t loc(LOCATOR_KIND_SHM, port);
  loc.address[0] = 'U';
  loc.address[1] = static_cast<rtps::octet>(host);
  loc.address[2] = static_cast<rtps::octet>(host >> 8);
  return loc;
}

// Participant ids number a participant's ports (metatraffic 7400 + 250 D + 10
// + 2 id, user data one more). They are fixed: the clock 0, the station 1,
// agent i 2 + i. Left to Fast DDS, a hundred processes starting at once raced
// for the free ids and two shared one: one agent never received a sample. On
// shared memory an agent also never reuses the ports of a process that died
// (a restarted agent, or a second process for a live id): the others still map
// the dead one's port and would write into it. It takes the first id past the
// team whose ports are not in /dev/shm. On UDP every process of the network lab
// has its own addresses: the fixed id always.
int ParticipantId(const DdsOptions& o, Role role, int uav_id, int team) {
  if (role == Role::kClock) return 0;
  if (role == Role::kStation) return 1;
  auto taken = [&](int id) {
    for (int port : {7400 + 250 * o.domain + 10 + 2 * id, 7400 + 250 * o.domain + 11 + 2 * id})
      if (access(("/dev/shm/fastrtps_port" + std::to_string(port)).c_str(), F_OK) == 0) return true;
    return false;
  };
  if (role == Role::kAgent && (o.transport == "udp" || !taken(2 + uav_id))) return 2 + uav_id;
  if (o.transport == "udp") return -1;
  for (int id = 2 + team; id < 2 + team + 1000; ++id)
    if (!taken(id)) return id;
  return -1;
}

// Fast DDS's log, one plain line per entry on stderr (its default consumer
// writes colour codes to stdout). The refusals of an endpoint that DDS
// Security denies are left out: DdsNode says them once, with the permissions
// file, the identity and the rule.
class PlainLog : public dds::LogConsumer {
 public:
  void Consume(const dds::Log::Entry& e) override {
    const std::string category = e.context.category ? e.context.category : "";
    const bool refusal = (category == "SECURITY" &&
                          (e.message.find("not found in rule") != std::string::npos ||
                           e.message.find("denied") != std::string::npos ||
                           e.message.find("Error checking creation") != std::string::npos)) ||
                         ((category == "DATA_WRITER" || category == "DATA_READER") &&
                          e.message.find("Problem creating") != std::string::npos);
    if (refusal) return;
    std::string m = e.message;
    for (char& c : m)
      if (c == '\n') c = ' ';
    const char* kind = e.kind == dds::Log::Kind::Error     ? "error"
                       : e.kind == dds::Log::Kind::Warning ? "warning"
                                                           : "info";
    std::fprintf(stderr, "fast-dds %s [%s] %s\n", kind, category.c_str(), m.c_str());
  }
};

// Fast DDS's log through PlainLog, once per process; WILDFIRE_DDS_LOG=warning
// (or info) shows what Fast DDS logs below errors.
void SetUpLogging() {
  static std::once_flag log_once;
  std::call_once(log_once, [] {
    dds::Log::ClearConsumers();
    dds::Log::RegisterConsumer(std::make_unique<PlainLog>());
  });
  if (const char* level = std::getenv("WILDFIRE_DDS_LOG")) {
    const std::string l = level;
    if (l == "warning") dds::Log::SetVerbosity(dds::Log::Kind::Warning);
    if (l == "info") dds::Log::SetVerbosity(dds::Log::Kind::Info);
  }
}

// The clock's prefix: fixed, or, secured, as DDS Security derives it from the
// fire server's certificate (every client must name the server by it).
GuidPrefix_t ClockPrefixOf(const DdsOptions& o) {
  GuidPrefix_t prefix = ClockPrefix(o.domain);
  if (o.secure) {
    std::array<uint8_t, 12> candidate;
    std::copy(prefix.value, prefix.value + 12, candidate.begin());
    try {
      const auto p = SecuredPrefix(o.keystore + "/identities/fire_server/cert.pem", candidate);
      std::copy(p.begin(), p.end(), prefix.value);
    } catch (const SecurityError& e) {
      throw ConfigError(e.what());
    }
  }
  return prefix;
}

// Discovery: a server (the clock) and its clients, or simple discovery (secured, or asked for).
void SetDiscovery(const DdsOptions& o, Role role, const GuidPrefix_t& clock_prefix,
                  dds::DomainParticipantQos* pq) {
  auto& wire = pq->wire_protocol();
  // A long participant lease. Fast DDS 2.9.1 checks each remote participant's
  // lease on a timer, and a check that fires while that participant is being
  // removed (it left) finds its cleared proxy and aborts the process
  // (PDP::check_remote_participant_liveliness: assertion "GUID_t::unknown() !=
  // remote_participant->m_guid"; Debian builds keep asserts). With the default
  // 20 s the first checks of a whole team fall 20 s after start-up, just when a
  // 20-second run ends and every agent leaves at once: the fire server died so
  // once in about 12 free-running runs of 30 agents. Nothing here relies on the
  // lease: the protocol's own deadlines drop a silent process in seconds.
  wire.builtin.discovery_config.leaseDuration = eprosima::fastrtps::Duration_t(kLeaseSeconds, 0);
  rtps::Locator_t server;
  if (o.transport == "shm") {
    server = ShmLocator(static_cast<uint32_t>(o.DiscoveryPort()));
  } else {
    rtps::IPLocator::setIPv4(server, o.SimpleDiscovery() ? "127.0.0.1" : o.discovery);
    server.port = static_cast<uint32_t>(o.DiscoveryPort());
  }
  if (o.SimpleDiscovery()) {
    // Fast DDS 2.9.1 cannot secure a discovery server (secure discovery-server
    // endpoints came in 2.10): secured, every participant discovers every other
    // (simple discovery; multicast stays on loopback, or on the lab's bridge).
    wire.builtin.discovery_config.discoveryProtocol = rtps::DiscoveryProtocol_t::SIMPLE;
    if (role == Role::kClock) wire.prefix = ClockPrefix(o.domain);
  } else if (role == Role::kClock) {
    wire.builtin.discovery_config.discoveryProtocol = rtps::DiscoveryProtocol_t::SERVER;
    wire.prefix = ClockPrefix(o.domain);
    wire.builtin.metatrafficUnicastLocatorList.push_back(server);
  } else {
    wire.builtin.discovery_config.discoveryProtocol = rtps::DiscoveryProtocol_t::CLIENT;
    eprosima::fastdds::rtps::RemoteServerAttributes r;
    r.guidPrefix = clock_prefix;
    r.metatrafficUnicastLocatorList.push_back(server);
    wire.builtin.discovery_config.m_DiscoveryServers.push_back(r);
    // An explicit unicast locator (its port filled from the participant id) and
    // none for multicast: a client talks to the server only, so it needs no
    // multicast socket, nor the shared-memory port every participant of the
    // domain would listen on (whose health check failed the whole start-up
    // when one listener lagged).
    rtps::Locator_t own;
    if (o.transport == "shm") {
      own = ShmLocator(0);
    } else {
      rtps::IPLocator::setIPv4(own, o.Interface());
      own.port = 0;
    }
    wire.builtin.metatrafficUnicastLocatorList.push_back(own);
  }
}

// The one transport, shared memory or UDPv4 on one interface.
void SetTransport(const DdsOptions& o, Role role, dds::DomainParticipantQos* pq) {
  auto& transport = pq->transport();
  transport.use_builtin_transports = false;
  if (o.transport == "shm") {
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    shm->segment_size(SegmentBytes(role));
    // Fast DDS declares a port dead, for good, when its listener has not
    // answered a health check for this long; every idle listener wakes every
    // third of it to answer, and opening a port can wait that third. At 250 ms,
    // with a hundred processes on two cores, healthy agents lost their radio
    // for the rest of the run; at 10 s, opening ports stalled the start-up. A
    // killed process's port is found by its file lock, not by this timeout.
    shm->healthy_check_timeout_ms(2000);
    transport.user_transports.push_back(shm);
  } else {
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->sendBufferSize = udp->receiveBufferSize = 4u << 20;
    // One datagram per Ethernet frame: a 16 KiB tile is then sent as RTPS
    // fragments, each repaired on its own, not as 11 IP fragments of which any
    // lost one loses the whole datagram (at 10% loss, 31% of tile datagrams got
    // through and a lockstep agent once missed its deadline in the lab).
    // On loopback (MTU 64 KiB) nothing is fragmented at all: Fast DDS 2.9.1
    // asserts on a keyed sample reassembled from fragments that reached a reader
    // out of order (DataReaderHistory::update_instance_nts; fixed upstream in
    // 2.10.x / 2.14.x, eProsima/Fast-DDS#4261), which a frozen agent hit on
    // resume (docs/protocol.md, "Faults").
    udp->maxMessageSize = o.Interface() == "127.0.0.1" ? 65000 : 1400;
    udp->interfaceWhiteList.push_back(o.Interface());
    transport.user_transports.push_back(udp);
  }
}

// The identity a secured participant authenticates as.
std::string IdentityOf(const DdsOptions& o, Role role, int uav_id) {
  return !o.identity.empty()      ? o.identity
         : role == Role::kClock   ? "fire_server"
         : role == Role::kStation ? "ground_station"
         : role == Role::kAgent   ? "uav_" + std::to_string(uav_id)
                                  : "observer";
}

}  // namespace

void DdsOptions::AddTo(FlagSet* f) {
  f->Int("domain", &domain, 0, 232, "D", "DDS domain id (required); every run needs its own");
  f->String("discovery", &discovery, "ADDR",
            "IPv4 address of the fire server, which runs discovery (fire_server: the address it "
            "listens on; default 127.0.0.1); or simple: standard SPDP/SEDP discovery with no "
            "server, so any DDS implementation or tool on the host can discover and read the team");
  f->Choice("transport", &transport, {"udp", "shm"},
            "udp: UDPv4 only, shared memory and data sharing off (the default: one host on "
            "loopback, the network lab, several hosts); shm: Fast DDS shared memory (one host, "
            "about 4% faster, but a process killed or frozen while it holds a port's lock "
            "stalls every process that sends to that port: docs/protocol.md, Faults)");
  f->String("interface", &interface, "ADDR",
            "the local IPv4 address UDP uses (default: 127.0.0.1, "
            "or with --transport udp the --discovery address)");
  f->Bool("secure", &secure,
          "DDS Security: authentication, access control and encryption (needs --keystore)");
  f->String("keystore", &keystore, "DIR", "the keystore made by scripts/make_keystore.sh");
  f->String("identity", &identity, "NAME",
            "the keystore identity to use (default: fire_server, ground_station or uav_<id>)");
}

void DdsOptions::Check(const FlagSet& flags) const {
  flags.Require("domain");
  if (discovery != "simple" && !ValidIPv4(discovery))
    throw ConfigError("--discovery = " + discovery + ": must be an IPv4 address or simple");
  if (!interface.empty() && !ValidIPv4(interface))
    throw ConfigError("--interface = " + interface + ": must be an IPv4 address");
  if (secure && keystore.empty())
    throw ConfigError("--secure needs --keystore DIR (scripts/make_keystore.sh DIR)");
  if (!secure && (!keystore.empty() || !identity.empty()))
    throw ConfigError("--keystore and --identity take effect only with --secure");
}

std::string DdsOptions::Interface() const {
  if (!interface.empty()) return interface;
  return transport == "udp" && discovery != "simple" ? discovery : "127.0.0.1";
}

uint64_t HashGuid(const GUID_t& g) { return Fnv(g.entityId.value, 4, Fnv(g.guidPrefix.value, 12)); }

uint64_t HashPrefix(const GuidPrefix_t& p) { return Fnv(p.value, 12); }

GuidPrefix_t ClockPrefix(int domain) {
  GuidPrefix_t p;
  const uint8_t v[12] = {'W', 'F', 'C', 'L', 'O', 'C',
                         'K', 0,   0,   0,   0,   static_cast<uint8_t>(domain)};
  std::copy(v, v + 12, p.value);
  return p;
}

void MatchTracker::on_publication_matched(dds::DataWriter*,
                                          const dds::PublicationMatchedStatus& st) {
  const GUID_t reader = rtps::iHandle2GUID(st.last_subscription_handle);
  {
    std::lock_guard<std::mutex> lock(mu_);
    changes_.push_back({HashPrefix(reader.guidPrefix), st.current_count_change > 0});
  }
  wake_->set_trigger_value(true);
}

std::vector<MatchTracker::Change> MatchTracker::Take() {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<Change> out;
  out.swap(changes_);
  return out;
}

// Everything the participant owns, declared in the order of creation, so that
// the participant (which deletes its contained entities) goes before the
// listeners its writers call.
struct DdsNode::Entities {
  explicit Entities(dds::GuardCondition* wake)
      : tick_matches(wake), tile_matches(wake), radio_matches(wake) {}
  MatchTracker tick_matches, tile_matches, radio_matches;
  WriterPartitions partitions;
  struct Participant {
    dds::DomainParticipant* p = nullptr;
    ~Participant() {
      if (!p) return;
      p->delete_contained_entities();
      dds::DomainParticipantFactory::get_instance()->delete_participant(p);
    }
  } participant;
  dds::Publisher* publisher = nullptr;
  dds::Publisher* state_publisher = nullptr;  // partition uav_<id> (an agent)
  dds::Subscriber* subscriber = nullptr;
  dds::Subscriber* state_subscriber = nullptr;  // partition uav_*
  dds::Topic* tick = nullptr;
  dds::Topic* tile = nullptr;
  std::map<int, dds::Topic*> radio;  // by receiver
  dds::Topic* state = nullptr;
  dds::Topic* peer = nullptr;
  dds::ContentFilteredTopic* peer_filtered = nullptr;  // an agent's range-filtered view of peer
  dds::ContentFilteredTopic* state_joins = nullptr;    // uav_state, joins only (CreateJoinReader)
  dds::Topic* station = nullptr;
};

DdsNode::DdsNode(const DdsOptions& o, Role role, const std::string& name, const Scenario& s,
                 int uav_id)
    : s_(s), o_(o), uav_id_(uav_id), e_(std::make_unique<Entities>(&wake_)) {
  SetUpLogging();
  auto* factory = dds::DomainParticipantFactory::get_instance();
  const std::string path = QosProfilePath();
  if (factory->load_XML_profiles_file(path) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("cannot load QoS profiles from " + path);
  dds::DomainParticipantQos pq;
  pq.name(name);
  clock_prefix_ = ClockPrefixOf(o);
  SetDiscovery(o, role, clock_prefix_, &pq);
  SetTransport(o, role, &pq);
  const int pid = ParticipantId(o, role, uav_id, s.team.uavs);
  // A participant's user ports are 7400 + 250 domain + 10 + 2 id and one more: past
  // 65535 Fast DDS forms no locator and the process is silently deaf (seen: uavs 61-99
  // of 100 on domain 232 were never heard). Every process checks the team's highest id.
  const auto last_port = [](int domain, int id) { return 7400 + 250 * domain + 11 + 2 * id; };
  const int top = std::max(pid, s.team.uavs + 1);
  if (const int port = last_port(o.domain, top); port > 65535)
    throw std::runtime_error(
        "domain " + std::to_string(o.domain) + " has no UDP ports for a team of " +
        std::to_string(s.team.uavs) + " (participant " + std::to_string(top) + " would need port " +
        std::to_string(port) +
        "): use a domain <= " + std::to_string((65535 - last_port(0, s.team.uavs + 1)) / 250));
  pq.wire_protocol().participant_id = pid;
  if (o.secure) {
    identity_ = IdentityOf(o, role, uav_id);
    try {
      const SecurityFiles files = CheckKeystore(o.keystore, identity_);
      permissions_ = files.permissions;
      ApplySecurity(files, &pq);
    } catch (const SecurityError& e) {
      throw ConfigError(e.what());
    }
  }
  e_->participant.p =
      factory->create_participant(o.domain, pq, &e_->partitions, dds::StatusMask::none());
  if (!e_->participant.p)
    throw std::runtime_error(
        "cannot create a DDS participant on domain " + std::to_string(o.domain) +
        (o.secure ? " (DDS Security refused identity " + identity_ + ": see the log above)" : ""));
  CreateEntities(uav_id);
}

// The types, the content filters, the publishers and subscribers and the topics.
void DdsNode::CreateEntities(int uav_id) {
  dds::DomainParticipant* p = e_->participant.p;

  // Checked: a sample fastcdr cannot read is refused and counted, never thrown (checked_type.h).
  dds::TypeSupport(new CheckedType<msg::TickPubSubType>(&undecodable_)).register_type(p);
  dds::TypeSupport(new CheckedType<msg::FireTilePubSubType>(&undecodable_)).register_type(p);
  dds::TypeSupport(new CheckedType<msg::RadioPubSubType>(&undecodable_)).register_type(p);
  dds::TypeSupport(new CheckedType<msg::StateSamplePubSubType>(&undecodable_)).register_type(p);
  dds::TypeSupport(new CheckedType<msg::StationStatusPubSubType>(&undecodable_)).register_type(p);
  dds::TypeSupport(new CheckedType<msg::PeerStatePubSubType>(&undecodable_)).register_type(p);
  // On every participant, so every writer can filter for its readers.
  for (const char* filter_class :
       {RangeFilterFactory::kClassName, RangeFilterFactory::kJoinsClassName})
    if (p->register_content_filter_factory(filter_class, &range_filter_) !=
        ReturnCode_t::RETCODE_OK)
      throw std::runtime_error(std::string("cannot register the content filter ") + filter_class);
  e_->publisher = p->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  e_->subscriber = p->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  // The state topic is partitioned by UAV id: an agent writes in uav_<id> (with
  // DDS Security its permissions allow no other), readers read uav_*.
  dds::PublisherQos state_pub = dds::PUBLISHER_QOS_DEFAULT;
  if (uav_id >= 0) state_pub.partition().push_back(("uav_" + std::to_string(uav_id)).c_str());
  e_->state_publisher = p->create_publisher(state_pub);
  dds::SubscriberQos state_sub = dds::SUBSCRIBER_QOS_DEFAULT;
  state_sub.partition().push_back("uav_*");
  e_->state_subscriber = p->create_subscriber(state_sub);
  e_->tick = p->create_topic("wildfire/tick", "wildfire::msg::Tick", dds::TOPIC_QOS_DEFAULT);
  e_->tile =
      p->create_topic("wildfire/fire_tile", "wildfire::msg::FireTile", dds::TOPIC_QOS_DEFAULT);
  e_->state =
      p->create_topic("wildfire/uav_state", "wildfire::msg::StateSample", dds::TOPIC_QOS_DEFAULT);
  e_->station =
      p->create_topic("wildfire/station", "wildfire::msg::StationStatus", dds::TOPIC_QOS_DEFAULT);
  e_->peer =
      p->create_topic("wildfire/peer_state", "wildfire::msg::PeerState", dds::TOPIC_QOS_DEFAULT);
  if (!e_->publisher || !e_->subscriber || !e_->state_publisher || !e_->state_subscriber ||
      !e_->tick || !e_->tile || !e_->state || !e_->station || !e_->peer)
    throw std::runtime_error("cannot create the DDS publishers, subscribers and topics");
}

DdsNode::~DdsNode() = default;

const GuidPrefix_t& DdsNode::prefix() const { return e_->participant.p->guid().guidPrefix; }

void WriterPartitions::on_publisher_discovery(
    dds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) {
  const auto names = info.info.m_qos.m_partition.getNames();
  std::lock_guard<std::mutex> lock(mu_);
  if (info.status == eprosima::fastrtps::rtps::WriterDiscoveryInfo::REMOVED_WRITER)
    partition_.erase(info.info.guid());
  else
    partition_[info.info.guid()] = names.size() == 1 ? names[0] : "";
}

bool WriterPartitions::Known(const GUID_t& writer) const {
  std::lock_guard<std::mutex> lock(mu_);
  return partition_.count(writer) > 0;
}

bool DdsNode::WriterKnown(const dds::SampleInfo& info) const {
  if (e_->partitions.Known(info.sample_identity.writer_guid())) return true;
  ++unverified_;
  return false;
}

std::string WriterPartitions::Of(const GUID_t& writer) const {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = partition_.find(writer);
  return it == partition_.end() ? "" : it->second;
}

bool DdsNode::SpeaksFor(const dds::SampleInfo& info, int uav_id, std::string* why) const {
  const std::string want = "uav_" + std::to_string(uav_id);
  const std::string got = e_->partitions.Of(info.sample_identity.writer_guid());
  if (got == want) return true;
  if (why)
    *why =
        "uav " + std::to_string(uav_id) + " from a writer " +
        (got.empty() ? "not discovered (or not in exactly one partition)" : "in partition " + got) +
        ", not " + want;
  return false;
}

void DdsNode::Refused(const std::string& what, const std::string& topic,
                      const std::string& partition) const {
  if (!o_.secure) throw std::runtime_error("cannot create a " + what + " for " + topic);
  throw ConfigError(
      permissions_ + " (identity " + identity_ + "): the permissions do not allow " +
      (what == "writer" ? "publishing " : "subscribing to ") + topic +
      (partition.empty() ? " in the default partition" : " in partition " + partition));
}

bool DdsNode::FromClock(const dds::SampleInfo& info) const {
  return info.sample_identity.writer_guid().guidPrefix == clock_prefix_;
}

dds::DataWriter* DdsNode::MakeWriter(dds::Publisher* pub, dds::Topic* topic,
                                     const std::string& profile, int instances,
                                     dds::DataWriterListener* listener) {
  dds::DataWriterQos q;
  if (pub->get_datawriter_qos_from_profile(profile, q) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(QosProfilePath() + ": no data_writer profile '" + profile + "'");
  SizeResources(&q, instances);
  if (o_.transport == "udp") q.data_sharing().off();
  // Per-step topics: no heartbeat after every sample (each made every reader
  // answer at once); their periodic heartbeat (qos.xml) repairs a loss. Tiles
  // keep it: their periodic heartbeat is slower.
  q.reliable_writer_qos().disable_heartbeat_piggyback = topic != e_->tile;
  // Their periodic heartbeat is then the only repair of a lost sample, and each
  // one makes every reader answer. On shared memory a loss is rare and a 20 ms
  // period flooded 2 cores at 100 agents (a heartbeat and an answer per writer
  // and reader 50 times a second); on UDP, where the lab drops packets, repairs
  // must be prompt.
  if (topic != e_->tile)
    q.reliable_writer_qos().times.heartbeatPeriod =
        eprosima::fastrtps::Duration_t(0, o_.transport == "udp" ? 20000000u : 200000000u);
  dds::DataWriter* w =
      pub->create_datawriter(topic, q, listener, dds::StatusMask::publication_matched());
  if (!w) {
    dds::PublisherQos pq;
    pub->get_qos(pq);
    const auto names = pq.partition().names();
    Refused("writer", topic->get_name(), names.empty() ? "" : names[0]);
  }
  return w;
}

dds::DataReader* DdsNode::MakeReader(dds::Subscriber* sub, dds::TopicDescription* topic,
                                     const std::string& profile, int instances) {
  dds::DataReaderQos q;
  if (sub->get_datareader_qos_from_profile(profile, q) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(QosProfilePath() + ": no data_reader profile '" + profile + "'");
  SizeResources(&q, instances);
  if (o_.transport == "udp") q.data_sharing().off();
  dds::DataReader* r = sub->create_datareader(topic, q);
  if (!r) {
    dds::SubscriberQos sq;
    sub->get_qos(sq);
    const auto names = sq.partition().names();
    Refused("reader", topic->get_name(), names.empty() ? "" : names[0]);
  }
  return r;
}

namespace {
int Tiles(const Scenario& s) { return GridSpec::FromConfig(s.field).tiles(); }
// Room for the team plus hostile ids that are read, counted and dropped.
int StateInstances(const Scenario& s) { return s.team.uavs + 64; }
}  // namespace

dds::DataWriter* DdsNode::CreateTickWriter() {
  return MakeWriter(e_->publisher, e_->tick, "tick_writer", 1, &e_->tick_matches);
}
dds::DataWriter* DdsNode::CreateTileWriter() {
  return MakeWriter(e_->publisher, e_->tile, "tile_writer", Tiles(s_), &e_->tile_matches);
}
dds::Topic* DdsNode::RadioTopic(int receiver) {
  dds::Topic*& t = e_->radio[receiver];
  if (!t) {
    t = e_->participant.p->create_topic("wildfire/radio/uav_" + std::to_string(receiver),
                                        "wildfire::msg::Radio", dds::TOPIC_QOS_DEFAULT);
    if (!t)
      throw std::runtime_error("cannot create the radio topic of uav " + std::to_string(receiver));
  }
  return t;
}
dds::DataWriter* DdsNode::CreateRadioWriter(int receiver) {
  return MakeWriter(e_->publisher, RadioTopic(receiver), "radio_writer", 1, &e_->radio_matches);
}
std::vector<MatchTracker::Change> DdsNode::TakeMatches(ClockEndpoint e) {
  switch (e) {
    case ClockEndpoint::kTick:
      return e_->tick_matches.Take();
    case ClockEndpoint::kTile:
      return e_->tile_matches.Take();
    case ClockEndpoint::kRadio:
      return e_->radio_matches.Take();
  }
  return {};
}
dds::DataWriter* DdsNode::CreateStateWriter(bool free_running) {
  return MakeWriter(e_->state_publisher, e_->state,
                    free_running ? "state_writer_free" : "state_writer", 1, nullptr);
}
dds::DataWriter* DdsNode::CreatePeerWriter() {
  dds::DataWriterQos q;
  if (e_->state_publisher->get_datawriter_qos_from_profile("peer_writer", q) !=
      ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(QosProfilePath() + ": no data_writer profile 'peer_writer'");
  SizeResources(&q, 1);
  q.data_sharing().off();  // the writer filters only what it sends itself (no data sharing)
  // Room to filter for the whole team (Fast DDS sends unfiltered to readers past the limit).
  q.writer_resource_limits().reader_filters_allocation =
      eprosima::fastrtps::ResourceLimitedContainerConfig(0, static_cast<size_t>(StateInstances(s_)),
                                                         8);
  dds::DataWriter* w =
      e_->state_publisher->create_datawriter(e_->peer, q, nullptr, dds::StatusMask::none());
  if (!w) Refused("writer", e_->peer->get_name(), "uav_" + std::to_string(uav_id_));
  return w;
}
dds::DataReader* DdsNode::CreatePeerReader(const Vec3* centre, double radius_m) {
  dds::TopicDescription* topic = e_->peer;
  if (centre) {
    const std::vector<std::string> params = RangeFilterFactory::Parameters(*centre, radius_m);
    e_->peer_filtered = e_->participant.p->create_contentfilteredtopic(
        "wildfire/peer_state/in_range", e_->peer, RangeFilterFactory::kExpression, params,
        RangeFilterFactory::kClassName);
    if (!e_->peer_filtered)
      throw std::runtime_error("cannot create the range-filtered peer-state topic");
    topic = e_->peer_filtered;
  }
  dds::DataReaderQos q;
  if (e_->state_subscriber->get_datareader_qos_from_profile("peer_reader", q) !=
      ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(QosProfilePath() + ": no data_reader profile 'peer_reader'");
  SizeResources(&q, StateInstances(s_));
  q.data_sharing().off();  // the writer filters only what it sends itself (no data sharing)
  dds::DataReader* r = e_->state_subscriber->create_datareader(topic, q);
  if (!r) Refused("reader", e_->peer->get_name(), "uav_*");
  return r;
}
void DdsNode::MovePeerFilter(const Vec3& centre, double radius_m) {
  if (!e_->peer_filtered) return;
  if (e_->peer_filtered->set_expression_parameters(
          RangeFilterFactory::Parameters(centre, radius_m)) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("cannot move the peer-state range filter");
}
dds::DataWriter* DdsNode::CreateStationWriter() {
  return MakeWriter(e_->publisher, e_->station, "station_writer", 1, nullptr);
}
dds::DataReader* DdsNode::CreateTickReader() {
  return MakeReader(e_->subscriber, e_->tick, "tick_reader", 1);
}
dds::DataReader* DdsNode::CreateTileReader() {
  return MakeReader(e_->subscriber, e_->tile, "tile_reader", Tiles(s_) + 16);
}
dds::DataReader* DdsNode::CreateRadioReader(int receiver) {
  return MakeReader(e_->subscriber, RadioTopic(receiver), "radio_reader", 1);
}
dds::DataReader* DdsNode::CreateStateReader(bool reliable, bool free_running) {
  return MakeReader(e_->state_subscriber, e_->state,
                    free_running ? "state_reader_free"
                    : reliable   ? "state_reader"
                                 : "state_reader_clock",
                    StateInstances(s_));
}
dds::DataReader* DdsNode::CreateJoinReader() {
  // The free-running fire server and the lockstep station need the joins only, not the
  // team's states: a filter evaluated by each writer before it sends (range_filter.h).
  e_->state_joins = e_->participant.p->create_contentfilteredtopic(
      "wildfire/uav_state/joins", e_->state, RangeFilterFactory::kJoinsExpression,
      {std::to_string(s_.team.uavs)}, RangeFilterFactory::kJoinsClassName);
  if (!e_->state_joins) throw std::runtime_error("cannot create the joins-only uav_state topic");
  return MakeReader(e_->state_subscriber, e_->state_joins, "state_reader_clock",
                    StateInstances(s_));
}
dds::DataReader* DdsNode::CreateStationReader() {
  return MakeReader(e_->subscriber, e_->station, "station_reader", 4);
}

ReaderWait::ReaderWait() { waitset_.attach_condition(stop_); }

void ReaderWait::Add(dds::DataReader* reader) {
  dds::StatusCondition& c = reader->get_statuscondition();
  c.set_enabled_statuses(dds::StatusMask::data_available());
  waitset_.attach_condition(c);
}

void ReaderWait::Add(dds::GuardCondition& guard) {
  waitset_.attach_condition(guard);
  guards_.push_back(&guard);
}

bool ReaderWait::Wait(double timeout_s) {
  if (timeout_s > 0) {
    dds::ConditionSeq active;
    const double t = std::min(timeout_s, 3600.0);
    const int32_t sec = static_cast<int32_t>(t);
    const uint32_t nsec = static_cast<uint32_t>((t - sec) * 1e9);
    waitset_.wait(active, eprosima::fastrtps::Duration_t(sec, nsec));
  }
  for (auto* g : guards_) g->set_trigger_value(false);
  return !stop_.get_trigger_value();
}

}  // namespace wildfire
