// Issue 27 target: an exact column of a family map (docs/families.md, "Columns"): zein2006 with
// a3y over [5, 15] at L1 = 14.98, every value of a3y decided, in <= 30 s on 2 cores. Prints each
// run's step timings (Q(t1, a3y) built and proved, the critical polynomials, the critical values,
// the engine's counts), the median wall time and the process's CPU time.
//
//   build/bin/bench_column [threads=2] [repetitions=3] [geometry=zein2006] [vary=a3y=5..15] [L1=14.98]
#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "apps/analyses/family/column.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "harness.hpp"

using namespace cuspidal;

namespace {

double cpu_seconds() {
  struct rusage u;
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : 2;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 3;
  const std::string spec = argc > 3 ? argv[3] : "zein2006";
  const std::string vary = argc > 4 ? argv[4] : "a3y=5..15";
  const std::string L1 = argc > 5 ? argv[5] : "14.98";
  family::ColumnRequest req(resolve_geometry(spec));
  const family::Vary v = family::parse_vary(vary + ":2", "vary");
  req.parameter = v.parameter;
  req.from = v.from;
  req.to = v.to;
  req.L1 = parse_exact_number(L1, "L1");
  req.threads = threads;
  double cpu = 0;
  const auto s = cuspidal_bench::measure(
      "column " + spec + " " + vary + " at L1 = " + L1 + ", " + std::to_string(threads) + " threads", reps,
      [&] {
        const double c0 = cpu_seconds();
        const family::Column col = family::classify_column(req);
        cpu = cpu_seconds() - c0;
        const auto& t = col.c.timings_ms;
        std::printf("  certified %d  intervals %zu  critical values %zu  max %d  engine calls %ld | Q %7.0f  polys %7.0f  "
                    "roots %7.0f  counts %7.0f  total %7.0f ms  CPU %.1f s\n",
                    int(col.certified), col.intervals.size(), col.critical.size(), col.max_count(), col.c.engine_calls,
                    t.family, t.polynomials, t.roots, t.counts, t.total, cpu);
        if (!col.certified) std::printf("  not certified: %s\n", col.failure.c_str());
        std::fflush(stdout);
      },
      0);
  std::printf("target: <= 30 s on 2 cores: %s (median %.1f s)\n", s.median_ms <= 30000 ? "met" : "NOT met",
              s.median_ms / 1000);
  return 0;
}
