// The exact test of elimination/leg_at_cusp (whether L2^2 or L3^2 equals a rational at a cusp),
// tag [leg_at_cusp], on cusps whose lengths are known in closed form by the test's own
// arithmetic: at alpha = 0 or pi the leg vectors are B1 - A_i + const, so |B_i - A_i|^2 is a
// rational function of cos theta1 and sin theta1, computed here in exact rationals from the
// design's six numbers (not from the slice's integers or its half-angle forms).
//  * 15/2,0,10,3,5,4 at L1 = 14: a cusp at t1 = 1/7, alpha = pi (the 3-4-5 platform): L2 = 49/10,
//    L3 = 84/5;
//  * 26,288/13,120/13,13,5,12 at L1 = 5: a cusp at t1 = -2/3, alpha = 0 (5-12-13): L2 = 12, L3 = 13;
//  * 5,16/5,12/5,5,3,4 at L1 = 9: cusps at t1 = +-1/sqrt(19), alpha = pi: L2^2 = 19, L3 irrational.
// Each is tested with its exact t1 (a linear or quadratic polynomial) and, where t1 is rational,
// with t1 given only as a root of the square-free resultant Res_t(Eq. 6, Eq. 11) of degree ~30
// and a small interval (the test's own isolation): the factor t1* belongs to must be found by
// splitting. A bound off by 10^-40 must differ, as must the other leg.
#include <catch2/catch.hpp>

#include <memory>

#include "elimination/cusp_routes.hpp"
#include "elimination/leg_at_cusp.hpp"
#include "elimination/resultant.hpp"
#include "kinematics/constraints.hpp"
#include "test_geometries.hpp"

using namespace cuspidal;
using namespace cuspidal::elimination;

