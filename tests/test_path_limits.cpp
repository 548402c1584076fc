// Paths and curves of a bounded robot (`path --limits`, `curves --limits`; docs/limits.md), tag
// [path_limits]. Every check is made by a route independent of the planner and its tracker:
//  * each vertex's exact joint values lie in the closed ranges (the test's own bounds), and its
//    reported pose put into the leg equations in 256-bit MPFR (the platform written here from
//    the design's side lengths) gives them back;
//  * every segment is resampled (400 points) by the test's own double Newton tracker from the
//    vertex's pose; at each point the legs are evaluated from the pose in 256-bit MPFR and must
//    lie in the ranges, Eq. 6 (the paper's leg-angle form) keeps the start's sign, and the
//    tracker arrives at the next vertex's pose; the ends are the requested modes of
//    direct_kinematics and no other;
//  * the reported leg ranges hold every resampled leg and lie in the ranges; the tracker's leg
//    enclosures hold every resampled leg;
//  * the box that the path without limits is shown (by the same resampling) to violate;
//  * a box that makes the pair unreachable: not joined, not claimed unreachable either, with the
//    reason naming the limit the path found without them leaves.
// zein2006 at L = (14.98, 17.106, 18.792), modes 2 -> 3: the path without limits goes once
// around cusp #4 (31.276, 16.178), out to L2 = 40 (docs/paths.md).
#include <mpfr.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <string>

#include "apps/analyses/curves/curves_limits.hpp"
#include "apps/analyses/curves/curves_product.hpp"
#include "apps/analyses/path/path_planner.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "apps/edges/io/limits_input.hpp"
#include "mpfr_real.hpp"
#include "roots/direct_kinematics.hpp"

using namespace cuspidal;
using namespace cuspidal_test;

