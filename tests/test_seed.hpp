// One place for the seeds of randomized tests: CUSPIDAL_SEED overrides the default, and the
// seed in use is printed with every failure (Catch2 INFO), so a failing case can be rerun.
#pragma once
#include <cstdlib>
#include <random>
#include <string>

namespace cuspidal_test {

inline unsigned long seed(unsigned long fallback) {
  const char* env = std::getenv("CUSPIDAL_SEED");
  return env ? std::strtoul(env, nullptr, 10) : fallback;
}

}  // namespace cuspidal_test
