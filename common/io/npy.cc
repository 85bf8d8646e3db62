#include "io/npy.h"

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <regex>
#include <stdexcept>

namespace wildfire {

void WriteNpyFloat32(const std::string& path, const float* data, int rows, int cols) {
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" +
                       std::to_string(rows) + ", " + std::to_string(cols) + "), }";
  const size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header += '\n';
  const std::string tmp = path + ".part";
  FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
  const uint16_t len = static_cast<uint16_t>(header.size());
  const unsigned char magic[8] = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0};
  bool ok = std::fwrite(magic, 1, 8, f) == 8;
  const unsigned char lenb[2] = {static_cast<unsigned char>(len & 0xff),
                                 static_cast<unsigned char>(len >> 8)};
  ok = ok && std::fwrite(lenb, 1, 2, f) == 2;
  ok = ok && std::fwrite(header.data(), 1, header.size(), f) == header.size();
  const size_t n = static_cast<size_t>(rows) * cols;
  ok = ok && std::fwrite(data, sizeof(float), n, f) == n;
  int err = ok ? 0 : errno;
  if (std::fclose(f) != 0 && ok) {
    ok = false;
    err = errno;
  }
  // Rename so a killed run never leaves a truncated snapshot under the final name.
  if (ok && std::rename(tmp.c_str(), path.c_str()) != 0) {
    ok = false;
    err = errno;
  }
  if (!ok) {
    std::remove(tmp.c_str());  // a partial snapshot must not fill what is left of the disk
    throw std::runtime_error(path + ": write failed: " + std::strerror(err ? err : EIO));
  }
}

NpyArray ReadNpy2D(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open .npy file");
  char magic[8];
  if (!in.read(magic, 8) || std::memcmp(magic, "\x93NUMPY", 6) != 0)
    throw std::runtime_error(path + ": not a .npy file");
  uint32_t hlen = 0;
  if (magic[6] == 1) {
    unsigned char b[2];
    in.read(reinterpret_cast<char*>(b), 2);
    hlen = b[0] | (b[1] << 8);
  } else {
    unsigned char b[4];
    in.read(reinterpret_cast<char*>(b), 4);
    hlen = b[0] | (b[1] << 8) | (b[2] << 16) | (static_cast<uint32_t>(b[3]) << 24);
  }
  if (!in || hlen > 1 << 16) throw std::runtime_error(path + ": bad .npy header");
  std::string header(hlen, '\0');
  in.read(header.data(), hlen);
  std::smatch m;
  if (!std::regex_search(header, m, std::regex("'descr':\\s*'([<|=]f[48])'")))
    throw std::runtime_error(path + ": .npy dtype must be little-endian float32 or float64");
  const bool f8 = m[1].str().back() == '8';
  if (std::regex_search(header, std::regex("'fortran_order':\\s*True")))
    throw std::runtime_error(path + ": .npy must be C-ordered");
  if (!std::regex_search(header, m, std::regex("'shape':\\s*\\((\\d+),\\s*(\\d+)\\s*,?\\s*\\)")))
    throw std::runtime_error(path + ": .npy must hold a 2-D array");
  NpyArray a;
  a.rows = std::stoi(m[1]);
  a.cols = std::stoi(m[2]);
  const size_t n = static_cast<size_t>(a.rows) * a.cols;
  a.data.resize(n);
  if (f8) {
    in.read(reinterpret_cast<char*>(a.data.data()), n * 8);
  } else {
    std::vector<float> tmp(n);
    in.read(reinterpret_cast<char*>(tmp.data()), n * 4);
    for (size_t i = 0; i < n; ++i) a.data[i] = tmp[i];
  }
  if (!in) throw std::runtime_error(path + ": .npy file is truncated");
  return a;
}

}  // namespace wildfire
