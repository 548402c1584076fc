// The project's benchmark harness: runs a body N times after a warm-up, prints the median,
// minimum and maximum wall time and the peak resident memory of the process. Every speed or
// memory target of an issue is a bench_*.cpp here, with its command in the README.
#pragma once
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace cuspidal_bench {

struct Summary {
  double median_ms, min_ms, max_ms;
  long peak_rss_kb;
};

inline long peak_rss_kb() {
  struct rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

inline Summary measure(const std::string& name, int repetitions, const std::function<void()>& body,
                       int warmup = 1) {
  for (int i = 0; i < warmup; ++i) body();
  std::vector<double> t;
  for (int i = 0; i < repetitions; ++i) {
    const auto a = std::chrono::steady_clock::now();
    body();
    t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count());
  }
  std::sort(t.begin(), t.end());
  Summary s{t[t.size() / 2], t.front(), t.back(), peak_rss_kb()};
  std::printf("%-48s median %9.2f ms  min %9.2f  max %9.2f  (n=%d)  peak RSS %.1f MB\n", name.c_str(), s.median_ms,
              s.min_ms, s.max_ms, repetitions, s.peak_rss_kb / 1024.0);
  std::fflush(stdout);
  return s;
}

// Median of a series of per-run figures (for step timings reported by the engine itself).
inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

}  // namespace cuspidal_bench
