// Interest management of the free-running radio: a content filter on
// wildfire/peer_state that passes a state only when the sender's position lies
// within a radius of a centre, both of them parameters of the reader.
//
// Every participant registers the factory, so Fast DDS evaluates the filter on
// the writer's side (StatelessWriter::deliver_sample checks each matched
// reader): a state is never sent to an agent too far away to hear it. The
// reader's centre trails the agent (AgentLink re-centres it once the agent has
// drifted kRecentreM from it) and the radius is comm.range_m plus kMarginM, so
// every state within comm.range_m of the agent still passes while a parameter
// update travels through discovery. The agent then applies the exact range
// rule itself (FreeRunningAgent::OnPeerState).
//
// The same factory serves WILDFIRE_JOINS, the free-running fire server's view of
// wildfire/uav_state: join requests only, not the team's telemetry. (Fast DDS's
// DDS-SQL filter would need the types' TypeObject, which this build does not
// generate.)
#pragma once

#include <fastdds/dds/topic/IContentFilter.hpp>
#include <fastdds/dds/topic/IContentFilterFactory.hpp>
#include <string>
#include <vector>

#include "types/geometry.h"

namespace wildfire {

namespace dds = eprosima::fastdds::dds;

class RangeFilterFactory : public dds::IContentFilterFactory {
 public:
  static constexpr const char* kClassName = "WILDFIRE_RANGE";
  static constexpr const char* kExpression = "|p - (%0, %1, %2)| <= %3";
  // The second class: wildfire/uav_state samples that are join requests, for the readers
  // that need nothing else (the free-running fire server, the lockstep station, which
  // has a step's states in its tick). A sample no reader could use (it does not parse,
  // or FromMsg refuses it for a team of %0 UAVs) passes too, so that the reader drops
  // and counts it as it does any bad sample: the filter takes away only honest states.
  static constexpr const char* kJoinsClassName = "WILDFIRE_JOINS";
  static constexpr const char* kJoinsExpression = "join or unusable for a team of %0";
  // How far past comm.range_m a state still passes, and how far the agent may
  // drift from the centre before it is moved: the 15 m between them is what the
  // agent may cover while a new centre reaches the writers (at 10 m/s and
  // speed 10, 150 ms). Every move is a discovery update that every writer
  // handles: with 25/10 m, 30 agents at speed 10 moved their filters 50 times a
  // second and overran 18% of their loops against 7-12% with no filter
  // (scripts/bench_realtime.sh --compare 30:10); with 60/45 m the filter costs
  // no more than no filter (11-12% against 9-12%, four runs each).
  static constexpr double kMarginM = 60.0;
  static constexpr double kRecentreM = 45.0;

  ReturnCode_t create_content_filter(const char* filter_class_name, const char* type_name,
                                     const dds::TopicDataType* data_type,
                                     const char* filter_expression,
                                     const ParameterSeq& filter_parameters,
                                     dds::IContentFilter*& filter_instance) override;
  ReturnCode_t delete_content_filter(const char* filter_class_name,
                                     dds::IContentFilter* filter_instance) override;

  // The four parameters of a filter centred at `centre` passing states within `radius_m`.
  static std::vector<std::string> Parameters(const Vec3& centre, double radius_m);
};

}  // namespace wildfire
