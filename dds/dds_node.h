// One DDS participant of wildfire-swarm with its topics. The constructor
// creates every entity and throws on failure; the entities are released in the
// order Fast DDS needs (contained entities, then the participant), also when a
// later step of the constructor throws.
//
// Discovery: the fire server's participant is Fast DDS's discovery server
// (a fixed GUID prefix, UDP port 7400 + 250 D + 2 of domain D, an address from
// --discovery), every other participant is its client. So discovery is O(N)
// (a client learns only the participants it shares topics with), a run on
// another domain never meets this one, and the clock's participant is known
// by its prefix. Transports: UDPv4 on one interface by default (127.0.0.1, so
// nothing leaves the machine; the lab's or the host's address with --discovery),
// shared memory and data sharing off; --transport shm for Fast DDS's shared
// memory on one host. The topics, writers and readers come from the topic
// table (dds/topics.h), their QoS from idl/qos.xml.
#pragma once

#include <atomic>
#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "config/flags.h"
#include "config/scenario.h"
#include "dds/range_filter.h"
#include "dds/topics.h"
#include "protocol/messages.h"
#include "protocol/transport.h"
#include "wildfirePubSubTypes.h"

namespace wildfire {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::GuidPrefix_t;

// The DDS transport: UDPv4 only (shared memory and data sharing off), or Fast
// DDS's shared memory (one host).
enum class Transport { kUdp, kShm };
const char* Name(Transport t);

// How participants find one another: through the fire server, a discovery
// server at an IPv4 address (the fire server: where it listens), or simple
// (standard SPDP/SEDP, no server).
struct Discovery {
  bool simple = false;
  std::string server = "127.0.0.1";  // when not simple
  // "simple" or an IPv4 address; anything else throws ConfigError naming --discovery.
  static Discovery Parse(const std::string& text);
  std::string ToString() const { return simple ? "simple" : server; }
};

// Where and how a process talks DDS (flags shared by the three programs).
struct DdsOptions {
  int domain = -1;
  Discovery discovery;
  Transport transport = Transport::kUdp;
  std::string interface;  // UDP interface address (default: 127.0.0.1, or --discovery with udp)
  bool secure = false;    // DDS Security: authentication, access control, encryption
  std::string keystore;   // made by scripts/make_keystore.sh (required with --secure)
  std::string identity;   // the keystore identity (default: the role's own)
  bool simple_discovery = false;  // every participant discovers every other (no server)
  // A multicast group (239.255.0.0/16, udp only; empty: none) the peer-state readers also
  // listen on, at PeerMulticastPort(). A writer whose readers share the group sends each
  // sample once, to the group, instead of once per reader (Fast DDS's locator selection).
  // Only dds_floor sets it today (--peer-multicast: the sender's CPU per beacon).
  std::string peer_multicast;
  // Standard SPDP/SEDP discovery (--discovery simple, or secured, or simple_discovery):
  // any DDS implementation or tool on the host can discover and read the team.
  bool SimpleDiscovery() const { return simple_discovery || secure || discovery.simple; }

  void AddTo(FlagSet* flags);
  // Checks what the flags cannot (the domain given, the flags that go together).
  void Check(const FlagSet& flags) const;
  int DiscoveryPort() const { return 7400 + 250 * domain + 2; }
  int PeerMulticastPort() const { return 7400 + 250 * domain + 1; }  // RTPS's user multicast
  std::string Interface() const;
};

enum class Role { kClock, kAgent, kStation, kObserver };

// A 64-bit name of a writer or participant, the same in every process (Sender).
uint64_t HashGuid(const GUID_t& guid);
uint64_t HashPrefix(const GuidPrefix_t& prefix);
// The clock's (fire server's) participant prefix on a domain.
GuidPrefix_t ClockPrefix(int domain);

// The partitions of every remote writer discovered, by writer GUID, so a reader
// can tell which UAV id a state's writer may speak for (uav_<id>; with DDS
// Security, the permissions let identity uav_I write only in uav_I).
class WriterPartitions : public dds::DomainParticipantListener {
 public:
  void on_publisher_discovery(dds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  // The writer's single partition, or "" if it has none or several, or was not discovered.
  std::string Of(const GUID_t& writer) const;
  // Whether discovery has told this participant of the writer yet (a sample
  // can arrive before the listener has been told of its writer).
  bool Known(const GUID_t& writer) const;

 private:
  mutable std::mutex mu_;
  std::map<GUID_t, std::string> partition_;
};

// Tells which readers of other participants have matched one writer, by
// participant (HashPrefix); wakes a guard condition when that changes.
class MatchTracker : public dds::DataWriterListener {
 public:
  explicit MatchTracker(dds::GuardCondition* wake) : wake_(wake) {}
  void on_publication_matched(dds::DataWriter* writer,
                              const dds::PublicationMatchedStatus& status) override;
  struct Change {
    uint64_t participant;
    bool matched;
  };
  std::vector<Change> Take();

