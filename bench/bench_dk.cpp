// Direct kinematics per joint point (target: under 5 ms, median). Times the certified
// `direct_kinematics` at the zein2006 reference point and on a fixed-seed set of random joint
// points of zein2006, zein2006b and one rational-q design, 15 digits, plus 50 digits once.
//   build/bin/bench_dk [repetitions]
#include <cstdlib>
#include <random>

#include "apps/edges/io/geometry_input.hpp"
#include "harness.hpp"
#include "roots/direct_kinematics.hpp"

int main(int argc, char** argv) {
  using namespace cuspidal;
  const int reps = argc > 1 ? std::atoi(argv[1]) : 201;
  const Geometry zein = resolve_geometry("zein2006"), flat = resolve_geometry("zein2006b");
  const Geometry rat = resolve_geometry("1.75,3,7,5,4,3");
  const mpq_class L1 = parse_exact_number("14.98", "L1"), L2 = parse_exact_number("15.38", "L2"), L3 = 12;
  int count = 0;
  cuspidal_bench::measure("dk zein2006 L=(14.98,15.38,12), 15 digits", reps,
                          [&] { count = direct_kinematics(zein, L1, L2, L3, 15).count; });
  std::printf("count %d\n", count);
  cuspidal_bench::measure("dk zein2006 L=(14.98,15.38,12), 50 digits", reps,
                          [&] { count = direct_kinematics(zein, L1, L2, L3, 50).count; });

  struct Pt { const Geometry* g; mpq_class L[3]; };
  std::vector<Pt> pts;
  std::mt19937_64 rng(12345);
  const Geometry* gs[3] = {&zein, &flat, &rat};
  for (int i = 0; i < 300; ++i) {
    const Geometry* g = gs[i % 3];
    const double s = std::max(g->a2().get_d(), g->d1().get_d());
    std::uniform_int_distribution<long> l1(long(30 * s), long(150 * s)), l(long(5 * s), long(200 * s));
    pts.push_back(Pt{g, {mpq_class(l1(rng), 100), mpq_class(l(rng), 100), mpq_class(l(rng), 100)}});
  }
  size_t next = 0;
  long total_modes = 0;
  const auto sum = cuspidal_bench::measure("dk random points (zein2006, zein2006b, rational q), per point",
                                           reps, [&] {
    const Pt& p = pts[next++ % pts.size()];
    total_modes += direct_kinematics(*p.g, p.L[0], p.L[1], p.L[2], 15).count;
  });
  std::printf("median per point %.3f ms (target < 5 ms): %s\n", sum.median_ms, sum.median_ms < 5 ? "met" : "NOT met");
  return 0;
}
