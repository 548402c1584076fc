// Non-singular assembly-mode changing paths (apps/analyses/path), tag [path]. Every check is made by a
// route independent of the planner and its certified tracker:
//  * each vertex's reported pose is put into the leg equations in 256-bit MPFR (the platform
//    written here from the geometry's side lengths) and must give the vertex's L2, L3;
//  * every segment is resampled densely by a plain double Newton tracker (written here) from the
//    vertex's pose: Eq. 6 in the paper's form (leg angles, a2 s2 s31 + (a3x s3 - a3y c3) s12,
//    the sign of det J on assembled poses) keeps one sign all along and the tracker arrives at
//    the next vertex's pose;
//  * the two ends are the requested direct-kinematics solutions (roots/direct_kinematics) and no
//    other one;
//  * the set of joined modes is the set of modes whose Eq. 6 sign (computed here) equals the
//    start's, and the others are certified unreachable;
//  * a polyline through a fold of the tracked solution is refused by the certifier.
#include <mpfr.h>

#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <string>
#include <thread>

#include "apps/edges/io/geometry_input.hpp"
#include "apps/analyses/path/path_figures.hpp"
#include "apps/analyses/path/path_planner.hpp"
#include "roots/direct_kinematics.hpp"
#include "mpfr_real.hpp"

using namespace cuspidal;
using namespace cuspidal_test;

namespace {

double mid_d(const Arb& x) { return arf_get_d(arb_midref(x.get()), ARF_RND_NEAR); }


// L2 and L3 of the pose (theta1, alpha) at leg length L1, from the six design numbers' text.
void legs_mpfr(const Geometry& g, const mpq_class& L1, const std::string& t1, const std::string& al, M* L2, M* L3) {
  const auto& t = g.input().text;
  const M a2(t[0]), a3x(t[1]), a3y(t[2]), d1(t[3]), d2(t[4]), d3(t[5]);
  const M p = (d1 * d1 + d3 * d3 - d2 * d2) / (M("2") * d1);
  const M q = msqrt(d3 * d3 - p * p);
  const M th(t1), a(al), l1 = of(L1);
  const M x1 = l1 * mcos(th), y1 = l1 * msin(th), ca = mcos(a), sa = msin(a);
  const M x2 = x1 + d1 * ca - a2, y2 = y1 + d1 * sa;
  const M x3 = x1 + p * ca - q * sa - a3x, y3 = y1 + p * sa + q * ca - a3y;
  *L2 = msqrt(x2 * x2 + y2 * y2);
  *L3 = msqrt(x3 * x3 + y3 * y3);
}

// The test's own double kinematics.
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
  // Hadamard's ratio |det J| / (|J_1| |J_2| |J_3|) of the distance Jacobian J = dGamma/dtheta
  // (Gamma: |B2 - B1|^2, |B3 - B2|^2, |B1 - B3|^2 with B_i = A_i + L_i (cos theta_i, sin
  // theta_i)), written here from the pose: row k is the gradient of one side in the leg angles.
  double hadamard(double L1, double t1, double al) const {
    double b[3][2];
    B(L1, t1, al, b);
    const double A[3][2] = {{0, 0}, {a2, 0}, {a3x, a3y}};
    double d[3][2];  // dB_i/dtheta_i = J (B_i - A_i), J the quarter turn
    for (int i = 0; i < 3; ++i) d[i][0] = -(b[i][1] - A[i][1]), d[i][1] = b[i][0] - A[i][0];
    const int side[3][2] = {{0, 1}, {1, 2}, {2, 0}};
    double J[3][3] = {};
    for (int r = 0; r < 3; ++r) {
      const int i = side[r][0], j = side[r][1];
      const double ux = b[i][0] - b[j][0], uy = b[i][1] - b[j][1];
      J[r][i] = 2 * (ux * d[i][0] + uy * d[i][1]);
      J[r][j] = -2 * (ux * d[j][0] + uy * d[j][1]);
    }
    const double det = J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) - J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
                       J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
    double prod = 1;
    for (int r = 0; r < 3; ++r) prod *= std::sqrt(J[r][0] * J[r][0] + J[r][1] * J[r][1] + J[r][2] * J[r][2]);
    return std::abs(det) / prod;
  }
  // Eq. 6 in the paper's form with the leg angles theta_i of A_i B_i.
  double eq6(double L1, double t1, double al) const {
    double b[3][2];
    B(L1, t1, al, b);
    const double th1 = std::atan2(b[0][1], b[0][0]);
    const double th2 = std::atan2(b[1][1], b[1][0] - a2);
    const double th3 = std::atan2(b[2][1] - a3y, b[2][0] - a3x);
    return a2 * std::sin(th2) * std::sin(th3 - th1) + (a3x * std::sin(th3) - a3y * std::cos(th3)) * std::sin(th1 - th2);
  }
  // |det J| / (|J_1| |J_2| |J_3|) with J the distance Jacobian of Eq. 5 as printed (leg angles
  // and lengths of the pose; tests/test_kinematics.cpp checks it against the derived one).
  double normalized_det(double L1, double t1, double al) const {
    double b[3][2];
    B(L1, t1, al, b);
    const double A[3][2] = {{0, 0}, {a2, 0}, {a3x, a3y}};
    double L[3], c[3], sn[3];
    for (int i = 0; i < 3; ++i) {
      const double x = b[i][0] - A[i][0], y = b[i][1] - A[i][1];
      L[i] = std::hypot(x, y), c[i] = x / L[i], sn[i] = y / L[i];
    }
    auto S = [&](int i, int j) { return sn[i] * c[j] - c[i] * sn[j]; };
    const double J[3][3] = {
        {L[0] * (a2 * sn[0] + L[1] * S(0, 1)), L[1] * (L[0] * S(1, 0) - a2 * sn[1]), 0},
        {0, -L[1] * ((a2 - a3x) * sn[1] - L[2] * S(1, 2) + a3y * c[1]),
         L[2] * ((a2 - a3x) * sn[2] - L[1] * S(1, 2) + a3y * c[2])},
        {L[0] * (a3x * sn[0] - L[2] * S(2, 0) - a3y * c[0]), 0, -L[2] * (a3x * sn[2] - L[0] * S(2, 0) - a3y * c[2])}};
    const double det = J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) -
                       J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) + J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
    double prod = 1;
    for (const auto& row : J) prod *= std::sqrt(row[0] * row[0] + row[1] * row[1] + row[2] * row[2]);
    return std::abs(det) / prod;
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
      // (doubles resolve a length L to about 1e-16 L: the leg lengths of 10^4 need the L term)
      if (std::abs(f[0]) + std::abs(f[1]) < 1e-12 + 1e-15 * (L2 + L3)) return true;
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

