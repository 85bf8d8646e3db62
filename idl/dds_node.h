// One DDS participant of wildfire-swarm with its topics, created from the QoS
// profile file (qos.xml) loaded from an explicit path. The constructor creates
// every entity and throws on failure; the destructor deletes them in the order
// Fast DDS needs (contained entities, then the participant).
#pragma once

#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <string>

#include "config/scenario.h"
#include "wildfirePubSubTypes.h"

namespace wildfire {

namespace dds = eprosima::fastdds::dds;

// Path of the QoS profile file: $WILDFIRE_QOS_XML, else the one next to the sources.
std::string QosProfilePath();

class DdsNode {
 public:
  DdsNode(int domain, const std::string& name, const Scenario& s);
  ~DdsNode();
  DdsNode(const DdsNode&) = delete;
  DdsNode& operator=(const DdsNode&) = delete;

  dds::DataWriter* TickWriter();
  dds::DataWriter* TileWriter();
  dds::DataWriter* StateWriter();
  // `history`: transient local (the ground station); else live ticks only (agents).
  dds::DataReader* TickReader(bool history);
  dds::DataReader* TileReader();
  dds::DataReader* StateReader();

  dds::DomainParticipant* participant() { return participant_; }

 private:
  dds::DataWriter* MakeWriter(dds::Topic* topic, const std::string& profile, int instances, bool piggyback);
  dds::DataReader* MakeReader(dds::Topic* topic, const std::string& profile, int instances);

  Scenario s_;
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  dds::Topic* tick_topic_ = nullptr;
  dds::Topic* tile_topic_ = nullptr;
  dds::Topic* state_topic_ = nullptr;
};

// A WaitSet over a set of readers plus a guard condition that stop() triggers.
class ReaderWait {
 public:
  void Add(dds::DataReader* reader);
  // Waits up to timeout_ms; returns false when stopped.
  bool Wait(double timeout_ms);
  void Stop() { stop_.set_trigger_value(true); }
  bool stopped() const { return stop_.get_trigger_value(); }
  ReaderWait() { waitset_.attach_condition(stop_); }

 private:
  dds::WaitSet waitset_;
  dds::GuardCondition stop_;
};

}  // namespace wildfire
