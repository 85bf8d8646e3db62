#include "dds/dds_node.h"

#include <arpa/inet.h>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPFinder.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/utils/md5.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <map>
#include <stdexcept>
#include <tuple>
#include <type_traits>

#include "config/load_scenario.h"
#include "dds/checked_type.h"
#include "dds/security.h"
#include "dds/topic_types.h"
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
  if (role == Role::kAgent && (o.transport == Transport::kUdp || !taken(2 + uav_id)))
    return 2 + uav_id;
  if (o.transport == Transport::kUdp) return -1;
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
  if (o.transport == Transport::kShm) {
    server = ShmLocator(static_cast<uint32_t>(o.DiscoveryPort()));
  } else {
    rtps::IPLocator::setIPv4(server, o.SimpleDiscovery() ? "127.0.0.1" : o.discovery.server);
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
    if (o.transport == Transport::kShm) {
      own = ShmLocator(0);
    } else {
      rtps::IPLocator::setIPv4(own, o.Interface());
      own.port = 0;
    }
    wire.builtin.metatrafficUnicastLocatorList.push_back(own);
  }
}

// The MTU of the interface that holds `ipv4`, or 0 if none does.
int InterfaceMtu(const std::string& ipv4) {
  ifaddrs* all = nullptr;
  if (getifaddrs(&all) != 0) return 0;
  int mtu = 0;
  for (ifaddrs* a = all; a != nullptr && mtu == 0; a = a->ifa_next) {
    if (a->ifa_addr == nullptr || a->ifa_addr->sa_family != AF_INET) continue;
    char text[INET_ADDRSTRLEN] = {};
    const auto* in = reinterpret_cast<const sockaddr_in*>(a->ifa_addr);
    if (inet_ntop(AF_INET, &in->sin_addr, text, sizeof text) == nullptr || ipv4 != text) continue;
    const int fd = socket(AF_INET, SOCK_DGRAM, 0);
    if (fd < 0) break;
    ifreq r{};
    std::snprintf(r.ifr_name, sizeof r.ifr_name, "%s", a->ifa_name);
    if (ioctl(fd, SIOCGIFMTU, &r) == 0) mtu = r.ifr_mtu;
    close(fd);
  }
  freeifaddrs(all);
  return mtu;
}

// A UDP datagram's largest size on `ipv4`'s interface: one frame, with room for the IP and UDP
// headers (1400 on Ethernet's 1500, 8900 in the lab's jumbo frames, 65000 on loopback).
uint32_t MaxMessageSize(const std::string& ipv4) {
  const int mtu = InterfaceMtu(ipv4);
  return static_cast<uint32_t>(std::clamp(mtu > 0 ? mtu - 100 : 1400, 1400, 65000));
}

// The one transport, shared memory or UDPv4 on one interface.
void SetTransport(const DdsOptions& o, Role role, dds::DomainParticipantQos* pq) {
  auto& transport = pq->transport();
  transport.use_builtin_transports = false;
  if (o.transport == Transport::kShm) {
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
    // One datagram per frame of the interface (MaxMessageSize): a 16 KiB tile is then sent as RTPS
    // fragments, each repaired on its own, not as 11 IP fragments of which any
    // lost one loses the whole datagram (at 10% loss, 31% of tile datagrams got
    // through and a lockstep agent once missed its deadline in the lab).
    // On loopback (MTU 64 KiB) nothing is fragmented at all: Fast DDS 2.9.1
    // asserts on a keyed sample reassembled from fragments that reached a reader
    // out of order (DataReaderHistory::update_instance_nts; fixed upstream in
    // 2.10.x / 2.14.x, eProsima/Fast-DDS#4261), which a frozen agent hit on
    // resume (docs/protocol.md, "Faults").
    udp->maxMessageSize = MaxMessageSize(o.Interface());
    udp->interfaceWhiteList.push_back(o.Interface());
    transport.user_transports.push_back(udp);
  }
}

