// Issue 9 targets: the critical-values classification
//  - zein2006 over L1 in [0.05, 40], certified end to end: < 60 s on 2 cores (aim 10 s);
//  - `design` (the whole half-line) on 20 seeded random designs with 3-4 significant digits
//    (the generator of `cuspidal generate`, seed 9): median < 60 s, each < 5 min, peak memory < 2 GB.
// Prints each run's step timings, then the medians.
//
//   build/bin/bench_design [designs=20] [threads=2] [repetitions of zein2006=3]
#include <cstdio>
#include <algorithm>
#include <cstdlib>
#include <vector>

#include "apps/analyses/batch/batch.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "apps/analyses/sweep/classification.hpp"
#include "harness.hpp"

using namespace cuspidal;

namespace {

Classification run(const Geometry& g, const mpq_class& from, const std::optional<mpq_class>& to, int threads) {
  ClassificationOptions opt;
  opt.from = from;
  opt.to = to;
  opt.threads = threads;
  return classify_over_L1(g, opt, engine_counter(g, CuspOptions{}));
}

void print(const char* name, const Classification& c) {
  std::printf("%-34s certified %d  critical values %3zu  transitions %2zu  max %2d  | family %6.0f  polys %6.0f  "
              "roots %6.0f  counts %6.0f  total %7.0f ms\n",
              name, int(c.certified), c.critical.size(), c.transitions.size(), c.max_count(), c.timings_ms.family,
              c.timings_ms.polynomials, c.timings_ms.roots, c.timings_ms.counts, c.timings_ms.total);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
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