namespace {

double mid_d(const Arb& x) { return arf_get_d(arb_midref(x.get()), ARF_RND_NEAR); }

std::string arb_str(const Arb& a) {
  char* s = arb_get_str(a.get(), 30, ARB_STR_NO_RADIUS);
  std::string r(s);
  flint_free(s);
  return r;
}

std::string dstr(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

// The legs L1, L2, L3 of the pose (theta1, alpha) at leg length L1 (256-bit MPFR), from the six
// design numbers' text.
void legs_mpfr(const Geometry& g, const M& l1, const std::string& t1, const std::string& al, M L[3]) {
  const auto& t = g.input().text;
  const M a2(t[0]), a3x(t[1]), a3y(t[2]), d1(t[3]), d2(t[4]), d3(t[5]);
  const M p = (d1 * d1 + d3 * d3 - d2 * d2) / (M("2") * d1);
  const M q = msqrt(d3 * d3 - p * p);
  const M th(t1), a(al);
  const M x1 = l1 * mcos(th), y1 = l1 * msin(th), ca = mcos(a), sa = msin(a);
  const M x2 = x1 + d1 * ca - a2, y2 = y1 + d1 * sa;
  const M x3 = x1 + p * ca - q * sa - a3x, y3 = y1 + p * sa + q * ca - a3y;
  L[0] = msqrt(x1 * x1 + y1 * y1);
  L[1] = msqrt(x2 * x2 + y2 * y2);
  L[2] = msqrt(x3 * x3 + y3 * y3);
}

// The test's own double kinematics: a Newton tracker and Eq. 6 in the paper's leg-angle form.
struct Kin {
  double a2, a3x, a3y, d1, p, q;
  explicit Kin(const Geometry& g) {
    a2 = g.a2().get_d(), a3x = g.a3x().get_d(), a3y = g.a3y().get_d(), d1 = g.d1().get_d();
    const double d2 = g.d2().get_d(), d3 = g.d3().get_d();
    p = (d1 * d1 + d3 * d3 - d2 * d2) / (2 * d1);
    q = std::sqrt(d3 * d3 - p * p);
  }
  void B(double L1, double t1, double al, double b[3][2]) const {
    b[0][0] = L1 * std::cos(t1), b[0][1] = L1 * std::sin(t1);
    b[1][0] = b[0][0] + d1 * std::cos(al), b[1][1] = b[0][1] + d1 * std::sin(al);
    b[2][0] = b[0][0] + p * std::cos(al) - q * std::sin(al), b[2][1] = b[0][1] + p * std::sin(al) + q * std::cos(al);
  }
  double eq6(double L1, double t1, double al) const {
    double b[3][2];
    B(L1, t1, al, b);
    const double th1 = std::atan2(b[0][1], b[0][0]);
    const double th2 = std::atan2(b[1][1], b[1][0] - a2);
    const double th3 = std::atan2(b[2][1] - a3y, b[2][0] - a3x);
    return a2 * std::sin(th2) * std::sin(th3 - th1) + (a3x * std::sin(th3) - a3y * std::cos(th3)) * std::sin(th1 - th2);
  }
  // Newton on (|B2 - A2| - L2, |B3 - A3| - L3) with a finite-difference Jacobian.
  bool newton(double L1, double L2, double L3, double* x) const {
    auto F = [&](double t, double a, double* f) {
      double b[3][2];
      B(L1, t, a, b);
      f[0] = std::hypot(b[1][0] - a2, b[1][1]) - L2;
      f[1] = std::hypot(b[2][0] - a3x, b[2][1] - a3y) - L3;
    };
    for (int it = 0; it < 50; ++it) {
      double f[2], ft[2], fa[2];
      const double h = 1e-7;
      F(x[0], x[1], f);
      if (std::abs(f[0]) + std::abs(f[1]) < 1e-12) return true;
      F(x[0] + h, x[1], ft);
      F(x[0], x[1] + h, fa);
      const double j00 = (ft[0] - f[0]) / h, j10 = (ft[1] - f[1]) / h, j01 = (fa[0] - f[0]) / h, j11 = (fa[1] - f[1]) / h;
      const double det = j00 * j11 - j01 * j10;
      if (det == 0) return false;
      x[0] -= (j11 * f[0] - j01 * f[1]) / det;
      x[1] -= (-j10 * f[0] + j00 * f[1]) / det;
    }
    return false;
  }
};

double angle_gap(double a, double b) { return std::abs(std::remainder(a - b, 2 * M_PI)); }

// The test's own box: exact bounds per leg (an absent upper bound: none).
struct Box {
  mpq_class lo[3] = {0, 0, 0};
  bool has_hi[3] = {false, false, false};
  mpq_class hi[3];
  bool contains(int i, const mpq_class& x) const { return x >= lo[i] && (!has_hi[i] || x <= hi[i]); }
  // within 1e-9 of the range (a value evaluated from a double pose)
  bool holds(int i, double x) const {
    return x >= lo[i].get_d() - 1e-9 && (!has_hi[i] || x <= hi[i].get_d() + 1e-9);
  }
};

struct Resampled {
  double min[3] = {1e300, 1e300, 1e300}, max[3] = {-1e300, -1e300, -1e300};
  bool within = true;  // every resampled leg in the box
};

// The path resampled by the test's own tracker (400 points a segment), the legs evaluated from the
// pose at 256-bit MPFR; Eq. 6 keeps its sign, the next vertex's pose is met. `box` null: only the
// legs' extent is measured.
Resampled resample(const Geometry& g, const ModePath& p, const Box* box) {
  const Kin k(g);
  Resampled out;
  const auto& s = p.vertices.front();
  const int sign = k.eq6(s.L1.get_d(), mid_d(s.theta1), mid_d(s.alpha)) > 0 ? 1 : -1;
  for (size_t i = 0; i + 1 < p.vertices.size(); ++i) {
    const auto& a = p.vertices[i];
    const auto& b = p.vertices[i + 1];
    double x[2] = {mid_d(a.theta1), mid_d(a.alpha)};
    const int n = 400;
    bool ok = true;
    for (int j = 0; j <= n && ok; ++j) {
      const mpq_class t(j, n);
      const mpq_class Lq[3] = {a.L1 + t * (b.L1 - a.L1), a.L2 + t * (b.L2 - a.L2), a.L3 + t * (b.L3 - a.L3)};
      double y[2] = {x[0], x[1]};
      if (j > 0) ok = k.newton(Lq[0].get_d(), Lq[1].get_d(), Lq[2].get_d(), y) && std::abs(y[0] - x[0]) + std::abs(y[1] - x[1]) < 0.1;
      x[0] = y[0], x[1] = y[1];
      if (!ok) break;
      if ((k.eq6(Lq[0].get_d(), x[0], x[1]) > 0 ? 1 : -1) != sign) {
        FAIL_CHECK("Eq. 6 changes sign on segment " << i + 1 << " at s = " << j << "/" << n);
        ok = false;
        break;
      }
      M L[3];
      legs_mpfr(g, of(Lq[0]), dstr(x[0]), dstr(x[1]), L);
      for (int leg = 0; leg < 3; ++leg) {
        const double v = L[leg].d();
        INFO("segment " << i + 1 << ", s = " << j << "/" << n << ", leg L" << leg + 1 << " = " << v);
        // the pose is on the path: its legs are the interpolated joint values
        CHECK(std::abs((L[leg] - of(Lq[leg])).d()) < 1e-8);
        out.min[leg] = std::min(out.min[leg], v);
        out.max[leg] = std::max(out.max[leg], v);
        if (box && !box->holds(leg, v)) {
          out.within = false;
          FAIL_CHECK("leg L" << leg + 1 << " = " << v << " leaves the box");
        }
        if (!box) continue;
        // the tracker's leg enclosure holds it
        REQUIRE(p.has_leg_enclosures);
        Arf lo, hi;
        arb_get_lbound_arf(lo.get(), p.leg_enclosures[leg].get(), 64);
        arb_get_ubound_arf(hi.get(), p.leg_enclosures[leg].get(), 64);
        CHECK(arf_get_d(lo.get(), ARF_RND_FLOOR) <= v + 1e-9);
        CHECK(arf_get_d(hi.get(), ARF_RND_CEIL) >= v - 1e-9);
      }
    }
    INFO("segment " << i + 1);
    CHECK(ok);
    CHECK(angle_gap(x[0], mid_d(b.theta1)) + angle_gap(x[1], mid_d(b.alpha)) < 1e-7);
  }
  return out;
}

// A certified path within the box: its vertices (exact, and their MPFR poses), its resampling,
// its ends, its reported ranges.
Resampled check_within(const Geometry& g, const mpq_class L[3], const DkResult& dk, int from, const ModePath& p,
                       const Box& box) {
  INFO("path " << from << " -> " << p.to_mode);
  REQUIRE(p.certified);
  CHECK(p.within_limits);
  REQUIRE(p.vertices.size() >= 3);
  for (const auto* v : {&p.vertices.front(), &p.vertices.back()}) {
    CHECK(v->L1 == L[0]);
    CHECK(v->L2 == L[1]);
    CHECK(v->L3 == L[2]);
  }
  for (const auto& v : p.vertices) {
    const mpq_class* Lv[3] = {&v.L1, &v.L2, &v.L3};
    M legs[3];
    legs_mpfr(g, of(v.L1), arb_str(v.theta1), arb_str(v.alpha), legs);
    for (int i = 0; i < 3; ++i) {
      CHECK(box.contains(i, *Lv[i]));
      CHECK(std::abs((legs[i] - of(*Lv[i])).d()) < 1e-9);
    }
  }
  const auto& s = p.vertices.front();
  const auto& e = p.vertices.back();
  for (int m = 0; m < int(dk.poses.size()); ++m) {
    const double ds = angle_gap(mid_d(s.theta1), mid_d(dk.poses[m].theta1)) + angle_gap(mid_d(s.alpha), mid_d(dk.poses[m].alpha));
    const double de = angle_gap(mid_d(e.theta1), mid_d(dk.poses[m].theta1)) + angle_gap(mid_d(e.alpha), mid_d(dk.poses[m].alpha));
    if (m == from - 1) CHECK(ds < 1e-10);
    else CHECK(ds > 1e-6);
    if (m == p.to_mode - 1) CHECK(de < 1e-10);
    else CHECK(de > 1e-6);
  }
  const Resampled r = resample(g, p, &box);
  CHECK(r.within);
  for (int i = 0; i < 3; ++i) {
    INFO("leg L" << i + 1 << ": reported [" << p.leg_min[i].get_d() << ", " << p.leg_max[i].get_d() << "], resampled ["
                 << r.min[i] << ", " << r.max[i] << "]");
    CHECK(box.contains(i, p.leg_min[i]));
    CHECK(box.contains(i, p.leg_max[i]));
    CHECK(p.leg_min[i].get_d() <= r.min[i] + 1e-9);
    CHECK(p.leg_max[i].get_d() >= r.max[i] - 1e-9);
  }
  return r;
}

struct Point {
  Geometry g = resolve_geometry("zein2006");
  mpq_class L[3] = {parse_exact_number("14.98", "L1"), parse_exact_number("17.106", "L2"),
                    parse_exact_number("18.792", "L3")};
  DkResult dk = direct_kinematics(g, L[0], L[1], L[2], 20);
  PathRequest request(const std::string& limits) const {
    PathRequest req;
    req.L1 = L[0], req.L2 = L[1], req.L3 = L[2];
    req.L1_text = "14.98";
    req.from_mode = 2;
    req.to_mode = 3;
    if (!limits.empty()) req.limits = parse_limits(limits);
    return req;
  }
};

}  // namespace

TEST_CASE("path --limits: a box the path without limits leaves, joined inside it", "[path_limits]") {
  const Point P;
  REQUIRE(P.dk.poses.size() == 6);
  // without limits: the path goes out to L2 > 35 (the test's own resampling says so)
  const PathResult free = plan_paths(P.g, P.request(""));
  REQUIRE(free.paths.size() == 1);
  const Resampled fr = resample(P.g, free.paths[0], nullptr);
  INFO("without limits: L2 in [" << fr.min[1] << ", " << fr.max[1] << "], L3 in [" << fr.min[2] << ", " << fr.max[2] << "]");
  CHECK(fr.max[1] > 35);
  // inside L2 <= 35: another loop around cusp #4, every leg inside
  Box box;
  box.has_hi[1] = true, box.hi[1] = 35;
  const PathResult r = plan_paths(P.g, P.request("L2=0..35"));
  REQUIRE(r.paths.size() == 1);
  CHECK(r.unreachable.empty());
  const Resampled in = check_within(P.g, P.L, P.dk, 2, r.paths[0], box);
  INFO("inside L2 <= 35: L2 in [" << in.min[1] << ", " << in.max[1] << "]");
  CHECK(in.max[1] > 31.276);  // around cusp #4 (31.276, 16.178)
  bool around4 = false;
  for (const auto& c : r.paths[0].cusps_encircled) around4 = around4 || (c.cusp == 4 && c.winding != 0);
  CHECK(around4);
}

TEST_CASE("path --limits: a box wide enough holds the path, every leg bounded", "[path_limits]") {
  const Point P;
  Box box;
  const int lo[3] = {10, 5, 5}, hi[3] = {20, 45, 40};
  for (int i = 0; i < 3; ++i) box.lo[i] = lo[i], box.has_hi[i] = true, box.hi[i] = hi[i];
  const PathResult r = plan_paths(P.g, P.request("L1=10..20,L2=5..45,L3=5..40"));
  REQUIRE(r.paths.size() == 1);
  check_within(P.g, P.L, P.dk, 2, r.paths[0], box);
  CHECK(r.paths[0].leg_min[0] == P.L[0]);  // L1 constant in the slice
  CHECK(r.paths[0].leg_max[0] == P.L[0]);
}

TEST_CASE("path --limits: a box that leaves no loop around the cusp: not joined, the reason says why", "[path_limits]") {
  const Point P;
  const PathResult r = plan_paths(P.g, P.request("L2=0..30"));
  CHECK(r.paths.empty());
  REQUIRE(r.unreachable.size() == 1);
  const Unreachable& u = r.unreachable[0];
  CHECK(u.mode == 3);
  CHECK(!u.certified);  // not proved unreachable within the limits either
  CHECK(u.joined_without_limits);
  INFO(u.reason);
  CHECK(u.reason.find("L2 up to ") != std::string::npos);
  CHECK(u.reason.find("> 30") != std::string::npos);
  CHECK(u.reason.find("not proved either way") != std::string::npos);
  CHECK(!r.certified());
  // --free-L1 with L1 held in [14.9, 15.1]: every candidate slice L1' lies outside
  PathRequest req = P.request("L1=14.9..15.1,L2=0..30");
  req.free_L1 = true;
  const PathResult f = plan_paths(P.g, req);
  CHECK(f.paths.empty());
  REQUIRE(f.unreachable.size() == 1);
  INFO(f.unreachable[0].reason);
  CHECK(f.unreachable[0].reason.find("L1' = 14.6804: outside the limits L1 in [14.9, 15.1]") != std::string::npos);
}

TEST_CASE("path --limits: --free-L1 changes L1 inside its range", "[path_limits]") {
  const Point P;
  PathRequest req = P.request("L1=14..16,L2=0..30");
  req.free_L1 = true;
  const PathResult r = plan_paths(P.g, req);
  REQUIRE(r.paths.size() == 1);
  const ModePath& p = r.paths[0];
  CHECK(p.changes_L1);
  Box box;
  box.lo[0] = 14, box.has_hi[0] = true, box.hi[0] = 16, box.has_hi[1] = true, box.hi[1] = 30;
  check_within(P.g, P.L, P.dk, 2, p, box);
}

TEST_CASE("path --limits: a joint point outside the limits is bad input", "[path_limits]") {
  const Point P;
  for (const char* spec : {"L1=15..16", "L2=0..17", "L3=19..20"}) {
    INFO(spec);
    try {
      plan_paths(P.g, P.request(spec));
      FAIL("no InputError");
    } catch (const InputError& e) {
      CHECK(e.field() == "L");
    }
  }
}

TEST_CASE("curves --limits: the cusps and regions inside the box, by the poses' own legs", "[path_limits]") {
  // zein2006, slice L1 = 14.98 (6 cusps), box L2 in [5, 30], L3 in [2, 28]: a cusp is inside when
  // the legs of its pose, evaluated here in MPFR, lie in the box; a region's sample inside the box.
  const Geometry g = resolve_geometry("zein2006");
  CurvesRequest req;
  req.geometry_spec = "zein2006";
  req.L1_text = "14.98";
  req.limits = parse_limits("L2=5..30,L3=2..28");
  const mpq_class L1 = parse_exact_number("14.98", "L1");
  const CurvesProduct p = make_curves(g, L1, req);
  REQUIRE(p.cusps.certified);
  REQUIRE(p.cusps.cusps.size() == 6);
  REQUIRE(p.cusp_limits.cusps.size() == 6);
  CHECK(p.cusp_limits.decided());
  int inside = 0;
  for (size_t k = 0; k < 6; ++k) {
    M legs[3];
    legs_mpfr(g, of(L1), arb_str(p.cusps.cusps[k].theta1), arb_str(p.cusps.cusps[k].alpha), legs);
    const double L2 = legs[1].d(), L3 = legs[2].d();
    // no cusp of this slice is within 1e-3 of a bound: doubles of the MPFR legs decide here
    for (double b : {5.0, 30.0}) CHECK(std::abs(L2 - b) > 1e-3);
    for (double b : {2.0, 28.0}) CHECK(std::abs(L3 - b) > 1e-3);
    const bool in = L2 >= 5 && L2 <= 30 && L3 >= 2 && L3 <= 28;
    INFO("cusp " << k + 1 << " at (" << L2 << ", " << L3 << ")");
    CHECK((p.cusp_limits.cusps[k].within == Within::Yes) == in);
    CHECK((p.cusp_limits.cusps[k].within == Within::No) == !in);
    inside += in;
  }
  CHECK(p.cusp_limits.count_within == inside);
  CHECK(inside == 2);  // #2 (17.989, 26.446) and #6 (13.851, 6.260)
  // regions: the box's edges cut them, so a sample inside the box and one outside are different
  // regions; the 6-mode region around (17.1, 18.8) is inside, the outer 0-mode region is not
  int in_regions = 0;
  bool six_inside = false;
  for (const auto& r : p.regions) {
    const double x = std::stod(r.L2_text), y = std::stod(r.L3_text);
    const bool in = x >= 5 && x <= 30 && y >= 2 && y <= 28;
    CHECK(region_within_limits(req.limits, r) == in);
    in_regions += in;
    if (r.count == 6) six_inside = in;
  }
  CHECK(six_inside);
  CHECK(in_regions >= 8);
  // the box's edges are walls: more regions than the curves alone cut out
  CurvesRequest plain = req;
  plain.limits = JointLimits{};
  const CurvesProduct q = make_curves(g, L1, plain);
  INFO(p.regions.size() << " regions with the box, " << q.regions.size() << " without");
  CHECK(p.regions.size() > q.regions.size());
}
