// Every sample the processes take from the wire, from raw bytes: the first byte
// picks what the bytes are, the second the team size (1 to 128), the rest is the
// serialized payload as Fast DDS hands it to the type (a CDR encapsulation header,
// then the sample), or, for the content filters, their parameters.
//
//   0 Tick   1 Radio   2 FireTile   3 StateSample   4 PeerState   5 StationStatus
//   6 the range filter on a PeerState payload   7 the joins filter on a StateSample payload
//   8 the filters' parameters (NUL-separated strings, from a remote reader)
//
// What must hold for every input:
//   - the type's deserialize() (what Fast DDS calls on receipt, dds/checked_type.h) returns
//     true or false and never throws; FromMsg (dds/convert) accepts or refuses with a reason;
//   - an accepted sample, converted back (ToMsg) and serialized, deserializes and converts
//     again to the same bytes: what the core trusts is what the wire said;
//   - a filter never throws and never passes a sample its reader would refuse for a reason
//     the filter checks (the range filter: a position that is not finite).
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fastdds/dds/core/StackAllocatedSequence.hpp>
#include <string>
#include <vector>

#include "config/load_scenario.h"
#include "dds/checked_type.h"
#include "dds/convert.h"
#include "dds/range_filter.h"
#include "invariant.h"
#include "wildfirePubSubTypes.h"

namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;
namespace dds = eprosima::fastdds::dds;
using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;

[[noreturn]] void Bug(const std::string& what) { wildfire::fuzz::Broken("dds_samples_fuzz", what); }

SerializedPayload_t Payload(const uint8_t* data, size_t size) {
  SerializedPayload_t p(static_cast<uint32_t>(size));
  if (size) std::memcpy(p.data, data, size);
  p.length = static_cast<uint32_t>(size);
  return p;
}

template <class Type>
std::vector<uint8_t> Serialize(typename Type::type m) {
  Type type;
  SerializedPayload_t p(type.getSerializedSizeProvider(&m)());
  if (!type.serialize(&m, &p)) Bug("a converted sample does not serialize");
  return std::vector<uint8_t>(p.data, p.data + p.length);
}

// Deserializes as Fast DDS does on receipt (DataReader::take -> TopicDataType::deserialize),
// with the type every participant registers (dds/checked_type.h): it must never throw.
template <class Type>
bool Deserialize(const uint8_t* data, size_t size, typename Type::type* m) {
  SerializedPayload_t p = Payload(data, size);
  wildfire::CheckedType<Type> type(nullptr);
  return type.deserialize(&p, m);
}

// Accepted samples round-trip: bytes -> core -> bytes -> core -> the same bytes.
template <class Type, class Core, class From, class To>
void RoundTrip(const uint8_t* data, size_t size, From from, To to) {
  typename Type::type m;
  if (!Deserialize<Type>(data, size, &m)) return;
  Core core;
  std::string why;
  if (!from(m, &core, &why)) {
    if (why.empty()) Bug("a sample refused without a reason");
    return;
  }
  const std::vector<uint8_t> once = Serialize<Type>(to(core));
  typename Type::type m2;
  if (!Deserialize<Type>(once.data(), once.size(), &m2)) Bug("our own bytes do not deserialize");
  Core core2;
  if (!from(m2, &core2, &why)) Bug("our own sample is refused: " + why);
  if (Serialize<Type>(to(core2)) != once) Bug("a sample changed on its second crossing");
}

