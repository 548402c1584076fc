// Issue 27's family map: zein2006 with a3y over [5, 15], 101 rows (a3y = 5, 5.1, ..., 15), each
// the exact classification over L1 of `cuspidal design`, 2 threads (rows side by side), rows
// appended to a JSON Lines output as in `cuspidal family --output`. Target: <= 10 minutes on 2
// cores. A smaller N is a quick run over the same range (N = 11: a3y = 5, 6, ..., 15, every tenth
// row of the full map); the full map's time is then extrapolated as (time / N) x 101.
//
//   build/bin/bench_family [rows=101] [threads=2] [a3y_from=5] [a3y_to=15]
//
// Prints every row (value, certified, max count, intervals), then the wall time, the time per
// row, the extrapolation to 101 rows, the rows certified, the family's maximum count, peak RSS.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "apps/analyses/family/family.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "harness.hpp"

using namespace cuspidal;

namespace {

// CPU seconds of this process and its reaped children (the root isolations' child processes).
double cpu_seconds() {
  double total = 0;
  for (const int who : {RUSAGE_SELF, RUSAGE_CHILDREN}) {
    struct rusage u;
    getrusage(who, &u);
    total += double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  }
  return total;
}

}  // namespace

int main(int argc, char** argv) {
  const long rows = argc > 1 ? std::atol(argv[1]) : 101;
  const int threads = argc > 2 ? std::atoi(argv[2]) : 2;
  const std::string from = argc > 3 ? argv[3] : "5", to = argc > 4 ? argv[4] : "15";
  if (rows < 1 || threads < 1) {
    std::fprintf(stderr, "usage: bench_family [rows>=1] [threads>=1] [a3y_from] [a3y_to]\n");
    return 2;
  }
  family::Request req;
  req.base_spec = "zein2006";
  req.base = resolve_geometry(req.base_spec);
  req.vary = family::parse_vary("a3y=" + from + ".." + to + ":" + std::to_string(rows), "rows");
  req.threads = threads;
  req.output = "/tmp/cuspidal_bench_family_" + std::to_string(::getpid()) + ".jsonl";
  family::Result res;
  const std::string name = "family zein2006 a3y=" + from + ".." + to + ":" + std::to_string(rows) + ", threads " +
                           std::to_string(threads);
  const double cpu0 = cpu_seconds();
  const cuspidal_bench::Summary s = cuspidal_bench::measure(name, 1, [&] { res = family::run(req); }, 0);
  const double cpu = cpu_seconds() - cpu0;
  std::remove(req.output.c_str());
  long certified = 0;
  int max_count = -1;
  for (const auto& r : res.rows) {
    std::printf("  a3y = %-6s certified %d  max count %2d  intervals %3zu\n", r.value_text.c_str(), int(r.certified),
                r.max_count, r.intervals.size());
    certified += r.certified;
    max_count = std::max(max_count, r.max_count);
  }
  // The wall time per row on `threads` threads is what a map costs (rows run side by side); on a
  // shared machine the CPU time per row, divided by the threads, is what it costs on free cores.
  const double rows_run = double(std::max<long>(1, res.computed));
  const double per_row = s.median_ms / 1000 / rows_run, cpu_per_row = cpu / rows_run;
  std::printf("family map: %ld rows (%ld certified, %ld missing), max count %d, wall %.1f s (%.2f s per row on %d "
              "threads), CPU %.1f s (%.2f s per row); 101 rows: %.0f s at this wall rate, %.0f s on %d free cores "
              "(target <= 600 s); peak RSS %.1f MB\n",
              long(res.rows.size()), certified, res.missing, max_count, s.median_ms / 1000, per_row, threads, cpu,
              cpu_per_row, per_row * 101, cpu_per_row * 101 / threads, threads, s.peak_rss_kb / 1024.0);
  return res.missing == 0 ? 0 : 1;
}