double angle_gap(double a, double b) {
  const double d = std::remainder(a - b, 2 * M_PI);
  return std::abs(d);
}

std::string angle_str(const Arb& a) {
  char* s = arb_get_str(a.get(), 30, ARB_STR_NO_RADIUS);
  std::string r(s);
  flint_free(s);
  return r;
}

// Returns the least |det J| / (|J_1| |J_2| |J_3|) met by the dense resampling.
double check_path(const Geometry& g, const mpq_class L[3], const DkResult& dk, int from, const ModePath& p) {
  const Kin k(g);
  INFO("path " << from << " -> " << p.to_mode);
  REQUIRE(p.certified);
  REQUIRE(p.vertices.size() >= 3);
  // the loop starts and ends at the joint point, exactly
  for (const auto* v : {&p.vertices.front(), &p.vertices.back()}) {
    CHECK(v->L1 == L[0]);
    CHECK(v->L2 == L[1]);
    CHECK(v->L3 == L[2]);
  }
  // each vertex's pose gives its joint values (MPFR, 256 bits)
  for (const auto& v : p.vertices) {
    CHECK(arb_rel_accuracy_bits(v.theta1.get()) > 40);
    M L2, L3;
    legs_mpfr(g, v.L1, angle_str(v.theta1), angle_str(v.alpha), &L2, &L3);
    CHECK(std::abs((L2 - of(v.L2)).d()) < 1e-9);
    CHECK(std::abs((L3 - of(v.L3)).d()) < 1e-9);
  }
  // the ends are the requested direct-kinematics solutions and no other
  const auto& s = p.vertices.front();
  const auto& e = p.vertices.back();
  for (int m = 0; m < int(dk.poses.size()); ++m) {
    const double dt_s = angle_gap(mid_d(s.theta1), mid_d(dk.poses[m].theta1)) + angle_gap(mid_d(s.alpha), mid_d(dk.poses[m].alpha));
    const double dt_e = angle_gap(mid_d(e.theta1), mid_d(dk.poses[m].theta1)) + angle_gap(mid_d(e.alpha), mid_d(dk.poses[m].alpha));
    if (m == from - 1) CHECK(dt_s < 1e-10);
    else CHECK(dt_s > 1e-6);
    if (m == p.to_mode - 1) CHECK(dt_e < 1e-10);
    else CHECK(dt_e > 1e-6);
  }
  // dense resampling of every segment: Eq. 6 keeps the start's sign, and the tracker meets the
  // next vertex's pose
  // and the certified lower bound of the normalised |det J| is below every value met
  const int sign = k.eq6(L[0].get_d(), mid_d(s.theta1), mid_d(s.alpha)) > 0 ? 1 : -1;
  // the reported min |det J| (normalised) is a positive lower bound of Hadamard's ratio, which
  // the test computes at every resampled pose
  CHECK(p.min_abs_det_normalized > 0);
  double ratio_min = 1;
  double least = 1;
  for (size_t i = 0; i + 1 < p.vertices.size(); ++i) {
    const auto& a = p.vertices[i];
    const auto& b = p.vertices[i + 1];
    double x[2] = {mid_d(a.theta1), mid_d(a.alpha)};
    const int n = 400;
    bool ok = true;
    for (int j = 1; j <= n && ok; ++j) {
      const double t = double(j) / n;
      const double L1 = a.L1.get_d() + t * (b.L1.get_d() - a.L1.get_d());
      const double L2 = a.L2.get_d() + t * (b.L2.get_d() - a.L2.get_d());
      const double L3 = a.L3.get_d() + t * (b.L3.get_d() - a.L3.get_d());
      double y[2] = {x[0], x[1]};
      ok = k.newton(L1, L2, L3, y) && std::abs(y[0] - x[0]) + std::abs(y[1] - x[1]) < 0.1;
      x[0] = y[0], x[1] = y[1];
      if (ok) ratio_min = std::min(ratio_min, k.hadamard(L1, x[0], x[1]));
      const double v = k.eq6(L1, x[0], x[1]);
      if (ok && (v > 0 ? 1 : -1) != sign) {
        ok = false;
        FAIL_CHECK("Eq. 6 changes sign on segment " << i + 1 << " at s = " << t);
      }
      if (ok) least = std::min(least, k.normalized_det(L1, x[0], x[1]));
    }
    INFO("segment " << i + 1);
    CHECK(ok);
    CHECK(angle_gap(x[0], mid_d(b.theta1)) + angle_gap(x[1], mid_d(b.alpha)) < 1e-7);
  }
  INFO("reported bound " << p.min_abs_det_normalized << ", resampled minimum " << ratio_min);
  CHECK(p.min_abs_det_normalized <= ratio_min * (1 + 1e-9));
  CHECK(p.min_abs_det_normalized <= least * (1 + 1e-6));
  return least;
}

