// Seeded random numbers. Every draw in the project comes from one of these,
// seeded from the scenario seed and a stable stream offset. The integer
// generator and the hash are exact everywhere; the normals use libm's log, cos
// and sin, so a run is bit-for-bit reproducible with the same libm (the same
// machine and distribution), and may differ in the last bits elsewhere.
// std:: distributions are implementation-defined and are not used.
#pragma once

#include <cmath>
#include <cstdint>

namespace wildfire {

// SplitMix64 finaliser: a bijective 64-bit mixer.
inline uint64_t Mix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// Counter-based hash of up to four words: the same inputs always give the same
// value, in every process. Used by the link model's loss decision.
inline uint64_t HashWords(uint64_t a, uint64_t b, uint64_t c = 0, uint64_t d = 0) {
  uint64_t h = Mix64(a ^ 0x243F6A8885A308D3ULL);
  h = Mix64(h ^ b);
  h = Mix64(h ^ c);
  return Mix64(h ^ d);
}

// Uniform double in [0, 1) from the top 53 bits of a 64-bit word.
inline double ToUnit(uint64_t x) { return static_cast<double>(x >> 11) * 0x1.0p-53; }

// Stable stream offsets: one per consumer of randomness.
enum class Stream : uint64_t {
  kFire = 1,
  kTeamStart = 2,
  kLink = 3,
  kIgnition = 4,
  kChannel = 5,
  kBeacon = 6
};

// xoshiro256** generator with Box-Muller normals.
class Rng {
 public:
  Rng(uint64_t seed, Stream stream) {
    uint64_t s = HashWords(seed, static_cast<uint64_t>(stream));
    for (auto& w : s_) {
      s = Mix64(s);
      w = s;
    }
  }
  uint64_t Next() {
    const uint64_t result = Rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }
  double Uniform() { return ToUnit(Next()); }
  // Two independent standard normals (Box-Muller); both are used by callers.
  void Normal2(double* n0, double* n1) {
    double u1 = Uniform();
    const double u2 = Uniform();
    if (u1 < 1e-300) u1 = 1e-300;
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * M_PI * u2;
    *n0 = r * std::cos(a);
    *n1 = r * std::sin(a);
  }

 private:
  static uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
};

}  // namespace wildfire
