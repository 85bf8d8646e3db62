#include "io/fire_inputs.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "config/load_scenario.h"
#include "io/npy.h"
#include "model/grid.h"

namespace wildfire {

std::vector<double> LoadRosGrid(const Scenario& s) {
  if (s.fire.ros_raster.empty()) return {};
  NpyArray a;
  try {
    a = ReadNpy2D(s.fire.ros_raster);
  } catch (const std::exception& e) {
    throw ConfigError("fire.ros_raster = " + s.fire.ros_raster + ": " + e.what());
  }
  return RosGridFromArray(std::move(a), s);
}

std::vector<double> RosGridFromArray(NpyArray a, const Scenario& s) {
  const std::string key = "fire.ros_raster = " + s.fire.ros_raster + ": ";
  const GridSpec g = GridSpec::FromConfig(s.field);
  if (a.rows != g.ny || a.cols != g.nx)
    throw ConfigError(key + "shape (" + std::to_string(a.rows) + ", " + std::to_string(a.cols) +
                      ") must be (ny, nx) = (" + std::to_string(g.ny) + ", " +
                      std::to_string(g.nx) + ")");
  for (double v : a.data)
    if (!std::isfinite(v) || v < 0) throw ConfigError(key + "every R must be finite and >= 0");
  return std::move(a.data);
}

}  // namespace wildfire
