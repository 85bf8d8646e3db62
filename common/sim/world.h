// The whole world in one process, no DDS: the lockstep protocol's own objects
// (the LockstepClock with the fire and the radio, one LockstepAgent per UAV, the
// ground station's LockstepStation) wired through an in-memory transport. A step runs
// them in the order the distributed system imposes:
//
//   step k -> k+1:  every agent i runs its controller on RadioMsg k (its
//                     neighbours' states of step k - delay that passed the
//                     link, and the frame published at the last revision <= k)
//                     and sends its state of step k + 1;
//                   the clock steps the fire to k + 1 (every fire.publish_every
//                     steps its changed tiles go out), sends tick k + 1 and the
//                     radios;
//                   the station records step k + 1 while the agents step from
//                     k + 1 (it reads the same frame and nothing they write), as
//                     the distributed station records behind the clock.
//
// Every process of the distributed system runs the same objects on what DDS
// delivers, so the two runs agree byte for byte.
#pragma once

#include <memory>
#include <vector>

#include "config/scenario.h"
#include "io/run_recorder.h"
#include "model/fire_model.h"
#include "model/fire_view.h"
#include "protocol/lockstep/agent.h"
#include "protocol/lockstep/clock.h"
#include "protocol/lockstep/station.h"
#include "protocol/view_assembler.h"
#include "sim/worker_pool.h"

namespace wildfire {

class World {
 public:
  // `threads` share the agents' steps (results are the same for any count);
  // `rec` (may be null) receives the run directory through the station.
  explicit World(const Scenario& s, std::vector<double> ros_grid = {}, int threads = 2,
                 RunRecorder* rec = nullptr);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  void Step() {
    StepAgents();
    StepClock();
  }
  // The two halves of a step, timed apart by the benchmark: every agent's
  // controller step (k -> k+1) beside the station's record of step k, then the
  // clock's (fire, frame, tick k + 1, radios).
  void StepAgents();
  void StepClock();
  // The station records what the clock has sent and it has not (the last step, after
  // a stop). Step() does this too; call it before reading the run directory.
  void Flush();

  int step() const { return clock_.step(); }
  bool finished() const { return clock_.run_state() == RunState::kDone; }
  // The team's states of the current step, ascending id.
  const std::vector<UavState>& uavs() const { return uavs_; }
  const FireView& view() const { return view_.view(); }
  const FireModel& fire() const { return clock_.fire(); }
  const Scenario& scenario() const { return s_; }

 private:
  class Wire;
  class Slot;
  void Deliver();
  void Settle();

  Scenario s_;
  ProtocolTimeouts t_;
  ViewAssembler view_;
  std::unique_ptr<Wire> wire_;
  std::vector<std::unique_ptr<Slot>> slots_;
  LockstepClock clock_;
  std::vector<std::unique_ptr<LockstepAgent>> agents_;
  LockstepStation station_;
  WorkerPool pool_;
  FrameRef frame_;  // the frame of the current tick
  std::vector<UavState> uavs_;
};

}  // namespace wildfire
