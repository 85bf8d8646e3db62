#include "dds/range_filter.h"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <limits>
#include <mutex>

#include "dds/convert.h"
#include "wildfire.h"

namespace wildfire {
namespace {

using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;
constexpr double kMaxTeam = 1000;  // the largest team.uavs (load_scenario.cc)

// A serialized sample as its writer sent it; false when it does not parse.
template <class Msg>
bool Parse(const dds::IContentFilter::SerializedPayload& payload, Msg* m) {
  try {
    eprosima::fastcdr::FastBuffer buf(reinterpret_cast<char*>(payload.data), payload.length);
    eprosima::fastcdr::Cdr cdr(buf, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                               eprosima::fastcdr::Cdr::DDS_CDR);
    cdr.read_encapsulation();
    m->deserialize(cdr);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  } catch (const std::exception&) {  // never into Fast DDS's thread
    return false;
  }
  return true;
}

// Both filters are updated in place, under their own lock: Fast DDS 2.9.1 calls the factory
// with the old instance for an update (a local reader's set_expression_parameters, a remote
// reader's new parameters through discovery) without excluding the threads that evaluate it
// (the writer's, filtering what it sends; a reader's receive thread). Deleting the old one and
// making a new one, as this did, was a use after free in waiting (ThreadSanitizer: a data race
// between create_content_filter and evaluate, in every free-running agent).
class RangeFilter final : public dds::IContentFilter {
 public:
  RangeFilter(const Vec3& centre, double radius) { Set(centre, radius); }
  void Set(const Vec3& centre, double radius) {
    std::lock_guard<std::mutex> lock(mu_);
    centre_ = centre;
    radius2_ = radius * radius;
  }

  // A sample that does not parse, or holds a non-finite position, passes no
  // filter: the reader would drop it anyway (FromMsg), and no reader sees it.
  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo&,
                const GUID_t&) const override {
    msg::PeerState m;
    if (!Parse(payload, &m)) return false;
    const Vec3 p(m.p().x_m(), m.p().y_m(), m.p().z_m());
    if (!p.allFinite()) return false;
    std::lock_guard<std::mutex> lock(mu_);
    return (p - centre_).squaredNorm() <= radius2_;
  }

 private:
  mutable std::mutex mu_;
  Vec3 centre_;
  double radius2_ = 0;
};

// The joins, and the samples the reader must count as bad (range_filter.h).
class JoinFilter final : public dds::IContentFilter {
 public:
  explicit JoinFilter(int team_size) : team_size_(team_size) {}
  void Set(int team_size) { team_size_ = team_size; }
  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo&,
                const GUID_t&) const override {
    msg::StateSample m;
    if (!Parse(payload, &m) || m.join()) return true;
    StateMsg s;
    std::string why;
    return !FromMsg(m, team_size_, &s, &why);
  }

 private:
  std::atomic<int> team_size_;
};

// A whole, finite number, or false.
bool Number(const char* s, double* out) {
  if (!s || !*s) return false;
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (*end != '\0' || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

}  // namespace

ReturnCode_t RangeFilterFactory::create_content_filter(const char* filter_class_name,
                                                       const char* type_name,
                                                       const dds::TopicDataType*, const char*,
                                                       const ParameterSeq& filter_parameters,
                                                       dds::IContentFilter*& filter_instance) {
  // Parameters come from the reader, possibly a remote and hostile one: each
  // must be a finite number, the radius non-negative, or the filter is refused
  // (Fast DDS then does not match that reader).
  if (std::strcmp(filter_class_name, kJoinsClassName) == 0) {
    double team = 0;
    if (std::strcmp(type_name, "wildfire::msg::StateSample") != 0 ||
        filter_parameters.length() != 1 || !Number(filter_parameters[0], &team) || team < 1 ||
        team > kMaxTeam || team != std::floor(team))
      return ReturnCode_t::RETCODE_BAD_PARAMETER;
    if (filter_instance)
      static_cast<JoinFilter*>(filter_instance)->Set(static_cast<int>(team));
    else
      filter_instance = new JoinFilter(static_cast<int>(team));
    return ReturnCode_t::RETCODE_OK;
  }
  if (std::strcmp(filter_class_name, kClassName) != 0 ||
      std::strcmp(type_name, "wildfire::msg::PeerState") != 0 || filter_parameters.length() != 4)
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  double v[4];
  for (int i = 0; i < 4; ++i)
    if (!Number(filter_parameters[i], &v[i])) return ReturnCode_t::RETCODE_BAD_PARAMETER;
  if (v[3] < 0) return ReturnCode_t::RETCODE_BAD_PARAMETER;
  // An update (Fast DDS passes the old instance) changes it in place: see RangeFilter.
  if (filter_instance)
    static_cast<RangeFilter*>(filter_instance)->Set(Vec3(v[0], v[1], v[2]), v[3]);
  else
    filter_instance = new RangeFilter(Vec3(v[0], v[1], v[2]), v[3]);
  return ReturnCode_t::RETCODE_OK;
}

ReturnCode_t RangeFilterFactory::delete_content_filter(const char* filter_class_name,
                                                       dds::IContentFilter* filter_instance) {
  if (std::strcmp(filter_class_name, kJoinsClassName) == 0) {
    delete static_cast<JoinFilter*>(filter_instance);
    return ReturnCode_t::RETCODE_OK;
  }
  if (std::strcmp(filter_class_name, kClassName) != 0) return ReturnCode_t::RETCODE_BAD_PARAMETER;
  delete static_cast<RangeFilter*>(filter_instance);
  return ReturnCode_t::RETCODE_OK;
}

std::vector<std::string> RangeFilterFactory::Parameters(const Vec3& c, double radius_m) {
  auto num = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", v);
    return std::string(buf);
  };
  return {num(c.x()), num(c.y()), num(c.z()), num(radius_m)};
}

}  // namespace wildfire
