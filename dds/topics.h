// The topic table: every DDS topic of wildfire-swarm and every endpoint on it,
// one row each. DdsNode makes its topics, writers and readers from it, Inbound
// checks each sample's sender by its row's origin, and the DDS Security
// permissions of every identity are written from it (PermissionRules, printed
// by `wildfire_topics --rules IDENTITY` for scripts/make_keystore.sh).
//
// Adding a message: its IDL struct, a Topic and its row here (and an endpoint
// row per writer and reader, with a QoS profile of that name in idl/qos.xml),
// its line in dds/topic_types.h, its conversion (dds/convert), and the roles
// that send or take it.
#pragma once

#include <string>
#include <vector>

namespace wildfire {

enum class Topic { kTick, kTile, kRadio, kState, kPeer, kStation };

// Who may send a topic's samples (checked on every sample by Inbound).
enum class Origin {
  kClock,    // only the fire server's participant
  kSpeaker,  // a state of uav I only from a writer in partition uav_I
  kAnyone,   // any participant the security plugins (if on) let in
};

// Where a topic's writers and readers are.
enum class PartitionRule {
  kDefault,  // the default partition
  kPerUav,   // uav_<id>'s writer in partition uav_<id> (its permissions allow no
             // other, which binds an identity to its UAV id); readers in uav_*
};

// The identities of the permissions, as a set.
enum Identities : unsigned {
  kFireServer = 1u << 0,
  kGroundStation = 1u << 1,
  kUav = 1u << 2,
};

struct TopicRow {
  Topic topic;
  const char* name;  // per_receiver: the topics are "<name>/uav_<id>"
  const char* type;  // the IDL type's full name
  const char* what;  // one sample's name in a drop message ("a tile from ...")
  Origin origin;
  PartitionRule partition;
  bool per_receiver;  // a topic per receiving agent: uav_<id> may read only its own
  unsigned writers;   // Identities that may write it
  unsigned readers;   // Identities that may read it
};

const std::vector<TopicRow>& Topics();
const TopicRow& RowOf(Topic t);
// The topic's DDS name; per_receiver topics need the receiver's id.
std::string TopicName(Topic t, int receiver = -1);

// Every writer and reader the programs make. The QoS is the profile of that
// name in idl/qos.xml; a profile "<name>_shm", where there is one, is used
// instead on the shared-memory transport.
enum class Endpoint {
  kTickWriter,
  kTileWriter,
  kRadioWriter,
  kStateWriter,      // lockstep: reliable, for the clock and a DDS tool
  kStateWriterFree,  // free running: best effort
  kPeerWriter,
  kStationWriter,
  kTickReader,
  kTileReader,
  kRadioReader,
  kStateReader,       // every state, reliable (a DDS tool's view)
  kStateReaderClock,  // lockstep clock: best effort (a late state gets its radio again)
  kStateReaderFree,   // free-running station
  kJoinReader,        // joins only, filtered by each writer (RangeFilterFactory)
  kPeerReader,        // free-running agent: peers' states, optionally range-filtered
  kStationReader,
};

// How many instances an endpoint's history holds (sized from the scenario).
enum class Instances {
  kOne,
  kTiles,       // one per tile of the field
  kTilesSpare,  // the tiles and 16 more (a reader of several versions)
  kStates,      // the team and 64 more: hostile ids are read, counted and dropped
  kStatuses,    // four station statuses
};

// Which content filter a reader reads through.
enum class Filter { kNone, kJoins, kRange };

struct EndpointRow {
  Endpoint endpoint;
  Topic topic;
  bool writer;
  const char* profile;
  Instances instances;
  // A reader's filter; a writer with kRange has room to evaluate one per reader of the team
  // (Fast DDS sends unfiltered to the readers past that room).
  Filter filter;
  bool tracks_matches;  // the clock's writers: which participants matched (DdsNode::TakeMatches)
};

const std::vector<EndpointRow>& Endpoints();
const EndpointRow& RowOf(Endpoint e);

// DDS Security: the <allow_rule> elements of one identity's grant (fire_server,
// ground_station or uav_<id>), from the table: one rule per (publish or
// subscribe, partition), in table order. Throws std::invalid_argument for any
// other identity.
std::string PermissionRules(const std::string& identity);
// The table as Markdown (docs and `wildfire_topics`).
std::string TopicTable();

}  // namespace wildfire
