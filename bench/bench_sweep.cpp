// Issue 4 target: a 1000-slice sweep of zein2006 over L1 in [0.05, 40] on 2 cores in under 60 s
// (certified counts on every slice and every transition located to 1e-10 relative; interval
// proofs off, they have their own figure below). Also reports the speed-up from 1 to 2 threads.
//
//   build/bin/bench_sweep [slices=1000] [threads: "1,2" | "2" | ...]
#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <algorithm>
#include <string>
#include <vector>

#include "apps/edges/io/geometry_input.hpp"
#include "apps/analyses/sweep/sweep.hpp"
#include "apps/analyses/sweep/sweep_output.hpp"
#include "harness.hpp"

using namespace cuspidal;

namespace {
double cpu_seconds() {
  struct rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_utime.tv_usec * 1e-6 + u.ru_stime.tv_sec + u.ru_stime.tv_usec * 1e-6;
}
double load_average() {
  double l[1] = {0};
  return getloadavg(l, 1) == 1 ? l[0] : -1;
}
}  // namespace

int main(int argc, char** argv) {
  const int slices = argc > 1 ? std::atoi(argv[1]) : 1000;
  std::vector<int> threads;
  {
    std::stringstream ss(argc > 2 ? argv[2] : "2,1");
    std::string item;
    while (std::getline(ss, item, ',')) threads.push_back(std::atoi(item.c_str()));
  }
  const Geometry g = resolve_geometry("zein2006");
  SweepRequest req;
  req.L1 = sweep_grid(mpq_class(5, 100), mpq_class(40), slices);
  std::vector<double> wall;
  std::string reference;
  for (int t : threads) {
    SweepOptions o;
    o.threads = t;
    o.certify_intervals = false;
    SweepResult r;
    const double cpu0 = cpu_seconds(), load0 = load_average();
    const auto s = cuspidal_bench::measure(
        "sweep zein2006 [0.05, 40], " + std::to_string(slices) + " slices, " + std::to_string(t) + " thread(s)", 1,
        [&] { r = sweep(req, engine_counter(g, CuspOptions{}), box_prover(g), o); }, 0);
    wall.push_back(s.median_ms);
    const double cpu = cpu_seconds() - cpu0;
    std::printf("  CPU %.1f s (%.1f ms per engine call), load average %.2f -> %.2f on this machine\n", cpu,
                1000 * cpu / std::max(1L, r.engine_calls), load0, load_average());
    int certified = 0;
    for (const auto& x : r.slices) certified += x.point.certified;
    std::printf("  %d/%zu slices certified, %zu transitions, %ld engine calls (slices %.1f s, transitions %.1f s)\n",
                certified, r.slices.size(), r.transitions.size(), r.engine_calls, r.timings_ms.slices / 1000,
                r.timings_ms.transitions / 1000);
    for (const auto& x : r.transitions)
      std::printf("    %d -> %d in [%s, %s]\n", x.count_below, x.count_above, sweep_number(x.lo).c_str(),
                  sweep_number(x.hi).c_str());
    SweepOutputInfo info;
    info.geometry = &g;
    std::string js;
    write_sweep_json(&js, r, info, false);
    if (reference.empty())
      reference = js;
    else
      std::printf("  output identical to the first run: %s\n", js == reference ? "yes" : "NO");
    std::fflush(stdout);
  }
  if (wall.size() >= 2)
    std::printf("speed-up %d -> %d threads: %.2fx\n", threads[1], threads[0], wall[1] / wall[0]);

  // Interval proofs: one short stretch of constant count proved by the box solver.
  SweepOptions o;
  o.threads = 1;
  SweepRequest stretch;
  stretch.L1 = {mpq_class(10), mpq_class(10002, 1000)};
  SweepResult r;
  cuspidal_bench::measure("interval proof [10, 10.002] (box solver, 1 thread)", 3,
                          [&] { r = sweep(stretch, engine_counter(g, CuspOptions{}), box_prover(g), o); }, 0);
  std::printf("  certified: %s, %ld prover calls\n", r.intervals.at(0).certified ? "yes" : "no", r.prover_calls);
  return 0;
}
