// Issue 2's target: the full certified zein2006 slice L1 = 14.98 in under 100 ms wall,
// peak memory under 200 MB, with the time of each step (medians over the runs).
// `bench_cusps random N SEED THREADS` (issue 11): N seeded random designs (those of
// `generate --seed SEED`: 2-decimal lengths, a random L1), each slice timed once after a warm-up
// run of the first; the median over the designs and how many were certified.
#include <cstdlib>
#include <cstring>

#include "algebra/exact_number.hpp"
#include "apps/analyses/batch/batch.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "apps/analyses/engine/cusp_engine.hpp"
#include "harness.hpp"

namespace {

int random_designs(int n, unsigned long seed, int threads) {
  using namespace cuspidal;
  CuspOptions options;
  options.threads = threads;
  std::vector<double> ms;
  int certified = 0;
  const auto designs = batch::generate_geometries(n, seed);
  for (size_t k = 0; k < designs.size(); ++k) {
    GeometryInput in;
    in.text = designs[k].text;
    const Geometry g = Geometry::from_strings(in);
    const mpq_class L1 = parse_exact_number(designs[k].L1, "L1");
    if (k == 0) compute_cusps(g, L1, designs[k].L1, options);  // warm-up
    const auto t0 = std::chrono::steady_clock::now();
    const CuspReport r = compute_cusps(g, L1, designs[k].L1, options);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    certified += r.certified;
  }
  std::vector<double> sorted = ms;
  std::sort(sorted.begin(), sorted.end());
  std::printf("cusps on %d random designs (seed %lu) threads=%d: median %.2f ms  min %.2f  max %.2f  "
              "certified %d/%d  peak RSS %.1f MB\n",
              n, seed, threads, cuspidal_bench::median(ms), sorted.front(), sorted.back(), certified, n,
              cuspidal_bench::peak_rss_kb() / 1024.0);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace cuspidal;
  if (argc > 1 && std::strcmp(argv[1], "random") == 0)
    return random_designs(argc > 2 ? std::atoi(argv[2]) : 50, argc > 3 ? std::strtoul(argv[3], nullptr, 10) : 11,
                          argc > 4 ? std::atoi(argv[4]) : 1);
  const int runs = argc > 1 ? std::atoi(argv[1]) : 21;
  const std::string spec = argc > 2 ? argv[2] : "zein2006";
  const std::string L1_text = argc > 3 ? argv[3] : "14.98";
  CuspOptions options;
  options.threads = argc > 4 ? std::atoi(argv[4]) : 2;
  const Geometry g = resolve_geometry(spec);
  const mpq_class L1 = parse_exact_number(L1_text, "L1");
  std::vector<double> build, res, fac, iso, back, total;
  int count = -1;
  bool certified = false;
  cuspidal_bench::measure("cusps " + spec + " L1=" + L1_text + " threads=" + std::to_string(options.threads), runs, [&] {
    CuspReport r = compute_cusps(g, L1, L1_text, options);
    build.push_back(r.timings_ms.build);
    res.push_back(r.timings_ms.resultant);
    fac.push_back(r.timings_ms.factor);
    iso.push_back(r.timings_ms.isolate);
    back.push_back(r.timings_ms.backsubstitute);
    total.push_back(r.timings_ms.total);
    count = r.count();
    certified = r.certified;
  });
  using cuspidal_bench::median;
  std::printf("steps (median ms): build %.2f  resultant %.2f  factor %.2f  isolate %.2f  backsubstitute %.2f  total %.2f\n",
              median(build), median(res), median(fac), median(iso), median(back), median(total));
  std::printf("count %d certified %s\n", count, certified ? "true" : "false");
  return 0;
}
