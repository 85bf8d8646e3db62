<?xml version="1.0" encoding="UTF-8" ?>
<!-- QoS of wildfire-swarm, loaded from an explicit path by every process.
     Resource limits (instances) are sized from the scenario in code (dds_node.cc). -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <!-- 16 KiB tiles throttle in the default 512 KiB segment (FASTDDS_NOTES.md): use 4 MiB. -->
    <transport_descriptor>
      <transport_id>wildfire_shm</transport_id>
      <type>SHM</type>
      <segment_size>4194304</segment_size>
      <!-- Sending to the port of a process that died runs a health check that can block
           the sender this long (believed 1 s by default: as long as the agent deadline, so a
           killed agent could make a live one late and dropped). -->
      <healthy_check_timeout_ms>250</healthy_check_timeout_ms>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>wildfire_udp</transport_id>
      <type>UDPv4</type>
      <sendBufferSize>4194304</sendBufferSize>
      <receiveBufferSize>4194304</receiveBufferSize>
    </transport_descriptor>
  </transport_descriptors>

  <participant profile_name="wildfire_participant">
    <rtps>
      <userTransports>
        <transport_id>wildfire_shm</transport_id>
        <transport_id>wildfire_udp</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>

  <!-- wildfire/tick: reliable; transient local so a reader matched late still gets the
       start; a deep history so the ground station never misses a step. -->
  <data_writer profile_name="tick_writer">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>2000</depth></historyQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
    </qos>
    <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_writer>
  <data_reader profile_name="tick_reader">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>2000</depth></historyQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
    </qos>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_reader>

  <!-- The agents' tick reader: volatile. An agent never needs old ticks, and a late joiner
       with a transient-local reader first had to receive up to 2000 historical ticks, in
       order, before the live one: longer than the deadline late in a run. The fire server
       waits for every reader to match before step 0, so no tick is missed at start-up. -->
  <data_reader profile_name="tick_reader_live">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
    </qos>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_reader>

  <!-- wildfire/fire_tile: the writer keeps the latest sample of every tile for late joiners;
       so every update of a tile leaves a sequence-number hole, and each heartbeat makes every
       reader walk all holes since the oldest kept tile (WriterProxy::irrelevant_change_set),
       a cost that grows through the run. Measured, paper scenario distributed: 33.7 s with a
       20 ms heartbeat here, 11.2 s with the default (3 s). But the heartbeat is also what
       repairs a tile lost in transport (a full shared-memory port under load) when no later
       tile write piggy-backs one, as at a lockstep agent's frame or the run's last frame;
       at 3 s that outlasted the 1 s deadline (an agent dropped, or the ground station
       stuck). 250 ms: well inside the deadline, 12x fewer hole walks than 20 ms.
       readers keep 64 versions per tile so one that lags the clock misses none. -->
  <data_writer profile_name="tile_writer">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
    </qos>
    <times><heartbeatPeriod><sec>0</sec><nanosec>250000000</nanosec></heartbeatPeriod></times>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_writer>
  <data_reader profile_name="tile_reader">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
    </qos>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_reader>

  <!-- wildfire/uav_state: reliable; transient local so a join is not lost at start-up;
       a per-instance depth so a second writer on an id cannot push out the real one. -->
  <data_writer profile_name="state_writer">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
    </qos>
    <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_writer>
  <data_reader profile_name="state_reader">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
    </qos>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_reader>
</profiles>
