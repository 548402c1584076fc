// Certified non-singular path planning (target: a path in under 2 s). Times `plan_paths` for
// zein2006 at L1 = 14.98: mode 2 -> 3 at the 6-mode point (14.98, 17.106, 18.792) (one path:
// planning, certified tracking, the slice's cusps), and every mode from mode 1 there (two paths,
// three certified unreachable answers); and a --free-L1 path at (27, 30.857, 2.787), modes 1 -> 3.
//   build/bin/bench_path [repetitions]
#include <cstdlib>

#include "apps/edges/io/geometry_input.hpp"
#include "apps/analyses/path/path_planner.hpp"
#include "harness.hpp"

namespace {

cuspidal::PathRequest request(const char* L1, const char* L2, const char* L3, int from, int to) {
  cuspidal::PathRequest r;
  r.L1 = cuspidal::parse_exact_number(L1, "L1");
  r.L2 = cuspidal::parse_exact_number(L2, "L2");
  r.L3 = cuspidal::parse_exact_number(L3, "L3");
  r.L1_text = L1;
  r.from_mode = from;
  r.to_mode = to;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace cuspidal;
  const int reps = argc > 1 ? std::atoi(argv[1]) : 7;
  const Geometry g = resolve_geometry("zein2006");
  PathRequest req = request("14.98", "17.106", "18.792", 2, 3);
  size_t certified = 0;
  const auto one = cuspidal_bench::measure("path zein2006 L=(14.98,17.106,18.792), mode 2 -> 3", reps, [&] {
    certified = plan_paths(g, req).paths.size();
  });
  std::printf("certified paths %zu\n", certified);
  req.from_mode = 1;
  req.to_mode.reset();
  size_t unreachable = 0;
  cuspidal_bench::measure("path zein2006 L=(14.98,17.106,18.792), every mode from mode 1", reps, [&] {
    const PathResult r = plan_paths(g, req);
    certified = r.paths.size();
    unreachable = r.unreachable.size();
  });
  std::printf("certified paths %zu, unreachable %zu\n", certified, unreachable);
  // --free-L1: zein2006 (27, 30.857, 2.787), modes 1 -> 3 (same sign, not joined in the slice
  // L1 = 27): out to L1' = 26.46, around cusps of that slice, back (docs/paths.md).
  PathRequest fr = request("27", "30.857", "2.787", 1, 3);
  fr.free_L1 = true;
  bool changes = false;
  const auto free = cuspidal_bench::measure("path zein2006 L=(27,30.857,2.787), mode 1 -> 3, --free-L1", reps, [&] {
    const PathResult r = plan_paths(g, fr);
    certified = r.paths.size();
    changes = certified && r.paths[0].changes_L1;
  });
  std::printf("certified paths %zu, changes L1: %s\n", certified, changes ? "yes" : "no");
  std::printf("median per path %.1f ms (target < 2000 ms): %s\n", one.median_ms, one.median_ms < 2000 ? "met" : "NOT met");
  std::printf("median --free-L1 path %.1f ms\n", free.median_ms);
  return 0;
}
