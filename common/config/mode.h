// The protocol's two distributed modes (and the in-process world, which runs
// the lockstep protocol in one process): docs/protocol.md.
#pragma once

namespace wildfire {

enum class Mode {
  kLockstep,     // one barrier per step: byte for byte the in-process world
  kFreeRunning,  // every process on its own clock, the agents talk peer to peer
};

inline const char* Name(Mode m) { return m == Mode::kFreeRunning ? "free-running" : "lockstep"; }

}  // namespace wildfire
