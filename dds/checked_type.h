// The type support every participant registers: the generated one (fastddsgen),
// with a deserialize() that refuses a sample fastcdr cannot read, whatever
// fastcdr throws, and counts it.
//
// Why: the generated deserialize() catches only NotEnoughMemoryException. Any
// other exception of the reading (a boolean byte that is neither 0 nor 1 throws
// BadParamException, found by tests/fuzz/dds_samples_fuzz) escapes
// DataReader::take() in Fast DDS 2.9.1 with the sample left in the reader's
// history: one hostile sample on the wire, and the process dies of an uncaught
// exception. A `false` from deserialize() is what Fast DDS handles: it removes
// the sample (ReadTakeCommand::add_sample) and take() goes on with the next.
#pragma once

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <atomic>
#include <cstdint>
#include <exception>

namespace wildfire {

template <class Generated>
class CheckedType final : public Generated {
 public:
  // `refused` counts the samples refused (shared by every type of a participant).
  explicit CheckedType(std::atomic<uint64_t>* refused) : refused_(refused) {}

  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      if (Generated::deserialize(payload, data)) return true;
    } catch (const eprosima::fastcdr::exception::Exception&) {
    } catch (const std::exception&) {  // bad_alloc, length_error: never past Fast DDS
    }
    if (refused_) refused_->fetch_add(1, std::memory_order_relaxed);
    return false;
  }

 private:
  std::atomic<uint64_t>* refused_;
};

}  // namespace wildfire