void check_point(const std::string& L2, const std::string& L3, int expected_modes, const std::string& L1 = "14.98") {
  const Geometry g = resolve_geometry("zein2006");
  const mpq_class L[3] = {parse_exact_number(L1, "L1"), parse_exact_number(L2, "L2"), parse_exact_number(L3, "L3")};
  const DkResult dk = direct_kinematics(g, L[0], L[1], L[2], 20);
  REQUIRE(dk.certified);
  REQUIRE(!dk.on_singular_curve);
  REQUIRE(int(dk.poses.size()) == expected_modes);
  const Kin k(g);
  std::vector<int> sign;
  for (const auto& pose : dk.poses) sign.push_back(k.eq6(L[0].get_d(), mid_d(pose.theta1), mid_d(pose.alpha)) > 0 ? 1 : -1);
  for (int I = 1; I <= expected_modes; ++I) {
    PathRequest req;
    req.L1 = L[0], req.L2 = L[1], req.L3 = L[2];
    req.L1_text = L1;
    req.from_mode = I;
    const PathResult r = plan_paths(g, req);
    INFO("from mode " << I);
    CHECK(int(r.paths.size() + r.unreachable.size()) == expected_modes - 1);
    for (int J = 1; J <= expected_modes; ++J) {
      if (J == I) continue;
      const ModePath* found = nullptr;
      for (const auto& p : r.paths)
        if (p.to_mode == J) found = &p;
      const Unreachable* u = nullptr;
      for (const auto& x : r.unreachable)
        if (x.mode == J) u = &x;
      INFO("to mode " << J);
      if (sign[J - 1] != sign[I - 1]) {
        REQUIRE(u != nullptr);
        CHECK(u->certified);
        CHECK(found == nullptr);
      } else {
        // the slice's non-singular poses of one sign form one aspect here: a path must exist
        REQUIRE(found != nullptr);
        check_path(g, L, dk, I, *found);
        CHECK(found->min_abs_det_normalized > 0);
        CHECK(found->winding_certified);
        CHECK(!found->cusps_encircled.empty());  // a mode change in a slice goes around a cusp
      }
    }
  }
}

}  // namespace

