#include "apps/path/path_planner.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <queue>
#include <sstream>

#include "kinematics/pose_map.hpp"

namespace cuspidal {
namespace {

constexpr slong kPrec = 128;

// ---------------------------------------------------------------- ball bounds

using R = RealBall;

// Lower bound of |a| (0 when a contains 0), rounded down.
double abs_lower(const R& a) {
  Arb t;
  arb_abs(t.get(), a.get());
  Arf lo;
  arb_get_lbound_arf(lo.get(), t.get(), 64);
  const double d = arf_get_d(lo.get(), ARF_RND_DOWN);
  return d > 0 ? d : 0;
}
// An upper bound of |(a, b)| (from the bounds of |a| and |b|: the square of a ball holding 0 is
// not one that the square root can take).
double norm_upper(const R& a, const R& b) {
  Arf ua, ub;
  arb_get_abs_ubound_arf(ua.get(), a.get(), 64);
  arb_get_abs_ubound_arf(ub.get(), b.get(), 64);
  arf_mul(ua.get(), ua.get(), ua.get(), 64, ARF_RND_UP);
  arf_addmul(ua.get(), ub.get(), ub.get(), 64, ARF_RND_UP);
  arf_sqrt(ua.get(), ua.get(), 64, ARF_RND_UP);
  return arf_get_d(ua.get(), ARF_RND_UP);
}
int sign_of(const R& a) { return arb_is_positive(a.get()) ? 1 : arb_is_negative(a.get()) ? -1 : 0; }
double mid(const Arb& a) { return arf_get_d(arb_midref(a.get()), ARF_RND_NEAR); }

// ---------------------------------------------------------------- the kinematics (kinematics/pose_map)

struct Consts {
  PoseShape<R> b;       // balls
  PoseShape<double> d;  // their midpoints (the guide)
};

Consts make_consts(const Geometry& g) {
  Consts k;
  k.b = pose_shape(g, kPrec);
  k.d = midpoints(k.b);
  return k;
}

// det J of the constraint system over a box of poses (kinematics/pose_map: 8 d1 q L1 L2 L3 Eq. 6,
// every cross product pairing a leg with an O(d) vector), and a lower bound of its Hadamard
// normalisation |det J| / (|J_1| |J_2| |J_3|), rounded down to a double (0 when none is shown).
// The row norms are bounded from upper bounds of the entries: the ball of J_i1^2 + ... itself may
// reach below 0 when an entry's ball is wide (midpoint-radius squaring), and its square root is
// then NaN.
void det_on_box(const Consts& k, const R& t1, const R& al, const R& L1, R* det, double* normalized_lower) {
  const Pose<R> x = pose_at(k.b, t1, al, L1);
  *det = det_J(k.b, x);
  if (!normalized_lower) return;
  R rows[3][2];
  jacobian_rows(x, rows);
  double prod = 1;
  for (const auto& row : rows) prod *= 2 * norm_upper(row[0], row[1]);
  const double lo = abs_lower(*det);
  *normalized_lower = prod > 0 ? lo / prod * (1 - 1e-12) : 0;
}

// ---------------------------------------------------------------- the same in doubles (guide)

void joint_of(const Consts& k, double t1, double al, double L1, double* L2, double* L3) {
  const Pose<double> x = pose_at(k.d, t1, al, L1);
  *L2 = std::hypot(x.l2x, x.l2y);
  *L3 = std::hypot(x.l3x, x.l3y);
}

// Eq. 6 / (L2 L3) scaled by the base: the guide's measure of distance to the singular set (it
// has the sign of det J up to a constant factor on assembled poses).
double eq6_normalized(const Consts& k, double t1, double al, double L1) {
  const Pose<double> x = pose_at(k.d, t1, al, L1);
  const double e = eq6_legs(k.d, x);
  const double n =
      L1 * std::hypot(x.l2x, x.l2y) * std::hypot(x.l3x, x.l3y) * std::max(k.d.a2, std::hypot(k.d.a3x, k.d.a3y));
  return n > 0 ? e / n : 0;
}

// Newton in doubles at joint L: a guide only. False when it does not converge.
bool newton_d(const Consts& k, double* x, double L1, double L2, double L3) {
  for (int it = 0; it < 30; ++it) {
    const LegEquations<double> e = leg_equations(pose_at(k.d, x[0], x[1], L1), L2, L3);
    const double det = e.J[0][0] * e.J[1][1] - e.J[0][1] * e.J[1][0];
    if (!std::isfinite(det) || det == 0) return false;
    const double dx = (e.J[1][1] * e.f[0] - e.J[0][1] * e.f[1]) / det;
    const double dy = (-e.J[1][0] * e.f[0] + e.J[0][0] * e.f[1]) / det;
    x[0] -= dx;
    x[1] -= dy;
    if (std::abs(dx) + std::abs(dy) > 0.5) return false;  // jumped: not the branch we follow
    if (std::abs(dx) + std::abs(dy) < 1e-14) return true;
  }
  const LegEquations<double> e = leg_equations(pose_at(k.d, x[0], x[1], L1), L2, L3);
  return std::abs(e.f[0]) + std::abs(e.f[1]) < 1e-9 * (1 + L2 * L2 + L3 * L3);
}

const double kTwoPi = 2 * M_PI;
double wrap(double a) { return a - kTwoPi * std::floor((a + M_PI) / kTwoPi); }  // into [-pi, pi)

R shift_2pi(const Arb& a, long k) {
  R r(a, kPrec);
  if (k == 0) return r;
  R pi(Arb(), kPrec);
  arb_const_pi(pi.get(), kPrec);
  return r + R(double(2 * k), kPrec) * pi;
}

std::string describe_s(int segment, double s) {
  std::ostringstream o;
  o << "segment " << segment + 1 << " at s = " << s;
  return o.str();
}

// ---------------------------------------------------------------- exact winding numbers

// The winding number of the closed polyline (L2, L3) around the ball point c; false when a
// comparison cannot be decided (c on or too close to the polyline).
bool winding_number(const std::vector<std::array<mpq_class, 3>>& v, const Arb& cx, const Arb& cy, int* wn) {
  *wn = 0;
  for (size_t i = 0; i + 1 < v.size(); ++i) {
    const R ax = R::of(v[i][1], kPrec), ay = R::of(v[i][2], kPrec), bx = R::of(v[i + 1][1], kPrec),
            by = R::of(v[i + 1][2], kPrec);
    const R X(cx, kPrec), Y(cy, kPrec);
    const int sa = sign_of(ay - Y), sb = sign_of(by - Y);
    if (sa == 0 || sb == 0) return false;
    if (sa == sb) continue;
    const int left = sign_of((bx - ax) * (Y - ay) - (X - ax) * (by - ay));
    if (left == 0) return false;
    if (sa < 0 && sb > 0 && left > 0) ++*wn;
    if (sa > 0 && sb < 0 && left < 0) --*wn;
  }
  return true;
}

// ---------------------------------------------------------------- the planning grid

struct Grid {
  int n = 0;
  std::vector<double> v;   // eq6_normalized at cell centres
  std::vector<int> label;  // component of the cell's sign (4-neighbours, wrapping)
  int components = 0;
  double centre(int i) const { return -M_PI + kTwoPi * (i + 0.5) / n; }
  int index(int i, int j) const { return ((i % n + n) % n) * n + ((j % n + n) % n); }
  int cell_of(double a) const { return std::clamp(int(std::floor((wrap(a) + M_PI) / kTwoPi * n)), 0, n - 1); }
};

Grid make_grid(const Consts& k, double L1, int n) {
  Grid g;
  g.n = n;
  g.v.resize(size_t(n) * n);
  for (int i = 0; i < n; ++i) {
    stop_point();  // a row: at most 1024 cells
    for (int j = 0; j < n; ++j) g.v[g.index(i, j)] = eq6_normalized(k, g.centre(i), g.centre(j), L1);
  }
  g.label.assign(size_t(n) * n, -1);
  for (int start = 0; start < n * n; ++start) {
    if (g.label[start] >= 0) continue;
    const bool pos = g.v[start] > 0;
    std::vector<int> stack = {start};
    g.label[start] = g.components;
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      const int i = c / n, j = c % n;
      const int nb[4] = {g.index(i + 1, j), g.index(i - 1, j), g.index(i, j + 1), g.index(i, j - 1)};
      for (int d : nb)
        if (g.label[d] < 0 && (g.v[d] > 0) == pos) {
          g.label[d] = g.components;
          stack.push_back(d);
        }
    }
    ++g.components;
  }
  return g;
}

// The cell of a pose with the given sign of the guide measure: its own, or the nearest such.
int start_cell(const Grid& g, double t1, double al, int sign) {
  const int i0 = g.cell_of(t1), j0 = g.cell_of(al);
  int best = -1;
  double best_d = 1e300;
  for (int r = 0; r <= 4 && best < 0; ++r)
    for (int di = -r; di <= r; ++di)
      for (int dj = -r; dj <= r; ++dj) {
        const int c = g.index(i0 + di, j0 + dj);
        if ((g.v[c] > 0 ? 1 : -1) != sign) continue;
        const double d = di * di + dj * dj;
        if (d < best_d) best_d = d, best = c;
      }
  return best;
}

// Dijkstra through cells of one component, with a cost that keeps away from the singular curve;
// the cells from a to b, or empty.
std::vector<int> grid_path(const Grid& g, int a, int b) {
  const int n = g.n;
  double vmax = 0;
  for (double x : g.v) vmax = std::max(vmax, std::abs(x));
  std::vector<double> dist(g.v.size(), std::numeric_limits<double>::infinity());
  std::vector<int> prev(g.v.size(), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> pq;
  dist[a] = 0;
  pq.push({0, a});
  const int lab = g.label[a];
  for (unsigned long pops = 1; !pq.empty(); ++pops) {
    if ((pops & 4095) == 0) stop_point();
    auto [d, c] = pq.top();
    pq.pop();
    if (d > dist[c]) continue;
    if (c == b) break;
    const int i = c / n, j = c % n;
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj) {
        if (!di && !dj) continue;
        const int e = g.index(i + di, j + dj);
        if (g.label[e] != lab) continue;
        // a diagonal move only between two cells whose common neighbours are in the component
        if (di && dj && (g.label[g.index(i + di, j)] != lab || g.label[g.index(i, j + dj)] != lab)) continue;
        const double w = std::abs(g.v[e]) / vmax;
        const double step = (di && dj ? M_SQRT2 : 1.0) * (1 + 3.0 / (w + 0.03));
        if (d + step < dist[e]) {
          dist[e] = d + step;
          prev[e] = c;
          pq.push({dist[e], e});
        }
      }
  }
  if (!std::isfinite(dist[b])) return {};
  std::vector<int> cells;
  for (int c = b; c >= 0; c = prev[c]) cells.push_back(c);
  std::reverse(cells.begin(), cells.end());
  return cells;
}

// Douglas-Peucker on a polyline of the plane; keeps the first and last point.
void simplify(const std::vector<std::array<double, 2>>& pts, size_t a, size_t b, double tol, std::vector<bool>* keep) {
  if (b <= a + 1) return;
  const double dx = pts[b][0] - pts[a][0], dy = pts[b][1] - pts[a][1];
  const double len = std::hypot(dx, dy);
  double worst = -1;
  size_t at = a;
  for (size_t i = a + 1; i < b; ++i) {
    const double ex = pts[i][0] - pts[a][0], ey = pts[i][1] - pts[a][1];
    const double d = len > 0 ? std::abs(ex * dy - ey * dx) / len : std::hypot(ex, ey);
    if (d > worst) worst = d, at = i;
  }
  if (worst > tol) {
    (*keep)[at] = true;
    simplify(pts, a, at, tol, keep);
    simplify(pts, at, b, tol, keep);
  }
}

// An exact decimal close to x (6 digits after the point).
mpq_class decimal6(double x) {
  const long long m = std::llround(x * 1e6);
  return mpq_class(mpz_class(std::to_string(m)), mpz_class(1000000));
}

}  // namespace

