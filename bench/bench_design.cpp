// Issue 9 targets: the critical-values classification
//  - zein2006 over L1 in [0.05, 40], certified end to end: < 60 s on 2 cores (aim 10 s);
//  - `design` (the whole half-line) on 20 seeded random designs with 3-4 significant digits
//    (the generator of `cuspidal generate`, seed 9): median < 60 s, each < 5 min, peak memory < 2 GB.
// Prints each run's step timings, then the medians.
//
//   build/bin/bench_design [designs=20] [threads=2] [repetitions of zein2006=3]
//
// Joint limits (issue 26: `design --limits` costs at most 1.5x `design`): zein2006 over (0, inf)
// without limits and with a box, alternately, medians of the repetitions and their ratio.
//
//   build/bin/bench_design limits [threads=2] [repetitions=3] [box=L2=10..30,L3=10..30]
#include <chrono>
#include <cstdio>
#include <algorithm>
#include <string>
#include <cstdlib>
#include <vector>

#include "apps/analyses/batch/batch.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "apps/analyses/sweep/classification.hpp"
#include "apps/edges/io/limits_input.hpp"
#include "harness.hpp"

using namespace cuspidal;

namespace {

Classification run(const Geometry& g, const mpq_class& from, const std::optional<mpq_class>& to, int threads,
                   const JointLimits& limits = {}) {
  ClassificationOptions opt;
  opt.from = from;
  opt.to = to;
  opt.threads = threads;
  opt.limits = limits;
  return classify_over_L1(g, opt, counter_for(g, CuspOptions{}, limits));
}

void print(const char* name, const Classification& c) {
  std::printf("%-34s certified %d  critical values %3zu  transitions %2zu  max %2d  | family %6.0f  polys %6.0f  "
              "roots %6.0f  counts %6.0f  total %7.0f ms\n",
              name, int(c.certified), c.critical.size(), c.transitions.size(), c.max_count(), c.timings_ms.family,
              c.timings_ms.polynomials, c.timings_ms.roots, c.timings_ms.counts, c.timings_ms.total);
  std::fflush(stdout);
}

}  // namespace

// zein2006 over (0, inf) without and with the box, alternately (the machine's load falls on both).
int bench_limits(int threads, int reps, const std::string& box) {
  const Geometry zein = resolve_geometry("zein2006");
  const JointLimits limits = parse_limits(box);
  std::vector<double> free_ms, box_ms;
  for (int k = 0; k <= reps; ++k) {  // the first pair warms up
    const auto t0 = std::chrono::steady_clock::now();
    const Classification a = run(zein, 0, std::nullopt, threads);
    const auto t1 = std::chrono::steady_clock::now();
    const Classification b = run(zein, 0, std::nullopt, threads, limits);
    const auto t2 = std::chrono::steady_clock::now();
    print("  zein2006", a);
    print(("  zein2006 --limits " + box).c_str(), b);
    if (k == 0) continue;
    free_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    box_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    if (k == reps) {
      std::printf("  critical values %zu -> %zu, gaps %zu -> %zu, engine calls %ld -> %ld\n", a.critical.size(),
                  b.critical.size(), a.gaps.size(), b.gaps.size(), a.engine_calls, b.engine_calls);
      for (size_t i = 0; i < b.polynomials.size(); ++i)
        if (b.polynomials[i].part_degree >= 0)
          std::printf("  %-14s degree %ld over K, norm %ld, the part isolated %ld, roots in range %d\n",
                      b.polynomials[i].kind.c_str(), b.polynomials[i].degree, b.polynomials[i].norm_degree,
                      b.polynomials[i].part_degree, b.polynomials[i].roots_in_range);
    }
  }
  const double f = cuspidal_bench::median(free_ms), l = cuspidal_bench::median(box_ms);
  std::printf("design zein2006, threads %d, medians of %d: %.0f ms; with --limits %s: %.0f ms; ratio %.2f "
              "(target <= 1.5); peak RSS %.1f MB\n",
              threads, reps, f, box.c_str(), l, l / f, cuspidal_bench::peak_rss_kb() / 1024.0);
  return 0;
}

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "limits")
    return bench_limits(argc > 2 ? std::atoi(argv[2]) : 2, argc > 3 ? std::atoi(argv[3]) : 3,
                        argc > 4 ? argv[4] : "L2=10..30,L3=10..30");
  const int designs = argc > 1 ? std::atoi(argv[1]) : 20;
  const int threads = argc > 2 ? std::atoi(argv[2]) : 2;
  const int reps = argc > 3 ? std::atoi(argv[3]) : 3;
  const Geometry zein = resolve_geometry("zein2006");
  cuspidal_bench::measure("zein2006 over [0.05, 40], threads " + std::to_string(threads), reps, [&] {
    print("  zein2006 [0.05, 40]", run(zein, mpq_class(1, 20), mpq_class(40), threads));
  }, 0);
  std::vector<double> totals;
  int certified = 0;
  for (const auto& gg : batch::generate_geometries(designs, 9)) {
    std::string spec;
    for (const auto& t : gg.text) spec += (spec.empty() ? "" : ",") + t;
    const Geometry g = resolve_geometry(spec);
    const Classification c = run(g, 0, std::nullopt, threads);
    print(spec.c_str(), c);
    totals.push_back(c.timings_ms.total);
    certified += c.certified;
  }
  if (!totals.empty())
    std::printf("design on %zu random designs: median %.0f ms, max %.0f ms, %d certified, peak RSS %.1f MB\n",
                totals.size(), cuspidal_bench::median(totals), *std::max_element(totals.begin(), totals.end()),
                certified, cuspidal_bench::peak_rss_kb() / 1024.0);
}
