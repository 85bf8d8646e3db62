#include "dds/topics.h"

#include <map>
#include <sstream>
#include <stdexcept>

namespace wildfire {

namespace {
constexpr unsigned kAll = kFireServer | kGroundStation | kUav;
}  // namespace

const std::vector<TopicRow>& Topics() {
  // clang-format off
  static const std::vector<TopicRow> rows = {
    // topic            name                   type                            what              origin            partition            per_receiver writers         readers
    {Topic::kTick,    "wildfire/tick",       "wildfire::msg::Tick",          "tick",           Origin::kClock,   PartitionRule::kDefault, false,       kFireServer,    kGroundStation | kUav},
    {Topic::kTile,    "wildfire/fire_tile",  "wildfire::msg::FireTile",      "tile",           Origin::kClock,   PartitionRule::kDefault, false,       kFireServer,    kGroundStation | kUav},
    {Topic::kRadio,   "wildfire/radio",      "wildfire::msg::Radio",         "radio sample",   Origin::kClock,   PartitionRule::kDefault, true,        kFireServer,    kUav},
    {Topic::kState,   "wildfire/uav_state",  "wildfire::msg::StateSample",   "state",          Origin::kSpeaker, PartitionRule::kPerUav,  false,       kUav,           kAll},
    {Topic::kPeer,    "wildfire/peer_state", "wildfire::msg::PeerState",     "peer state",     Origin::kSpeaker, PartitionRule::kPerUav,  false,       kUav,           kUav},
    {Topic::kStation, "wildfire/station",    "wildfire::msg::StationStatus", "station status", Origin::kAnyone,  PartitionRule::kDefault, false,       kGroundStation, kFireServer},
  };
  // clang-format on
  return rows;
}

const std::vector<EndpointRow>& Endpoints() {
  using I = Instances;
  // clang-format off
  static const std::vector<EndpointRow> rows = {
    // endpoint                     topic            writer profile               instances       filter          tracks_matches
    {Endpoint::kTickWriter,       Topic::kTick,    true,  "tick_writer",       I::kOne,        Filter::kNone,  true},
    {Endpoint::kTileWriter,       Topic::kTile,    true,  "tile_writer",       I::kTiles,      Filter::kNone,  true},
    {Endpoint::kRadioWriter,      Topic::kRadio,   true,  "radio_writer",      I::kOne,        Filter::kNone,  true},
    {Endpoint::kStateWriter,      Topic::kState,   true,  "state_writer",      I::kOne,        Filter::kNone,  false},
    {Endpoint::kStateWriterFree,  Topic::kState,   true,  "state_writer_free", I::kOne,        Filter::kNone,  false},
    {Endpoint::kPeerWriter,       Topic::kPeer,    true,  "peer_writer",       I::kOne,        Filter::kRange, false},
    {Endpoint::kStationWriter,    Topic::kStation, true,  "station_writer",    I::kOne,        Filter::kNone,  false},
    {Endpoint::kTickReader,       Topic::kTick,    false, "tick_reader",       I::kOne,        Filter::kNone,  false},
    {Endpoint::kTileReader,       Topic::kTile,    false, "tile_reader",       I::kTilesSpare, Filter::kNone,  false},
    {Endpoint::kRadioReader,      Topic::kRadio,   false, "radio_reader",      I::kOne,        Filter::kNone,  false},
    {Endpoint::kStateReader,      Topic::kState,   false, "state_reader",      I::kStates,     Filter::kNone,  false},
    {Endpoint::kStateReaderClock, Topic::kState,   false, "state_reader_clock", I::kStates,    Filter::kNone,  false},
    {Endpoint::kStateReaderFree,  Topic::kState,   false, "state_reader_free", I::kStates,     Filter::kNone,  false},
    {Endpoint::kJoinReader,       Topic::kState,   false, "state_reader_clock", I::kStates,    Filter::kJoins, false},
    {Endpoint::kPeerReader,       Topic::kPeer,    false, "peer_reader",       I::kStates,     Filter::kRange, false},
    {Endpoint::kStationReader,    Topic::kStation, false, "station_reader",    I::kStatuses,   Filter::kNone,  false},
  };
  // clang-format on
  return rows;
}

const TopicRow& RowOf(Topic t) {
  for (const TopicRow& r : Topics())
    if (r.topic == t) return r;
  throw std::logic_error("a topic without a row in dds/topics.cc");
}

const EndpointRow& RowOf(Endpoint e) {
  for (const EndpointRow& r : Endpoints())
    if (r.endpoint == e) return r;
  throw std::logic_error("an endpoint without a row in dds/topics.cc");
}

std::string TopicName(Topic t, int receiver) {
  const TopicRow& row = RowOf(t);
  if (!row.per_receiver) return row.name;
  if (receiver < 0)
    throw std::logic_error(std::string(row.name) + ": a topic per receiver needs its receiver");
  return std::string(row.name) + "/uav_" + std::to_string(receiver);
}

namespace {

// The identity's bit and, for uav_<id>, its id; throws for any other name.
unsigned ParseIdentity(const std::string& identity, int* uav_id) {
  *uav_id = -1;
  if (identity == "fire_server") return kFireServer;
  if (identity == "ground_station") return kGroundStation;
  const std::string prefix = "uav_";
  if (identity.size() > prefix.size() && identity.compare(0, prefix.size(), prefix) == 0 &&
      identity.size() <= prefix.size() + 5 &&
      identity.find_first_not_of("0123456789", prefix.size()) == std::string::npos) {
    *uav_id = std::stoi(identity.substr(prefix.size()));
    return kUav;
  }
  throw std::invalid_argument("no permissions defined for identity '" + identity +
                              "' (fire_server, ground_station or uav_<id>)");
}

// One <allow_rule>, as the permissions document holds it.
void WriteRule(std::ostringstream& out, const char* kind, const std::string& partition,
               const std::vector<std::string>& topics) {
  out << "      <allow_rule>\n"
      << "        <domains><id_range><min>0</min><max>232</max></id_range></domains>\n"
      << "        <" << kind << ">\n"
      << "          <topics>\n";
  for (const std::string& t : topics) out << "            <topic>" << t << "</topic>\n";
  out << "          </topics>\n";
  if (!partition.empty())
    out << "          <partitions><partition>" << partition << "</partition></partitions>\n";
  out << "        </" << kind << ">\n"
      << "      </allow_rule>\n";
}

}  // namespace

// Fast DDS 2.9.1 (Permissions.cpp, check_create_datawriter and the three other
// checks) takes the FIRST allow_rule whose publish (or subscribe) list names
// the topic, and then matches each of the endpoint's partitions against the
// partitions of ALL criteria in that list of that rule. So each rule holds the
// topics that share one partition: a topic is in one rule per kind. A criteria
// without <partitions> stands for the default (empty) partition only
// (PermissionsParser.cpp adds ""); the fnmatch pattern "uav_*" does not match
// the empty partition.
std::string PermissionRules(const std::string& identity) {
  int uav_id = -1;
  const unsigned self = ParseIdentity(identity, &uav_id);
  std::ostringstream out;
  for (const bool publish : {true, false}) {
    std::map<std::string, std::vector<std::string>> by_partition;  // "" first
    for (const TopicRow& row : Topics()) {
      if (!((publish ? row.writers : row.readers) & self)) continue;
      std::string partition;
      if (row.partition == PartitionRule::kPerUav) {
        if (publish && self != kUav)
          throw std::logic_error(std::string(row.name) + ": only a UAV writes a per-UAV topic");
        partition = publish ? identity : "uav_*";
      }
      // A per-receiver topic: the fire server writes them all, a UAV reads its own.
      const std::string name = !row.per_receiver          ? row.name
                               : self == kUav && !publish ? TopicName(row.topic, uav_id)
                                                          : std::string(row.name) + "/uav_*";
      by_partition[partition].push_back(name);
    }
    for (const auto& [partition, topics] : by_partition)
      WriteRule(out, publish ? "publish" : "subscribe", partition, topics);
  }
  return out.str();
}

std::string TopicTable() {
  auto who = [](unsigned set) {
    std::string s;
    for (auto [bit, name] :
         {std::pair{kFireServer, "fire_server"}, std::pair{kGroundStation, "ground_station"},
          std::pair{kUav, "uav_<id>"}})
      if (set & bit) s += (s.empty() ? "" : ", ") + std::string(name);
    return s;
  };
  std::ostringstream out;
  out << "| topic | type | written by | read by | partition | sender checked |\n"
      << "|---|---|---|---|---|---|\n";
  for (const TopicRow& r : Topics())
    out << "| `" << r.name << (r.per_receiver ? "/uav_<id>" : "") << "` | `" << r.type << "` | "
        << who(r.writers) << " | " << who(r.readers) << (r.per_receiver ? " (its own)" : "")
        << " | "
        << (r.partition == PartitionRule::kPerUav ? "writer `uav_<id>`, readers `uav_*`"
                                                  : "default")
        << " | "
        << (r.origin == Origin::kClock     ? "the fire server's participant"
            : r.origin == Origin::kSpeaker ? "a writer in partition `uav_<id>` of the state's id"
                                           : "none beyond DDS Security")
        << " |\n";
  return out.str();
}

}  // namespace wildfire
