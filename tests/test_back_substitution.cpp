// The engine's back-substitution and refutation (elimination/cusp_points), checked through
// formulations the engine did not use: the poses it returns are rebuilt from the design's
// rationals (legs 2, 3 must have the returned lengths, the leg lines must be concurrent), the
// constraint system of kinematics/constraints is evaluated there in leg coordinates, and
// regular points of the singular curve are found by bisection on the concurrency determinant.
#include <catch2/catch.hpp>

#include <random>

#include "elimination/cusp_points.hpp"
#include "elimination/quotient.hpp"
#include "elimination/resultant.hpp"
#include "roots/configuration.hpp"
#include "roots/precision.hpp"
#include "roots/univariate_kernel.hpp"
#include "test_geometries.hpp"
#include "test_seed.hpp"

using namespace cuspidal;
using namespace cuspidal::elimination;

namespace {

std::string dec(int v) {
  const int a = std::abs(v);
  return std::string(v < 0 ? "-" : "") + std::to_string(a / 100) + "." + (a % 100 < 10 ? "0" : "") +
         std::to_string(a % 100);
}

std::array<std::string, 6> random_design(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> coord(100, 2500), side(800, 2500);
  int d1, d2, d3;
  do {
    d1 = side(rng);
    d2 = side(rng);
    d3 = side(rng);
  } while (!(d1 < d2 + d3 && d2 < d1 + d3 && d3 < d1 + d2));
  return {dec(coord(rng)), dec(coord(rng) - 1300), dec(coord(rng)), dec(d1), dec(d2), dec(d3)};
}

// The platform from the user's rationals (not from the slice's scaled integers):
// B1 = L1 (c1, s1), B2 = B1 + d1 (ca, sa), B3 = B1 + R(alpha) (p, q).
struct Pose {
  Arb B[3][2];
};

Pose pose_of(const Geometry& g, const mpq_class& L1, const Arb& theta1, const Arb& alpha, slong prec) {
  Arb c1, s1, ca, sa, q;
  arb_sin_cos(s1.get(), c1.get(), theta1.get(), prec);
  arb_sin_cos(sa.get(), ca.get(), alpha.get(), prec);
  arb_sqrt(q.get(), ball(g.q_squared(), prec).get(), prec);
  const Arb l1 = ball(L1, prec), d1 = ball(g.d1(), prec), p = ball(g.p(), prec);
  Pose P;
  arb_mul(P.B[0][0].get(), l1.get(), c1.get(), prec);
  arb_mul(P.B[0][1].get(), l1.get(), s1.get(), prec);
  arb_set(P.B[1][0].get(), P.B[0][0].get());
  arb_addmul(P.B[1][0].get(), d1.get(), ca.get(), prec);
  arb_set(P.B[1][1].get(), P.B[0][1].get());
  arb_addmul(P.B[1][1].get(), d1.get(), sa.get(), prec);
  arb_set(P.B[2][0].get(), P.B[0][0].get());
  arb_addmul(P.B[2][0].get(), p.get(), ca.get(), prec);
  arb_submul(P.B[2][0].get(), q.get(), sa.get(), prec);
  arb_set(P.B[2][1].get(), P.B[0][1].get());
  arb_addmul(P.B[2][1].get(), p.get(), sa.get(), prec);
  arb_addmul(P.B[2][1].get(), q.get(), ca.get(), prec);
  return P;
}

void base_point(const Geometry& g, int i, slong prec, Arb* x, Arb* y) {
  const mpq_class ax[3] = {0, g.a2(), g.a3x()}, ay[3] = {0, 0, g.a3y()};
  *x = ball(ax[i], prec);
  *y = ball(ay[i], prec);
}

// |B_i - A_i|^2 - L^2.
Arb leg_residual(const Geometry& g, const Pose& P, int i, const Arb& L, slong prec) {
  Arb ax, ay, dx, dy, r;
  base_point(g, i, prec, &ax, &ay);
  arb_sub(dx.get(), P.B[i][0].get(), ax.get(), prec);
  arb_sub(dy.get(), P.B[i][1].get(), ay.get(), prec);
  arb_sqr(r.get(), dx.get(), prec);
  arb_addmul(r.get(), dy.get(), dy.get(), prec);
  arb_submul(r.get(), L.get(), L.get(), prec);
  return r;
}

// The leg lines A_i B_i are concurrent (or parallel): det [n_i, n_i . A_i] = 0 with n_i the
// normal of B_i - A_i. The singular curve (Eq. 6) written from the geometry, not the slice.
Arb concurrency(const Geometry& g, const Pose& P, slong prec) {
  Arb m[3][3];
  for (int i = 0; i < 3; ++i) {
    Arb ax, ay, dx, dy;
    base_point(g, i, prec, &ax, &ay);
    arb_sub(dx.get(), P.B[i][0].get(), ax.get(), prec);
    arb_sub(dy.get(), P.B[i][1].get(), ay.get(), prec);
    arb_neg(m[i][0].get(), dy.get());  // n = (-dy, dx)
    arb_set(m[i][1].get(), dx.get());
    arb_mul(m[i][2].get(), m[i][0].get(), ax.get(), prec);
    arb_addmul(m[i][2].get(), m[i][1].get(), ay.get(), prec);
  }
  Arb det, t;
  for (int j = 0; j < 3; ++j) {
    const int a = (j + 1) % 3, b = (j + 2) % 3;
    arb_mul(t.get(), m[1][a].get(), m[2][b].get(), prec);
    arb_submul(t.get(), m[1][b].get(), m[2][a].get(), prec);
    arb_addmul(det.get(), m[0][j].get(), t.get(), prec);
  }
  return det;
}

Arb tan_half(const Arb& angle, slong prec) {
  Arb h;
  arb_mul_2exp_si(h.get(), angle.get(), -1);
  arb_tan(h.get(), h.get(), prec);
  return h;
}

// The slice's pipeline up to Q's real roots (as the engine runs it), then back-substitution.
struct Slice {
  ScaledSlice s;
  ConstraintSystem sys;
  RouteEquations eq;
  ZwPoly Q;
  bool ok = false;
  Slice(const Geometry& g, const mpq_class& L1) : s(ScaledSlice::make(g, L1)), sys(derive_constraints(s)) {
    eq = paper_route(s, sys);
    const ZwPoly R = resultant_in_t(eq.curve2, eq.condition2, s.field);
    if (R.is_zero()) return;
    std::vector<ResultantFactor> factors;
    std::string why;
    if (!split_resultant(R, s.field, eq.loci, &factors, &why)) return;
    std::vector<const ZwPoly*> loci;
    for (const auto& L : eq.loci) loci.push_back(&L.poly);
    ok = quotient_by_removed(R, factors, s.field, &Q, &why, loci);
  }
};

}  // namespace