// ---------------------------------------------------------------- certified tracking

int det_sign_at(const Geometry& g, const mpq_class& L1, const DkPose& pose) {
  const Consts k = make_consts(g);
  R det;
  det_on_box(k, R(pose.theta1, kPrec), R(pose.alpha, kPrec), R::of(L1, kPrec), &det, nullptr);
  return sign_of(det);
}

ModePath track_polyline(const Geometry& g, const std::vector<std::array<mpq_class, 3>>& joints, const DkPose& start,
                        int start_sign, const DkResult& end_dk, int expect_end, const TrackOptions& options) {
  ModePath out;
  long sample_every = 1;  // a sample every this many steps (doubled as the samples are thinned)
  const Consts k = make_consts(g);
  out.min_abs_det_normalized = 1;
  R E[2] = {R(start.theta1, kPrec), R(start.alpha, kPrec)};  // enclosure of the tracked pose at the current s
  double x[2] = {E[0].mid(), E[1].mid()};
  R X_last[2];
  PathVertex v0;
  v0.L1 = joints[0][0], v0.L2 = joints[0][1], v0.L3 = joints[0][2];
  v0.theta1 = E[0].arb(), v0.alpha = E[1].arb();
  out.vertices.push_back(v0);
  for (size_t seg = 0; seg + 1 < joints.size(); ++seg) {
    const auto& P = joints[seg];
    const auto& Q = joints[seg + 1];
    double Pd[3], Dd[3];
    R Pr[3], Dr[3];
    for (int i = 0; i < 3; ++i) {
      Pr[i] = R::of(P[i], kPrec);
      Dr[i] = R::of(Q[i] - P[i], kPrec);
      Pd[i] = P[i].get_d();
      Dd[i] = mpq_class(Q[i] - P[i]).get_d();
    }
    if (P[0] != Q[0]) out.changes_L1 = true;
    auto Ld = [&](double s, int i) { return Pd[i] + s * Dd[i]; };
    double s0 = 0, h = 0.125;
    int last_sign = start_sign;
    while (s0 < 1) {
      stop_point();
      if (out.steps >= options.max_steps) {
        out.why = "more than " + std::to_string(options.max_steps) + " certified steps, stopped at " +
                  describe_s(int(seg), s0) + " (the tracked pose stays close to a singularity all along: an "
                  "ill-conditioned path; --max-steps raises the bound)";
        return out;
      }
      if (h < 1e-9) {
        out.why = "the certified step became too small at " + describe_s(int(seg), s0) +
                  " (the tracked pose comes too close to a singularity, or the guide lost the branch)";
        return out;
      }
      const double s1 = std::min(1.0, s0 + h);
      const double sm = 0.5 * (s0 + s1);
      // predictor / corrector in doubles
      double xm[2] = {x[0], x[1]}, x1[2];
      bool ok = newton_d(k, xm, Ld(sm, 0), Ld(sm, 1), Ld(sm, 2));
      x1[0] = xm[0] + (xm[0] - x[0]), x1[1] = xm[1] + (xm[1] - x[1]);
      ok = ok && newton_d(k, x1, Ld(s1, 0), Ld(s1, 1), Ld(s1, 2));
      if (!ok || std::abs(x1[0] - x[0]) + std::abs(x1[1] - x[1]) > 0.2) {
        h *= 0.5;
        continue;
      }
      // the box X around the midpoint, holding the enclosure E of the previous step's end
      // Each side at least a quarter of the step's largest move: a box flat in one coordinate
      // (the pose moving along theta1 only, say) cannot hold K, whose every side also takes a
      // share of the other sides through the spread of J over the box.
      R X[2];
      const double move[2] = {std::max(std::abs(x[0] - xm[0]), std::abs(x1[0] - xm[0])),
                              std::max(std::abs(x[1] - xm[1]), std::abs(x1[1] - xm[1]))};
      for (int i = 0; i < 2; ++i) {
        const double rad = 1.5 * move[i] + 0.25 * std::max(move[0], move[1]) + 1e-9;
        X[i] = hull(R::around(xm[i], rad, kPrec), E[i]);
        // inflate by 10 % so that K can fall strictly inside
        mag_t m;
        mag_init(m);
        mag_set_d(m, 1.1);
        mag_mul(arb_radref(X[i].get()), arb_radref(X[i].get()), m);
        mag_clear(m);
      }
      const R S = hull(R(s0, kPrec), R(s1, kPrec));  // contains [s0, s1] (s0, s1 exact doubles)
      R Ls[3];
      for (int i = 0; i < 3; ++i) Ls[i] = Pr[i] + S * Dr[i];
      // Krawczyk: K = c - Y f(c, S) + (I - Y J(X, S)) (X - c)
      const R c[2] = {R(X[0].mid(), kPrec), R(X[1].mid(), kPrec)};
      // f(c, S) enclosed by the mean value form in s around sm: f(c, sm) + f_s(c, S) (S - sm), so
      // that Y f keeps the correlation of the two equations' variations over S
      R Lm[3];
      {
        mpq_class smq;
        smq = sm;
        for (int i = 0; i < 3; ++i) Lm[i] = R::of(P[i] + smq * (Q[i] - P[i]), kPrec);
      }
      const LegEquations<R> fc = leg_equations(pose_at(k.b, c[0], c[1], Lm[0]), Lm[1], Lm[2]);
      const LegEquations<R> fcS = leg_equations(pose_at(k.b, c[0], c[1], Ls[0]), Ls[1], Ls[2]);
      // f_s = df/dL . dL/ds, with df_i/dL_{i+1} = -2 L_{i+1}
      R fs[2];
      fs[0] = fcS.dL1[0] * Dr[0] + -(2.0 * Ls[1]) * Dr[1];
      fs[1] = fcS.dL1[1] * Dr[0] + -(2.0 * Ls[2]) * Dr[2];
      const R Sd = S - R(sm, kPrec);  // S - sm, sm the exact double at which Lm was taken
      const LegEquations<R> fX = leg_equations(pose_at(k.b, X[0], X[1], Ls[0]), Ls[1], Ls[2]);
      const LegEquations<double> ed =
          leg_equations(pose_at(k.d, c[0].mid(), c[1].mid(), Ld(sm, 0)), Ld(sm, 1), Ld(sm, 2));
      const double dd = ed.J[0][0] * ed.J[1][1] - ed.J[0][1] * ed.J[1][0];
      if (dd == 0 || !std::isfinite(dd)) {
        h *= 0.5;
        continue;
      }
      const double Yd[2][2] = {{ed.J[1][1] / dd, -ed.J[0][1] / dd}, {-ed.J[1][0] / dd, ed.J[0][0] / dd}};
      R Y[2][2];
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) Y[i][j] = R(Yd[i][j], kPrec);
      auto krawczyk = [&](const LegEquations<R>& at_c, const LegEquations<R>& on_box, const R* box, const R* centre, R* K,
                          const R* f_s) {
        for (int i = 0; i < 2; ++i) {
          R acc = centre[i] - (Y[i][0] * at_c.f[0] + Y[i][1] * at_c.f[1]);
          if (f_s) acc = acc - (Y[i][0] * f_s[0] + Y[i][1] * f_s[1]) * Sd;
          for (int j = 0; j < 2; ++j) {
            R m = R(i == j ? 1.0 : 0.0, kPrec) - (Y[i][0] * on_box.J[0][j] + Y[i][1] * on_box.J[1][j]);
            acc = acc + m * (box[j] - centre[j]);
          }
          K[i] = acc;
        }
      };
      R K[2];
      krawczyk(fc, fX, X, c, K, fs);
      bool proved = arb_contains_interior(X[0].get(), K[0].get()) && arb_contains_interior(X[1].get(), K[1].get());
      R det;
      double nlow = 0;
      if (proved) {
        // det J over the whole box (K holds the branch, but X is the box proved)
        det_on_box(k, X[0], X[1], Ls[0], &det, &nlow);
        const int sg = sign_of(det);
        // the reported bound must be a positive double too (it is, whenever det excludes 0 and
        // the ratio is above 1e-308)
        proved = sg != 0 && sg == start_sign && nlow > 0;
        if (sg != 0 && sg != start_sign) last_sign = sg;
      }
      if (!proved) {
        h *= 0.5;
        continue;
      }
      // enclosure at s1: every solution in X at s = s1 lies in K(X) at s1 (and in X)
      R L1b[3];
      {
        mpq_class s1q;
        s1q = s1;  // s1 is a dyadic double: exact
        for (int i = 0; i < 3; ++i) L1b[i] = R::of(P[i] + s1q * (Q[i] - P[i]), kPrec);
        const R c1[2] = {R(x1[0], kPrec), R(x1[1], kPrec)};
        const LegEquations<R> f1c = leg_equations(pose_at(k.b, c1[0], c1[1], L1b[0]), L1b[1], L1b[2]);
        const LegEquations<R> f1X = leg_equations(pose_at(k.b, X[0], X[1], L1b[0]), L1b[1], L1b[2]);
        R K1[2];
        krawczyk(f1c, f1X, X, c1, K1, nullptr);
        for (int i = 0; i < 2; ++i) {
          if (!arb_contains(X[i].get(), K1[i].get())) arb_intersection(K1[i].get(), K1[i].get(), X[i].get(), kPrec);
          E[i] = K1[i];
        }
        // contractions on the small box (more at a vertex, whose pose is reported)
        for (int it = 0; it < (s1 == 1.0 ? 8 : 1); ++it) {
          const R c2[2] = {R(E[0].mid(), kPrec), R(E[1].mid(), kPrec)};
          const LegEquations<R> f2c = leg_equations(pose_at(k.b, c2[0], c2[1], L1b[0]), L1b[1], L1b[2]);
          const LegEquations<R> f2X = leg_equations(pose_at(k.b, E[0], E[1], L1b[0]), L1b[1], L1b[2]);
          R K2[2];
          // a preconditioner at this point: the contraction is then quadratic
          const LegEquations<double> ev =
              leg_equations(pose_at(k.d, c2[0].mid(), c2[1].mid(), Ld(s1, 0)), Ld(s1, 1), Ld(s1, 2));
          const double dv = ev.J[0][0] * ev.J[1][1] - ev.J[0][1] * ev.J[1][0];
          if (dv != 0 && std::isfinite(dv)) {
            Y[0][0] = R(ev.J[1][1] / dv, kPrec), Y[0][1] = R(-ev.J[0][1] / dv, kPrec);
            Y[1][0] = R(-ev.J[1][0] / dv, kPrec), Y[1][1] = R(ev.J[0][0] / dv, kPrec);
          }
          krawczyk(f2c, f2X, E, c2, K2, nullptr);
          for (int i = 0; i < 2; ++i) arb_intersection(E[i].get(), E[i].get(), K2[i].get(), kPrec);
          if (mag_cmp_2exp_si(arb_radref(E[0].get()), -60) < 0 && mag_cmp_2exp_si(arb_radref(E[1].get()), -60) < 0) break;
        }
      }
      (void)last_sign;
      out.min_abs_det_normalized = std::min(out.min_abs_det_normalized, nlow);
      ++out.steps;
      if (out.steps % sample_every == 0) {
        out.samples.push_back({Ld(sm, 0), Ld(sm, 1), Ld(sm, 2), xm[0], xm[1]});
        if (out.samples.size() >= ModePath::kMaxSamples) {
          // every other one kept: still evenly spaced, half as dense
          size_t kept = 0;
          for (size_t i = 0; i < out.samples.size(); i += 2) out.samples[kept++] = out.samples[i];
          out.samples.resize(kept);
          sample_every *= 2;
        }
      }
      if (options.progress) options.progress(seg, joints.size() - 1, out.steps);
      X_last[0] = X[0], X_last[1] = X[1];
      x[0] = x1[0], x[1] = x1[1];
      s0 = s1;
      h = std::min(0.5, h * 1.6);
    }
    PathVertex v;
    v.L1 = Q[0], v.L2 = Q[1], v.L3 = Q[2];
    v.theta1 = E[0].arb(), v.alpha = E[1].arb();
    out.vertices.push_back(v);
  }
  if (expect_end < 0) {
    out.certified = true;
    return out;
  }
  // The end: the expected direct-kinematics pose (shifted by multiples of 2 pi) inside the last
  // proved box, where the solution is unique, is the tracked one.
  auto inside = [&](int m) {
    const DkPose& p = end_dk.poses[m];
    const long kt = std::lround((E[0].mid() - mid(p.theta1)) / kTwoPi);
    const long ka = std::lround((E[1].mid() - mid(p.alpha)) / kTwoPi);
    const R t = shift_2pi(p.theta1, kt), a = shift_2pi(p.alpha, ka);
    return arb_contains(X_last[0].get(), t.get()) && arb_contains(X_last[1].get(), a.get());
  };
  if (inside(expect_end)) {
    out.certified = true;
    return out;
  }
  int ended = -1;
  for (int m = 0; m < int(end_dk.poses.size()); ++m)
    if (inside(m)) ended = m;
  out.why = ended >= 0 ? "the tracked path ends at mode " + std::to_string(ended + 1) + ", not the requested one"
                       : "the end of the tracked path could not be matched to a direct-kinematics solution";
  return out;
}

