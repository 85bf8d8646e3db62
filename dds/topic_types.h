// The types of each topic of the table (dds/topics.h): its IDL message, the
// generated type support, and the core message Inbound converts it to. The
// second half of a topic's row, apart only so that the table itself needs no
// generated code (wildfire_topics prints it without Fast DDS).
#pragma once

#include <tuple>

#include "dds/topics.h"
#include "protocol/messages.h"
#include "wildfirePubSubTypes.h"

namespace wildfire {

template <Topic T, class Msg_, class PubSub_, class Core_>
struct TopicTypesOf {
  static constexpr Topic topic = T;
  using Msg = Msg_;
  using PubSub = PubSub_;
  using Core = Core_;
};

template <Topic T>
struct TopicTypes;
template <>
struct TopicTypes<Topic::kTick>
    : TopicTypesOf<Topic::kTick, msg::Tick, msg::TickPubSubType, TickMsg> {};
template <>
struct TopicTypes<Topic::kTile>
    : TopicTypesOf<Topic::kTile, msg::FireTile, msg::FireTilePubSubType, TileMsg> {};
template <>
struct TopicTypes<Topic::kRadio>
    : TopicTypesOf<Topic::kRadio, msg::Radio, msg::RadioPubSubType, RadioMsg> {};
template <>
struct TopicTypes<Topic::kState>
    : TopicTypesOf<Topic::kState, msg::StateSample, msg::StateSamplePubSubType, StateMsg> {};
template <>
struct TopicTypes<Topic::kPeer>
    : TopicTypesOf<Topic::kPeer, msg::PeerState, msg::PeerStatePubSubType, StateMsg> {};
template <>
struct TopicTypes<Topic::kStation>
    : TopicTypesOf<Topic::kStation, msg::StationStatus, msg::StationStatusPubSubType, StationMsg> {
};

// Every topic's types, for what is done for each (DdsNode registers them all).
using AllTopicTypes =
    std::tuple<TopicTypes<Topic::kTick>, TopicTypes<Topic::kTile>, TopicTypes<Topic::kRadio>,
               TopicTypes<Topic::kState>, TopicTypes<Topic::kPeer>, TopicTypes<Topic::kStation>>;

}  // namespace wildfire
