// Douglas-Peucker, the project's one polyline simplification: the figures' device-space thinning
// (render.cpp) and the path planner's joint polylines (apps/analyses/path).
#include <cmath>

#include "apps/edges/plot/plot.hpp"

namespace cuspidal {
namespace plot {

std::vector<size_t> douglas_peucker(const Polyline& p, double tol) {
  const size_t n = p.size();
  std::vector<size_t> out;
  if (n <= 2) {
    for (size_t i = 0; i < n; ++i) out.push_back(i);
    return out;
  }
  std::vector<char> keep(n, 0);
  keep[0] = keep[n - 1] = 1;
  std::vector<std::pair<size_t, size_t>> stack = {{0, n - 1}};
  while (!stack.empty()) {
    auto [a, b] = stack.back();
    stack.pop_back();
    if (b <= a + 1) continue;
    const double ax = p[a].first, ay = p[a].second, bx = p[b].first, by = p[b].second;
    const double dx = bx - ax, dy = by - ay, len = std::hypot(dx, dy);
    // the farthest point from the chord (the first of equals), or from a when the chord is a point
    double worst = -1;
    size_t wi = a;
    for (size_t i = a + 1; i < b; ++i) {
      const double d = len > 0 ? std::fabs((p[i].first - ax) * dy - (p[i].second - ay) * dx) / len
                               : std::hypot(p[i].first - ax, p[i].second - ay);
      if (d > worst) {
        worst = d;
        wi = i;
      }
    }
    if (worst > tol) {
      keep[wi] = 1;
      stack.push_back({a, wi});
      stack.push_back({wi, b});
    }
  }
  for (size_t i = 0; i < n; ++i)
    if (keep[i]) out.push_back(i);
  return out;
}

}  // namespace plot
}  // namespace cuspidal