// ---------------------------------------------------------------- changing L1 (--free-L1)

namespace {

// An exact rational as text: a terminating decimal when it is one, num/den otherwise.
std::string exact_text(const mpq_class& q) {
  mpz_class den = q.get_den();
  int k = 0;
  while (k < 40) {
    mpz_class p10;
    mpz_ui_pow_ui(p10.get_mpz_t(), 10, k);
    if (mpz_divisible_p(p10.get_mpz_t(), den.get_mpz_t())) {
      mpz_class n = q.get_num() * (p10 / den);
      const bool neg = n < 0;
      if (neg) n = -n;
      std::string d = n.get_str();
      if (k > 0) {
        if (int(d.size()) <= k) d = std::string(k - d.size() + 1, '0') + d;
        d.insert(d.size() - k, ".");
      }
      return (neg ? "-" : "") + d;
    }
    ++k;
  }
  return q.get_str();
}

// The candidate slices L1' = f L1, tried in this order (a fixed list: no dependence on time or
// threads). Near factors first: the shorter the L1 segment, the likelier both modes survive it.
const char* const kL1Factors[] = {"49/50", "51/50", "24/25", "26/25", "19/20", "21/20", "9/10", "11/10", "4/5",
                                  "6/5",   "7/10",  "7/5",   "3/5",   "1/2",   "3/2",   "2/5",  "2",     "3/10"};

// The mode of `dk` nearest to the pose enclosed at the end of `p` (doubles: a guide; the whole
// path is certified afterwards from its start to the requested end mode). -1 when none is close.
int arrival_mode(const ModePath& p, const DkResult& dk) {
  const auto& v = p.vertices.back();
  const double t = mid(v.theta1), a = mid(v.alpha);
  int best = -1;
  double gap = 1e-6;
  for (int m = 0; m < int(dk.poses.size()); ++m) {
    const double d = std::abs(std::remainder(t - mid(dk.poses[m].theta1), kTwoPi)) +
                     std::abs(std::remainder(a - mid(dk.poses[m].alpha), kTwoPi));
    if (d < gap) gap = d, best = m;
  }
  return best;
}

}  // namespace