 private:
  dds::GuardCondition* wake_;
  std::mutex mu_;
  std::vector<Change> changes_;
};

class DdsNode {
 public:
  // `uav_id` is the agent's id (Role::kAgent), whose state writer lives in partition uav_<id>.
  DdsNode(const DdsOptions& o, Role role, const std::string& name, const Scenario& s,
          int uav_id = -1);
  ~DdsNode();
  DdsNode(const DdsNode&) = delete;
  DdsNode& operator=(const DdsNode&) = delete;

  // Makes one writer or reader of the topic table (dds/topics.h), owned by the
  // participant, or throws (with --secure, a refusal names the permissions and
  // the rule). `receiver`: the agent of a per-receiver topic (its radio: with
  // DDS Security, uav_<id> may read no other).
  dds::DataWriter* Writer(Endpoint e, int receiver = -1);
  // `centre`: a Filter::kRange reader reads through the range filter
  // (RangeFilterFactory) centred there, radius_m wide; MovePeerFilter moves it.
  // A Filter::kJoins reader reads the joins only (a writer-side filter).
  dds::DataReader* Reader(Endpoint e, int receiver = -1, const Vec3* centre = nullptr,
                          double radius_m = 0);
  void MovePeerFilter(const Vec3& centre, double radius_m);

  // The participants whose readers matched (or left) a clock writer since the last call.
  std::vector<MatchTracker::Change> TakeMatches(ClockEndpoint endpoint);

  const GuidPrefix_t& prefix() const;
  bool FromClock(const dds::SampleInfo& info) const;
  // Whether a state sample's writer may speak for `uav_id` (it writes in
  // partition uav_<id>); if not, `why` says what was found instead.
  bool SpeaksFor(const dds::SampleInfo& info, int uav_id, std::string* why = nullptr) const;
  // Whether the sample's writer is discovered yet; if not, counts it: such a
  // sample cannot be checked, and is ignored rather than counted as bad.
  bool WriterKnown(const dds::SampleInfo& info) const;
  uint64_t unverified() const { return unverified_; }
  // Samples that did not deserialize (CheckedType) since the last call: Fast DDS removed them.
  uint64_t TakeUndecodable() const { return undecodable_.exchange(0); }
  dds::GuardCondition& wake() { return wake_; }

 private:
  struct Entities;
  // The topic of a row (a per-receiver topic is made on first use).
  dds::Topic* TopicOf(Topic t, int receiver);
  dds::TopicDescription* FilteredTopic(const EndpointRow& row, const Vec3* centre, double radius_m);
  // The QoS profile of an endpoint: "<profile>_shm" on shared memory where there is one.
  template <class Qos, class Entity>
  Qos ProfileQos(Entity* factory, const EndpointRow& row, const char* kind) const;
  int InstancesOf(Instances i) const;

  // The types, content filters, publishers, subscribers and topics on the new participant.
  void CreateEntities(int uav_id);
  // A writer or reader that DDS refused: with --secure, the permissions said no.
  [[noreturn]] void Refused(const std::string& what, const std::string& topic,
                            const std::string& partition) const;

  Scenario s_;
  DdsOptions o_;
  std::string identity_, permissions_;
  GuidPrefix_t clock_prefix_;
  mutable std::atomic<uint64_t> unverified_{0};
  mutable std::atomic<uint64_t> undecodable_{0};  // outlives the participant's types
  RangeFilterFactory range_filter_;               // outlives the participant (declared before e_)
  dds::GuardCondition wake_;
  std::unique_ptr<Entities> e_;  // last: released first
};

// A WaitSet over readers and guard conditions, plus a stop condition.
class ReaderWait {
 public:
  ReaderWait();
  void Add(dds::DataReader* reader);
  void Add(dds::GuardCondition& guard);
  // Waits up to timeout_s; returns false once stopped. Resets triggered guards.
  bool Wait(double timeout_s);
  // Safe from a signal handler.
  void Stop() { stop_.set_trigger_value(true); }
  bool stopped() const { return stop_.get_trigger_value(); }

 private:
  dds::WaitSet waitset_;
  dds::GuardCondition stop_;
  std::vector<dds::GuardCondition*> guards_;
};

}  // namespace wildfire
