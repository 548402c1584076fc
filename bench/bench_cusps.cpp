// Issue 2's target: the full certified zein2006 slice L1 = 14.98 in under 100 ms wall,
// peak memory under 200 MB, with the time of each step (medians over the runs).
#include <cstdlib>

#include "apps/io/geometry_input.hpp"
#include "apps/engine/cusp_engine.hpp"
#include "harness.hpp"

int main(int argc, char** argv) {
  using namespace cuspidal;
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