TEST_CASE("path: zein2006 L1 = 14.98, a point with 6 assembly modes", "[path]") {
  check_point("17.106", "18.792", 6);
}

TEST_CASE("path: zein2006 L1 = 14.98, points with 4 assembly modes", "[path]") {
  check_point("9.797", "6.99", 4);
  check_point("21.978", "23.832", 4);
}

// At (30, 30, 30) a step's row norm of J was the square root of a ball reaching below 0 (NaN),
// and the certified path reported min |det J| (normalised) >= 0. Every mode of three points, the
// paths' bounds checked against the resampled ratio (check_path).
TEST_CASE("path: min |det J| (normalised) is a positive lower bound on every certified path", "[path]") {
  check_point("30", "30", 4, "30");
  check_point("22", "24", 4, "20");
  check_point("25", "25", 4, "25");
}

TEST_CASE("path: the lower bound's text is an exact decimal at or below it, 4 digits, never 0 above 0", "[path]") {
  CHECK(format_lower_bound(0) == "0");
  CHECK(format_lower_bound(0.5) == "0.5");
  CHECK(format_lower_bound(1) == "1");
  CHECK(format_lower_bound(0.0089671234) == "0.008967");
  CHECK(format_lower_bound(0.001) == "0.001");
  CHECK(format_lower_bound(0.0001) == "0.0001");
  CHECK(format_lower_bound(0.00009999) == "9.998e-5");  // the double is 9.99899...e-5
  CHECK(format_lower_bound(2.35987e-7) == "2.359e-7");
  CHECK(format_lower_bound(1e-12) == "9.999e-13");      // the double is 9.99999...e-13
  CHECK(format_lower_bound(std::ldexp(1.0, -20)) == "9.536e-7");
  CHECK(format_lower_bound(std::ldexp(1.0, -40)) == "9.094e-13");
  for (double x : {0.7, 0.04643, 0.002359, 1.5e-5, 3.33e-9, 1e-100, 2.2250738585072014e-308, 4.9406564584124654e-324}) {
    const std::string t = format_lower_bound(x);
    INFO(x << " -> " << t);
    // the text read back exactly: below x, within 1e-3 of it relatively
    std::string num = t, exp = "0";
    if (const size_t e = t.find('e'); e != std::string::npos) num = t.substr(0, e), exp = t.substr(e + 1);
    const size_t dot = num.find('.');
    const std::string digits = dot == std::string::npos ? num : num.substr(0, dot) + num.substr(dot + 1);
    const int scale = int(dot == std::string::npos ? 0 : num.size() - dot - 1) - std::stoi(exp);
    mpz_class p10;
    mpz_ui_pow_ui(p10.get_mpz_t(), 10, (unsigned long)std::abs(scale));
    const mpq_class value = scale >= 0 ? mpq_class(mpz_class(digits, 10), p10) : mpq_class(mpz_class(digits, 10) * p10);
    const mpq_class exact(x);
    CHECK(value > 0);
    CHECK(value <= exact);
    CHECK(value * mpq_class(1001, 1000) > exact);
  }
}

