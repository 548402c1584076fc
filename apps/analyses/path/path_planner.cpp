#include "apps/analyses/path/path_planner.hpp"
#include "algebra/stopwatch.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <queue>
#include <sstream>

#include "apps/edges/plot/plot.hpp"
#include "kinematics/pose_map.hpp"
#include "roots/precision.hpp"
#include "roots/univariate_kernel.hpp"

namespace cuspidal {
namespace {

// ---------------------------------------------------------------- the guide (doubles, kinematics/pose_map)

void joint_of(const PoseShape<double>& k, double t1, double al, double L1, double* L2, double* L3) {
  const Pose<double> x = pose_at(k, t1, al, L1);
  *L2 = std::hypot(x.l2x, x.l2y);
  *L3 = std::hypot(x.l3x, x.l3y);
}

// Eq. 6 / (L2 L3) scaled by the base: the guide's measure of distance to the singular set (it
// has the sign of det J up to a constant factor on assembled poses).
double eq6_normalized(const PoseShape<double>& k, double t1, double al, double L1) {
  const Pose<double> x = pose_at(k, t1, al, L1);
  const double e = eq6_legs(k, x);
  const double n = L1 * std::hypot(x.l2x, x.l2y) * std::hypot(x.l3x, x.l3y) * std::max(k.a2, std::hypot(k.a3x, k.a3y));
  return n > 0 ? e / n : 0;
}

const double kTwoPi = 2 * M_PI;
double wrap(double a) { return a - kTwoPi * std::floor((a + M_PI) / kTwoPi); }  // into [-pi, pi)

// ---------------------------------------------------------------- exact winding numbers

// The winding number of the closed polyline (L2, L3) around the ball point c; false when a
// comparison cannot be decided (c on or too close to the polyline).
bool winding_number(const std::vector<std::array<mpq_class, 3>>& v, const Arb& cx, const Arb& cy, int* wn) {
  using R = RealBall;
  const slong prec = precision::kIsolationStart;  // exact vertices rounded once; the cusps' own balls decide
  auto sign = [](const R& a) {  // +1, -1, or 0 when undecided (or exactly 0)
    const Sign s = sign_of(a.arb());
    return s == Sign::Positive ? 1 : s == Sign::Negative ? -1 : 0;
  };
  *wn = 0;
  for (size_t i = 0; i + 1 < v.size(); ++i) {
    const R ax = R::of(v[i][1], prec), ay = R::of(v[i][2], prec), bx = R::of(v[i + 1][1], prec),
            by = R::of(v[i + 1][2], prec);
    const R X(cx, prec), Y(cy, prec);
    const int sa = sign(ay - Y), sb = sign(by - Y);
    if (sa == 0 || sb == 0) return false;
    if (sa == sb) continue;
    const int left = sign((bx - ax) * (Y - ay) - (X - ax) * (by - ay));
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
  // component of the cell's sign (4-neighbours, wrapping); -1 for a cell outside the limits (a
  // masked grid: its centre's legs beyond a bound, in doubles: a guide)
  std::vector<int> label;
  int components = 0;
  double centre(int i) const { return -M_PI + kTwoPi * (i + 0.5) / n; }
  int index(int i, int j) const { return ((i % n + n) % n) * n + ((j % n + n) % n); }
  int cell_of(double a) const { return std::clamp(int(std::floor((wrap(a) + M_PI) / kTwoPi * n)), 0, n - 1); }
};

// Whether the legs 2 and 3 of a pose lie in their ranges (doubles: the planner's mask, a guide).
bool legs_inside(const PoseShape<double>& k, double t1, double al, double L1, const JointLimits& limits) {
  double L[3] = {L1, 0, 0};
  joint_of(k, t1, al, L1, &L[1], &L[2]);
  for (int i = 1; i < 3; ++i) {
    if (!limits.leg[i]) continue;
    const LegRange& r = *limits.leg[i];
    if (L[i] < r.lo.get_d() || (r.hi && L[i] > r.hi->get_d())) return false;
  }
  return true;
}

// The pose grid of the slice; with `limits`, masked to the cells whose centre's legs lie inside
// them (the cells outside belong to no component).
Grid make_grid(const PoseShape<double>& k, double L1, int n, const JointLimits* limits = nullptr) {
  Grid g;
  g.n = n;
  g.v.resize(size_t(n) * n);
  std::vector<char> outside(size_t(n) * n, 0);
  for (int i = 0; i < n; ++i) {
    stop_point();  // a row: at most 1024 cells
    for (int j = 0; j < n; ++j) {
      g.v[g.index(i, j)] = eq6_normalized(k, g.centre(i), g.centre(j), L1);
      if (limits) outside[g.index(i, j)] = !legs_inside(k, g.centre(i), g.centre(j), L1, *limits);
    }
  }
  g.label.assign(size_t(n) * n, -1);
  for (int start = 0; start < n * n; ++start) {
    if (g.label[start] >= 0 || outside[start]) continue;
    const bool pos = g.v[start] > 0;
    std::vector<int> stack = {start};
    g.label[start] = g.components;
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      const int i = c / n, j = c % n;
      const int nb[4] = {g.index(i + 1, j), g.index(i - 1, j), g.index(i, j + 1), g.index(i, j - 1)};
      for (int d : nb)
        if (g.label[d] < 0 && !outside[d] && (g.v[d] > 0) == pos) {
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
        if (g.label[c] < 0 || (g.v[c] > 0 ? 1 : -1) != sign) continue;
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

// An exact decimal close to x (6 digits after the point).
mpq_class decimal6(double x) {
  const long long m = std::llround(x * 1e6);
  return mpq_class(mpz_class(std::to_string(m)), mpz_class(1000000));
}

// The same, moved onto the range of leg i when the rounding (or the grid's double) put it just
// beyond a bound: a vertex of a planned path lies in the closed ranges exactly.
mpq_class decimal6_within(double x, const JointLimits& limits, int i) {
  mpq_class v = decimal6(x);
  if (limits.leg[i]) {
    const LegRange& r = *limits.leg[i];
    if (v < r.lo) v = r.lo;
    if (r.hi && v > *r.hi) v = *r.hi;
  }
  return v;
}

}  // namespace

// ---------------------------------------------------------------- the legs along a path

void set_leg_ranges(ModePath* p, const JointLimits& limits, std::string* why) {
  p->within_limits = true;
  if (p->vertices.empty()) return;
  for (int i = 0; i < 3; ++i) {
    auto leg = [&](const TrackedVertex& v) -> const mpq_class& { return i == 0 ? v.L1 : i == 1 ? v.L2 : v.L3; };
    p->leg_min[i] = p->leg_max[i] = leg(p->vertices.front());
    for (const auto& v : p->vertices) {
      if (leg(v) < p->leg_min[i]) p->leg_min[i] = leg(v);
      if (leg(v) > p->leg_max[i]) p->leg_max[i] = leg(v);
    }
    if (!limits.leg[i]) continue;
    const LegRange& r = *limits.leg[i];
    const std::string name = JointLimits::kLegs[i];
    std::string out;
    if (p->leg_min[i] < r.lo) out = name + " down to " + exact_decimal_or_fraction(p->leg_min[i]) + " < " + r.lo_text;
    if (r.hi && p->leg_max[i] > *r.hi)
      out += (out.empty() ? "" : ", ") + name + " up to " + exact_decimal_or_fraction(p->leg_max[i]) + " > " + r.hi_text;
    if (out.empty()) continue;
    p->within_limits = false;
    if (why) *why += (why->empty() ? "" : ", ") + out;
  }
}

// ---------------------------------------------------------------- changing L1 (--free-L1)

namespace {

// The candidate slices L1' = f L1, tried in this order (a fixed list: no dependence on time or
// threads). Near factors first: the shorter the L1 segment, the likelier both modes survive it.
const char* const kL1Factors[] = {"49/50", "51/50", "24/25", "26/25", "19/20", "21/20", "9/10", "11/10", "4/5",
                                  "6/5",   "7/10",  "7/5",   "3/5",   "1/2",   "3/2",   "2/5",  "2",     "3/10"};

// The mode of `dk` nearest to the pose enclosed at the end of `p` (doubles: a guide; the whole
// path is certified afterwards from its start to the requested end mode). -1 when none is close.
int arrival_mode(const ModePath& p, const DkResult& dk) {
  const auto& v = p.vertices.back();
  const double t = mid_double(v.theta1), a = mid_double(v.alpha);
  int best = -1;
  double gap = 1e-6;
  for (int m = 0; m < int(dk.poses.size()); ++m) {
    const double d = std::abs(std::remainder(t - mid_double(dk.poses[m].theta1), kTwoPi)) +
                     std::abs(std::remainder(a - mid_double(dk.poses[m].alpha), kTwoPi));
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
                    const std::string& in_slice_why, bool joined_without_limits = false) {
  if (!req.free_L1) {
    res->unreachable.push_back(
        {J + 1, false, in_slice_why + "; not proved either way (L1 kept fixed: --free-L1 searches paths changing L1)",
         joined_without_limits});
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
    const std::string L1p_text = exact_decimal_or_fraction(L1p);
    if (req.progress)
      req.progress("mode " + std::to_string(I + 1) + " -> " + std::to_string(J + 1) + ": --free-L1, slice L1' = " +
                       L1p_text + " (" + std::to_string(++candidate) + "/" +
                       std::to_string(std::size(kL1Factors)) + ")",
                   -1);
    tried << (tried.tellp() > 0 ? "; " : "") << "L1' = " << L1p_text << ": ";
    if (!req.limits.contains(0, L1p)) {
      tried << "outside the limits L1 in " << req.limits.leg[0]->describe();
      continue;
    }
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
    sub.limits = req.limits;
    const PathResult sr = plan_paths(g, sub);
    if (sr.stopped != StopToken::Why::None) throw Stopped(sr.stopped);
    if (sr.paths.empty()) {
      tried << "modes " << Ip + 1 << ", " << Jp + 1 << " of it not joined in its slice (" << sr.cusps.count()
            << " cusps" << (req.limits.any() ? ", within the limits" : "") << ")";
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
    std::string leaves;
    set_leg_ranges(&mp, req.limits, &leaves);
    if (!mp.within_limits) {  // not expected: each of its parts keeps the limits, which are convex
      tried << "the whole path leaves the limits (" << leaves << ")";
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
                                  tried.str() + "; not proved either way",
                              joined_without_limits});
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
  const PoseShape<double> k = guide_shape(g);
  const double L1d = req.L1.get_d();
  // With limits on L2 or L3 the grid is masked to the poses inside them (L1 is the slice's, inside
  // its range); the slice's whole grid is made too when a pair is not joined inside the limits,
  // to tell whether the limits are what keeps the modes apart.
  const bool masked = req.limits.restricts(1) || req.limits.restricts(2);
  const Grid grid = make_grid(k, L1d, req.grid, masked ? &req.limits : nullptr);
  res.aspects_on_grid = grid.components;
  std::optional<Grid> whole;

  const int sI = res.det_sign[I];
  const DkPose& pI = res.dk.poses[I];
  const double tI = mid_double(pI.theta1), aI = mid_double(pI.alpha);
  const std::array<mpq_class, 3> Pq = {req.L1, req.L2, req.L3};
  const JointLimits none;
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
    const double tJ = mid_double(pJ.theta1), aJ = mid_double(pJ.alpha);
    // the guide's sign at the modes (eq6 has the sign of det J times a fixed constant)
    const int gs = eq6_normalized(k, tI, aI, L1d) > 0 ? 1 : -1;
    // A path from mode I to mode J on the grid `gr`, its vertices kept in the ranges of `keep`,
    // certified: true with *out, or false with *why.
    auto search = [&](const Grid& gr, const JointLimits& keep, ModePath* out, std::string* why) {
      const int ca = start_cell(gr, tI, aI, gs), cb = start_cell(gr, tJ, aJ, gs);
      std::vector<int> cells;
      step = "searching the planning grid for " + which;
      if (ca >= 0 && cb >= 0 && gr.label[ca] == gr.label[cb]) cells = grid_path(gr, ca, cb);
      step = "answering " + which;
      if (cells.empty()) {
        *why = &gr != &grid || !masked
                   ? "no non-singular path found on the pose grid of the slice (the modes seem to lie in different "
                     "connected components of det J != 0 with the same sign)"
                   : "no non-singular path found on the pose grid of the slice inside the limits (the modes seem to "
                     "lie in different connected components of the poses with det J of their sign and the legs "
                     "inside the limits)";
        return false;
      }
      // the pose path, unwrapped, from mode I to mode J
      std::vector<std::array<double, 2>> pose = {{tI, aI}};
      for (int c : cells) {
        double t = gr.centre(c / gr.n), a = gr.centre(c % gr.n);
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
      plot::Polyline joint(pose.size());
      for (size_t i = 0; i < pose.size(); ++i)
        joint_of(k, pose[i][0], pose[i][1], L1d, &joint[i].first, &joint[i].second);
      // The tolerance is relative to the loop's own extent in the joint plane (about the design's
      // size), not to the leg lengths: at L = 10^4 d a share of L would be wider than the loop.
      double lo[2] = {joint[0].first, joint[0].second}, hi[2] = {lo[0], lo[1]};
      for (const auto& [x, y] : joint) {
        lo[0] = std::min(lo[0], x), hi[0] = std::max(hi[0], x);
        lo[1] = std::min(lo[1], y), hi[1] = std::max(hi[1], y);
      }
      const double span = std::max(hi[0] - lo[0], hi[1] - lo[1]);
      ModePath best;
      const double tolerances[] = {0.004, 0.0015, 0.0005, 0.0};
      for (size_t attempt = 0; attempt < std::size(tolerances); ++attempt) {
        const double tol = tolerances[attempt];
        // Douglas-Peucker (apps/edges/plot's); none at the last attempt: every point kept. The kept
        // points are points of the masked path, so the polyline between them stays in the limits
        // (a box: convex).
        std::vector<size_t> kept;
        if (tol > 0) kept = plot::douglas_peucker(joint, tol * span);
        else
          for (size_t i = 0; i < joint.size(); ++i) kept.push_back(i);
        std::vector<std::array<mpq_class, 3>> poly = {Pq};
        for (size_t i : kept) {
          if (i == 0 || i + 1 == joint.size()) continue;  // the ends are the joint point itself
          std::array<mpq_class, 3> v = {req.L1, decimal6_within(joint[i].first, keep, 1),
                                        decimal6_within(joint[i].second, keep, 2)};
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
                  {int(ci) + 1, wn, mid_double(res.cusps.cusps[ci].L2), mid_double(res.cusps.cusps[ci].L3)});
          }
          set_leg_ranges(&mp, req.limits);
          *out = std::move(mp);
          return true;
        }
        if (best.why.empty() || best.vertices.empty()) best = std::move(mp);
      }
      *why = "a path was planned on the pose grid but its certification failed (" + best.why + ")";
      return false;
    };
    ModePath mp;
    std::string why;
    if (search(grid, req.limits, &mp, &why)) {
      if (mp.within_limits) {
        res.paths.push_back(std::move(mp));
        continue;
      }
      std::string leaves;  // not expected: its vertices are kept in the limits
      set_leg_ranges(&mp, req.limits, &leaves);
      why = "the path certified on the masked grid leaves the limits (" + leaves + ")";
    }
    if (!masked) {
      join_or_report(g, req, &res, I, J, why);
      continue;
    }
    // Not joined inside the limits: is it the limits? The slice's whole grid, the vertices free.
    if (!whole) {
      step = "building the planning grid without the limits";
      whole = make_grid(k, L1d, req.grid);
    }
    ModePath free_path;
    std::string free_why;
    const bool joined_free = search(*whole, none, &free_path, &free_why);
    std::string leaves;
    if (joined_free) set_leg_ranges(&free_path, req.limits, &leaves);
    if (joined_free && free_path.within_limits) {  // a path the mask missed, inside the limits after all
      res.paths.push_back(std::move(free_path));
      continue;
    }
    const std::string reason =
        "inside the joint limits (" + req.limits.describe() + "): " + why + "; without the limits: " +
        (joined_free ? "a certified path of the slice joins them (" + std::to_string(free_path.vertices.size()) +
                           " vertices, " + std::to_string(free_path.steps) + " certified steps) but it leaves the limits (" +
                           leaves + ")"
                     : free_why);
    join_or_report(g, req, &res, I, J, reason, joined_free);
  }
}

}  // namespace

PathResult plan_paths(const Geometry& g, const PathRequest& req, const DkResult* dk) {
  const mpq_class* point[3] = {&req.L1, &req.L2, &req.L3};
  for (int i = 0; i < 3; ++i) require_within(req.limits, i, *point[i], exact_decimal_or_fraction(*point[i]), "L");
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
  res.elapsed_ms = ms_since(t0);
  return res;
}

}  // namespace cuspidal