// Modes I and J (0-based) of the same sign not joined inside the slice: with --free-L1, the
// construction of docs/paths.md (out along L1 to (L1', L2, L3) tracking both modes, around a cusp
// of the slice L1' between the arrival modes, back along L1), certified as one polyline from I to
// J; otherwise, or when every candidate fails, an uncertified answer naming what was tried.
static void join_or_report(const Geometry& g, const PathRequest& req, PathResult* res, int I, int J,
                    const std::string& in_slice_why) {
  if (!req.free_L1) {
    res->unreachable.push_back(
        {J + 1, false, in_slice_why + "; not proved either way (L1 kept fixed: --free-L1 searches paths changing L1)"});
    return;
  }
  const int sI = res->det_sign[I];
  const std::array<mpq_class, 3> P = {req.L1, req.L2, req.L3};
  TrackOptions track;
  track.max_steps = req.max_steps;
  std::ostringstream tried;
  int candidate = 0;
  for (const char* f : kL1Factors) {
    stop_point();
    const mpq_class L1p = req.L1 * mpq_class(f);
    const std::string L1p_text = exact_text(L1p);
    if (req.progress)
      req.progress("mode " + std::to_string(I + 1) + " -> " + std::to_string(J + 1) + ": --free-L1, slice L1' = " +
                       L1p_text + " (" + std::to_string(++candidate) + "/" +
                       std::to_string(std::size(kL1Factors)) + ")",
                   -1);
    tried << (tried.tellp() > 0 ? "; " : "") << "L1' = " << L1p_text << ": ";
    const DkResult dkp = direct_kinematics(g, L1p, req.L2, req.L3, 20);
    if (!dkp.certified || dkp.on_singular_curve || dkp.poses.size() < 2) {
      tried << dkp.poses.size() << " assembly mode(s)";
      continue;
    }
    const std::vector<std::array<mpq_class, 3>> out = {P, {L1p, req.L2, req.L3}};
    const ModePath tI = track_polyline(g, out, res->dk.poses[I], sI, dkp, -1, track);
    const ModePath tJ = track_polyline(g, out, res->dk.poses[J], sI, dkp, -1, track);
    if (!tI.certified || !tJ.certified) {
      tried << "mode " << (tI.certified ? J : I) + 1 << " not tracked to it";
      continue;
    }
    const int Ip = arrival_mode(tI, dkp), Jp = arrival_mode(tJ, dkp);
    if (Ip < 0 || Jp < 0 || Ip == Jp) {
      tried << "the arrival modes not told apart";
      continue;
    }
    PathRequest sub;
    sub.L1 = L1p, sub.L2 = req.L2, sub.L3 = req.L3, sub.L1_text = L1p_text;
    sub.from_mode = Ip + 1, sub.to_mode = Jp + 1, sub.grid = req.grid, sub.max_steps = req.max_steps;
    const PathResult sr = plan_paths(g, sub);
    if (sr.stopped != StopToken::Why::None) throw Stopped(sr.stopped);
    if (sr.paths.empty()) {
      tried << "modes " << Ip + 1 << ", " << Jp + 1 << " of it not joined in its slice (" << sr.cusps.count()
            << " cusps)";
      continue;
    }
    const ModePath& loop = sr.paths.front();
    std::vector<std::array<mpq_class, 3>> poly = {P};
    for (const auto& v : loop.vertices) poly.push_back({v.L1, v.L2, v.L3});
    poly.push_back(P);
    ModePath mp = track_polyline(g, poly, res->dk.poses[I], sI, res->dk, J, track);
    if (!mp.certified) {
      tried << "the whole path not certified (" << mp.why << ")";
      continue;
    }
    mp.to_mode = J + 1;
    mp.via_L1 = L1p_text;
    mp.via_from_mode = Ip + 1, mp.via_to_mode = Jp + 1;
    mp.winding_certified = loop.winding_certified;
    mp.cusps_encircled = loop.cusps_encircled;  // cusps of the slice L1' (cusps --L1 L1' order)
    res->paths.push_back(std::move(mp));
    return;
  }
  res->unreachable.push_back({J + 1, false,
                              in_slice_why + "; with --free-L1 tried (L1 -> L1' -> L1 at fixed L2, L3): " +
                                  tried.str() + "; not proved either way"});
}