TEST_CASE("path: the certifier refuses a polyline through a fold of the tracked solution", "[path]") {
  // Out from a 6-mode point to a 2-mode point and back: at least four of the six solutions meet a
  // fold on the way, and their tracking must not be certified.
  const Geometry g = resolve_geometry("zein2006");
  const mpq_class L1("749/50");
  const std::vector<std::array<mpq_class, 3>> line = {
      {L1, mpq_class("17106/1000"), mpq_class("18792/1000")},
      {L1, mpq_class("34799/1000"), mpq_class("34896/1000")},
      {L1, mpq_class("17106/1000"), mpq_class("18792/1000")}};
  const DkResult dk = direct_kinematics(g, L1, line[0][1], line[0][2], 20);
  REQUIRE(dk.poses.size() == 6);
  const DkResult far = direct_kinematics(g, L1, line[1][1], line[1][2], 20);
  REQUIRE(far.poses.size() == 2);
  int certified = 0;
  for (int m = 0; m < 6; ++m) {
    const int s = det_sign_at(g, L1, dk.poses[m]);
    REQUIRE(s != 0);
    const ModePath p = track_polyline(g, line, dk.poses[m], s, dk, m);
    if (p.certified) ++certified;
    else CHECK(!p.why.empty());
  }
  CHECK(certified <= 2);
}

TEST_CASE("path: --free-L1 joins two same-sign modes the slice L1 = 27 does not join", "[path]") {
  // zein2006 at (27, 30.857, 2.787), a 4-mode point of the slice L1 = 27: modes 1 and 3 have the
  // same det J sign but the in-slice planner finds no path between them; changing L1 does.
  const Geometry g = resolve_geometry("zein2006");
  const mpq_class L[3] = {mpq_class(27), parse_exact_number("30.857", "L2"), parse_exact_number("2.787", "L3")};
  const DkResult dk = direct_kinematics(g, L[0], L[1], L[2], 20);
  REQUIRE(dk.certified);
  REQUIRE(dk.poses.size() == 4);
  const Kin k(g);
  auto sgn = [&](int m) { return k.eq6(L[0].get_d(), mid_d(dk.poses[m].theta1), mid_d(dk.poses[m].alpha)) > 0 ? 1 : -1; };
  REQUIRE(sgn(0) == sgn(2));
  PathRequest req;
  req.L1 = L[0], req.L2 = L[1], req.L3 = L[2];
  req.L1_text = "27";
  req.from_mode = 1;
  req.to_mode = 3;
  {
    // in the slice: not a certified path, and not claimed unreachable either
    const PathResult r = plan_paths(g, req);
    CHECK(r.paths.empty());
    REQUIRE(r.unreachable.size() == 1);
    CHECK(r.unreachable[0].mode == 3);
    CHECK(!r.unreachable[0].certified);
  }
  req.free_L1 = true;
  const PathResult r = plan_paths(g, req);
  REQUIRE(r.paths.size() == 1);
  const ModePath& p = r.paths[0];
  CHECK(p.to_mode == 3);
  CHECK(p.changes_L1);
  REQUIRE(!p.via_L1.empty());
  const mpq_class L1p = parse_exact_number(p.via_L1, "L1'");
  CHECK(L1p != L[0]);
  // the vertices lie in the slices L1 and L1' only, and some in L1'
  int in_L1p = 0;
  for (const auto& v : p.vertices) {
    CHECK((v.L1 == L[0] || v.L1 == L1p));
    if (v.L1 == L1p) ++in_L1p;
  }
  CHECK(in_L1p >= 3);
  CHECK(p.min_abs_det_normalized > 0);
  // MPFR vertices, dense double resampling with Eq. 6's sign kept (L1 interpolated too), the ends
  check_path(g, L, dk, 1, p);
}