namespace {

struct Slice {
  Geometry g;
  mpq_class L1;
  ScaledSlice s;
  RouteEquations eq;
  Slice(const std::array<std::string, 6>& spec, const std::string& L1_text)
      : g(cuspidal_test::geometry(spec)), L1(parse_exact_number(L1_text, "L1")), s(ScaledSlice::make(g, L1)) {
    eq = paper_route(s, derive_constraints(s));
  }
  std::shared_ptr<const std::vector<ZwPoly2>> vanishing() const {
    return std::make_shared<const std::vector<ZwPoly2>>(std::vector<ZwPoly2>{eq.curve2, eq.condition2});
  }
};

// sqrt of a rational square (the test's designs have a rational q).
mpq_class rational_sqrt(const mpq_class& x) {
  mpz_class n = sqrt(x.get_num()), d = sqrt(x.get_den());
  REQUIRE(n * n == x.get_num());
  REQUIRE(d * d == x.get_den());
  return mpq_class(n, d);
}

// |B_i - A_i|^2 at (cos theta1, sin theta1) = (c1, s1), alpha = 0 (ca = 1) or pi (ca = -1), in
// rationals: B1 = L1 (c1, s1), B2 = B1 + d1 (ca, 0), B3 = B1 + ca (p, q).
mpq_class leg_squared(const Slice& sl, int leg, const mpq_class& c1, const mpq_class& s1, int ca) {
  const Geometry& g = sl.g;
  const mpq_class x1 = sl.L1 * c1, y1 = sl.L1 * s1;
  mpq_class X, Y;
  if (leg == 2) {
    X = x1 + ca * g.d1() - g.a2();
    Y = y1;
  } else {
    const mpq_class q = rational_sqrt(g.q_squared());
    X = x1 + ca * g.p() - g.a3x();
    Y = y1 + ca * q - g.a3y();
  }
  return X * X + Y * Y;
}

Arb angle_of(const mpq_class& t1, slong prec) { return two_atan(ball(t1, prec), prec); }

Arb pi_ball(slong prec) {
  Arb p;
  arb_const_pi(p.get(), prec);
  return p;
}

ZwPoly linear(const mpz_class& a, const mpz_class& b) {  // a t1 + b
  ZwPoly f;
  f.a.set_coeff(1, a);
  f.a.set_coeff(0, b);
  return f;
}

// The square-free part of Res_t(curve, condition) over Q (the designs here have K = Q).
ZwPoly squarefree_resultant(const Slice& sl) {
  REQUIRE(sl.s.field.is_rational());
  const ZwPoly R = resultant_in_t(sl.eq.curve2, sl.eq.condition2, sl.s.field);
  ZPoly g, q;
  fmpz_poly_gcd(g.get(), R.a.get(), R.a.derivative().get());
  REQUIRE(R.a.divisible_by(g, &q));
  ZwPoly f;
  f.a = q;
  return f;
}

Equality verdict(const Slice& sl, const CuspDescription& d, const Arb& theta1, const Arb& alpha, int leg,
                 const mpq_class& c) {
  const EqualityTest t = leg_squared_equals(sl.s, d, theta1, alpha, leg, c);
  INFO("leg L" << leg << "^2 = " << c.get_str() << ": " << t.why);
  CHECK(!t.why.empty());
  return t.verdict;
}

void check_rational_cusp(const Slice& sl, const mpq_class& t1, int ca) {
  const slong prec = 256;
  const mpq_class c1 = (1 - t1 * t1) / (1 + t1 * t1), s1 = 2 * t1 / (1 + t1 * t1);
  const mpq_class L2sq = leg_squared(sl, 2, c1, s1, ca), L3sq = leg_squared(sl, 3, c1, s1, ca);
  const Arb theta1 = angle_of(t1, prec);
  Arb alpha;
  if (ca < 0) alpha = pi_ball(prec);  // else exactly 0
  const mpq_class tiny(1, mpz_class("10000000000000000000000000000000000000000"));  // 10^-40
  CuspDescription exact;
  exact.t1_poly = linear(t1.get_den(), -t1.get_num());
  exact.t1_lo = exact.t1_hi = t1;
  exact.vanishing = sl.vanishing();
  CuspDescription split = exact;  // t1 only as a root of the square-free resultant
  split.t1_poly = squarefree_resultant(sl);
  split.t1_lo = t1 - mpq_class(1, mpz_class("1000000000000"));
  split.t1_hi = t1 + mpq_class(1, mpz_class("1000000000000"));
  for (const CuspDescription* d : {&exact, &split}) {
    INFO((d == &exact ? "t1 exact" : "t1 a root of the resultant, degree ") << d->t1_poly.degree());
    CHECK(verdict(sl, *d, theta1, alpha, 2, L2sq) == Equality::Equal);
    CHECK(verdict(sl, *d, theta1, alpha, 3, L3sq) == Equality::Equal);
    CHECK(verdict(sl, *d, theta1, alpha, 2, L2sq + tiny) == Equality::Differs);
    CHECK(verdict(sl, *d, theta1, alpha, 3, L3sq - tiny) == Equality::Differs);
    if (L2sq != L3sq) CHECK(verdict(sl, *d, theta1, alpha, 3, L2sq) == Equality::Differs);
  }
}

}  // namespace

TEST_CASE("leg at a cusp: t1 = 1/7, alpha = pi, L2 = 49/10 and L3 = 84/5 exactly (15/2,0,10,3,5,4, L1 = 14)",
          "[leg_at_cusp]") {
  const Slice sl({"15/2", "0", "10", "3", "5", "4"}, "14");
  const mpq_class t1(1, 7);
  const mpq_class c1 = (1 - t1 * t1) / (1 + t1 * t1), s1 = 2 * t1 / (1 + t1 * t1);
  CHECK(leg_squared(sl, 2, c1, s1, -1) == mpq_class(49 * 49, 100));
  CHECK(leg_squared(sl, 3, c1, s1, -1) == mpq_class(84 * 84, 25));
  check_rational_cusp(sl, t1, -1);
}

