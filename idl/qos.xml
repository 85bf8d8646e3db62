<?xml version="1.0" encoding="UTF-8" ?>
<!-- Endpoint QoS of wildfire-swarm, loaded from an explicit path by every process:
     all of it. Each profile is named by an endpoint row of the topic table
     (dds/topics.cc); on the shared-memory transport a profile "<name>_shm" replaces
     <name> where there is one. Only what depends on the flags or the scenario is set
     in dds/dds_node.cc: the participant (discovery, transports) and the resource
     limits (instances from the team and the field).
     Data sharing is off everywhere: a writer filters (peer states, joins) only what
     it sends itself, no other type here is bounded (Fast DDS would not use it), and
     on UDP a process must not map another's memory.
     The reliable per-step writers (tick, state, station) send no heartbeat after
     each sample (each one made every reader answer at once); their periodic
     heartbeat is then the only repair of a loss: 20 ms on UDP, where the lab drops
     packets; 200 ms on shared memory, where a loss is rare and 20 ms flooded 2
     cores at 100 agents (a heartbeat and an answer per writer and reader 50 times
     a second). Tiles keep the piggy-backed heartbeat: their periodic one is slower.
     Why each choice: docs/protocol.md, "QoS". -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">

  <!-- wildfire/tick: reliable; volatile (every reader is matched before step 0, and a
       late station records from the first step it can assemble); deep enough for a
       station the clock lets fall 200 steps behind. The heartbeat: see the top. -->
  <data_writer profile_name="tick_writer">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos></topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <data_sharing><kind>OFF</kind></data_sharing>
      <durability><kind>VOLATILE</kind></durability>
      <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
    </qos>
    <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_writer>
  <data_writer profile_name="tick_writer_shm">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos></topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <data_sharing><kind>OFF</kind></data_sharing>
      <durability><kind>VOLATILE</kind></durability>
      <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
    </qos>
    <times><heartbeatPeriod><sec>0</sec><nanosec>200000000</nanosec></heartbeatPeriod></times>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_writer>
  <data_reader profile_name="tick_reader">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos></topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <data_sharing><kind>OFF</kind></data_sharing>
      <durability><kind>VOLATILE</kind></durability>
    </qos>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_reader>

  <!-- wildfire/radio/uav_<id>: one sample per agent per step, on a topic of its own.
       Best effort: the clock sends a member's radio again when its state is late
       (ProtocolTimeouts::resend_s), which repairs a lost radio and a lost state alike
       without a heartbeat and an acknowledgement per agent per step. -->
  <data_writer profile_name="radio_writer">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <data_sharing><kind>OFF</kind></data_sharing>
      <durability><kind>VOLATILE</kind></durability>
    </qos>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_writer>
  <data_reader profile_name="radio_reader">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos></topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <data_sharing><kind>OFF</kind></data_sharing>
      <durability><kind>VOLATILE</kind></durability>
    </qos>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_reader>

  <!-- wildfire/fire_tile: the writer keeps the latest version of every tile for late
       joiners (transient local, keep last 1); the clock overwrites a version only once
       the ground station holds it. Each update of a tile leaves a sequence-number hole
       that every heartbeat makes the readers walk, so the periodic heartbeat is 250 ms
       (20 ms made the paper run 3x slower); a write piggy-backs one, which repairs a
       loss promptly. Readers keep 64 versions per tile: one that lags the clock misses none. -->
  <data_writer profile_name="tile_writer">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <data_sharing><kind>OFF</kind></data_sharing>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
    </qos>
    <times><heartbeatPeriod><sec>0</sec><nanosec>250000000</nanosec></heartbeatPeriod></times>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_writer>
  <data_reader profile_name="tile_reader">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos></topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <data_sharing><kind>OFF</kind></data_sharing>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
    </qos>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_reader>

  <!-- wildfire/uav_state, lockstep: the clock reads best effort (a late state gets the
       radio sent again); the station reads only the joins, through a writer-side filter
       (a step's states reach it in the tick), so no reader of it is reliable now. The
       writer stays reliable, so that a reliable reader (a DDS tool's) still matches;
       volatile (a joiner repeats its join until admitted); deep enough for a reliable
       reader 200 steps behind. The heartbeat: see the top. (Disabling positive
       acknowledgements was tried: Fast DDS 2.9.1 asserts when a write is slower than
       the keep duration, and killed agents on a loaded machine.) -->
  <data_writer profile_name="state_writer">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos></topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <data_sharing><kind>OFF</kind></data_sharing>
      <durability><kind>VOLATILE</kind></durability>
      <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
    </qos>
    <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_writer>
  <data_writer profile_name="state_writer_shm">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos></topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <data_sharing><kind>OFF</kind></data_sharing>
      <durability><kind>VOLATILE</kind></durability>
      <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
    </qos>
    <times><heartbeatPeriod><sec>0</sec><nanosec>200000000</nanosec></heartbeatPeriod></times>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_writer>
  <data_reader profile_name="state_reader">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos></topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <data_sharing><kind>OFF</kind></data_sharing>
      <durability><kind>VOLATILE</kind></durability>
    </qos>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_reader>
  <data_reader profile_name="state_reader_clock">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <data_sharing><kind>OFF</kind></data_sharing>
      <durability><kind>VOLATILE</kind></durability>
    </qos>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_reader>

  <!-- wildfire/uav_state in the free-running mode: each agent's full state and link
       report for the ground station (and its joins for the fire server), best effort:
       a lost one is a row without that UAV, never a stall. -->
  <data_writer profile_name="state_writer_free">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <data_sharing><kind>OFF</kind></data_sharing>
      <durability><kind>VOLATILE</kind></durability>
    </qos>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_writer>
  <data_reader profile_name="state_reader_free">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos></topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <data_sharing><kind>OFF</kind></data_sharing>
      <durability><kind>VOLATILE</kind></durability>
    </qos>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_reader>

  <!-- wildfire/peer_state (free-running mode): the radio between agents, best
       effort (a lost state is simply not heard). The reader keeps a few per sender
       so that two states arriving within one of its periods are both counted. -->
  <data_writer profile_name="peer_writer">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <data_sharing><kind>OFF</kind></data_sharing>
      <durability><kind>VOLATILE</kind></durability>
    </qos>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_writer>
  <data_reader profile_name="peer_reader">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos></topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <data_sharing><kind>OFF</kind></data_sharing>
      <durability><kind>VOLATILE</kind></durability>
    </qos>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_reader>

  <!-- wildfire/station: the ground station's latest status; transient local so the
       clock has it as soon as they match. -->
  <data_writer profile_name="station_writer">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <data_sharing><kind>OFF</kind></data_sharing>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
      <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
    </qos>
    <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_writer>
  <data_writer profile_name="station_writer_shm">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <data_sharing><kind>OFF</kind></data_sharing>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
      <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
    </qos>
    <times><heartbeatPeriod><sec>0</sec><nanosec>200000000</nanosec></heartbeatPeriod></times>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_writer>
  <data_reader profile_name="station_reader">
    <topic><historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos></topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <data_sharing><kind>OFF</kind></data_sharing>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
    </qos>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_reader>
</profiles>
