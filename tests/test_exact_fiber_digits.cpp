// Cusps on exact fibers (a rational t1, theta1 = pi, the root of a removed factor, alpha = 0 or
// pi) reach the digits asked, tag [cusps][digits]. The point's coordinates are algebraic, so the
// engine recomputes them from their exact description at each precision; here every printed
// value (the text `cusps --json` writes) is checked by routes of the test's own:
//  * the printed pose (theta1, alpha) put into the leg equations in MPFR (the platform written
//    from the six design numbers) gives the printed L2, L3;
//  * the printed pose satisfies both equations of a cusp in MPFR: det dF = 0 for the pose map
//    F = (L2^2, L3^2) (dF written out here), and Whitney's condition grad(det dF) . k = 0 for
//    the kernel k of dF (grad by central differences far below the digits);
//  * the 30- and 60-digit prints agree with the 200-digit one to one unit of their last digit,
//    and every value carries the number of digits asked (or is 0);
//  * a pose moved by 1e-12 fails the cusp check (the check is not vacuous) where no leg is
//    nearly 0.
#include <mpfr.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "apps/analyses/engine/cusp_engine.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "mpfr_real.hpp"
#include "roots/arb_util.hpp"

using namespace cuspidal;
using namespace cuspidal_test;

namespace {

double d(const M& a) { return a.d(); }

// The design in MPFR, from its six numbers' text (platform B3 at (p, q) in the frame of B1B2).
struct Design {
  M a2, a3x, a3y, d1, p, q, L1;
  Design(const Geometry& g, const std::string& L1_text) {
    const auto& t = g.input().text;
    auto num = [](const std::string& s) {  // "15/2" or a decimal
      const size_t slash = s.find('/');
      return slash == std::string::npos ? M(s) : M(s.substr(0, slash)) / M(s.substr(slash + 1));
    };
    a2 = num(t[0]), a3x = num(t[1]), a3y = num(t[2]), d1 = num(t[3]);
    const M d2 = num(t[4]), d3 = num(t[5]);
    p = (d1 * d1 + d3 * d3 - d2 * d2) / (M("2") * d1);
    q = msqrt(d3 * d3 - p * p);
    L1 = num(L1_text);
  }
  // B2 - A2 and B3 - A3, and their derivatives in theta1 and alpha.
  void legs(const M& th, const M& al, M v2[2], M v3[2], M v2t[2], M v2a[2], M v3t[2], M v3a[2]) const {
    const M c1 = mcos(th), s1 = msin(th), ca = mcos(al), sa = msin(al);
    const M x1 = L1 * c1, y1 = L1 * s1;
    v2[0] = x1 + d1 * ca - a2, v2[1] = y1 + d1 * sa;
    v3[0] = x1 + p * ca - q * sa - a3x, v3[1] = y1 + p * sa + q * ca - a3y;
    const M zero;
    v2t[0] = zero - y1, v2t[1] = x1;
    v3t[0] = v2t[0], v3t[1] = v2t[1];
    v2a[0] = zero - d1 * sa, v2a[1] = d1 * ca;
    v3a[0] = zero - p * sa - q * ca, v3a[1] = p * ca - q * sa;
  }
  // dF of F = (|B2 - A2|^2, |B3 - A3|^2) in (theta1, alpha).
  void dF(const M& th, const M& al, M J[2][2]) const {
    M v2[2], v3[2], v2t[2], v2a[2], v3t[2], v3a[2];
    legs(th, al, v2, v3, v2t, v2a, v3t, v3a);
    const M two("2");
    J[0][0] = two * (v2[0] * v2t[0] + v2[1] * v2t[1]);
    J[0][1] = two * (v2[0] * v2a[0] + v2[1] * v2a[1]);
    J[1][0] = two * (v3[0] * v3t[0] + v3[1] * v3t[1]);
    J[1][1] = two * (v3[0] * v3a[0] + v3[1] * v3a[1]);
  }
  M det_dF(const M& th, const M& al) const {
    M J[2][2];
    dF(th, al, J);
    return J[0][0] * J[1][1] - J[0][1] * J[1][0];
  }
  void lengths(const M& th, const M& al, M* L2, M* L3) const {
    M v2[2], v3[2], v2t[2], v2a[2], v3t[2], v3a[2];
    legs(th, al, v2, v3, v2t, v2a, v3t, v3a);
    *L2 = msqrt(v2[0] * v2[0] + v2[1] * v2[1]);
    *L3 = msqrt(v3[0] * v3[0] + v3[1] * v3[1]);
  }
  // Whitney's cusp condition: grad(det dF) . k, k = (-dF_i,alpha, dF_i,theta1) from the longer
  // row i of dF (the kernel's direction where det dF = 0).
  M whitney(const M& th, const M& al, const M& h) const {
    M J[2][2];
    dF(th, al, J);
    const M n0 = J[0][0] * J[0][0] + J[0][1] * J[0][1], n1 = J[1][0] * J[1][0] + J[1][1] * J[1][1];
    const int r = n1 <= n0 ? 0 : 1;
    const M two("2");
    const M gt = (det_dF(th + h, al) - det_dF(th - h, al)) / (two * h);
    const M ga = (det_dF(th, al + h) - det_dF(th, al - h)) / (two * h);
    return gt * (M() - J[r][1]) + ga * J[r][0];
  }
};

struct Printed {
  std::string theta1, alpha, L2, L3;
};

std::vector<Printed> printed(const CuspReport& r, int digits) {
  std::vector<Printed> out;
  for (const auto& c : r.cusps)
    out.push_back({format_value(c.theta1, digits), format_value(c.alpha, digits), format_value(c.L2, digits),
                   format_value(c.L3, digits)});
  return out;
}

// Significant digits of a printed value ("0" has none).
int significant(const std::string& s) {
  int n = 0;
  bool lead = true;
  for (char ch : s) {
    if (ch == 'e') break;
    if (ch < '0' || ch > '9') continue;
    if (lead && ch == '0') continue;
    lead = false;
    ++n;
  }
  return n;
}

// One unit of the last printed digit of s (digits significant ones).
M ulp(const std::string& s, int digits) {
  const M x = mabs(M(s));
  const long e = long(std::floor(std::log10(d(x))));
  return pow10(e - digits + 1);
}

void check_slice(const char* spec, const char* L1_text) {
  INFO(spec << " at L1 = " << L1_text);
  const Geometry g = resolve_geometry(spec);
  const mpq_class L1 = parse_exact_number(L1_text, "L1");
  std::vector<std::vector<Printed>> runs;
  MpfrBits bits(256);  // set per run below, restored for the other tests
  const int asked[] = {30, 60, 200};
  for (int digits : asked) {
    INFO("--digits " << digits);
    CuspOptions opt;
    opt.digits = digits;
    const CuspReport r = compute_cusps(g, L1, L1_text, opt);
    CHECK(r.certified);
    for (const auto& why : r.uncertified_reasons) FAIL_CHECK(why);
    REQUIRE(!r.cusps.empty());
    runs.push_back(printed(r, digits));
    bits.set(mpfr_prec_t(4 * 3.33 * digits + 128));
    const Design D(g, L1_text);
    const M scale(20.0);  // about the size of every design here (lengths up to ~30)
    const M tol_len = pow10(-(digits - 4)) * scale;
    const M tol_det = pow10(-(digits - 5)) * scale * scale * scale * scale;
    const M tol_whitney = pow10(-(digits - 6)) * scale * scale * scale * scale * scale * scale;
    const M h = pow10(-2 * digits);
    for (const auto& c : runs.back()) {
      INFO("cusp theta1 = " << c.theta1 << ", alpha = " << c.alpha << ", L2 = " << c.L2 << ", L3 = " << c.L3);
      for (const std::string* v : {&c.theta1, &c.alpha, &c.L2, &c.L3})
        if (*v != "0") CHECK(significant(*v) == digits);
      const M th(c.theta1), al(c.alpha);
      M L2, L3;
      D.lengths(th, al, &L2, &L3);
      CHECK(mabs(L2 - M(c.L2)) <= tol_len);
      CHECK(mabs(L3 - M(c.L3)) <= tol_len);
      CHECK(mabs(D.det_dF(th, al)) <= tol_det);
      CHECK(mabs(D.whitney(th, al, h)) <= tol_whitney);
      // moved off the cusp, the same checks fail (where no leg is nearly 0: there dF's second
      // row is itself tiny, and so are both equations near the point)
      if (M("0.001") <= L2 && M("0.001") <= L3) {
        const M moved = th + pow10(-12);
        CHECK_FALSE((mabs(D.det_dF(moved, al)) <= tol_det && mabs(D.whitney(moved, al, h)) <= tol_whitney));
      }
    }
  }
  // The shorter prints are the 200-digit values to one unit of their last digit.
  bits.set(2800);
  REQUIRE(runs[0].size() == runs[2].size());
  REQUIRE(runs[1].size() == runs[2].size());
  for (int k = 0; k < 2; ++k)
    for (size_t i = 0; i < runs[k].size(); ++i) {
      const Printed &a = runs[k][i], &b = runs[2][i];
      for (const auto& [x, y] : {std::pair{a.theta1, b.theta1}, {a.alpha, b.alpha}, {a.L2, b.L2}, {a.L3, b.L3}}) {
        INFO(x << " against " << y);
        if (x == "0" || y == "0") {
          CHECK(x == y);
          continue;
        }
        CHECK(mabs(M(x) - M(y)) <= ulp(x, asked[k]) * M(1.01));
      }
    }
}

}  // namespace

TEST_CASE("exact-fiber cusps reach 30, 60 and 200 digits: t1 = 1/7, alpha = pi (15/2,0,10,3,5,4 at L1 = 14)",
          "[cusps][digits]") {
  check_slice("15/2,0,10,3,5,4", "14");
}

TEST_CASE("exact-fiber cusps reach 30, 60 and 200 digits: special lines of a similar and a congruent design",
          "[cusps][digits]") {
  check_slice("12,6,8,6,5,5", "5");
  check_slice("12,6,8,6,5,5", "15");
  check_slice("5,16/5,12/5,5,3,4", "9");
}

TEST_CASE("exact-fiber cusps reach 30, 60 and 200 digits: roots of removed factors of a nearly special design",
          "[cusps][digits]") {
  check_slice("12,6.001,8,6,5,5", "5.000600031998080952754955893736");
}