TEST_CASE("leg at a cusp: t1 = -2/3, alpha = 0, L2 = 12 and L3 = 13 exactly (26,288/13,120/13,13,5,12, L1 = 5)",
          "[leg_at_cusp]") {
  const Slice sl({"26", "288/13", "120/13", "13", "5", "12"}, "5");
  const mpq_class t1(-2, 3);
  const mpq_class c1 = (1 - t1 * t1) / (1 + t1 * t1), s1 = 2 * t1 / (1 + t1 * t1);
  CHECK(leg_squared(sl, 2, c1, s1, 1) == 144);
  CHECK(leg_squared(sl, 3, c1, s1, 1) == 169);
  check_rational_cusp(sl, t1, 1);
}

TEST_CASE("leg at a cusp: t1 = +-1/sqrt(19), alpha = pi, L2^2 = 19, L3 irrational (5,16/5,12/5,5,3,4, L1 = 9)",
          "[leg_at_cusp]") {
  const Slice sl({"5", "16/5", "12/5", "5", "3", "4"}, "9");
  const slong prec = 256;
  // t1^2 = 1/19: cos theta1 = 9/10 (rational), sin theta1 = +-sqrt(19)/10 (not).
  const mpq_class c1(9, 10);
  // At alpha = pi, |B2 - A2|^2 = L1^2 + (d1 + a2)^2 - 2 L1 (d1 + a2) cos theta1: cos theta1 only.
  const mpq_class e = sl.g.d1() + sl.g.a2();
  CHECK(sl.L1 * sl.L1 + e * e - 2 * sl.L1 * e * c1 == 19);
  for (int sign : {1, -1}) {
    INFO("t1 = " << sign << "/sqrt(19)");
    CuspDescription d;
    ZwPoly f;  // 19 t1^2 - 1
    f.a.set_coeff(2, 19);
    f.a.set_coeff(0, -1);
    d.t1_poly = f;
    d.t1_lo = sign > 0 ? mpq_class(229, 1000) : mpq_class(-230, 1000);
    d.t1_hi = sign > 0 ? mpq_class(230, 1000) : mpq_class(-229, 1000);
    d.vanishing = sl.vanishing();
    Arb t1, theta1;
    arb_sqrt_ui(t1.get(), 19, prec);
    arb_inv(t1.get(), t1.get(), prec);
    if (sign < 0) arb_neg(t1.get(), t1.get());
    theta1 = two_atan(t1, prec);
    const Arb alpha = pi_ball(prec);
    CHECK(verdict(sl, d, theta1, alpha, 2, 19) == Equality::Equal);
    CHECK(verdict(sl, d, theta1, alpha, 2, mpq_class(19) + mpq_class(1, mpz_class("10000000000000000000000000000000000000000"))) ==
          Equality::Differs);
    CHECK(verdict(sl, d, theta1, alpha, 3, 19) == Equality::Differs);
    // L3^2 = 145 - 18 (6.4 cos theta1 + 4.8 sin theta1) is irrational: no rational equals it, the
    // nearest 40-digit one included.
    Arb L3sq, sn;
    arb_sqrt_ui(sn.get(), 19, prec);
    arb_mul_si(sn.get(), sn.get(), sign, prec);
    arb_div_ui(sn.get(), sn.get(), 10, prec);  // sin theta1
    const mpq_class c = mpq_class(145) - mpq_class(18) * mpq_class(32, 5) * c1;  // 145 - 18 * 6.4 cos theta1
    arb_set(L3sq.get(), ball(c, prec).get());
    arb_submul(L3sq.get(), ball(mpq_class(18) * mpq_class(24, 5), prec).get(), sn.get(), prec);
    mpq_class lo, hi;
    ball_endpoints(L3sq, &lo, &hi);
    CHECK(verdict(sl, d, theta1, alpha, 3, lo) == Equality::Differs);
  }
}
