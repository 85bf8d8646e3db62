// The CPU's vector instructions, checked once at run time: the vector sums
// (coverage, team metrics) run their AVX loops only where the CPU has AVX, and
// their scalar loops elsewhere, with the same bits either way.
#pragma once

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
// This build can hold AVX loops (compiled with target("avx"), chosen at run time).
#define WILDFIRE_X86_AVX 1
#endif

namespace wildfire {

// Whether this CPU runs AVX instructions (always false off x86).
inline bool CpuHasAvx() {
#ifdef WILDFIRE_X86_AVX
  static const bool avx = __builtin_cpu_supports("avx");
  return avx;
#else
  return false;
#endif
}

}  // namespace wildfire