// ---------------------------------------------------------------- planning

bool PathResult::certified() const {
  if (!undecided.empty()) return false;
  if (stopped != StopToken::Why::None && det_sign.empty()) return false;  // stopped before the modes were known
  for (const auto& u : unreachable)
    if (!u.certified) return false;
  return true;
}

namespace {

// The planning of plan_paths, which throws Stopped when asked to stop; `next` is the index in
// `targets` of the first mode not answered yet, `step` what is being done.
void plan(const Geometry& g, const PathRequest& req, const DkResult* given_dk, PathResult& res, std::vector<int>& targets,
          size_t& next, std::string& step) {
  auto report = [&](const std::string& text, double fraction) {
    if (req.progress) req.progress(text, fraction);
  };
  step = "computing the direct kinematics";
  report("direct kinematics", 0);
  res.dk = given_dk ? *given_dk : direct_kinematics(g, req.L1, req.L2, req.L3, 20);
  const int modes = int(res.dk.poses.size());
  const int I = req.from_mode - 1;
  if (req.to_mode) targets.push_back(*req.to_mode - 1);
  else
    for (int m = 0; m < modes; ++m)
      if (m != I) targets.push_back(m);
  for (const auto& p : res.dk.poses) res.det_sign.push_back(det_sign_at(g, req.L1, p));
  step = "computing the cusps of the slice";
  report("cusps of the slice", 0.02);
  CuspOptions copt;
  if (req.progress)
    copt.progress = [&](const std::string& name, int k) {
      report("cusps of the slice: " + name, 0.02 + 0.06 * k / CuspOptions::kSteps);
    };
  res.cusps = compute_cusps(g, req.L1, req.L1_text, copt);
  step = "building the planning grid";
  report("planning grid", 0.08);
  const Consts k = make_consts(g);
  const double L1d = req.L1.get_d();
  const Grid grid = make_grid(k, L1d, req.grid);
  res.aspects_on_grid = grid.components;

  const int sI = res.det_sign[I];
  const DkPose& pI = res.dk.poses[I];
  const double tI = mid(pI.theta1), aI = mid(pI.alpha);
  const std::array<mpq_class, 3> Pq = {req.L1, req.L2, req.L3};
  for (; next < targets.size(); ++next) {
    const int J = targets[next];
    const double base = 0.1 + 0.9 * double(next) / double(targets.size()), share = 0.9 / double(targets.size());
    const std::string which = "mode " + std::to_string(I + 1) + " -> " + std::to_string(J + 1);
    step = "answering " + which;
    report(which, base);
    const int sJ = res.det_sign[J];
    const char* sgn[3] = {"-", "?", "+"};
    if (sI == 0 || sJ == 0) {
      res.unreachable.push_back({J + 1, false, "the sign of det J at a mode could not be certified"});
      continue;
    }
    if (sI != sJ) {
      std::ostringstream o;
      o << "det J has opposite signs (mode " << I + 1 << ": " << sgn[sI + 1] << ", mode " << J + 1 << ": "
        << sgn[sJ + 1] << "): the two poses lie in different aspects, every path between them in the joint space "
        << "(L1 free or not) crosses the singular set det J = 0";
      res.unreachable.push_back({J + 1, true, o.str()});
      continue;
    }
    const DkPose& pJ = res.dk.poses[J];
    const double tJ = mid(pJ.theta1), aJ = mid(pJ.alpha);
    // the guide's sign at the modes (eq6 has the sign of det J times a fixed constant)
    const int gs = eq6_normalized(k, tI, aI, L1d) > 0 ? 1 : -1;
    const int ca = start_cell(grid, tI, aI, gs), cb = start_cell(grid, tJ, aJ, gs);
    std::vector<int> cells;
    step = "searching the planning grid for " + which;
    if (ca >= 0 && cb >= 0 && grid.label[ca] == grid.label[cb]) cells = grid_path(grid, ca, cb);
    step = "answering " + which;
    if (cells.empty()) {
      const std::string why = "no non-singular path found on the pose grid of the slice (the modes seem to lie in "
                              "different connected components of det J != 0 with the same sign)";
      join_or_report(g, req, &res, I, J, why);
      continue;
    }
    // the pose path, unwrapped, from mode I to mode J
    std::vector<std::array<double, 2>> pose = {{tI, aI}};
    for (int c : cells) {
      double t = grid.centre(c / grid.n), a = grid.centre(c % grid.n);
      t += kTwoPi * std::round((pose.back()[0] - t) / kTwoPi);
      a += kTwoPi * std::round((pose.back()[1] - a) / kTwoPi);
      pose.push_back({t, a});
    }
    {
      double t = tJ + kTwoPi * std::round((pose.back()[0] - tJ) / kTwoPi);
      double a = aJ + kTwoPi * std::round((pose.back()[1] - aJ) / kTwoPi);
      pose.push_back({t, a});
    }
    // denser: midpoints, so that the joint chords stay close to the image of the pose path
    std::vector<std::array<double, 2>> joint(pose.size());
    for (size_t i = 0; i < pose.size(); ++i) joint_of(k, pose[i][0], pose[i][1], L1d, &joint[i][0], &joint[i][1]);
    // The tolerance is relative to the loop's own extent in the joint plane (about the design's
    // size), not to the leg lengths: at L = 10^4 d a share of L would be wider than the loop.
    double lo[2] = {joint[0][0], joint[0][1]}, hi[2] = {lo[0], lo[1]};
    for (const auto& q : joint)
      for (int i = 0; i < 2; ++i) lo[i] = std::min(lo[i], q[i]), hi[i] = std::max(hi[i], q[i]);
    const double span = std::max(hi[0] - lo[0], hi[1] - lo[1]);
    ModePath best;
    bool done = false;
    const double tolerances[] = {0.004, 0.0015, 0.0005, 0.0};
    for (size_t attempt = 0; attempt < std::size(tolerances); ++attempt) {
      const double tol = tolerances[attempt];
      std::vector<bool> keep(joint.size(), tol == 0.0);
      keep.front() = keep.back() = true;
      simplify(joint, 0, joint.size() - 1, tol * span, &keep);
      std::vector<std::array<mpq_class, 3>> poly = {Pq};
      for (size_t i = 1; i + 1 < joint.size(); ++i) {
        if (!keep[i]) continue;
        std::array<mpq_class, 3> v = {req.L1, decimal6(joint[i][0]), decimal6(joint[i][1])};
        if (v != poly.back()) poly.push_back(v);
      }
      if (poly.size() < 3) continue;
      poly.push_back(Pq);
      step = "tracking the path for " + which;
      TrackOptions track;
      track.max_steps = req.max_steps;
      if (req.progress)
        track.progress = [&](size_t seg, size_t segs, long steps) {
          req.progress(which + ": attempt " + std::to_string(attempt + 1) + ", segment " + std::to_string(seg + 1) +
                           "/" + std::to_string(segs) + ", " + std::to_string(steps) + " certified steps",
                       base + share * (double(seg) + 1) / double(segs + 1));
        };
      ModePath mp = track_polyline(g, poly, pI, sI, res.dk, J, track);
      step = "answering " + which;
      mp.to_mode = J + 1;
      if (mp.certified) {
        // winding numbers around the slice's cusps (exact vertices, certified cusp balls)
        mp.winding_certified = res.cusps.certified;
        for (size_t ci = 0; ci < res.cusps.cusps.size(); ++ci) {
          int wn = 0;
          if (!winding_number(poly, res.cusps.cusps[ci].L2, res.cusps.cusps[ci].L3, &wn)) {
            mp.winding_certified = false;
            continue;
          }
          if (wn != 0)
            mp.cusps_encircled.push_back(
                {int(ci) + 1, wn, mid(res.cusps.cusps[ci].L2), mid(res.cusps.cusps[ci].L3)});
        }
        best = std::move(mp);
        done = true;
        break;
      }
      if (best.why.empty() || best.vertices.empty()) best = std::move(mp);
    }
    if (done) {
      res.paths.push_back(std::move(best));
    } else {
      join_or_report(g, req, &res, I, J,
                     "a path was planned on the pose grid but its certification failed (" + best.why + ")");
    }
  }
}

}  // namespace

PathResult plan_paths(const Geometry& g, const PathRequest& req, const DkResult* dk) {
  const auto t0 = std::chrono::steady_clock::now();
  PathResult res;
  std::vector<int> targets;  // 0-based modes to answer, known once the modes are
  size_t next = 0;
  std::string step;
  try {
    plan(g, req, dk, res, targets, next, step);
  } catch (const Stopped& s) {
    // What was answered stands; every mode from the one being worked on is undecided.
    res.stopped = s.why;
    res.stopped_while = step;
    for (size_t i = next; i < targets.size(); ++i)
      res.undecided.push_back({targets[i] + 1, stop_reason(s.why) + " while " + step + ": not decided"});
  }
  res.elapsed_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace cuspidal
