// Loads the fire's per-cell inputs named by the scenario (the rate-of-spread raster).
#pragma once

#include <vector>

#include "config/scenario.h"
#include "io/npy.h"

namespace wildfire {

// R per cell (row = y) from fire.ros_raster, or empty when none is named (uniform R).
// Throws ConfigError naming the key, the file and what is wrong.
std::vector<double> LoadRosGrid(const Scenario& s);
// The same from an array already read: its shape must be the field's (ny, nx), every R finite
// and >= 0.
std::vector<double> RosGridFromArray(NpyArray a, const Scenario& s);

}  // namespace wildfire
