// Certified direct kinematics (roots/direct_kinematics.hpp), tag [dk].
//  * every pose substituted back into the three leg equations and the platform distances with
//    certified Arb bounds;
//  * the count against an independent formulation: theta1 eliminated instead (the legs seen
//    from B1: three circles through B1), a degree-8 polynomial in t = tan(alpha/2) with ball
//    coefficients, real roots validated by Arb — no norm, no exact factorisation, no Cramer in
//    theta1;
//  * exactly constructed singular configurations (parallel and concurrent legs) give a double
//    solution; degenerate cases (zero-length legs, theta1 = pi, alpha = pi, flat platform).
#include <acb_poly.h>
#include <arb_poly.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <random>

#include "apps/edges/io/geometry_input.hpp"
#include "apps/analyses/engine/cusp_engine.hpp"
#include "roots/direct_kinematics.hpp"
#include "test_seed.hpp"

using namespace cuspidal;

namespace {

constexpr slong kPrec = 256;

Arb qball(const mpq_class& q, slong prec = kPrec) {
  Arb r;
  fmpq_t f;
  fmpq_init(f);
  fmpq_set_mpq(f, q.get_mpq_t());
  arb_set_fmpq(r.get(), f, prec);
  fmpq_clear(f);
  return r;
}

Geometry make_geometry(const std::array<mpq_class, 6>& v) {
  GeometryInput in;
  for (int i = 0; i < 6; ++i) in.text[i] = exact_string(v[i]);
  return Geometry::from_strings(in);
}

mpq_class Q(const char* s) { return parse_exact_number(s, "test"); }

// |X - Y|^2 - r2 as a ball (X a pair of balls, Y exact).
Arb dist2_minus(const Arb X[2], const mpq_class& y0, const mpq_class& y1, const mpq_class& r2) {
  Arb dx, dy, s;
  arb_sub(dx.get(), X[0].get(), qball(y0).get(), kPrec);
  arb_sub(dy.get(), X[1].get(), qball(y1).get(), kPrec);
  arb_sqr(s.get(), dx.get(), kPrec);
  arb_addmul(s.get(), dy.get(), dy.get(), kPrec);
  arb_sub(s.get(), s.get(), qball(r2).get(), kPrec);
  return s;
}

Arb dist2_minus(const Arb X[2], const Arb Y[2], const mpq_class& r2) {
  Arb dx, dy, s;
  arb_sub(dx.get(), X[0].get(), Y[0].get(), kPrec);
  arb_sub(dy.get(), X[1].get(), Y[1].get(), kPrec);
  arb_sqr(s.get(), dx.get(), kPrec);
  arb_addmul(s.get(), dy.get(), dy.get(), kPrec);
  arb_sub(s.get(), s.get(), qball(r2).get(), kPrec);
  return s;
}

bool tight_zero(const Arb& x, double tol) {
  return arb_contains_zero(x.get()) && mag_cmp_2exp_si(arb_radref(x.get()), 0) < 0 &&
         mag_get_d(arb_radref(x.get())) < tol;
}

// Every pose satisfies the three leg equations and the three platform distances; the
// orientation is this platform's (q >= 0: B3 on the left of B1 -> B2), not the mirror's.
void check_poses(const Geometry& g, const mpq_class& L1, const mpq_class& L2sq, const mpq_class& L3sq,
                 const DkResult& r) {
  for (const auto& p : r.poses) {
    INFO("theta1 = " << decimal_string(p.theta1, 15) << ", alpha = " << decimal_string(p.alpha, 15));
    CHECK(tight_zero(dist2_minus(p.B[0], 0, 0, L1 * L1), 1e-9));
    CHECK(tight_zero(dist2_minus(p.B[1], g.a2(), 0, L2sq), 1e-9));
    CHECK(tight_zero(dist2_minus(p.B[2], g.a3x(), g.a3y(), L3sq), 1e-9));
    CHECK(tight_zero(dist2_minus(p.B[0], p.B[1], g.d1() * g.d1()), 1e-9));
    CHECK(tight_zero(dist2_minus(p.B[1], p.B[2], g.d2() * g.d2()), 1e-9));
    CHECK(tight_zero(dist2_minus(p.B[2], p.B[0], g.d3() * g.d3()), 1e-9));
    // Signed area: (B2 - B1) x (B3 - B1) = d1 q >= 0.
    Arb ux, uy, vx, vy, cr;
    arb_sub(ux.get(), p.B[1][0].get(), p.B[0][0].get(), kPrec);
    arb_sub(uy.get(), p.B[1][1].get(), p.B[0][1].get(), kPrec);
    arb_sub(vx.get(), p.B[2][0].get(), p.B[0][0].get(), kPrec);
    arb_sub(vy.get(), p.B[2][1].get(), p.B[0][1].get(), kPrec);
    arb_mul(cr.get(), ux.get(), vy.get(), kPrec);
    arb_submul(cr.get(), uy.get(), vx.get(), kPrec);
    Arb expect;
    arb_sqrt(expect.get(), qball(g.q_squared()).get(), kPrec);
    arb_mul(expect.get(), expect.get(), qball(g.d1()).get(), kPrec);
    arb_sub(cr.get(), cr.get(), expect.get(), kPrec);
    CHECK(tight_zero(cr, 1e-9));
    CHECK(p.multiplicity >= 1);
  }
}

// ---- the independent formulation: eliminate theta1, polynomial in t = tan(alpha/2) --------
// |B1| = L1, |B1 - C2| = L2, |B1 - C3| = L3 with C2 = A2 - d1 u, C3 = A3 - R(alpha)(p, q):
// 2 B1.C2 = S2, 2 B1.C3 = S3, S_i = L1^2 + |C_i|^2 - L_i^2, then |B1|^2 = L1^2.
struct AlphaRoots {
  bool ok = false;
  std::vector<double> alpha;  // real roots as angles
  std::vector<Arb> alpha_balls;
};

void lin_poly(arb_poly_t out, const Arb& A, const Arb& B, const Arb& C) {  // (A + B ca + C sa)(1 + t^2)
  Arb c0, c1, c2;
  arb_add(c0.get(), A.get(), B.get(), kPrec);
  arb_mul_2exp_si(c1.get(), C.get(), 1);
  arb_sub(c2.get(), A.get(), B.get(), kPrec);
  arb_poly_zero(out);
  arb_poly_set_coeff_arb(out, 0, c0.get());
  arb_poly_set_coeff_arb(out, 1, c1.get());
  arb_poly_set_coeff_arb(out, 2, c2.get());
}

AlphaRoots alpha_formulation(const Geometry& g, const mpq_class& L1, const mpq_class& L2sq, const mpq_class& L3sq,
                             slong prec) {
  AlphaRoots out;
  const Arb a2 = qball(g.a2(), prec), a3x = qball(g.a3x(), prec), a3y = qball(g.a3y(), prec), d1 = qball(g.d1(), prec),
            p = qball(g.p(), prec);
  Arb q, zero;
  arb_sqrt(q.get(), qball(g.q_squared(), prec).get(), prec);
  auto mq = [&](const Arb& x) { Arb r; arb_neg(r.get(), x.get()); return r; };
  auto mul = [&](const Arb& x, const Arb& y) { Arb r; arb_mul(r.get(), x.get(), y.get(), prec); return r; };
  auto add = [&](const Arb& x, const Arb& y) { Arb r; arb_add(r.get(), x.get(), y.get(), prec); return r; };
  auto sub = [&](const Arb& x, const Arb& y) { Arb r; arb_sub(r.get(), x.get(), y.get(), prec); return r; };
  const Arb two = qball(2, prec);
  arb_poly_t C2x, C2y, C3x, C3y, S2, S3, u, v, det, F, tmp;
  arb_poly_t* all[] = {&C2x, &C2y, &C3x, &C3y, &S2, &S3, &u, &v, &det, &F, &tmp};
  for (auto* x : all) arb_poly_init(*x);
  lin_poly(C2x, a2, mq(d1), zero);
  lin_poly(C2y, zero, zero, mq(d1));
  lin_poly(C3x, a3x, mq(p), q);
  lin_poly(C3y, a3y, mq(q), mq(p));
  const Arb L1sq = qball(L1 * L1, prec);
  lin_poly(S2, sub(add(add(L1sq, mul(a2, a2)), mul(d1, d1)), qball(L2sq, prec)), mq(mul(two, mul(a2, d1))), zero);
  const Arb A3sq = add(add(mul(a3x, a3x), mul(a3y, a3y)), qball(g.d3() * g.d3(), prec));
  lin_poly(S3, sub(add(L1sq, A3sq), qball(L3sq, prec)), mq(mul(two, add(mul(a3x, p), mul(a3y, q)))),
           mul(two, sub(mul(a3x, q), mul(a3y, p))));
  // u = C3y S2 - C2y S3, v = C2x S3 - C3x S2, det = C2x C3y - C2y C3x; F = u^2 + v^2 - 4 L1^2 det^2.
  arb_poly_mul(u, C3y, S2, prec);
  arb_poly_mul(tmp, C2y, S3, prec);
  arb_poly_sub(u, u, tmp, prec);
  arb_poly_mul(v, C2x, S3, prec);
  arb_poly_mul(tmp, C3x, S2, prec);
  arb_poly_sub(v, v, tmp, prec);
  arb_poly_mul(det, C2x, C3y, prec);
  arb_poly_mul(tmp, C2y, C3x, prec);
  arb_poly_sub(det, det, tmp, prec);
  arb_poly_mul(F, u, u, prec);
  arb_poly_mul(tmp, v, v, prec);
  arb_poly_add(F, F, tmp, prec);
  arb_poly_mul(tmp, det, det, prec);
  arb_poly_scalar_mul(tmp, tmp, mul(qball(4, prec), L1sq).get(), prec);
  arb_poly_sub(F, F, tmp, prec);
  const slong deg = arb_poly_degree(F);
  if (deg == 8 && !arb_contains_zero(arb_poly_get_coeff_ptr(F, 8))) {
    acb_poly_t G;
    acb_poly_init(G);
    acb_poly_set_arb_poly(G, F);
    acb_ptr roots = _acb_vec_init(deg);
    const slong isolated = acb_poly_find_roots(roots, G, nullptr, 0, prec);
    if (isolated == deg && acb_poly_validate_real_roots(roots, G, prec)) {
      out.ok = true;
      for (slong i = 0; i < deg; ++i)
        if (arb_contains_zero(acb_imagref(roots + i))) {
          Arb a;
          arb_atan(a.get(), acb_realref(roots + i), prec);
          arb_mul_2exp_si(a.get(), a.get(), 1);
          out.alpha_balls.push_back(a);
          out.alpha.push_back(arf_get_d(arb_midref(a.get()), ARF_RND_NEAR));
        }
    }
    _acb_vec_clear(roots, deg);
    acb_poly_clear(G);
  }
  for (auto* x : all) arb_poly_clear(*x);
  return out;
}

mpq_class random_rational(std::mt19937_64& rng, double lo, double hi, long den = 100) {
  std::uniform_int_distribution<long> d(long(std::ceil(lo * den)), long(std::floor(hi * den)));
  return mpq_class(d(rng), den);
}

// A rational point on the unit circle, (1 - m^2, 2m) / (1 + m^2).
void pythagorean(const mpq_class& m, mpq_class* c, mpq_class* s) {
  *c = (1 - m * m) / (1 + m * m);
  *s = 2 * m / (1 + m * m);
}

const DkPose* pose_near(const DkResult& r, double theta1, double alpha) {
  for (const auto& p : r.poses) {
    const double t = arf_get_d(arb_midref(p.theta1.get()), ARF_RND_NEAR);
    const double a = arf_get_d(arb_midref(p.alpha.get()), ARF_RND_NEAR);
    auto close = [](double x, double y) { return std::fabs(std::remainder(x - y, 2 * M_PI)) < 1e-9; };
    if (close(t, theta1) && close(a, alpha)) return &p;
  }
  return nullptr;
}

bool has_note(const DkResult& r, const std::string& piece) {
  for (const auto& n : r.notes)
    if (n.find(piece) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_CASE("dk: zein2006 at L = (14.98, 15.38, 12) has 6 certified assembly modes", "[dk]") {
  const Geometry g = resolve_geometry("zein2006");
  const mpq_class L1 = Q("14.98"), L2 = Q("15.38"), L3 = Q("12");
  const DkResult r = direct_kinematics(g, L1, L2, L3, 15);
  CHECK(r.count == 6);
  CHECK(r.certified);
  CHECK_FALSE(r.on_singular_curve);
  REQUIRE(r.poses.size() == 6);
  check_poses(g, L1, L2 * L2, L3 * L3, r);
  // theta1 values from an independent sweep (circle intersection + sign changes, 2e5 steps).
  const double ref[6] = {-2.68113, -1.94641, -0.20248, -0.08941, 2.19267, 3.03575};
  for (int i = 0; i < 6; ++i) {
    CHECK(std::fabs(arf_get_d(arb_midref(r.poses[i].theta1.get()), ARF_RND_NEAR) - ref[i]) < 1e-3);
    CHECK(r.poses[i].multiplicity == 1);
    CHECK(accurate_digits(r.poses[i].theta1) >= 15);
  }
  // The alpha values agree with the independent formulation's real roots.
  const AlphaRoots ar = alpha_formulation(g, L1, L2 * L2, L3 * L3, kPrec);
  REQUIRE(ar.ok);
  REQUIRE(ar.alpha.size() == 6);
  for (const auto& p : r.poses) {
    bool found = false;
    for (const auto& a : ar.alpha_balls) found = found || arb_overlaps(a.get(), p.alpha.get());
    CHECK(found);
  }
}

TEST_CASE("dk: the DK polynomial has degree 6 after removing one (1 + t1^2)", "[dk]") {
  const Geometry g = resolve_geometry("zein2006");
  const DkPolynomial P = dk_polynomial(g, Q("14.98"), Q("15.38") * Q("15.38"), 144);
  CHECK(P.artefact_power == 1);
  CHECK(P.nominal_degree == 6);
  CHECK(P.f.degree() == 6);
  CHECK_FALSE(P.f.b.is_zero());  // q irrational: coefficients in Q(sqrt(D))
  const Geometry gb = resolve_geometry("zein2006b");
  const DkPolynomial Pb = dk_polynomial(gb, Q("2"), Q("2.25"), Q("1.5"));
  CHECK(Pb.f.b.is_zero());  // flat platform: over Q
  CHECK(Pb.nominal_degree == 6);
}

TEST_CASE("dk: count agrees with the theta1-eliminated formulation on random rational points", "[dk]") {
  const unsigned long seed = cuspidal_test::seed(20240611);
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  int compared = 0, nonzero = 0;
  std::map<int, int> histogram;
  std::vector<Geometry> geoms = {resolve_geometry("zein2006"), resolve_geometry("zein2006b")};
  for (int k = 0; k < 4; ++k) {
    // Random valid designs: sides with the triangle inequality, a3y != 0.
    for (;;) {
      std::array<mpq_class, 6> v = {random_rational(rng, 3, 20), random_rational(rng, -5, 15),
                                    random_rational(rng, 2, 15), random_rational(rng, 2, 15),
                                    random_rational(rng, 2, 15), random_rational(rng, 2, 15)};
      if (v[3] < v[4] + v[5] && v[4] < v[3] + v[5] && v[5] < v[3] + v[4]) {
        geoms.push_back(make_geometry(v));
        break;
      }
    }
  }
  for (int i = 0; i < 60; ++i) {
    const Geometry& g = geoms[i % geoms.size()];
    const double s = std::max(g.a2().get_d(), g.d1().get_d());
    const mpq_class L1 = random_rational(rng, 0.3 * s, 1.5 * s), L2 = random_rational(rng, 0.05 * s, 2 * s),
                    L3 = random_rational(rng, 0.05 * s, 2 * s);
    INFO("point " << i << ": L = (" << L1.get_str() << ", " << L2.get_str() << ", " << L3.get_str() << ")");
    const DkResult r = direct_kinematics(g, L1, L2, L3, 15);
    CHECK(r.certified);
    check_poses(g, L1, L2 * L2, L3 * L3, r);
    const AlphaRoots ar = alpha_formulation(g, L1, L2 * L2, L3 * L3, kPrec);
    if (!ar.ok) continue;
    ++compared;
    CHECK(r.count == int(ar.alpha.size()));
    CHECK(r.count % 2 == 0);  // generic points: real modes come in pairs (6 complex in all)
    histogram[r.count]++;
    if (r.count > 0) ++nonzero;
    for (const auto& p : r.poses) {
      bool found = false;
      for (const auto& a : ar.alpha_balls) found = found || arb_overlaps(a.get(), p.alpha.get());
      CHECK(found);
    }
  }
  CHECK(compared >= 30);
  CHECK(nonzero >= 15);
  CHECK(histogram.size() >= 3);  // several region types were visited (0, 2, 4, 6 modes)
}

TEST_CASE("dk: parallel legs (a singular configuration, all lengths rational) give a double solution", "[dk]") {
  // Leg direction e = (3/5, 4/5): B1 = 10 e = (6, 8), u = (4/5, 3/5), 3-4-5 platform.
  // B2 = (10, 11) = A2 + 13.75 e with A2 = (1.75, 0); B3 = (6, 11) = A3 + 5 e with A3 = (3, 7).
  const Geometry g = make_geometry({Q("1.75"), 3, 7, 5, 4, 3});
  const DkResult r = direct_kinematics(g, 10, Q("13.75"), 5, 15);
  check_poses(g, 10, Q("13.75") * Q("13.75"), 25, r);
  CHECK(r.on_singular_curve);
  const DkPose* p = pose_near(r, std::atan2(8.0, 6.0), std::atan2(0.6, 0.8));
  REQUIRE(p != nullptr);
  CHECK(p->multiplicity == 2);
  CHECK(r.certified);
}

TEST_CASE("dk: concurrent legs constructed exactly give a double solution", "[dk]") {
  const unsigned long seed = cuspidal_test::seed(777);
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  int done = 0;
  for (int attempt = 0; attempt < 200 && done < 8; ++attempt) {
    // Rational configuration: B1 = L1 e1, u a rational unit vector, a k(3, 4, 5) platform with
    // either orientation of the legs 3, 4 (p, q rational).
    mpq_class c1, s1, ca, sa;
    pythagorean(random_rational(rng, -3, 3, 7), &c1, &s1);
    pythagorean(random_rational(rng, -3, 3, 7), &ca, &sa);
    const mpq_class k = random_rational(rng, 0.5, 3, 4);
    const bool swap = attempt % 2;
    const mpq_class d1 = 5 * k, d2 = (swap ? 3 : 4) * k, d3 = (swap ? 4 : 3) * k;
    const mpq_class p = (d1 * d1 + d3 * d3 - d2 * d2) / (2 * d1);
    const mpq_class q = d2 * d3 / d1;  // right angle at B3
    const mpq_class L1 = random_rational(rng, 1, 8, 4);
    const mpq_class B1x = L1 * c1, B1y = L1 * s1;
    const mpq_class B2x = B1x + d1 * ca, B2y = B1y + d1 * sa;
    const mpq_class B3x = B1x + p * ca - q * sa, B3y = B1y + p * sa + q * ca;
    // Concurrency point I on the line A1 B1; A2 = line(I, B2) meets y = 0; A3 on line(I, B3).
    const mpq_class sigma = random_rational(rng, -2, 3, 3);
    if (sigma == 1) continue;
    const mpq_class Ix = sigma * B1x, Iy = sigma * B1y;
    if (B2y == Iy) continue;
    const mpq_class lam = -Iy / (B2y - Iy);
    const mpq_class a2 = Ix + lam * (B2x - Ix);
    const mpq_class mu = random_rational(rng, -2, 3, 5);
    if (mu == 1) continue;
    const mpq_class a3x = Ix + mu * (B3x - Ix), a3y = Iy + mu * (B3y - Iy);
    if (a2 <= 0 || a3y == 0) continue;
    const Geometry g = make_geometry({a2, a3x, a3y, d1, d2, d3});
    if (g.q_squared() != q * q) continue;
    const mpq_class L2sq = (B2x - a2) * (B2x - a2) + B2y * B2y;
    const mpq_class L3sq = (B3x - a3x) * (B3x - a3x) + (B3y - a3y) * (B3y - a3y);
    if (L2sq == 0 || L3sq == 0) continue;
    INFO("attempt " << attempt << " geometry " << a2.get_str() << "," << a3x.get_str() << "," << a3y.get_str()
                    << " L1 " << L1.get_str() << " L2^2 " << L2sq.get_str() << " L3^2 " << L3sq.get_str());
    const DkResult r = direct_kinematics_squared(g, L1, L2sq, L3sq, 15);
    check_poses(g, L1, L2sq, L3sq, r);
    const DkPose* pose = pose_near(r, std::atan2(s1.get_d(), c1.get_d()), std::atan2(sa.get_d(), ca.get_d()));
    REQUIRE(pose != nullptr);
    CHECK(pose->multiplicity >= 2);
    CHECK(r.on_singular_curve);
    if (pose->multiplicity == 2) ++done;
  }
  CHECK(done >= 5);  // generic folds: exactly double
}

TEST_CASE("dk: theta1 = pi and alpha = pi (the half-angle blind spots) are found", "[dk]") {
  const Geometry g = make_geometry({Q("1.75"), 3, 7, 5, 4, 3});  // p = 1.8, q = 2.4
  const mpq_class L1 = 4;
  struct Case { mpq_class c1, s1, ca, sa; };
  const Case cases[] = {{-1, 0, Q("0.8"), Q("0.6")}, {Q("0.6"), Q("0.8"), -1, 0}, {-1, 0, -1, 0}};
  for (const auto& cs : cases) {
    const mpq_class B1x = L1 * cs.c1, B1y = L1 * cs.s1;
    const mpq_class B2x = B1x + 5 * cs.ca, B2y = B1y + 5 * cs.sa;
    const mpq_class B3x = B1x + Q("1.8") * cs.ca - Q("2.4") * cs.sa, B3y = B1y + Q("1.8") * cs.sa + Q("2.4") * cs.ca;
    const mpq_class L2sq = (B2x - g.a2()) * (B2x - g.a2()) + B2y * B2y;
    const mpq_class L3sq = (B3x - 3) * (B3x - 3) + (B3y - 7) * (B3y - 7);
    const DkResult r = direct_kinematics_squared(g, L1, L2sq, L3sq, 15);
    check_poses(g, L1, L2sq, L3sq, r);
    const DkPose* p = pose_near(r, std::atan2(cs.s1.get_d(), cs.c1.get_d()), std::atan2(cs.sa.get_d(), cs.ca.get_d()));
    REQUIRE(p != nullptr);
    CHECK(r.certified);
    if (cs.c1 == -1) {
      CHECK(p->t1_lo == "infinity");
      CHECK(has_note(r, "degree drop"));
    }
  }
}

TEST_CASE("dk: two poses over one theta1 (Delta = 0 at the root) are both found", "[dk]") {
  // B1 rational, two orientations u, u' with B2 = B1 + d1 u, B2' = B1 + d1 u'. A2 on the
  // bisector of B2 B2' (through B1, direction u + u'), A3 on the bisector of B3 B3' (through B1,
  // direction (B3 - B1) + (B3' - B1)): both poses satisfy the same leg lengths at one theta1,
  // the two leg equations are dependent there, and f has a double root carrying two poses.
  const unsigned long seed = cuspidal_test::seed(4242);
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  int done = 0;
  for (int attempt = 0; attempt < 200 && done < 4; ++attempt) {
    mpq_class c1, s1, ca, sa, cb, sb;
    pythagorean(random_rational(rng, -3, 3, 5), &c1, &s1);
    pythagorean(random_rational(rng, -3, 3, 5), &ca, &sa);
    pythagorean(random_rational(rng, -3, 3, 5), &cb, &sb);
    if (ca == cb && sa == sb) continue;
    const mpq_class L1 = random_rational(rng, 1, 8, 4), d1 = 5, d2 = 4, d3 = 3, p = Q("1.8"), q = Q("2.4");
    const mpq_class Bx = L1 * c1, By = L1 * s1;
    const mpq_class B2x = Bx + d1 * ca, B2y = By + d1 * sa;
    const mpq_class B3x = Bx + p * ca - q * sa, B3y = By + p * sa + q * ca;
    const mpq_class B3bx = Bx + p * cb - q * sb, B3by = By + p * sb + q * cb;
    const mpq_class vx = ca + cb, vy = sa + sb;  // bisector of u, u'
    if (vy == 0) continue;
    const mpq_class a2 = Bx - By / vy * vx;
    const mpq_class wx = (B3x - Bx) + (B3bx - Bx), wy = (B3y - By) + (B3by - By);
    const mpq_class mu = random_rational(rng, -3, 3, 4);
    const mpq_class a3x = Bx + mu * wx, a3y = By + mu * wy;
    if (a2 <= 0 || a3y == 0) continue;
    const Geometry g = make_geometry({a2, a3x, a3y, d1, d2, d3});
    const mpq_class L2sq = (B2x - a2) * (B2x - a2) + B2y * B2y;
    const mpq_class L3sq = (B3x - a3x) * (B3x - a3x) + (B3y - a3y) * (B3y - a3y);
    INFO("attempt " << attempt);
    const DkResult r = direct_kinematics_squared(g, L1, L2sq, L3sq, 15);
    check_poses(g, L1, L2sq, L3sq, r);
    const double th = std::atan2(s1.get_d(), c1.get_d());
    const DkPose* x = pose_near(r, th, std::atan2(sa.get_d(), ca.get_d()));
    const DkPose* y = pose_near(r, th, std::atan2(sb.get_d(), cb.get_d()));
    REQUIRE(x != nullptr);
    REQUIRE(y != nullptr);
    CHECK(x != y);
    CHECK(x->t1_lo == y->t1_lo);
    CHECK(has_note(r, "dependent"));
    for (const auto& n : r.notes) UNSCOPED_INFO(n);
    CHECK(r.certified);
    if (x->multiplicity == 1 && y->multiplicity == 1) ++done;
  }
  CHECK(done >= 3);
}

TEST_CASE("dk: legs of length 0 at attainable points are named, not crashes", "[dk]") {
  // B1 = 3.75 (3/5, 4/5) = (2.25, 3), u = (4/5, -3/5): B2 = (6.25, 0), B3 = (5.13, 3.84).
  {
    const Geometry g = make_geometry({Q("6.25"), Q("2.13"), Q("7.84"), 5, 4, 3});  // A2 = B2, |A3 B3| = 5
    const DkResult r = direct_kinematics(g, Q("3.75"), 0, 5, 15);
    check_poses(g, Q("3.75"), 0, 25, r);
    CHECK(has_note(r, "leg 2 has length 0"));
    CHECK(pose_near(r, std::atan2(0.8, 0.6), std::atan2(-0.6, 0.8)) != nullptr);
    CHECK_FALSE(r.on_singular_curve);
  }
  {
    const Geometry g = make_geometry({Q("9.25"), Q("5.13"), Q("3.84"), 5, 4, 3});  // |A2 B2| = 3, A3 = B3
    const DkResult r = direct_kinematics(g, Q("3.75"), 3, 0, 15);
    check_poses(g, Q("3.75"), 9, 0, r);
    CHECK(has_note(r, "leg 3 has length 0"));
    CHECK(pose_near(r, std::atan2(0.8, 0.6), std::atan2(-0.6, 0.8)) != nullptr);
  }
  {
    // L1 = 0: B1 = A1; u = (4/5, 3/5) gives B2 = (4, 3), B3 = (0, 3): L2 = 3.75, L3 = 5.
    const Geometry g = make_geometry({Q("1.75"), 3, 7, 5, 4, 3});
    const DkResult r = direct_kinematics(g, 0, Q("3.75"), 5, 15);
    check_poses(g, 0, Q("3.75") * Q("3.75"), 25, r);
    CHECK(has_note(r, "leg 1 has length 0"));
    CHECK(r.count >= 1);
    CHECK(pose_near(r, 0, std::atan2(0.6, 0.8)) != nullptr);
  }
}

TEST_CASE("dk: a self-motion (base congruent to the platform, equal legs) is reported, not enumerated", "[dk]") {
  const Geometry g = make_geometry({5, Q("1.8"), Q("2.4"), 5, 4, 3});
  const DkResult r = direct_kinematics(g, 2, 2, 2, 15);
  CHECK(r.count == -1);
  CHECK(r.self_motion);
  CHECK(r.on_singular_curve);
  CHECK(r.certified);
  CHECK(r.poses.empty());
  CHECK(has_note(r, "vanishes identically"));
}

// Congruent designs (the base is the platform at alpha = 0): at (L1, L1, L1) the translates
// B_i = A_i + v, |v| = L1, are poses — infinitely many, checked here in exact rationals from the
// geometry, with all legs parallel (so every one is singular). The engine must say self-motion
// there (and on_singular_curve), name the same joint point as the cusps report's special line,
// and answer every point near it normally: a finite, certified count that agrees with the
// theta1-eliminated formulation.
TEST_CASE("dk: self-motion points of congruent designs, and points near them", "[dk]") {
  struct Design { std::array<mpq_class, 6> v; const char* L1s[2]; };
  const Design designs[] = {
      {{5, Q("16/5"), Q("12/5"), 5, 3, 4}, {"9", "5"}},
      {{6, 3, 4, 6, 5, 5}, {"7", "15"}},
      {{13, Q("144/13"), Q("60/13"), 13, 5, 12}, {"7", "9"}},
      {{5, Q("1.8"), Q("2.4"), 5, 4, 3}, {"2", "11/3"}},
  };
  for (const auto& d : designs) {
    const Geometry g = make_geometry(d.v);
    for (const char* L1s : d.L1s) {
      const mpq_class L1 = Q(L1s);
      INFO("design " << exact_string(d.v[0]) << "," << exact_string(d.v[1]) << "," << exact_string(d.v[2]) << ","
                     << exact_string(d.v[3]) << "," << exact_string(d.v[4]) << "," << exact_string(d.v[5])
                     << ", L1 = " << L1s);
      // The translates: six rational poses over (L1, L1, L1), the platform's side lengths kept
      // and every leg along v.
      const mpq_class A[3][2] = {{0, 0}, {g.a2(), 0}, {g.a3x(), g.a3y()}};
      for (int m = 0; m < 6; ++m) {
        mpq_class c, sn;
        pythagorean(mpq_class(m, 3), &c, &sn);
        const mpq_class v[2] = {L1 * c, L1 * sn};
        mpq_class B[3][2];
        for (int i = 0; i < 3; ++i)
          for (int k = 0; k < 2; ++k) B[i][k] = A[i][k] + v[k];
        auto d2 = [](const mpq_class* x, const mpq_class* y) -> mpq_class {
          return (x[0] - y[0]) * (x[0] - y[0]) + (x[1] - y[1]) * (x[1] - y[1]);
        };
        for (int i = 0; i < 3; ++i) CHECK(d2(B[i], A[i]) == L1 * L1);
        CHECK(d2(B[0], B[1]) == g.d1() * g.d1());
        CHECK(d2(B[1], B[2]) == g.d2() * g.d2());
        CHECK(d2(B[2], B[0]) == g.d3() * g.d3());
        CHECK((B[1][0] - B[0][0]) * (B[2][1] - B[0][1]) - (B[1][1] - B[0][1]) * (B[2][0] - B[0][0]) > 0);
      }
      const DkResult r = direct_kinematics(g, L1, L1, L1, 15);
      CHECK(r.self_motion);
      CHECK(r.on_singular_curve);
      CHECK(r.certified);
      CHECK(r.count == -1);
      CHECK(r.poses.empty());
      CHECK(r.self_motion_reason.find("congruent") != std::string::npos);
      // Near it, along each axis and off the diagonal (every diagonal point (L, L, L) is the
      // self-motion point of its own slice): an ordinary finite answer.
      const mpq_class e6(1, 1000000), e30("1/1000000000000000000000000000000");
      const mpq_class near[][3] = {{L1, L1, L1 + e6}, {L1, L1 - e6, L1}, {L1 + e6, L1, L1},
                                   {L1, L1, L1 + e30}, {L1 + e6, L1 + e6, L1}};
      for (const auto& P : near) {
        INFO("near point (" << P[0].get_str() << ", " << P[1].get_str() << ", " << P[2].get_str() << ")");
        const DkResult n = direct_kinematics(g, P[0], P[1], P[2], 15);
        CHECK_FALSE(n.self_motion);
        CHECK(n.certified);
        CHECK(n.count >= 0);
        CHECK(n.count == int(n.poses.size()));
        check_poses(g, P[0], P[1] * P[1], P[2] * P[2], n);
        const AlphaRoots ar = alpha_formulation(g, P[0], P[1] * P[1], P[2] * P[2], 1024);
        if (ar.ok && !n.on_singular_curve) CHECK(n.count == int(ar.alpha.size()));
      }
    }
  }
  // The cusps report's special line names the same joint point (its own route: Whitney's det dF
  // along alpha = 0, elimination/special_lines).
  for (const auto& d : {designs[0], designs[1]}) {
    const Geometry g = make_geometry(d.v);
    const CuspReport rep = compute_cusps(g, Q(d.L1s[0]), d.L1s[0], CuspOptions{});
    std::string at;
    for (const auto& c : rep.special_components)
      if (!c.self_motion_L.empty()) at = c.self_motion_L;
    REQUIRE(!at.empty());
    const mpq_class L = Q(at.c_str());
    CHECK(direct_kinematics(g, Q(d.L1s[0]), L, L, 15).self_motion);
  }
  // The diagonal: (L, L, L) is a self-motion point for every L.
  for (const char* L : {"1/3", "9.000001", "20"}) CHECK(direct_kinematics(make_geometry(designs[1].v), Q(L), Q(L), Q(L), 15).self_motion);
  // Not congruent: the mirror-congruent and a similar (not congruent) design at equal legs.
  for (const auto& v : {std::array<mpq_class, 6>{5, Q("16/5"), Q("-12/5"), 5, 3, 4},
                        std::array<mpq_class, 6>{10, Q("32/5"), Q("24/5"), 5, 3, 4}}) {
    const DkResult r = direct_kinematics(make_geometry(v), 9, 9, 9, 15);
    CHECK_FALSE(r.self_motion);
    CHECK(r.certified);
    CHECK(r.count >= 0);
  }
}

TEST_CASE("dk: the flat platform zein2006b is solved over Q", "[dk]") {
  const Geometry g = resolve_geometry("zein2006b");
  int with_modes = 0;
  for (const char* L : {"1.5", "2", "2.5", "3"}) {
    const DkResult r = direct_kinematics(g, Q(L), Q("2.2"), Q("1.7"), 15);
    CHECK(has_note(r, "flat platform"));
    CHECK(r.certified);
    check_poses(g, Q(L), Q("2.2") * Q("2.2"), Q("1.7") * Q("1.7"), r);
    const AlphaRoots ar = alpha_formulation(g, Q(L), Q("2.2") * Q("2.2"), Q("1.7") * Q("1.7"), kPrec);
    if (ar.ok) CHECK(r.count == int(ar.alpha.size()));
    if (r.count > 0) ++with_modes;
  }
  CHECK(with_modes >= 1);
}

TEST_CASE("dk: more digits on request", "[dk]") {
  const Geometry g = resolve_geometry("zein2006");
  const DkResult r = direct_kinematics(g, Q("14.98"), Q("15.38"), 12, 60);
  REQUIRE(r.count == 6);
  for (const auto& p : r.poses) {
    CHECK(accurate_digits(p.theta1) >= 60);
    CHECK(accurate_digits(p.B[2][0]) >= 55);
  }
}

TEST_CASE("dk_solutions_near: three solutions coalesce at each certified cusp of zein2006", "[dk]") {
  const Geometry g = resolve_geometry("zein2006");
  const mpq_class L1 = Q("14.98");
  const CuspReport cr = compute_cusps(g, L1, "14.98", CuspOptions{});
  REQUIRE(cr.count() == 6);
  const slong prec = 256;
  // The printed value (as a user would pass it on), widened by rad.
  auto ball = [&](const Arb& v, double rad) {
    Arb x;
    arb_set_str(x.get(), format_value(v, cr.digits).c_str(), prec);
    arb_add_error_2exp_si(x.get(), slong(std::floor(std::log2(rad))));
    return x;
  };
  int triple = 0;
  for (const auto& c : cr.cusps) {
    INFO("cusp theta1 = " << format_value(c.theta1, cr.digits) << " L2 = " << format_value(c.L2, cr.digits)
                          << " L3 = " << format_value(c.L3, cr.digits));
    const Arb L2 = ball(c.L2, 1e-12), L3 = ball(c.L3, 1e-12), th = ball(c.theta1, 1e-12);
    int best = -1;
    for (double rad : {1e-2, 3e-3, 1e-3, 3e-4}) {
      Arb r;
      arb_set_d(r.get(), rad);
      const int n = dk_solutions_near(g, L1, L2, L3, th, r, prec);
      if (n >= 0) CHECK(n == 3);
      if (n == 3) best = 3;
    }
    CHECK(best == 3);
    if (best == 3) ++triple;
  }
  CHECK(triple == 6);
  // A regular pose: a single solution nearby.
  const DkResult r = direct_kinematics(g, L1, Q("15.38"), 12, 15);
  Arb L2 = qball(Q("15.38")), L3 = qball(12), rad;
  arb_set_d(rad.get(), 1e-3);
  for (const auto& p : r.poses) CHECK(dk_solutions_near(g, L1, L2, L3, p.theta1, rad, prec) == 1);
}

TEST_CASE("dk: bad leg lengths are input errors naming the leg", "[dk]") {
  const Geometry g = resolve_geometry("zein2006");
  try {
    direct_kinematics(g, 1, -1, 1, 15);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.field() == "L2");
  }
}
