// The crossings of a special line with the rest of the singular curve (a base directly similar to
// the platform, issue 24), checked against an independent route: the pose map
// F(theta1, alpha) = (L2^2, L3^2) written here from the platform's coordinates, with no elimination.
// Its Jacobian determinant vanishes on the whole line alpha = alpha0, so on the line
// d/dalpha det dF = (d/dalpha of the line's factor) * (the rest): its zeros in theta1 are exactly
// where the rest crosses the line. They must be the engine's cusps on the line, one for one, and
// at each of them at least three direct-kinematics solutions meet (certified count in a disc).
#include <catch2/catch.hpp>

#include <cmath>

#include "apps/analyses/engine/cusp_engine.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "roots/direct_kinematics.hpp"
#include "special_catalogue.hpp"

using namespace cuspidal;
using namespace cuspidal_test;

namespace {

using Real = long double;

// A first-order jet in alpha: value and derivative.
struct Jet {
  Real v, d;
};
Jet operator+(Jet a, Jet b) { return {a.v + b.v, a.d + b.d}; }
Jet operator-(Jet a, Jet b) { return {a.v - b.v, a.d - b.d}; }
Jet operator*(Jet a, Jet b) { return {a.v * b.v, a.v * b.d + a.d * b.v}; }
Jet constant(Real x) { return {x, 0}; }

struct Design {
  Real a2, a3x, a3y, d1, p, q;
};

Design numbers(const Geometry& g) {
  Design d;
  d.a2 = g.a2().get_d();
  d.a3x = g.a3x().get_d();
  d.a3y = g.a3y().get_d();
  d.d1 = g.d1().get_d();
  d.p = g.p().get_d();
  const Real d3 = g.d3().get_d();
  d.q = std::sqrt(std::max<Real>(0, d3 * d3 - d.p * d.p));
  return d;
}

// d/dalpha det dF at (theta1, alpha0), and the two leg lengths there.
Real det_derivative(const Design& g, Real L1, Real theta1, Real alpha0, Real* L2, Real* L3) {
  const Real c1 = std::cos(theta1), s1 = std::sin(theta1);
  const Jet ca{std::cos(alpha0), -std::sin(alpha0)}, sa{std::sin(alpha0), std::cos(alpha0)};
  const Jet b1x = constant(L1 * c1), b1y = constant(L1 * s1);
  const Jet b1x_t = constant(-L1 * s1), b1y_t = constant(L1 * c1);  // d B1 / d theta1
  // B2 = B1 + d1 (cos a, sin a); B3 = B1 + R(a) (p, q).
  const Jet u2x = b1x + constant(g.d1) * ca - constant(g.a2), u2y = b1y + constant(g.d1) * sa;
  const Jet u3x = b1x + constant(g.p) * ca - constant(g.q) * sa - constant(g.a3x);
  const Jet u3y = b1y + constant(g.p) * sa + constant(g.q) * ca - constant(g.a3y);
  const Jet b2x_a = constant(-g.d1) * sa, b2y_a = constant(g.d1) * ca;                      // d B2 / d alpha
  const Jet b3x_a = constant(-g.p) * sa - constant(g.q) * ca, b3y_a = constant(g.p) * ca - constant(g.q) * sa;
  const Jet two = constant(2);
  const Jet L2_t = two * (u2x * b1x_t + u2y * b1y_t), L2_a = two * (u2x * b2x_a + u2y * b2y_a);
  const Jet L3_t = two * (u3x * b1x_t + u3y * b1y_t), L3_a = two * (u3x * b3x_a + u3y * b3y_a);
  const Jet det = L2_t * L3_a - L2_a * L3_t;
  *L2 = std::hypot(u2x.v, u2y.v);
  *L3 = std::hypot(u3x.v, u3y.v);
  return det.d;
}

struct Crossing {
  Real theta1, alpha0;
};

// The zeros in theta1 of d/dalpha det dF on the line alpha = alpha0 with both legs nonzero (sign
// changes on a fine grid, then bisection).
std::vector<Crossing> crossings_on(const Design& g, Real L1, Real alpha0) {
  std::vector<Crossing> out;
  const int n = 40000;
  const Real pi = std::acos(Real(-1));
  Real L2, L3;
  auto f = [&](Real t) { return det_derivative(g, L1, t, alpha0, &L2, &L3); };
  Real t0 = -pi, f0 = f(t0);
  for (int k = 1; k <= n; ++k) {
    const Real t1 = -pi + 2 * pi * k / n, f1 = f(t1);
    if ((f0 < 0) != (f1 < 0)) {
      Real lo = t0, hi = t1, flo = f0;
      for (int it = 0; it < 80; ++it) {
        const Real m = (lo + hi) / 2, fm = f(m);
        if ((fm < 0) == (flo < 0)) lo = m, flo = fm;
        else hi = m;
      }
      const Real t = (lo + hi) / 2;
      f(t);
      if (std::min(L2, L3) > 1e-6) out.push_back({t, alpha0});
    }
    t0 = t1, f0 = f1;
  }
  return out;
}

double mid(const Arb& x) { return arf_get_d(arb_midref(x.get()), ARF_RND_NEAR); }

}  // namespace

TEST_CASE("special crossings: the engine's cusps on the lines alpha = 0 and alpha = pi of every similar design in the "
          "catalogue are the crossings found on the pose map, one for one, each a point where three or more "
          "direct-kinematics solutions meet",
          "[design][crossings]") {
  const Real pi = std::acos(Real(-1));
  int crossings_checked = 0;
  for (const auto& d : kCatalogue) {
    if (d.kind != SpecialClass::Similar) continue;
    const Geometry g = resolve_geometry(d.spec);
    const Design n = numbers(g);
    for (const char* L1_text : {"4", "9", "23/2", "15"}) {
      const mpq_class L1(L1_text);
      CAPTURE(d.spec, L1_text);
      const CuspReport r = compute_cusps(g, L1, L1_text, CuspOptions{});
      REQUIRE(r.certified);
      std::vector<const CuspPointReport*> engine_on_lines;
      for (const auto& c : r.cusps)
        if (std::abs(std::sin(mid(c.alpha))) < 1e-9) engine_on_lines.push_back(&c);
      std::vector<Crossing> found = crossings_on(n, Real(L1.get_d()), 0);
      for (const auto& c : crossings_on(n, Real(L1.get_d()), pi)) found.push_back(c);
      CHECK(found.size() == engine_on_lines.size());
      for (const auto& x : found) {
        bool matched = false;
        for (const auto* c : engine_on_lines)
          matched = matched || (std::abs(mid(c->theta1) - double(x.theta1)) < 1e-7 &&
                                std::abs(std::cos(mid(c->alpha)) - std::cos(double(x.alpha0))) < 1e-9);
        CAPTURE(double(x.theta1), double(x.alpha0));
        CHECK(matched);
      }
      // At each crossing, three or more solutions of the direct kinematics meet (four, in fact).
      for (const auto* c : engine_on_lines) {
        Arb radius;
        arb_set_d(radius.get(), 1e-4);
        const int near = dk_solutions_near(g, L1, c->L2, c->L3, c->theta1, radius, 256);
        CAPTURE(mid(c->theta1), mid(c->alpha));
        CHECK(near >= 3);
        ++crossings_checked;
      }
    }
  }
  CHECK(crossings_checked > 20);
}
