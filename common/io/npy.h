// NumPy .npy files (format version 1.0): float32 writer and a float reader.
#pragma once

#include <string>
#include <vector>

namespace wildfire {

// Writes a C-order float32 array of shape (rows, cols). Throws std::runtime_error on I/O failure.
void WriteNpyFloat32(const std::string& path, const float* data, int rows, int cols);

struct NpyArray {
  std::vector<double> data;
  int rows = 0, cols = 0;
};
// Reads a 2-D little-endian float32 or float64 C-order array; throws with the path and reason.
NpyArray ReadNpy2D(const std::string& path);
// The same from the file's bytes (`name` in messages): format versions 1 to 3, and a shape
// whose data the bytes hold (nothing is allocated for a header that claims more).
NpyArray ParseNpy2D(const std::string& bytes, const std::string& name);

}  // namespace wildfire
