// The protocol's messages (both modes), as core value types (the DDS layer maps
// them to and from the IDL types in one place). Who sends what:
//
//   clock -> all       TileMsg   a tile of a camera frame (fire intensity, undecayed units)
//   clock -> all       TickMsg   step k: the frame to use, the roster and its states
//   clock -> agent i   RadioMsg  step k as agent i's radio heard it (range, loss, delay applied)
//   agent -> clock     StateMsg  its state of step k + 1, or a join request
//   station -> clock   StationMsg  what the ground station holds (flow control, start-up)
//
// Protocol rules: docs/protocol.md.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "types/uav_state.h"

namespace wildfire {

// Who sent a message, as the transport saw it: the writer, and the process
// (participant) it belongs to. In-process both are small constants.
struct Sender {
  uint64_t writer = 0;
  uint64_t participant = 0;
};

// A camera frame: the fire as published at fire step `revision`.
//   I(cell) = sample(cell) * decay_scale, over the tiles of `epoch`.
struct FrameRef {
  int revision = -1;          // the fire step the frame was taken at (-1: none)
  int epoch = 0;              // the decay reference the tiles' samples use
  double decay_scale = 1.0;   // e^{-lambda (t_revision - t_ref)}
  int tiles_in_revision = 0;  // tiles published with this revision
  int tiles_in_epoch = 0;     // distinct tiles published in this epoch: the frame's support
  bool operator==(const FrameRef& o) const {
    return revision == o.revision && epoch == o.epoch && decay_scale == o.decay_scale &&
           tiles_in_revision == o.tiles_in_revision && tiles_in_epoch == o.tiles_in_epoch;
  }
};

// One tile of a frame. The tiles published together at one revision form a
// batch; each tile names the batch's size and the revision of the batch before
// it, so a receiver can tell that it holds every batch (the station's
// acknowledgement, which lets the clock overwrite a tile safely).
struct TileMsg {
  int tile_id = 0;
  int revision = 0;
  int epoch = 0;
  int batch_tiles = 0;         // tiles in this revision's batch
  int prev_batch = -1;         // revision of the previous non-empty batch (-1: this is the first)
  std::vector<float> samples;  // tile_cells^2, row-major, row = y, edge tiles zero-padded
};

// A member of the roster and the writer that owns its id.
struct RosterEntry {
  int id = 0;
  uint64_t owner = 0;
};

// Tick k: the world clock. The roster is every member whose state of step k
// counts (ascending id); `states` holds those states, as the clock used them
// (the station records them: a member that dies just after its state reached
// the clock cannot leave the station without its row).
struct TickMsg {
  int step = 0;
  FrameRef frame;
  std::vector<RosterEntry> roster;
  std::vector<UavState> states;
  bool done = false;             // the last step: nothing follows
  uint64_t dropped_samples = 0;  // bad or unauthorised samples the clock dropped so far
};

enum class RadioStatus : uint8_t {
  kMember = 0,   // the receiver is in the roster: step on `heard`
  kPending = 1,  // no member owns this id: a joiner learns the frame to build its view for
  kDropped = 2,  // the member `owner` missed its deadline and is out of the roster
};

// Step k as receiver `receiver`'s radio heard it.
struct RadioMsg {
  int receiver = 0;
  int step = 0;
  FrameRef frame;
  RadioStatus status = RadioStatus::kPending;
  uint64_t owner = 0;               // the writer that owns the id (kMember, kDropped)
  bool done = false;                // the last step
  std::optional<UavState> admit;    // on admission: the state of step k to fly on from
  std::vector<NeighborPose> heard;  // neighbour poses of step k - delay that reached it
  int dropped = 0;                  // neighbour states in range but lost
};

// One receiver's account of one sender (free-running mode), cumulative.
struct LinkStat {
  int sender = 0;
  int heard = 0;             // states that passed the range filter and the seeded loss
  double latency_sum_s = 0;  // of those, the sum of their ages on arrival [simulated s]
  double age_s = -1;         // age of the sender's latest heard state at the last step (-1: none)
};
// An agent's state of step k + 1 (computed on frame `view_revision`), or, with
// `join`, a request to enter the roster; for a join `view_revision` is the frame
// its view is complete for (-1: none yet). With `waiting_view`, a member's word
// that it holds radio k but not yet every tile of frame `view_revision`: it is
// alive, and the network is still repairing its view (`state` is its state of
// step k; lockstep only).
struct StateMsg {
  UavState state;
  // Its camera's footprint at state.p (half extents on the ground, FovOf), for the state
  // topic's observers; set by the agent (SetFootprint).
  double fov_half_x_m = 0, fov_half_y_m = 0;
  int view_revision = -1;
  bool join = false;
  bool waiting_view = false;
  // Free-running mode only: what the agent's radio delivered from each sender
  // so far, and how many of its loops missed their period.
  std::vector<LinkStat> links;
  int overruns = 0;
  // Free-running: sent to the peers too (IsBeaconStep, which the station counts by).
  bool beacon = true;
};

struct Camera;  // model/coverage.h
// Sets m's footprint from its state's position and the camera.
void SetFootprint(const Camera& cam, StateMsg* m);

// The ground station's status, sent to the clock when it changes.
struct StationMsg {
  bool ready = false;              // its readers have matched the clock's writers
  std::vector<RosterEntry> heard;  // the joins it has heard: id and writer (the start-up rule)
  int held_batch = -1;             // it holds every tile batch up to this revision
  int recorded_step = -1;          // the last step it has written
};

}  // namespace wildfire