TEST_CASE("back-substitution: every cusp returned satisfies the legs, Eq. 6 and Eq. 11 elsewhere formulated",
          "[cusps][backsub]") {
  const unsigned long seed = cuspidal_test::seed(4242);
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> coord(100, 2500);
  const slong prec = 512;
  int cusps = 0, slices = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const std::array<std::string, 6> v = trial == 0 ? cuspidal_test::kZein2006 : random_design(rng);
    const std::string L1_text = trial == 0 ? "14.98" : dec(coord(rng));
    INFO("geometry " << v[0] << "," << v[1] << "," << v[2] << "," << v[3] << "," << v[4] << "," << v[5] << " L1 "
                     << L1_text);
    const Geometry g = cuspidal_test::geometry(v);
    const mpq_class L1 = parse_exact_number(L1_text, "L1");
    Slice sl(g, L1);
    if (!sl.ok) continue;
    KRoots roots(KPolynomial(sl.Q, sl.s.field));
    if (!roots.isolate(precision::kIsolationStart)) continue;
    ++slices;
    for (size_t i = 0; i < roots.roots().size(); ++i) {
      if (!roots.real()[i]) continue;
      const RootAt at = [&](slong p, Arb* t1) {
        if (!roots.refine(p)) return false;
        *t1 = real_part(roots.roots()[i]);
        return true;
      };
      const FiberVerdict fv = back_substitute(sl.eq, sl.s, at, 30);
      if (fv.kind != FiberVerdict::kCusp) continue;
      ++cusps;
      const Pose P = pose_of(g, L1, fv.theta1, fv.alpha, prec);
      CHECK(arb_contains_zero(leg_residual(g, P, 1, fv.L2, prec).get()));
      CHECK(arb_contains_zero(leg_residual(g, P, 2, fv.L3, prec).get()));
      CHECK(arb_contains_zero(concurrency(g, P, prec).get()));
      // The constraint system in leg coordinates (not the half-angle slice polynomials).
      const Arb w = sl.s.field.generator(prec);
      const Configuration c = configuration_at(sl.s, fv.theta1, fv.alpha, w, prec);
      for (int k = 0; k < 3; ++k) CHECK(arb_contains_zero(evaluate(sl.sys.gamma[k], c, prec).get()));
      CHECK(arb_contains_zero(evaluate(sl.sys.eq6_times_L1L2L3, c, prec).get()));
      CHECK(arb_contains_zero(Eq11AtConfiguration(sl.sys, c, prec).value(0, 0).get()));
      // ...and the values are tight: a wrong pose would show.
      CHECK(accurate_digits(fv.theta1) > 25);
    }
  }
  CHECK(slices >= 5);
  CHECK(cusps >= 12);
}

