// What a harness does when one of its invariants fails: it says which, after the harness's
// name, and aborts, so that libFuzzer (or standalone_main.cc) keeps the input as a crash.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

namespace wildfire::fuzz {

[[noreturn]] inline void Broken(const char* harness, const std::string& what) {
  std::fprintf(stderr, "%s: %s\n", harness, what.c_str());
  std::abort();
}

}  // namespace wildfire::fuzz
