#include "dds/links.h"

#include <stdexcept>
#include <type_traits>
#include <utility>

#include "control/initial_team.h"
#include "dds/convert.h"
#include "dds/topic_types.h"

namespace wildfire {

using eprosima::fastrtps::types::ReturnCode_t;

namespace {

Sender SenderOf(const dds::SampleInfo& info) {
  const GUID_t& w = info.sample_identity.writer_guid();
  return {HashGuid(w), HashPrefix(w.guidPrefix)};
}

template <class Msg>
void Write(dds::DataWriter* w, Msg m, const char* what) {
  if (!w->write(&m)) throw std::runtime_error(std::string(what) + " write failed");
}

// A best-effort write that may fail under overload (a full send queue): in the
// free-running mode that is a radio packet not sent, counted, not a fatal error.
template <class Msg>
bool TryWrite(dds::DataWriter* w, Msg m) {
  return w->write(&m);
}

// Appends to *missing when `w` has matched fewer than `readers` readers.
void ExpectMatched(dds::DataWriter* w, int readers, const char* whose, std::string* missing) {
  dds::PublicationMatchedStatus st;
  w->get_publication_matched_status(st);
  if (st.current_count >= readers) return;
  *missing += (missing->empty() ? "" : "; ") + w->get_topic()->get_name() + ": " +
              std::to_string(st.current_count) + " of " + std::to_string(readers) + " readers (" +
              whose + ") matched";
}
// Appends to *missing when `r` has matched no writer.
void ExpectMatched(dds::DataReader* r, std::string* missing) {
  dds::SubscriptionMatchedStatus st;
  r->get_subscription_matched_status(st);
  if (st.current_count >= 1) return;
  *missing += (missing->empty() ? "" : "; ") + r->get_topicdescription()->get_name() +
              ": no writer matched";
}

// How old a sample was when it arrived [s]: its writer's timestamp against this
// host's clock (the same clock in the network lab; across hosts, as good as NTP).
double AgeOnArrival(const dds::SampleInfo& info) {
  eprosima::fastrtps::rtps::Time_t now;
  eprosima::fastrtps::rtps::Time_t::now(now);
  const double age = (now - info.source_timestamp).to_ns() * 1e-9;
  return age > 0 ? age : 0.0;
}

bool Matched(dds::DataReader* r) {
  dds::SubscriptionMatchedStatus st;
  r->get_subscription_matched_status(st);
  return st.current_count > 0;
}

}  // namespace

Inbound::Inbound(const DdsNode& node, const Scenario& s, DropCount* drops)
    : node_(node), team_(s.team.uavs), grid_(GridSpec::FromConfig(s.field)), drops_(drops) {}

namespace {
// Which FromMsg a message has: checked against the team's size, the grid, or both.
template <class Msg, class Core, class = void>
struct ByTeam : std::false_type {};
template <class Msg, class Core>
struct ByTeam<Msg, Core,
              std::void_t<decltype(FromMsg(std::declval<const Msg&>(), 0, std::declval<Core*>(),
                                           std::declval<std::string*>()))>> : std::true_type {};
template <class Msg, class Core, class = void>
struct ByTeamAndGrid : std::false_type {};
template <class Msg, class Core>
struct ByTeamAndGrid<
    Msg, Core,
    std::void_t<decltype(FromMsg(std::declval<const Msg&>(), 0, std::declval<const GridSpec&>(),
                                 std::declval<Core*>(), std::declval<std::string*>()))>>
    : std::true_type {};
}  // namespace

template <class Msg, class Core>
bool Inbound::Decode(const Msg& m, Core* out, std::string* why) const {
  if constexpr (ByTeam<Msg, Core>::value)
    return FromMsg(m, team_, out, why);
  else if constexpr (ByTeamAndGrid<Msg, Core>::value)
    return FromMsg(m, team_, grid_, out, why);
  else
    return FromMsg(m, grid_, out, why);
}

namespace {
int SpeakerId(const StateMsg& m) { return m.state.id; }
template <class Core>
int SpeakerId(const Core&) {
  return -1;  // only states have a speaker
}
}  // namespace

template <class Core>
bool Inbound::Allowed(Origin origin, const dds::SampleInfo& info, const Core& core,
                      std::string* why) const {
  switch (origin) {
    case Origin::kClock:
      if (node_.FromClock(info)) return true;
      *why = "from a participant that is not the fire server";
      return false;
    case Origin::kSpeaker:
      if (node_.SpeaksFor(info, SpeakerId(core), why)) return true;
      *why = "of " + *why;
      return false;
    case Origin::kAnyone:
      break;
  }
  return true;
}

template <Topic T, class Deliver>
void Inbound::Take(dds::DataReader* reader, Deliver deliver) {
  using Core = typename TopicTypes<T>::Core;
  const TopicRow& row = RowOf(T);
  const Origin origin = row.origin;
  typename TopicTypes<T>::Msg m;
  dds::SampleInfo info;
  std::string why;
  while (reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    Core core;
    why.clear();
    if (!Decode(m, &core, &why)) {
      drops_->Add(why);
    } else if (origin == Origin::kSpeaker && !node_.WriterKnown(info)) {
      continue;  // not checkable yet: ignored, not counted as bad
    } else if (!Allowed(origin, info, core, &why)) {
      drops_->Add(std::string("a ") + row.what + " " + why);
    } else {
      deliver(std::move(core), info);
    }
  }
  // Samples the type refused on the way (CheckedType): dropped by Fast DDS, counted here.
  for (uint64_t n = node_.TakeUndecodable(); n > 0; --n)
    drops_->Add("a sample that does not deserialize");
}

ClockLink::ClockLink(DdsNode& node, const Scenario& s, Mode mode)
    : node_(node),
      grid_(GridSpec::FromConfig(s.field)),
      in_(node, s, &drops_),
      tick_writer_(node.Writer(Endpoint::kTickWriter)),
      tile_writer_(node.Writer(Endpoint::kTileWriter)),
      state_reader_(node.Reader(mode == Mode::kFreeRunning ? Endpoint::kJoinReader
                                                           : Endpoint::kStateReaderClock)),
      station_reader_(node.Reader(Endpoint::kStationReader)) {
  if (mode == Mode::kLockstep)  // free-running, the agents talk peer to peer
    for (int id = 0; id < s.team.uavs; ++id)
      radio_writers_.push_back(node.Writer(Endpoint::kRadioWriter, id));
  wait_.Add(state_reader_);
  wait_.Add(station_reader_);
  wait_.Add(node.wake());
}

void ClockLink::Attach(ClockRole* clock) {
  clock_ = clock;
  drops_.forward = [clock](const std::string& why) { clock->CountDropped(why); };
}

void ClockLink::SendTile(const TileMsg& t) { Write(tile_writer_, ToMsg(t, grid_), "fire_tile"); }
void ClockLink::SendTick(const TickMsg& t) { Write(tick_writer_, ToMsg(t), "tick"); }
void ClockLink::SendRadio(const RadioMsg& r) {
  Write(radio_writers_.at(r.receiver), ToMsg(r), "radio");
}

void ClockLink::Drain(double now_s) {
  for (ClockEndpoint e : {ClockEndpoint::kTick, ClockEndpoint::kTile, ClockEndpoint::kRadio})
    for (const auto& c : node_.TakeMatches(e)) clock_->OnMatched(e, c.participant, c.matched);
  in_.Take<Topic::kState>(state_reader_, [&](StateMsg s, const dds::SampleInfo& info) {
    clock_->OnState(s, SenderOf(info), now_s);
  });
  in_.Take<Topic::kStation>(station_reader_, [&](StationMsg st, const dds::SampleInfo& info) {
    clock_->OnStation(st, SenderOf(info), now_s);
  });
}

void ClockLink::Flush(double timeout_s) {
  const eprosima::fastrtps::Duration_t d(static_cast<int32_t>(timeout_s), 0);
  tick_writer_->wait_for_acknowledgments(d);
  tile_writer_->wait_for_acknowledgments(d);
  for (dds::DataWriter* w : radio_writers_) w->wait_for_acknowledgments(d);
}

bool ClockLink::Discovered(std::string* missing) const {
  missing->clear();  // the clock waits for the others (its start-up rule), not they for it
  return true;
}

AgentLink::AgentLink(DdsNode& node, const Scenario& s, int id, Mode mode, bool range_filter)
    : node_(node),
      s_(s),
      in_(node, s, &drops_),
      state_writer_(node.Writer(mode == Mode::kFreeRunning ? Endpoint::kStateWriterFree
                                                           : Endpoint::kStateWriter)),
      tile_reader_(node.Reader(Endpoint::kTileReader)),
      filter_radius_m_(HearingRangeM(s) + RangeFilterFactory::kMarginM) {
  if (mode == Mode::kFreeRunning) {
    // The peers' states are taken at each step of the agent's own loop, not as
    // they come: waking for each would cost a wake-up per peer per period.
    tick_reader_ = node.Reader(Endpoint::kTickReader);
    peer_writer_ = node.Writer(Endpoint::kPeerWriter);
    if (range_filter) {
      filter_centre_ = InitialTeam(s).at(id).p;
      filtered_ = true;
    }
    peer_reader_ = node.Reader(Endpoint::kPeerReader, -1, range_filter ? &filter_centre_ : nullptr,
                               filter_radius_m_);
    wait_.Add(tick_reader_);
  } else {
    radio_reader_ = node.Reader(Endpoint::kRadioReader, id);
    wait_.Add(radio_reader_);
  }
  wait_.Add(tile_reader_);
}

void AgentLink::Attach(AgentRole* agent, ViewAssembler* view) {
  agent_ = agent;
  view_ = view;
}

bool AgentLink::Discovered(std::string* missing) const {
  std::string m;
  ExpectMatched(state_writer_, 2, "the fire server's and the station's", &m);
  for (dds::DataReader* r : {radio_reader_, tick_reader_, tile_reader_})
    if (r) ExpectMatched(r, &m);
  *missing = m;
  return m.empty();
}

uint64_t AgentLink::self_writer() const { return HashGuid(state_writer_->guid()); }

void AgentLink::SendState(const StateMsg& m) {
  if (!peer_writer_ || m.join) {  // lockstep, or a join: these must not be lost
    Write(state_writer_, ToMsg(m), "uav_state");
    if (!peer_writer_) return;
  } else {
    if (!TryWrite(state_writer_, ToMsg(m))) ++write_failures_;
    if (m.beacon && !TryWrite(peer_writer_, ToPeerMsg(m))) ++write_failures_;
  }
  if (m.join) return;
  // The filter trails the agent: moved once the agent drifted kRecentreM from its centre.
  if (filtered_ && (m.state.p - filter_centre_).norm() > RangeFilterFactory::kRecentreM) {
    filter_centre_ = m.state.p;
    node_.MovePeerFilter(filter_centre_, filter_radius_m_);
    ++filter_moves_;
  }
}

void AgentLink::Flush(double timeout_s) {
  state_writer_->wait_for_acknowledgments(
      eprosima::fastrtps::Duration_t(static_cast<int32_t>(timeout_s), 0));
}

void AgentLink::SetNetworkDelay(double delay_s) { net_delay_s_ = delay_s; }

void AgentLink::Drain(double now_s) {
  in_.Take<Topic::kTile>(tile_reader_,
                         [&](TileMsg t, const dds::SampleInfo&) { view_->Offer(std::move(t)); });
  if (radio_reader_)
    in_.Take<Topic::kRadio>(radio_reader_,
                            [&](RadioMsg r, const dds::SampleInfo&) { agent_->OnRadio(r, now_s); });
  if (tick_reader_)
    in_.Take<Topic::kTick>(tick_reader_,
                           [&](TickMsg t, const dds::SampleInfo&) { agent_->OnTick(t, now_s); });
  if (!peer_reader_) return;
  in_.Take<Topic::kPeer>(peer_reader_, [&](StateMsg s, const dds::SampleInfo& info) {
    if (net_delay_s_ > 0)
      delayed_.push_back({now_s + net_delay_s_, now_s - AgeOnArrival(info), s});
    else
      agent_->OnPeerState(s, AgeOnArrival(info), now_s);
  });
  // The lab's emulated delay: each state is heard net_delay_s_ after it arrived.
  while (!delayed_.empty() && delayed_.front().due_s <= now_s) {
    agent_->OnPeerState(delayed_.front().state, now_s - delayed_.front().sent_s, now_s);
    delayed_.pop_front();
  }
}

StationLink::StationLink(DdsNode& node, const Scenario& s, Mode mode)
    : in_(node, s, &drops_),
      status_writer_(node.Writer(Endpoint::kStationWriter)),
      tick_reader_(node.Reader(Endpoint::kTickReader)),
      tile_reader_(node.Reader(Endpoint::kTileReader)),
      // Lockstep, a step's states come in its tick (the clock's, which checked each
      // writer): from the agents the station needs only their joins, so an agent
      // sends each state once, to the clock. Free running, every agent's telemetry.
      state_reader_(node.Reader(mode == Mode::kFreeRunning ? Endpoint::kStateReaderFree
                                                           : Endpoint::kJoinReader)) {
  wait_.Add(tick_reader_);
  wait_.Add(tile_reader_);
  // Free running, the states are taken when a row is due (the station's own clock).
  if (mode == Mode::kLockstep) wait_.Add(state_reader_);
}

void StationLink::Attach(StationRole* station, ViewAssembler* view) {
  station_ = station;
  view_ = view;
}

bool StationLink::Discovered(std::string* missing) const {
  std::string m;
  ExpectMatched(status_writer_, 1, "the fire server's", &m);
  ExpectMatched(tick_reader_, &m);
  ExpectMatched(tile_reader_, &m);
  *missing = m;
  return m.empty();
}

void StationLink::SendStatus(const StationMsg& m) { Write(status_writer_, ToMsg(m), "station"); }

void StationLink::Flush(double timeout_s) {
  status_writer_->wait_for_acknowledgments(
      eprosima::fastrtps::Duration_t(static_cast<int32_t>(timeout_s), 0));
}

void StationLink::Drain(double now_s) {
  station_->SetReady(Matched(tick_reader_) && Matched(tile_reader_));
  in_.Take<Topic::kTile>(tile_reader_,
                         [&](TileMsg t, const dds::SampleInfo&) { view_->Offer(std::move(t)); });
  in_.Take<Topic::kTick>(tick_reader_,
                         [&](TickMsg t, const dds::SampleInfo&) { station_->OnTick(t, now_s); });
  in_.Take<Topic::kState>(state_reader_, [&](StateMsg s, const dds::SampleInfo& info) {
    station_->OnState(s, SenderOf(info), now_s);
  });
}

}  // namespace wildfire
