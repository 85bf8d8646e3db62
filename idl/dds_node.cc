#include "dds_node.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <cstdlib>
#include <stdexcept>

#ifndef WILDFIRE_QOS_XML
#define WILDFIRE_QOS_XML "qos.xml"
#endif

namespace wildfire {

using eprosima::fastrtps::types::ReturnCode_t;

namespace {
// Keyed topics hold 10 instances unless told (FASTDDS_NOTES.md): size from the scenario.
template <class Qos>
void SizeResources(Qos* q, int instances) {
  q->resource_limits().max_instances = instances;
  q->resource_limits().max_samples_per_instance = std::max(1, q->history().depth);
  q->resource_limits().max_samples = instances * q->resource_limits().max_samples_per_instance;
}
}  // namespace

std::string QosProfilePath() {
  const char* env = std::getenv("WILDFIRE_QOS_XML");
  return env && *env ? env : WILDFIRE_QOS_XML;
}

DdsNode::DdsNode(int domain, const std::string& name, const Scenario& s) : s_(s) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  const std::string path = QosProfilePath();
  if (factory->load_XML_profiles_file(path) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("cannot load QoS profiles from " + path);
  dds::DomainParticipantQos pqos;
  if (factory->get_participant_qos_from_profile("wildfire_participant", pqos) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(path + ": no participant profile 'wildfire_participant'");
  pqos.name(name);
  participant_ = factory->create_participant(domain, pqos);
  if (!participant_) throw std::runtime_error("cannot create a DDS participant on domain " + std::to_string(domain));
  dds::TypeSupport(new msg::TickPubSubType()).register_type(participant_);
  dds::TypeSupport(new msg::FireTilePubSubType()).register_type(participant_);
  dds::TypeSupport(new msg::UavStatePubSubType()).register_type(participant_);
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  tick_topic_ = participant_->create_topic("wildfire/tick", "wildfire::msg::Tick", dds::TOPIC_QOS_DEFAULT);
  tile_topic_ = participant_->create_topic("wildfire/fire_tile", "wildfire::msg::FireTile", dds::TOPIC_QOS_DEFAULT);
  state_topic_ = participant_->create_topic("wildfire/uav_state", "wildfire::msg::UavState", dds::TOPIC_QOS_DEFAULT);
  if (!publisher_ || !subscriber_ || !tick_topic_ || !tile_topic_ || !state_topic_) {
    this->~DdsNode();
    throw std::runtime_error("cannot create DDS topics");
  }
}

DdsNode::~DdsNode() {
  if (!participant_) return;
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  participant_ = nullptr;
}

dds::DataWriter* DdsNode::MakeWriter(dds::Topic* topic, const std::string& profile, int instances,
                                     bool piggyback) {
  dds::DataWriterQos q;
  if (publisher_->get_datawriter_qos_from_profile(profile, q) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(QosProfilePath() + ": no data_writer profile '" + profile + "'");
  SizeResources(&q, instances);
  // No heartbeat after every sample for the per-step topics: each one made every
  // reader answer with an ACKNACK (a wake-up per reader per step). Their 20 ms
  // periodic heartbeat (qos.xml) still repairs a loss well inside the deadline.
  // Measured with it off everywhere, paper scenario: 12.3/11.4 s -> 10.1/9.0 s (runs vary
  // 9.8-12.8 s for one setting on this shared machine). Tiles keep it:
  // their heartbeat is 3 s (see qos.xml), too slow to be the only repair.
  q.reliable_writer_qos().disable_heartbeat_piggyback = !piggyback;
  dds::DataWriter* w = publisher_->create_datawriter(topic, q);
  if (!w) throw std::runtime_error("cannot create writer for " + topic->get_name());
  return w;
}

dds::DataReader* DdsNode::MakeReader(dds::Topic* topic, const std::string& profile, int instances) {
  dds::DataReaderQos q;
  if (subscriber_->get_datareader_qos_from_profile(profile, q) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(QosProfilePath() + ": no data_reader profile '" + profile + "'");
  SizeResources(&q, instances);
  dds::DataReader* r = subscriber_->create_datareader(topic, q);
  if (!r) throw std::runtime_error("cannot create reader for " + topic->get_name());
  return r;
}

namespace {
int Tiles(const Scenario& s) {
  const int t = s.field.tile_cells;
  const int nx = static_cast<int>(std::lround(s.field.size_x_m / s.field.cell_m));
  const int ny = static_cast<int>(std::lround(s.field.size_y_m / s.field.cell_m));
  return ((nx + t - 1) / t) * ((ny + t - 1) / t);
}
// Room for the team plus hostile ids that are read, counted and dropped.
int StateInstances(const Scenario& s) { return s.team.uavs + 64; }
}  // namespace

dds::DataWriter* DdsNode::TickWriter() { return MakeWriter(tick_topic_, "tick_writer", 1, false); }
dds::DataWriter* DdsNode::TileWriter() { return MakeWriter(tile_topic_, "tile_writer", Tiles(s_), true); }
dds::DataWriter* DdsNode::StateWriter() { return MakeWriter(state_topic_, "state_writer", 1, false); }
dds::DataReader* DdsNode::TickReader(bool history) {
  return MakeReader(tick_topic_, history ? "tick_reader" : "tick_reader_live", 1);
}
dds::DataReader* DdsNode::TileReader() { return MakeReader(tile_topic_, "tile_reader", Tiles(s_) + 16); }
dds::DataReader* DdsNode::StateReader() { return MakeReader(state_topic_, "state_reader", StateInstances(s_)); }

void ReaderWait::Add(dds::DataReader* reader) {
  dds::StatusCondition& c = reader->get_statuscondition();
  c.set_enabled_statuses(dds::StatusMask::data_available());
  waitset_.attach_condition(c);
}

bool ReaderWait::Wait(double timeout_ms) {
  dds::ConditionSeq active;
  const int32_t sec = static_cast<int32_t>(timeout_ms / 1000);
  const uint32_t nsec = static_cast<uint32_t>((timeout_ms - sec * 1000.0) * 1e6);
  waitset_.wait(active, eprosima::fastrtps::Duration_t(sec, nsec));
  return !stop_.get_trigger_value();
}

}  // namespace wildfire
