// Issue 5's target: `cuspidal batch` throughput in slices per second for paper-like geometries
// (cuspidal generate: zein2006-sized random designs, one slice each) with 1 and 2 worker
// processes, and the speed-up from 1 to 2. Target: >= 20 slices/s on 2 cores.
// Usage: bench_batch [slices=60] [runs=3] [seed=2006]
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "apps/analyses/batch/batch.hpp"
#include "harness.hpp"

namespace {

double cpu_s(int who) {
  struct rusage u;
  getrusage(who, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + double(u.ru_utime.tv_usec + u.ru_stime.tv_usec) / 1e6;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace cuspidal;
  const long slices = argc > 1 ? std::atol(argv[1]) : 60;
  const int runs = argc > 2 ? std::atoi(argv[2]) : 3;
  const unsigned long seed = argc > 3 ? std::strtoul(argv[3], nullptr, 10) : 2006;
  char tmpl[] = "/tmp/cuspidal_bench_batch_XXXXXX";
  const char* dir = mkdtemp(tmpl);
  if (!dir) return 1;
  const std::string in = std::string(dir) + "/in.jsonl", out = std::string(dir) + "/out.jsonl";
  {
    std::ofstream f(in);
    for (const auto& g : batch::generate_geometries(slices, seed)) f << batch::generated_json_line(g) << "\n";
  }
  std::printf("%ld paper-like slices (generate --seed %lu), %d CPUs available\n", slices, seed, batch::available_cpus());
  double rate[3] = {0, 0, 0};
  for (int threads : {1, 2}) {
    batch::Options opt;
    opt.input = in;
    opt.output = out;
    opt.threads = threads;
      long computed = 0;
    const double cpu0 = cpu_s(RUSAGE_CHILDREN), self0 = cpu_s(RUSAGE_SELF);
    int n = 0;
    const auto s = cuspidal_bench::measure(
        "batch " + std::to_string(slices) + " slices, --threads " + std::to_string(threads), runs,
        [&] {
          computed = batch::run(opt).computed;
          ++n;
        },
        0);
    const double cpu = (cpu_s(RUSAGE_CHILDREN) - cpu0) / n, self = (cpu_s(RUSAGE_SELF) - self0) / n;
    rate[threads] = double(computed) / (s.median_ms / 1000);
    const double per_slice_ms = 1000 * (cpu + self) / double(computed);
    std::printf("  --threads %d: %.2f slices/s (median wall); CPU per slice: workers %.1f ms, parent %.2f ms"
                " -> %.1f slices/s per free core\n",
                threads, rate[threads], 1000 * cpu / double(computed), 1000 * self / double(computed),
                1000 / per_slice_ms);
  }
  // Baseline: the same slices computed in this process, one after the other (no fork, no pipe).
  const auto geoms = batch::generate_geometries(slices, seed);
  const auto base = cuspidal_bench::measure(
      "in-process compute_cusps, " + std::to_string(slices) + " slices", 1,
      [&] {
        for (const auto& g : geoms) {
          GeometryInput gi;
          gi.text = g.text;
          compute_cusps(Geometry::from_strings(gi), parse_exact_number(g.L1, "L1"), g.L1, CuspOptions{});
        }
      },
      0);
  std::printf("  in-process: %.1f ms per slice; batch --threads 1 overhead %+.1f%%\n", base.median_ms / double(slices),
              100 * (double(slices) / rate[1] / (base.median_ms / 1000) - 1) / 1);
  std::printf("speed-up 1 -> 2 threads: %.2fx; target >= 20 slices/s on 2 cores: %s\n", rate[2] / rate[1],
              rate[2] >= 20 ? "met" : "NOT met");
  std::remove(in.c_str());
  std::remove(out.c_str());
  rmdir(dir);
  return 0;
}
