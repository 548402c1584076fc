// Milliseconds since a steady-clock instant: the timings_ms of every report (never part of an
// answer: a certified result does not depend on time).
#pragma once
#include <chrono>

namespace cuspidal {

using SteadyClock = std::chrono::steady_clock;

inline double ms_since(SteadyClock::time_point t) {
  return std::chrono::duration<double, std::milli>(SteadyClock::now() - t).count();
}

}  // namespace cuspidal
