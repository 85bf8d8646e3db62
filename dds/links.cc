#include "links.h"

#include <stdexcept>

#include "control/initial_team.h"
#include "convert.h"

namespace wildfire {

using eprosima::fastrtps::types::ReturnCode_t;

namespace {

Sender SenderOf(const dds::SampleInfo& info) {
  const GUID_t& w = info.sample_identity.writer_guid();
  return {HashGuid(w), HashPrefix(w.guidPrefix)};
}

// Takes every available sample of `reader` into `fn(sample, info)`.
template <class Msg, class Fn>
void TakeAll(dds::DataReader* reader, Fn fn) {
  Msg m;
  dds::SampleInfo info;
  while (reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK)
    if (info.valid_data) fn(m, info);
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

ClockLink::ClockLink(DdsNode& node, const Scenario& s, bool free_running)
    : node_(node),
      s_(s),
      grid_(GridSpec::FromConfig(s.field)),
      tick_writer_(node.CreateTickWriter()),
      tile_writer_(node.CreateTileWriter()),
      state_reader_(free_running ? node.CreateJoinReader() : node.CreateStateReader(false)),
      station_reader_(node.CreateStationReader()) {
  if (!free_running)  // free-running, the agents talk peer to peer
    for (int id = 0; id < s.team.uavs; ++id) radio_writers_.push_back(node.CreateRadioWriter(id));
  wait_.Add(state_reader_);
  wait_.Add(station_reader_);
  wait_.Add(node.wake());
}

void ClockLink::SendTile(const TileMsg& t) { Write(tile_writer_, ToMsg(t, grid_), "fire_tile"); }
void ClockLink::SendTick(const TickMsg& t) { Write(tick_writer_, ToMsg(t), "tick"); }
void ClockLink::SendRadio(const RadioMsg& r) {
  Write(radio_writers_.at(r.receiver), ToMsg(r), "radio");
}

template <class Clock>
void ClockLink::DrainInto(Clock* clock, double now_s) {
  for (ClockEndpoint e : {ClockEndpoint::kTick, ClockEndpoint::kTile, ClockEndpoint::kRadio})
    for (const auto& c : node_.TakeMatches(e)) clock->OnMatched(e, c.participant, c.matched);
  TakeAll<msg::StateSample>(state_reader_,
                            [&](const msg::StateSample& m, const dds::SampleInfo& info) {
                              StateMsg s;
                              std::string why;
                              if (!FromMsg(m, s_.team.uavs, &s, &why))
                                clock->CountDropped(why);
                              else if (!node_.WriterKnown(info))
                                return;  // not checkable yet: ignored, not counted as bad
                              else if (!node_.SpeaksFor(info, s.state.id, &why))
                                clock->CountDropped("a state of " + why);
                              else
                                clock->OnState(s, SenderOf(info), now_s);
                            });
  TakeAll<msg::StationStatus>(station_reader_,
                              [&](const msg::StationStatus& m, const dds::SampleInfo& info) {
                                StationMsg st;
                                std::string why;
                                if (FromMsg(m, s_.team.uavs, &st, &why))
                                  clock->OnStation(st, SenderOf(info), now_s);
                                else
                                  clock->CountDropped(why);
                              });
}
template void ClockLink::DrainInto(WorldClock*, double);
template void ClockLink::DrainInto(FreeRunningFire*, double);

void ClockLink::Flush(double timeout_s) {
  const eprosima::fastrtps::Duration_t d(static_cast<int32_t>(timeout_s), 0);
  tick_writer_->wait_for_acknowledgments(d);
  tile_writer_->wait_for_acknowledgments(d);
  for (dds::DataWriter* w : radio_writers_) w->wait_for_acknowledgments(d);
}

AgentLink::AgentLink(DdsNode& node, const Scenario& s, int id, bool free_running, bool range_filter)
    : node_(node),
      s_(s),
      grid_(GridSpec::FromConfig(s.field)),
      cam_(Camera::FromConfig(s.camera)),
      state_writer_(node.CreateStateWriter(free_running)),
      tile_reader_(node.CreateTileReader()),
      filter_radius_m_(s.comm.range_m + RangeFilterFactory::kMarginM) {
  if (free_running) {
    // The peers' states are taken at each step of the agent's own loop, not as
    // they come: waking for each would cost a wake-up per peer per period.
    tick_reader_ = node.CreateTickReader();
    peer_writer_ = node.CreatePeerWriter();
    if (range_filter) {
      filter_centre_ = InitialTeam(s).at(id).p;
      filtered_ = true;
    }
    peer_reader_ =
        node.CreatePeerReader(range_filter ? &filter_centre_ : nullptr, filter_radius_m_);
    wait_.Add(tick_reader_);
  } else {
    radio_reader_ = node.CreateRadioReader(id);
    wait_.Add(radio_reader_);
  }
  wait_.Add(tile_reader_);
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
    Write(state_writer_, ToMsg(m, cam_), "uav_state");
    if (!peer_writer_) return;
  } else {
    if (!TryWrite(state_writer_, ToMsg(m, cam_))) ++write_failures_;
    if (!TryWrite(peer_writer_, ToPeerMsg(m))) ++write_failures_;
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

void AgentLink::DrainTiles(ViewAssembler* view) {
  TakeAll<msg::FireTile>(tile_reader_, [&](const msg::FireTile& m, const dds::SampleInfo& info) {
    TileMsg t;
    std::string why;
    if (!node_.FromClock(info))
      drops_.Add("a tile from a participant that is not the fire server");
    else if (FromMsg(m, grid_, &t, &why))
      view->Offer(std::move(t));
    else
      drops_.Add(why);
  });
}

void AgentLink::Drain(FreeRunningAgent* agent, ViewAssembler* view, double now_s) {
  DrainTiles(view);
  TakeAll<msg::Tick>(tick_reader_, [&](const msg::Tick& m, const dds::SampleInfo& info) {
    TickMsg t;
    std::string why;
    if (!node_.FromClock(info))
      drops_.Add("a tick from a second clock");
    else if (FromMsg(m, s_.team.uavs, grid_, &t, &why))
      agent->OnTick(t, now_s);
    else
      drops_.Add(why);
  });
  TakeAll<msg::PeerState>(peer_reader_, [&](const msg::PeerState& m, const dds::SampleInfo& info) {
    StateMsg s;
    std::string why;
    if (!FromMsg(m, s_.team.uavs, &s, &why))
      drops_.Add(why);
    else if (!node_.WriterKnown(info))
      return;  // not checkable yet: ignored, not counted as bad
    else if (!node_.SpeaksFor(info, s.state.id, &why))
      drops_.Add("a peer state of " + why);
    else if (net_delay_s_ > 0)
      delayed_.push_back({now_s + net_delay_s_, now_s - AgeOnArrival(info), s});
    else
      agent->OnPeerState(s, AgeOnArrival(info), now_s);
  });
  // The lab's emulated delay: each state is heard net_delay_s_ after it arrived.
  while (!delayed_.empty() && delayed_.front().due_s <= now_s) {
    agent->OnPeerState(delayed_.front().state, now_s - delayed_.front().sent_s, now_s);
    delayed_.pop_front();
  }
}

void AgentLink::SetNetworkDelay(double delay_s) { net_delay_s_ = delay_s; }

void AgentLink::Drain(AgentLoop* agent, ViewAssembler* view, double now_s) {
  DrainTiles(view);
  TakeAll<msg::Radio>(radio_reader_, [&](const msg::Radio& m, const dds::SampleInfo& info) {
    RadioMsg r;
    std::string why;
    if (!node_.FromClock(info))
      drops_.Add("a radio sample from a participant that is not the fire server");
    else if (FromMsg(m, s_.team.uavs, grid_, &r, &why))
      agent->OnRadio(r, now_s);
    else
      drops_.Add(why);
  });
}

StationLink::StationLink(DdsNode& node, const Scenario& s, bool free_running)
    : node_(node),
      s_(s),
      grid_(GridSpec::FromConfig(s.field)),
      status_writer_(node.CreateStationWriter()),
      tick_reader_(node.CreateTickReader()),
      tile_reader_(node.CreateTileReader()),
      state_reader_(node.CreateStateReader(true, free_running)) {
  wait_.Add(tick_reader_);
  wait_.Add(tile_reader_);
  // Free running, the states are taken when a row is due (the station's own clock).
  if (!free_running) wait_.Add(state_reader_);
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

template <class S>
void StationLink::DrainInto(S* station, ViewAssembler* view, double now_s) {
  station->SetReady(Matched(tick_reader_) && Matched(tile_reader_));
  TakeAll<msg::FireTile>(tile_reader_, [&](const msg::FireTile& m, const dds::SampleInfo& info) {
    TileMsg t;
    std::string why;
    if (!node_.FromClock(info))
      drops_.Add("a tile from a participant that is not the fire server");
    else if (FromMsg(m, grid_, &t, &why))
      view->Offer(std::move(t));
    else
      drops_.Add(why);
  });
  TakeAll<msg::Tick>(tick_reader_, [&](const msg::Tick& m, const dds::SampleInfo& info) {
    TickMsg t;
    std::string why;
    if (!node_.FromClock(info))
      drops_.Add("a tick from a second clock");
    else if (FromMsg(m, s_.team.uavs, grid_, &t, &why))
      station->OnTick(t, now_s);
    else
      drops_.Add(why);
  });
  TakeAll<msg::StateSample>(state_reader_,
                            [&](const msg::StateSample& m, const dds::SampleInfo& info) {
                              StateMsg s;
                              std::string why;
                              if (!FromMsg(m, s_.team.uavs, &s, &why))
                                drops_.Add(why);
                              else if (!node_.WriterKnown(info))
                                return;  // not checkable yet: ignored, not counted as bad
                              else if (!node_.SpeaksFor(info, s.state.id, &why))
                                drops_.Add("a state of " + why);
                              else
                                station->OnState(s, SenderOf(info), now_s);
                            });
}
template void StationLink::DrainInto(Station*, ViewAssembler*, double);
template void StationLink::DrainInto(FreeRunningStation*, ViewAssembler*, double);

}  // namespace wildfire