TEST_CASE("path: the tracking's cost follows the conditioning, not the size of the leg lengths", "[path]") {
  // zein2006 at L = (L, L, L), modes 1 -> 3: after scaling every length by 1/L, a nearly
  // degenerate design (platform and base about 17/L). The pose-space picture hardly changes with
  // L, and neither may the certified steps (112 444 steps at L = 1000 and more than 300 s at 10^4
  // when the enclosures of J and det J carried the O(L) width of the legs); the normalised det J
  // shrinks like 1/L, and its certified lower bound must follow it (within a factor 10 of the
  // least value a dense resampling meets).
  const Geometry g = resolve_geometry("zein2006");
  for (const char* text : {"100", "1000", "10000"}) {
    const mpq_class L[3] = {mpq_class(text), mpq_class(text), mpq_class(text)};
    const DkResult dk = direct_kinematics(g, L[0], L[1], L[2], 20);
    REQUIRE(dk.certified);
    REQUIRE(dk.poses.size() == 4);
    PathRequest req;
    req.L1 = L[0], req.L2 = L[1], req.L3 = L[2];
    req.L1_text = text;
    req.from_mode = 1;
    req.to_mode = 3;
    const PathResult r = plan_paths(g, req);
    INFO("L = " << text);
    REQUIRE(r.paths.size() == 1);
    const ModePath& p = r.paths[0];
    CHECK(p.steps < 1000);
    CHECK(p.vertices.size() < 100);
    const double least = check_path(g, L, dk, 1, p);
    CHECK(p.min_abs_det_normalized > least / 10);
    CHECK(p.winding_certified);
    CHECK(!p.cusps_encircled.empty());
  }
}

TEST_CASE("path: a stop request ends the run with the modes not answered undecided", "[path]") {
  const Geometry g = resolve_geometry("zein2006");
  const mpq_class L[3] = {mpq_class("749/50"), parse_exact_number("17.106", "L2"), parse_exact_number("18.792", "L3")};
  const DkResult dk = direct_kinematics(g, L[0], L[1], L[2], 20);
  REQUIRE(dk.poses.size() == 6);
  PathRequest req;
  req.L1 = L[0], req.L2 = L[1], req.L3 = L[2];
  req.L1_text = "14.98";
  req.from_mode = 1;
  {
    // A signal while the first path is tracked: what was answered before it stands (here the
    // modes of the other sign before it in the order), the rest is undecided.
    std::atomic<bool> flag{false};
    const StopToken token(&flag, 0);
    StopScope scope(&token);
    std::string stopped_at;
    req.progress = [&](const std::string& text, double) {
      if (!flag && text.find("segment") != std::string::npos) flag = true, stopped_at = text;
    };
    const PathResult r = plan_paths(g, req, &dk);
    REQUIRE(!stopped_at.empty());
    CHECK(r.stopped == StopToken::Why::Signal);
    CHECK(r.stopped_while.rfind("tracking the path for mode 1 -> ", 0) == 0);
    CHECK(!r.certified());
    REQUIRE(!r.undecided.empty());
    CHECK(r.paths.empty());  // the path being tracked is not among them
    // every mode is answered once: joined, unreachable or undecided
    std::vector<int> seen;
    for (const auto& u : r.unreachable) seen.push_back(u.mode);
    for (const auto& u : r.undecided) {
      seen.push_back(u.mode);
      CHECK(u.reason.find("interrupted") != std::string::npos);
    }
    std::sort(seen.begin(), seen.end());
    CHECK(seen == std::vector<int>({2, 3, 4, 5, 6}));
    for (const auto& u : r.unreachable) CHECK(u.certified);  // only the opposite signs were answered
  }
  {
    // A time limit already reached: stopped at the first stop point (the slice's cusps), every
    // requested mode undecided; the calling thread is left as it was.
    req.progress = nullptr;
    req.to_mode = 3;
    const StopToken token(nullptr, 0.001);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    PathResult r;
    {
      StopScope scope(&token);
      r = plan_paths(g, req, &dk);
    }
    CHECK(r.stopped == StopToken::Why::Time);
    CHECK(r.stopped_while == "computing the cusps of the slice");
    REQUIRE(r.undecided.size() == 1);
    CHECK(r.undecided[0].mode == 3);
    CHECK(r.undecided[0].reason.find("time limit") != std::string::npos);
    CHECK(!r.certified());
    CHECK(current_stop_token() == nullptr);
    // the same request without a stop answers it
    const PathResult full = plan_paths(g, req, &dk);
    CHECK(full.stopped == StopToken::Why::None);
    CHECK(full.certified());
    CHECK(full.undecided.empty());
  }
}

