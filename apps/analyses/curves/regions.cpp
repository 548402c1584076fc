// Regions of the (L2, L3) plane cut out by the singular curves: the complement of the traced
// polylines (and of the lines L2 = 0, L3 = 0) is rasterised, each 4-connected component of free
// cells gets one sample point - the free cell farthest from every curve cell - and the number of
// assembly modes there is the certified count of the direct kinematics at that exact point.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>

#include "algebra/stop.hpp"
#include "apps/analyses/curves/singular_curves.hpp"
#include "roots/direct_kinematics.hpp"

namespace cuspidal {

namespace {

// A decimal with `digits` digits after the point, exact as typed.
std::string fixed_decimal(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

std::vector<RegionLabel> label_regions(const Geometry& g, const mpq_class& L1, const SingularCurves& c,
                                       const JointWindow& W, const RegionOptions& opt) {
  const int N = opt.grid;
  const double x0 = W.L2_lo, y0 = W.L3_lo, dx = (W.L2_hi - W.L2_lo) / N, dy = (W.L3_hi - W.L3_lo) / N;
  std::vector<char> mark(size_t(N) * N, 0);
  auto cell = [&](double x, double y, int* i, int* j) {
    *i = int(std::floor((x - x0) / dx));
    *j = int(std::floor((y - y0) / dy));
  };
  auto set = [&](int i, int j) {
    if (i >= 0 && j >= 0 && i < N && j < N) mark[size_t(j) * N + i] = 1;
  };
  // Supercover-like rasterisation: dense steps along each segment, and both cells of a
  // diagonal step, so that two 4-adjacent free cells are never separated by a curve.
  struct Point {
    double L2, L3;
  };
  std::vector<Point> wall_ends;  // the walls as two-vertex arcs
  for (const auto& w : opt.walls) wall_ends.insert(wall_ends.end(), {{w[0], w[1]}, {w[2], w[3]}});
  auto raster = [&](const auto& a, const auto& b) {
    const int steps = 1 + int(4 * std::max(std::fabs(b.L2 - a.L2) / dx, std::fabs(b.L3 - a.L3) / dy));
    int pi = 0, pj = 0;
    cell(a.L2, a.L3, &pi, &pj);
    set(pi, pj);
    for (int s = 1; s <= steps; ++s) {
      const double f = double(s) / steps;
      int i, j;
      cell(a.L2 + f * (b.L2 - a.L2), a.L3 + f * (b.L3 - a.L3), &i, &j);
      if (i != pi && j != pj) { set(pi, j); set(i, pj); }
      set(i, j);
      pi = i;
      pj = j;
    }
  };
  for (const auto& arc : c.arcs)
    for (size_t v = 0; v + 1 < arc.vertices.size(); ++v) {
      if ((v & 255) == 0) stop_point();  // algebra/stop.hpp
      raster(arc.vertices[v], arc.vertices[v + 1]);
    }
  for (size_t w = 0; w + 1 < wall_ends.size(); w += 2) raster(wall_ends[w], wall_ends[w + 1]);
  // The lines L2 = 0 and L3 = 0.
  if (x0 <= 0 && W.L2_hi >= 0) {
    const int i = int(std::floor(-x0 / dx));
    for (int j = 0; j < N; ++j) set(i, j);
  }
  if (y0 <= 0 && W.L3_hi >= 0) {
    const int j = int(std::floor(-y0 / dy));
    for (int i = 0; i < N; ++i) set(i, j);
  }
  // Clearance: multi-source BFS distance (8-neighbour steps) from the marked cells.
  std::vector<int> dist(size_t(N) * N, -1);
  std::deque<int> q;
  for (int k = 0; k < N * N; ++k)
    if (mark[k]) { dist[k] = 0; q.push_back(k); }
  // The window's border counts as an obstacle too: samples (and labels) stay inside.
  for (int k = 0; k < N * N; ++k) {
    const int i = k % N, j = k / N;
    if (!mark[k] && (i == 0 || j == 0 || i == N - 1 || j == N - 1)) { dist[k] = 1; q.push_back(k); }
  }
  for (unsigned long pops = 1; !q.empty(); ++pops) {
    if ((pops & 65535) == 0) stop_point();
    const int k = q.front();
    q.pop_front();
    const int i = k % N, j = k / N;
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj) {
        const int a = i + di, b = j + dj;
        if (a < 0 || b < 0 || a >= N || b >= N) continue;
        const int kk = b * N + a;
        if (dist[kk] < 0) { dist[kk] = dist[k] + 1; q.push_back(kk); }
      }
  }
  // Components of free cells (4-connected).
  std::vector<int> comp(size_t(N) * N, -1);
  std::vector<RegionLabel> out;
  for (int start = 0; start < N * N; ++start) {
    if ((start & 65535) == 0) stop_point();
    if (mark[start] || comp[start] >= 0) continue;
    const int id = int(out.size());
    int size = 0, best = start;
    q.push_back(start);
    comp[start] = id;
    while (!q.empty()) {
      const int k = q.front();
      q.pop_front();
      ++size;
      if (dist[k] > dist[best]) best = k;
      const int i = k % N, j = k / N;
      const int nb[4][2] = {{i + 1, j}, {i - 1, j}, {i, j + 1}, {i, j - 1}};
      for (const auto& n : nb) {
        if (n[0] < 0 || n[1] < 0 || n[0] >= N || n[1] >= N) continue;
        const int kk = n[1] * N + n[0];
        if (!mark[kk] && comp[kk] < 0) { comp[kk] = id; q.push_back(kk); }
      }
    }
    RegionLabel r;
    r.cells = size;
    r.clearance = dist[best];
    const int bi = best % N, bj = best / N;
    r.L2 = x0 + (bi + 0.5) * dx;
    r.L3 = y0 + (bj + 0.5) * dy;
    out.push_back(r);
  }
  // Keep the components large enough, in the physical quadrant; count the modes there.
  const double scale = std::max(W.L2_hi - W.L2_lo, W.L3_hi - W.L3_lo);
  const int digits = std::max(2, 4 - int(std::floor(std::log10(scale))));
  std::vector<RegionLabel> kept;
  for (auto& r : out) {
    if (r.cells < opt.min_cells || r.L2 <= 0 || r.L3 <= 0) continue;
    r.L2_text = fixed_decimal(r.L2, digits);
    r.L3_text = fixed_decimal(r.L3, digits);
    r.L2 = std::stod(r.L2_text);
    r.L3 = std::stod(r.L3_text);
    stop_point();
    try {
      const DkResult dk = direct_kinematics(g, L1, parse_exact_number(r.L2_text, "L2"), parse_exact_number(r.L3_text, "L3"),
                                            opt.dk_digits);
      r.count = dk.count;
      r.certified = dk.certified && !dk.on_singular_curve;
      if (dk.on_singular_curve) r.note = "sample point lies on the singular curve";
      else if (!dk.certified) r.note = "direct kinematics not certified";
    } catch (const Stopped&) {
      throw;  // asked to stop: not a failure of the direct kinematics
    } catch (const std::exception& e) {
      r.count = -1;
      r.certified = false;
      r.note = std::string("direct kinematics failed: ") + e.what();
    }
    kept.push_back(r);
  }
  return kept;
}

}  // namespace cuspidal