// Registers a topic's checked type support, after checking that the table
// names the type the IDL generated.
template <class PubSub>
void RegisterType(dds::DomainParticipant* p, const char* table_name,
                  std::atomic<uint64_t>* undecodable) {
  dds::TypeSupport type(new CheckedType<PubSub>(undecodable));
  if (type.get_type_name() != table_name)
    throw std::logic_error(std::string("dds/topics.cc names the type ") + table_name +
                           ", the IDL's is " + type.get_type_name());
  if (type.register_type(p) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(std::string("cannot register the DDS type ") + table_name);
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
  f->Parsed("discovery", "ADDR|simple",
            "IPv4 address of the fire server, which runs discovery (fire_server: the address it "
            "listens on; default 127.0.0.1); or simple: standard SPDP/SEDP discovery with no "
            "server, so any DDS implementation or tool on the host can discover and read the team",
            [this](const std::string& v) { discovery = Discovery::Parse(v); });
  f->Enum("transport", &transport, {{"udp", Transport::kUdp}, {"shm", Transport::kShm}},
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
  if (!interface.empty() && !ValidIPv4(interface))
    throw ConfigError("--interface = " + interface + ": must be an IPv4 address");
  if (secure && keystore.empty())
    throw ConfigError("--secure needs --keystore DIR (scripts/make_keystore.sh DIR)");
  if (!secure && (!keystore.empty() || !identity.empty()))
    throw ConfigError("--keystore and --identity take effect only with --secure");
  if (!peer_multicast.empty()) {
    // Administratively scoped (RFC 2365): a group that stays on the link it is sent on.
    if (!ValidIPv4(peer_multicast) || peer_multicast.rfind("239.255.", 0) != 0)
      throw ConfigError("--peer-multicast = " + peer_multicast +
                        ": must be an IPv4 address in 239.255.0.0/16");
    if (transport != Transport::kUdp)
      throw ConfigError("--peer-multicast takes effect only with --transport udp");
  }
}

std::string DdsOptions::Interface() const {
  if (!interface.empty()) return interface;
  return transport == Transport::kUdp && !discovery.simple ? discovery.server : "127.0.0.1";
}

const char* Name(Transport t) { return t == Transport::kShm ? "shm" : "udp"; }

Discovery Discovery::Parse(const std::string& text) {
  Discovery d;
  if (text == "simple") {
    d.simple = true;
  } else if (ValidIPv4(text)) {
    d.server = text;
  } else {
    throw ConfigError("--discovery = " + text + ": must be an IPv4 address or simple",
                      "--discovery", text, "an IPv4 address or simple");
  }
  return d;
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
      : matches{MatchTracker(wake), MatchTracker(wake), MatchTracker(wake)} {}
  std::array<MatchTracker, 3> matches;  // by ClockEndpoint
  WriterPartitions partitions;
  struct Participant {
    dds::DomainParticipant* p = nullptr;
    ~Participant() {
      if (!p) return;
      p->delete_contained_entities();
      dds::DomainParticipantFactory::get_instance()->delete_participant(p);
    }
  } participant;
  // By Partition: the default one, and uav_<id> (an agent's writers) or uav_* (readers).
  std::array<dds::Publisher*, 2> publishers{};
  std::array<dds::Subscriber*, 2> subscribers{};
  std::map<std::string, dds::Topic*> topics;           // by name
  dds::ContentFilteredTopic* peer_filtered = nullptr;  // an agent's range-filtered peer states
  dds::ContentFilteredTopic* state_joins = nullptr;    // uav_state, joins only
};

DdsNode::DdsNode(const DdsOptions& o, Role role, const std::string& name, const Scenario& s,
                 int uav_id)
    : s_(s), o_(o), e_(std::make_unique<Entities>(&wake_)) {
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
  std::apply(
      [&](auto... types) {
        (RegisterType<typename decltype(types)::PubSub>(p, RowOf(decltype(types)::topic).type,
                                                        &undecodable_),
         ...);
      },
      AllTopicTypes{});
  // On every participant, so every writer can filter for its readers.
  for (const char* filter_class :
       {RangeFilterFactory::kClassName, RangeFilterFactory::kJoinsClassName})
    if (p->register_content_filter_factory(filter_class, &range_filter_) !=
        ReturnCode_t::RETCODE_OK)
      throw std::runtime_error(std::string("cannot register the content filter ") + filter_class);
  for (const PartitionRule partition : {PartitionRule::kDefault, PartitionRule::kPerUav}) {
    dds::PublisherQos pub = dds::PUBLISHER_QOS_DEFAULT;
    dds::SubscriberQos sub = dds::SUBSCRIBER_QOS_DEFAULT;
    if (partition == PartitionRule::kPerUav) {
      if (uav_id >= 0) pub.partition().push_back(("uav_" + std::to_string(uav_id)).c_str());
      sub.partition().push_back("uav_*");
    }
    const auto i = static_cast<size_t>(partition);
    e_->publishers[i] = p->create_publisher(pub);
    e_->subscribers[i] = p->create_subscriber(sub);
    if (!e_->publishers[i] || !e_->subscribers[i])
      throw std::runtime_error("cannot create the DDS publishers and subscribers");
  }
  for (const TopicRow& row : Topics())
    if (!row.per_receiver) TopicOf(row.topic, -1);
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

dds::Topic* DdsNode::TopicOf(Topic t, int receiver) {
  const std::string name = TopicName(t, receiver);
  dds::Topic*& topic = e_->topics[name];
  if (!topic) {
    topic = e_->participant.p->create_topic(name, RowOf(t).type, dds::TOPIC_QOS_DEFAULT);
    if (!topic) throw std::runtime_error("cannot create the DDS topic " + name);
  }
  return topic;
}

template <class Qos, class Entity>
Qos DdsNode::ProfileQos(Entity* factory, const EndpointRow& row, const char* kind) const {
  Qos q;
  auto load = [&](const std::string& profile) {
    if constexpr (std::is_same_v<Qos, dds::DataWriterQos>)
      return factory->get_datawriter_qos_from_profile(profile, q) == ReturnCode_t::RETCODE_OK;
    else
      return factory->get_datareader_qos_from_profile(profile, q) == ReturnCode_t::RETCODE_OK;
  };
  if (!(o_.transport == Transport::kShm && load(std::string(row.profile) + "_shm")) &&
      !load(row.profile))
    throw std::runtime_error(QosProfilePath() + ": no " + kind + " profile '" + row.profile + "'");
  SizeResources(&q, InstancesOf(row.instances));
  return q;
}

int DdsNode::InstancesOf(Instances i) const {
  switch (i) {
    case Instances::kOne:
      return 1;
    case Instances::kTiles:
      return GridSpec::FromConfig(s_.field).tiles();
    case Instances::kTilesSpare:
      return GridSpec::FromConfig(s_.field).tiles() + 16;
    case Instances::kStates:
      return s_.team.uavs + 64;
    case Instances::kStatuses:
      return 4;
  }
  return 1;
}

dds::DataWriter* DdsNode::Writer(Endpoint e, int receiver) {
  const EndpointRow& row = RowOf(e);
  const TopicRow& topic_row = RowOf(row.topic);
  if (!row.writer) throw std::logic_error(std::string(row.profile) + " is not a writer");
  const auto part = static_cast<size_t>(topic_row.partition);
  dds::Publisher* pub = e_->publishers[part];
  auto q = ProfileQos<dds::DataWriterQos>(pub, row, "data_writer");
  // Room to filter for the whole team (Fast DDS sends unfiltered to readers past the limit).
  if (row.filter == Filter::kRange)
    q.writer_resource_limits().reader_filters_allocation =
        eprosima::fastrtps::ResourceLimitedContainerConfig(
            0, static_cast<size_t>(InstancesOf(Instances::kStates)), 8);
  MatchTracker* tracker = nullptr;
  if (row.tracks_matches) {
    const ClockEndpoint tracked = row.topic == Topic::kTick   ? ClockEndpoint::kTick
                                  : row.topic == Topic::kTile ? ClockEndpoint::kTile
                                                              : ClockEndpoint::kRadio;
    tracker = &e_->matches[static_cast<size_t>(tracked)];
  }
  dds::Topic* topic = TopicOf(row.topic, receiver);
  dds::DataWriter* w = pub->create_datawriter(
      topic, q, tracker,
      tracker ? dds::StatusMask::publication_matched() : dds::StatusMask::none());
  if (!w) {
    dds::PublisherQos pq;
    pub->get_qos(pq);
    const auto names = pq.partition().names();
    Refused("writer", topic->get_name(), names.empty() ? "" : names[0]);
  }
  return w;
}

dds::TopicDescription* DdsNode::FilteredTopic(const EndpointRow& row, const Vec3* centre,
                                              double radius_m) {
  dds::Topic* topic = TopicOf(row.topic, -1);
  // One filtered topic of each kind per participant, made by its first reader (DDS refuses a
  // second topic of the same name; the range filter is moved, not remade: MovePeerFilter).
  if (row.filter == Filter::kJoins) {
    if (e_->state_joins) return e_->state_joins;
    // The joins only, not the team's states: a filter each writer evaluates before it sends.
    e_->state_joins = e_->participant.p->create_contentfilteredtopic(
        topic->get_name() + "/joins", topic, RangeFilterFactory::kJoinsExpression,
        {std::to_string(s_.team.uavs)}, RangeFilterFactory::kJoinsClassName);
    if (!e_->state_joins) throw std::runtime_error("cannot create the joins-only topic");
    return e_->state_joins;
  }
  if (row.filter == Filter::kRange && centre) {
    if (e_->peer_filtered) {
      MovePeerFilter(*centre, radius_m);
      return e_->peer_filtered;
    }
    e_->peer_filtered = e_->participant.p->create_contentfilteredtopic(
        topic->get_name() + "/in_range", topic, RangeFilterFactory::kExpression,
        RangeFilterFactory::Parameters(*centre, radius_m), RangeFilterFactory::kClassName);
    if (!e_->peer_filtered) throw std::runtime_error("cannot create the range-filtered topic");
    return e_->peer_filtered;
  }
  return topic;
}

dds::DataReader* DdsNode::Reader(Endpoint e, int receiver, const Vec3* centre, double radius_m) {
  const EndpointRow& row = RowOf(e);
  if (row.writer) throw std::logic_error(std::string(row.profile) + " is not a reader");
  dds::Subscriber* sub = e_->subscribers[static_cast<size_t>(RowOf(row.topic).partition)];
  auto q = ProfileQos<dds::DataReaderQos>(sub, row, "data_reader");
  if (e == Endpoint::kPeerReader && !o_.peer_multicast.empty()) {
    rtps::Locator_t group;
    rtps::IPLocator::setIPv4(group, o_.peer_multicast);
    group.port = static_cast<uint32_t>(o_.PeerMulticastPort());
    q.endpoint().multicast_locator_list.push_back(group);
  }
  dds::TopicDescription* topic = RowOf(row.topic).per_receiver
                                     ? TopicOf(row.topic, receiver)
                                     : FilteredTopic(row, centre, radius_m);
  dds::DataReader* r = sub->create_datareader(topic, q);
  if (!r) {
    dds::SubscriberQos sq;
    sub->get_qos(sq);
    const auto names = sq.partition().names();
    Refused("reader", TopicName(row.topic, receiver), names.empty() ? "" : names[0]);
  }
  return r;
}

void DdsNode::MovePeerFilter(const Vec3& centre, double radius_m) {
  if (!e_->peer_filtered) return;
  if (e_->peer_filtered->set_expression_parameters(
          RangeFilterFactory::Parameters(centre, radius_m)) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("cannot move the peer-state range filter");
}

std::vector<MatchTracker::Change> DdsNode::TakeMatches(ClockEndpoint endpoint) {
  return e_->matches[static_cast<size_t>(endpoint)].Take();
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
