#include "io/npy.h"

#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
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

namespace {

// The header's dict as numpy writes it, {'descr': '<f4', 'fortran_order': False, 'shape': (4, 8),
// }, read by hand: libstdc++'s std::regex matches recursively, and a 60 KB header of spaces
// overflowed the stack (a crash on a raster file, found by tests/fuzz/npy_fuzz).
struct NpyHeader {
  std::string descr;
  int rows = 0, cols = 0;
};

template <class Bad>
NpyHeader ParseHeader(const std::string& h, const Bad& bad) {
  // The value after 'key': (spaces allowed around the colon), or npos.
  auto value = [&h](const char* key) {
    const size_t k = h.find(key);
    if (k == std::string::npos) return std::string::npos;
    size_t at = h.find_first_not_of(" \t", k + std::strlen(key));
    if (at == std::string::npos || h[at] != ':') return std::string::npos;
    return h.find_first_not_of(" \t", at + 1);
  };
  NpyHeader out;
  size_t at = value("'descr'");
  if (at != std::string::npos && h[at] == '\'') {
    const size_t end = h.find('\'', at + 1);
    if (end != std::string::npos) out.descr = h.substr(at + 1, end - at - 1);
  }
  if (out.descr != "<f4" && out.descr != "<f8" && out.descr != "|f4" && out.descr != "|f8" &&
      out.descr != "=f4" && out.descr != "=f8")
    throw bad(".npy dtype must be little-endian float32 or float64");
  at = value("'fortran_order'");
  if (at != std::string::npos && h.compare(at, 4, "True") == 0) throw bad(".npy must be C-ordered");
  at = value("'shape'");
  int dims[2] = {0, 0}, n = 0;
  bool ok = at != std::string::npos && h[at] == '(';
  for (++at; ok;) {
    at = h.find_first_not_of(" \t", at);
    if (at == std::string::npos) {
      ok = false;
    } else if (h[at] == ')') {
      break;
    } else if (std::isdigit(static_cast<unsigned char>(h[at])) && n < 2) {
      size_t end = at;
      while (end < h.size() && std::isdigit(static_cast<unsigned char>(h[end]))) ++end;
      ok = end - at <= 9;
      if (ok) dims[n++] = std::stoi(h.substr(at, end - at));
      at = h.find_first_not_of(" \t", end);
      if (at != std::string::npos && h[at] == ',') ++at;
    } else {
      ok = false;
    }
  }
  if (!ok || n != 2) throw bad(".npy must hold a 2-D array (each side at most 999999999)");
  out.rows = dims[0];
  out.cols = dims[1];
  return out;
}

}  // namespace

NpyArray ParseNpy2D(const std::string& bytes, const std::string& name) {
  auto bad = [&name](const std::string& why) { return std::runtime_error(name + ": " + why); };
  if (bytes.size() < 10 || std::memcmp(bytes.data(), "\x93NUMPY", 6) != 0)
    throw bad("not a .npy file");
  const unsigned char* b = reinterpret_cast<const unsigned char*>(bytes.data());
  const int version = b[6];
  if (version < 1 || version > 3)
    throw bad(".npy format version " + std::to_string(version) + " is not 1, 2 or 3");
  const size_t len_bytes = version == 1 ? 2 : 4;
  if (bytes.size() < 8 + len_bytes) throw bad("bad .npy header");
  uint32_t hlen = b[8] | (b[9] << 8);
  if (len_bytes == 4)
    hlen |= (static_cast<uint32_t>(b[10]) << 16) | (static_cast<uint32_t>(b[11]) << 24);
  const size_t data_at = 8 + len_bytes + static_cast<size_t>(hlen);
  if (hlen > 1 << 16 || data_at > bytes.size()) throw bad("bad .npy header");
  const NpyHeader h = ParseHeader(bytes.substr(8 + len_bytes, hlen), bad);
  const size_t item = h.descr.back() == '8' ? 8 : 4;
  NpyArray a;
  a.rows = h.rows;
  a.cols = h.cols;
  const size_t n = static_cast<size_t>(a.rows) * a.cols;
  // The data's length is known before anything is allocated: a header that claims more than
  // the file holds is refused, not trusted.
  if ((bytes.size() - data_at) / item < n)
    throw bad(".npy file is truncated (shape (" + std::to_string(a.rows) + ", " +
              std::to_string(a.cols) + ") needs " + std::to_string(n * item) + " bytes of data, " +
              std::to_string(bytes.size() - data_at) + " follow the header)");
  a.data.resize(n);
  const char* p = bytes.data() + data_at;
  for (size_t i = 0; i < n; ++i) {
    if (item == 8) {
      std::memcpy(&a.data[i], p + 8 * i, 8);
    } else {
      float f;
      std::memcpy(&f, p + 4 * i, 4);
      a.data[i] = f;
    }
  }
  return a;
}

NpyArray ReadNpy2D(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open .npy file");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error(path + ": cannot read .npy file");
  return ParseNpy2D(bytes, path);
}

}  // namespace wildfire
