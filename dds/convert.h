// The one place that sees both the IDL types and the core types: conversion
// and validation of every sample that crosses DDS. A sample that fails
// validation is reported (the caller drops and counts it), never trusted.
#pragma once

#include <string>

#include "model/coverage.h"
#include "model/grid.h"
#include "protocol/messages.h"
#include "wildfire.h"

namespace wildfire {

msg::StateSample ToMsg(const StateMsg& m);
// Valid: uav_id in [0, team), every value finite, zeta in {0, 1}, a state's step >= 0.
bool FromMsg(const msg::StateSample& m, int team_size, StateMsg* out, std::string* why);

// A peer's state as the free-running radio carries it: id, step and position.
msg::PeerState ToPeerMsg(const StateMsg& m);
bool FromMsg(const msg::PeerState& m, int team_size, StateMsg* out, std::string* why);

msg::Tick ToMsg(const TickMsg& t);
// Valid: a frame no newer than the step, a positive finite decay scale, tile
// counts within the grid, a roster of distinct ascending ids in the team, and
// states of roster members at the tick's step.
bool FromMsg(const msg::Tick& m, int team_size, const GridSpec& grid, TickMsg* out,
             std::string* why);

msg::Radio ToMsg(const RadioMsg& r);
bool FromMsg(const msg::Radio& m, int team_size, const GridSpec& grid, RadioMsg* out,
             std::string* why);

msg::FireTile ToMsg(const TileMsg& t, const GridSpec& grid);
// Valid: a tile of this grid (id, origin, cell size, size, sample count), samples finite and >= 0.
bool FromMsg(const msg::FireTile& m, const GridSpec& grid, TileMsg* out, std::string* why);

msg::StationStatus ToMsg(const StationMsg& s);
bool FromMsg(const msg::StationStatus& m, int team_size, StationMsg* out, std::string* why);

}  // namespace wildfire