void Filters(uint8_t kind, const uint8_t* data, size_t size, int team) {
  wildfire::RangeFilterFactory f;
  dds::IContentFilter* filter = nullptr;
  dds::StackAllocatedSequence<const char*, 8> seq;
  const std::string team_s = std::to_string(team);
  std::vector<std::string> params;
  if (kind == 8) {  // the parameters themselves are the input
    std::string s(reinterpret_cast<const char*>(data), size);
    size_t at = 0;
    while (params.size() < 8) {
      const size_t nul = s.find('\0', at);
      params.push_back(s.substr(at, nul == std::string::npos ? nul : nul - at));
      if (nul == std::string::npos) break;
      at = nul + 1;
    }
  }
  const bool joins = kind == 7 || (kind == 8 && size % 2);
  if (kind == 6) params = wildfire::RangeFilterFactory::Parameters({100, 100, 50}, 160);
  if (kind == 7) params = {team_s};
  seq.length(static_cast<dds::LoanableCollection::size_type>(params.size()));
  for (size_t i = 0; i < params.size(); ++i)
    seq[static_cast<dds::LoanableCollection::size_type>(i)] = params[i].c_str();
  const char* cls = joins ? wildfire::RangeFilterFactory::kJoinsClassName
                          : wildfire::RangeFilterFactory::kClassName;
  const char* type = joins ? "wildfire::msg::StateSample" : "wildfire::msg::PeerState";
  if (f.create_content_filter(cls, type, nullptr, "", seq, filter) != ReturnCode_t::RETCODE_OK) {
    if (filter) Bug("a refused filter was made");
    return;
  }
  if (!filter) Bug("an accepted filter is null");
  if (kind != 8) {
    const SerializedPayload_t p = Payload(data, size);
    const bool passed = filter->evaluate(p, dds::IContentFilter::FilterSampleInfo(), {});
    wildfire::msg::PeerState m;
    if (kind == 6 && passed &&
        !(Deserialize<wildfire::msg::PeerStatePubSubType>(data, size, &m) &&
          std::isfinite(m.p().x_m()) && std::isfinite(m.p().y_m()) && std::isfinite(m.p().z_m())))
      Bug("the range filter passed a sample without a finite position");
  }
  if (f.delete_content_filter(cls, filter) != ReturnCode_t::RETCODE_OK)
    Bug("a filter was not deleted");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildfire;
  if (size < 2) return 0;
  const uint8_t kind = data[0];
  const int team = 1 + data[1] % 128;
  data += 2;
  size -= 2;
  static const Scenario scenario = DefaultScenario();
  static const GridSpec grid = GridSpec::FromConfig(scenario.field);
  switch (kind % 9) {
    case 0:
      RoundTrip<msg::TickPubSubType, TickMsg>(
          data, size,
          [&](const msg::Tick& m, TickMsg* c, std::string* w) {
            return FromMsg(m, team, grid, c, w);
          },
          [](const TickMsg& c) { return ToMsg(c); });
      break;
    case 1:
      RoundTrip<msg::RadioPubSubType, RadioMsg>(
          data, size,
          [&](const msg::Radio& m, RadioMsg* c, std::string* w) {
            return FromMsg(m, team, grid, c, w);
          },
          [](const RadioMsg& c) { return ToMsg(c); });
      break;
    case 2:
      RoundTrip<msg::FireTilePubSubType, TileMsg>(
          data, size,
          [&](const msg::FireTile& m, TileMsg* c, std::string* w) {
            return FromMsg(m, grid, c, w);
          },
          [&](const TileMsg& c) { return ToMsg(c, grid); });
      break;
    case 3:
      RoundTrip<msg::StateSamplePubSubType, StateMsg>(
          data, size,
          [&](const msg::StateSample& m, StateMsg* c, std::string* w) {
            return FromMsg(m, team, c, w);
          },
          [&](const StateMsg& c) { return ToMsg(c); });
      break;
    case 4:
      RoundTrip<msg::PeerStatePubSubType, StateMsg>(
          data, size,
          [&](const msg::PeerState& m, StateMsg* c, std::string* w) {
            return FromMsg(m, team, c, w);
          },
          [](const StateMsg& c) { return ToPeerMsg(c); });
      break;
    case 5:
      RoundTrip<msg::StationStatusPubSubType, StationMsg>(
          data, size,
          [&](const msg::StationStatus& m, StationMsg* c, std::string* w) {
            return FromMsg(m, team, c, w);
          },
          [](const StationMsg& c) { return ToMsg(c); });
      break;
    default:
      Filters(kind % 9, data, size, team);
  }
  return 0;
}