TEST_CASE("refutation: regular points of the singular curve are refuted, a cusp is not", "[cusps][backsub]") {
  const Geometry g = cuspidal_test::geometry(cuspidal_test::kZein2006);
  const mpq_class L1("1498/100");
  Slice sl(g, L1);
  REQUIRE(sl.ok);
  const slong prec = 512;
  // Regular points: at theta1 = k/4, bisect the concurrency determinant in alpha over a grid.
  int refuted = 0;
  for (int k = -10; k <= 10; k += 3) {
    Arb theta1;
    arb_set_si(theta1.get(), k);
    arb_mul_2exp_si(theta1.get(), theta1.get(), -2);
    const int n = 64;
    for (int j = 0; j < n; ++j) {
      auto det_at = [&](const Arb& a) { return concurrency(g, pose_of(g, L1, theta1, a, prec), prec); };
      Arb lo, hi;
      arb_set_si(lo.get(), 2 * j - n);  // alpha in [-2.9, 2.9): away from the blind spot pi
      arb_set_si(hi.get(), 2 * j + 2 - n);
      Arb scale;
      arb_set_d(scale.get(), 2.9 / n);
      arb_mul(lo.get(), lo.get(), scale.get(), prec);
      arb_mul(hi.get(), hi.get(), scale.get(), prec);
      const Sign slo = sign_of(det_at(lo)), shi = sign_of(det_at(hi));
      if (!opposite_signs(slo, shi)) continue;
      for (int it = 0; it < 200; ++it) {
        Arb mid;
        arb_add(mid.get(), lo.get(), hi.get(), prec);
        arb_mul_2exp_si(mid.get(), mid.get(), -1);
        const Sign sm = sign_of(det_at(mid));
        if (sm == Sign::Undecided) break;
        if (sm == slo) arb_swap(lo.get(), mid.get());
        else arb_swap(hi.get(), mid.get());
      }
      Arb alpha;
      arb_union(alpha.get(), lo.get(), hi.get(), prec);
      PointRef pt;
      pt.t1 = tan_half(theta1, prec);
      acb_set_arb(pt.t.get(), tan_half(alpha, prec).get());
      const std::string why = refute_cusp(sl.eq, sl.s, sl.sys, pt, prec);
      INFO("theta1 = " << k << "/4, alpha in " << decimal_string(alpha, 12));
      CHECK_FALSE(why.empty());
      ++refuted;
    }
  }
  CHECK(refuted >= 10);
  // The cusps of the slice: refute_cusp finds no reason.
  KRoots roots(KPolynomial(sl.Q, sl.s.field));
  REQUIRE(roots.isolate(precision::kIsolationStart));
  int cusps = 0;
  for (size_t i = 0; i < roots.roots().size(); ++i) {
    if (!roots.real()[i]) continue;
    const RootAt at = [&](slong p, Arb* t1) {
      if (!roots.refine(p)) return false;
      *t1 = real_part(roots.roots()[i]);
      return true;
    };
    const FiberVerdict fv = back_substitute(sl.eq, sl.s, at, 40);
    if (fv.kind != FiberVerdict::kCusp) continue;
    PointRef pt;
    pt.t1 = tan_half(fv.theta1, prec);
    Arb abs_alpha, three;
    arb_abs(abs_alpha.get(), fv.alpha.get());
    arb_set_ui(three.get(), 3);
    if (!arb_lt(abs_alpha.get(), three.get())) {
      pt.rotated = true;  // t' = -1/t = -cot(alpha/2)
      Arb t = tan_half(fv.alpha, prec);
      arb_inv(t.get(), t.get(), prec);
      arb_neg(t.get(), t.get());
      acb_set_arb(pt.t.get(), t.get());
    } else {
      acb_set_arb(pt.t.get(), tan_half(fv.alpha, prec).get());
    }
    CHECK(refute_cusp(sl.eq, sl.s, sl.sys, pt, prec).empty());
    ++cusps;
  }
  CHECK(cusps == 6);
}
