// The .npy reader and the rate-of-spread raster (fire.ros_raster) from a file's
// bytes: any header, shape, dtype and length.
//
// What must hold:
//   - ParseNpy2D returns an array or throws std::runtime_error naming the file; it never
//     allocates for data the bytes do not hold (a header's shape is a claim, not a size);
//   - an array it returns holds rows x cols values;
//   - as a raster for a small field, it is refused with a ConfigError naming
//     fire.ros_raster, or every R is finite, >= 0 and the grid's size;
//   - what WriteNpyFloat32 writes (the run directory's fire/*.npy), the reader reads back.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "config/load_scenario.h"
#include "invariant.h"
#include "io/fire_inputs.h"
#include "io/npy.h"

namespace {

[[noreturn]] void Bug(const std::string& what) { wildfire::fuzz::Broken("npy_fuzz", what); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildfire;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  NpyArray a;
  try {
    a = ParseNpy2D(bytes, "fuzz.npy");
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).rfind("fuzz.npy: ", 0) != 0) Bug("a message without the file");
    return 0;
  }
  if (a.rows < 0 || a.cols < 0 || a.data.size() != static_cast<size_t>(a.rows) * a.cols)
    Bug("an array whose data is not its shape");
  // The writer's output reads back as the same float32 values, bit for bit.
  if (a.data.size() <= 4096 && a.rows > 0 && a.cols > 0) {
    std::vector<float> f(a.data.begin(), a.data.end());
    static const std::string path = "/dev/shm/npy_fuzz." + std::to_string(getpid()) + ".npy";
    WriteNpyFloat32(path, f.data(), a.rows, a.cols);
    const NpyArray back = ReadNpy2D(path);
    std::remove(path.c_str());
    if (back.rows != a.rows || back.cols != a.cols) Bug("the written shape reads back otherwise");
    for (size_t i = 0; i < f.size(); ++i) {
      const float b = static_cast<float>(back.data[i]);
      if (std::memcmp(&b, &f[i], sizeof b) != 0 && !(std::isnan(b) && std::isnan(f[i])))
        Bug("a written value reads back otherwise");
    }
  }
  static const Scenario small = [] {
    Scenario s = DefaultScenario();
    s.field.size_x_m = 8;
    s.field.size_y_m = 4;
    s.fire.ros_raster = "fuzz.npy";
    return s;
  }();
  try {
    const std::vector<double> r = RosGridFromArray(a, small);
    if (r.size() != 32) Bug("a raster of the wrong size");
    for (double v : r)
      if (!std::isfinite(v) || v < 0) Bug("a raster with a bad R");
  } catch (const ConfigError& e) {
    if (std::string(e.what()).rfind("fire.ros_raster = fuzz.npy: ", 0) != 0)
      Bug("a raster refused without its key");
  }
  return 0;
}