TEST_CASE("path: the certified steps of one polyline are bounded", "[path]") {
  const Geometry g = resolve_geometry("zein2006");
  const mpq_class L1("749/50");
  const std::vector<std::array<mpq_class, 3>> line = {{L1, mpq_class("17106/1000"), mpq_class("18792/1000")},
                                                      {L1, mpq_class("17906/1000"), mpq_class("19592/1000")},
                                                      {L1, mpq_class("17106/1000"), mpq_class("18792/1000")}};
  const DkResult dk = direct_kinematics(g, L1, line[0][1], line[0][2], 20);
  REQUIRE(dk.poses.size() == 6);
  const int s = det_sign_at(g, L1, dk.poses[0]);
  REQUIRE(s != 0);
  const ModePath free_run = track_polyline(g, line, dk.poses[0], s, dk, 0);
  REQUIRE(free_run.certified);
  REQUIRE(free_run.steps > 4);
  CHECK(free_run.samples.size() <= ModePath::kMaxSamples);
  TrackOptions opt;
  opt.max_steps = free_run.steps - 1;
  long reported = 0;
  opt.progress = [&](size_t, size_t segments, long steps) {
    CHECK(segments == 2);
    reported = steps;
  };
  const ModePath capped = track_polyline(g, line, dk.poses[0], s, dk, 0, opt);
  CHECK(!capped.certified);
  CHECK(capped.steps == opt.max_steps);
  CHECK(reported == opt.max_steps);
  CHECK(capped.why.find("more than " + std::to_string(opt.max_steps) + " certified steps") != std::string::npos);
}

TEST_CASE("path: the tracker works under the precision policy (raised while the rounding shows)", "[path]") {
  // The loop 2 -> 3 of the 6-mode point tracked again from a precision far too low for it: the
  // tracker must raise its precision (roots/precision.hpp: doubling, up to the cap) and prove the
  // same path, to the same end, with enclosures that meet the ones of the policy's start.
  const Geometry g = resolve_geometry("zein2006");
  PathRequest req;
  req.L1 = parse_exact_number("14.98", "L1"), req.L2 = parse_exact_number("17.106", "L2");
  req.L3 = parse_exact_number("18.792", "L3"), req.L1_text = "14.98";
  req.from_mode = 2, req.to_mode = 3;
  const PathResult r = plan_paths(g, req);
  REQUIRE(r.paths.size() == 1);
  const ModePath& planned = r.paths[0];
  CHECK(planned.max_prec == precision::kIsolationStart);  // the start suffices: nothing raised
  std::vector<std::array<mpq_class, 3>> line;
  for (const auto& v : planned.vertices) line.push_back({v.L1, v.L2, v.L3});
  const int s = det_sign_at(g, req.L1, r.dk.poses[1]);
  REQUIRE(s == r.det_sign[1]);
  for (slong start : {8, 40}) {  // 8: steps and vertices raise it; 40: the vertices' digits
    TrackOptions opt;
    opt.start_prec = start;
    const TrackedPath low = track_polyline(g, line, r.dk.poses[1], s, r.dk, 2, opt);
    INFO("start " << start << " bits: " << low.why);
    REQUIRE(low.certified);
    CHECK(low.max_prec > start);
    CHECK(low.max_prec <= precision::cap_from(start));
    REQUIRE(low.vertices.size() == planned.vertices.size());
    for (size_t i = 0; i < low.vertices.size(); ++i) {
      CHECK(arb_overlaps(low.vertices[i].theta1.get(), planned.vertices[i].theta1.get()));
      CHECK(arb_overlaps(low.vertices[i].alpha.get(), planned.vertices[i].alpha.get()));
      // as tight as at the start's precision: the reported digits do not depend on the start
      if (i > 0) CHECK(mag_cmp_2exp_si(arb_radref(low.vertices[i].theta1.get()), -60) < 0);
    }
  }
}
