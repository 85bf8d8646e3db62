// The small transport interface the protocol objects send through. Messages
// come in as plain method calls on the objects (LockstepClock::OnState, ...); what
// they send goes out through these. wildfire_sim implements them in memory
// (sim/world.cc), the processes over DDS (dds/).
#pragma once

#include <cstdint>
#include <map>
#include <set>

#include "protocol/messages.h"

namespace wildfire {

class ClockOutbox {
 public:
  virtual ~ClockOutbox() = default;
  virtual void SendTile(const TileMsg& tile) = 0;
  virtual void SendTick(const TickMsg& tick) = 0;
  virtual void SendRadio(const RadioMsg& radio) = 0;
};

class AgentOutbox {
 public:
  virtual ~AgentOutbox() = default;
  virtual void SendState(const StateMsg& state) = 0;
};

class StationOutbox {
 public:
  virtual ~StationOutbox() = default;
  virtual void SendStatus(const StationMsg& status) = 0;
};

// The clock's writers, for the start-up rule: a process is ready when the
// clock's writers it needs have matched its readers.
enum class ClockEndpoint : uint8_t { kTick = 0, kTile = 1, kRadio = 2 };

// Which participants' readers have matched each of the clock's writers (a
// participant may match one writer with several readers: counted).
class MatchedReaders {
 public:
  void Update(ClockEndpoint e, uint64_t participant, bool matched) {
    auto& set = by_endpoint_[e];
    if (matched) {
      set.insert(participant);
    } else if (auto it = set.find(participant); it != set.end()) {
      set.erase(it);
    }
  }
  bool Has(ClockEndpoint e, uint64_t participant) const {
    auto it = by_endpoint_.find(e);
    return it != by_endpoint_.end() && it->second.count(participant) > 0;
  }

 private:
  std::map<ClockEndpoint, std::multiset<uint64_t>> by_endpoint_;
};

}  // namespace wildfire
