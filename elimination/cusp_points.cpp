#include "elimination/cusp_points.hpp"

#include <optional>

#include "elimination/exact_fiber.hpp"
#include "roots/configuration.hpp"
#include "roots/precision.hpp"
#include "roots/univariate_kernel.hpp"

namespace cuspidal {
namespace elimination {

FiberVerdict back_substitute(const RouteEquations& eq, const ScaledSlice& s, const RootAt& root_at, int digits) {
  FiberVerdict v;
  slong prec = std::max(precision::kIsolationStart, precision::bits_for_digits(digits, 64));
  // Precision does not separate two genuine common roots over one t1 (a non-generic fiber).
  const slong max_prec = precision::cap_from(prec);
  for (; prec <= max_prec; prec = precision::next(prec)) {
    Arb t1;
    if (!root_at(prec, &t1)) { v.why = "root refinement lost track of the root"; return v; }
    const Arb w = s.field.generator(prec);
    Fiber fiber = solve_fiber(eq.curve, t1, w, prec);
    std::vector<size_t> zero;
    if (fiber.ok) {
      const FiberRestriction condition(eq.condition, t1, w, fiber.rotated, prec);
      for (size_t i = 0; i < fiber.roots.size(); ++i)
        if (acb_contains_zero(condition.at(fiber.roots[i].t).get())) zero.push_back(i);
    }
    if (zero.size() == 1 && !fiber.roots[zero[0]].real) {
      v.kind = FiberVerdict::kNoRealCusp;
      v.why = "the common root in t is not real";
      return v;
    }
    if (zero.size() == 1) {
      v.alpha = alpha_of(fiber, fiber.roots[zero[0]].t, prec);
    } else {
      // A double fiber (its roots cannot be isolated, or balls cannot tell which root is
      // common): the common root from the first subresultant, if it is the only one.
      Arb t;
      bool rotated = false;
      if (!unique_common_root(eq.curve, eq.condition, t1, w, prec, &t, &rotated)) {
        v.why = !fiber.ok ? fiber.why
                : zero.empty() ? "no common root found on the fiber at this precision"
                               : "several fiber roots may satisfy the cusp condition";
        continue;
      }
      Acb tc;
      acb_set_arb(tc.get(), t.get());
      v.alpha = alpha_of(tc, rotated, prec);
    }
    v.theta1 = two_atan(t1, prec);
    Configuration c = configuration_at(s, v.theta1, v.alpha, w, prec);
    v.L2 = leg_length(s, c, 2, prec);
    v.L3 = leg_length(s, c, 3, prec);
    if (enough_digits(v.theta1, digits) && enough_digits(v.alpha, digits) && enough_digits(v.L2, digits) &&
        enough_digits(v.L3, digits)) {
      v.kind = FiberVerdict::kCusp;
      return v;
    }
    v.why = "not enough digits yet";
  }
  v.kind = FiberVerdict::kUndecided;
  return v;
}

// A bivariate polynomial at the point, up to a nonzero factor (so only its zero-ness counts).
Acb evaluate_at(const ZwPoly2& P, const PointRef& pt, const Arb& w, slong prec) {
  const int n = P.deg2();
  std::vector<Acb> c(n + 1);
  if (pt.t1_infinite) {
    const ZwPoly top = homogeneous_fiber(P, 1, 0);
    Acb one;
    acb_one(one.get());
    for (int j = 0; j <= n; ++j) {
      ZwPoly cj;
      cj.a.set_coeff(0, top.a.coeff(j));
      cj.b.set_coeff(0, top.b.coeff(j));
      c[j] = evaluate(cj, one, w, prec);
    }
  } else {
    for (int j = 0; j <= n; ++j) {
      Arb v = evaluate(coefficient_in_t(P, j), pt.t1, w, prec);
      acb_set_arb(c[j].get(), v.get());
    }
  }
  if (pt.t_infinite) return c[n];
  AcbPoly poly;
  for (int j = 0; j <= n; ++j) {
    const int k = pt.rotated ? n - j : j;
    Acb v = c[j];
    if (pt.rotated && (j % 2)) acb_neg(v.get(), v.get());
    acb_poly_set_coeff_acb(poly.get(), k, v.get());
  }
  Acb r;
  acb_poly_evaluate(r.get(), poly.get(), pt.t.get(), prec);
  return r;
}

namespace {

// Among the boxes `fresh` (disjoint, one root each), the one that holds the root inside `old`
// (a box holding exactly one root of the same polynomial): the only one inside `old`, or else the
// only one that meets it. -1 when neither is unique.
int follow_root(const std::vector<Acb>& fresh, const Acb& old) {
  int inside = -1, meets = -1, n_inside = 0, n_meets = 0;
  for (int i = 0; i < int(fresh.size()); ++i) {
    if (acb_contains(old.get(), fresh[i].get())) inside = i, ++n_inside;
    if (acb_overlaps(old.get(), fresh[i].get())) meets = i, ++n_meets;
  }
  if (n_inside == 1) return inside;
  if (n_inside == 0 && n_meets == 1) return meets;
  return -1;
}

}  // namespace

bool refine_point(const RouteEquations& eq, const ScaledSlice& s, const PointRef& pt, slong prec, PointRef* out) {
  *out = pt;
  if (!pt.t1_infinite) {
    if (pt.t1_rational) {
      out->t1 = ball(pt.t1_value, prec);
    } else {
      if (pt.t1_poly.degree() < 1) return false;
      const Isolation iso = isolate_squarefree(pt.t1_poly, prec);
      if (!iso.ok()) return false;
      Acb old;
      acb_set_arb(old.get(), pt.t1.get());
      const int k = follow_root(iso.roots, old);
      if (k < 0 || !iso.real[k]) return false;
      out->t1 = real_part(iso.roots[k]);
    }
  }
  if (pt.t_infinite) return true;
  if (pt.t_rational) {
    const Arb t = ball(pt.t_value, prec);
    acb_set_arb(out->t.get(), t.get());
    return true;
  }
  Isolation iso;
  if (pt.t_poly.degree() >= 1) {
    iso = isolate_squarefree(pt.t_poly, prec);
  } else {
    // a root of the curve's fiber over the new t1, in the point's own variable
    if (pt.t1_infinite) return false;  // the exact fibers at theta1 = pi carry t_poly
    const Arb w = s.field.generator(prec);
    const std::vector<Acb> c = fiber_coefficients(eq.curve, out->t1, w, pt.rotated, prec);
    if (c.empty() || acb_contains_zero(c.back().get())) return false;
    AcbPoly poly;
    for (size_t k = 0; k < c.size(); ++k) acb_poly_set_coeff_acb(poly.get(), slong(k), c[k].get());
    iso = isolate_once(poly, prec);
  }
  if (!iso.ok()) return false;
  const int k = follow_root(iso.roots, pt.t);
  if (k < 0) return false;
  out->t = iso.roots[k];
  return true;
}

void angles_of(const PointRef& pt, slong prec, Arb* theta1, Arb* alpha) {
  Arb pi;
  arb_const_pi(pi.get(), prec);
  if (pt.t1_infinite) arb_set(theta1->get(), pi.get());
  else *theta1 = two_atan(pt.t1, prec);
  if (pt.t_infinite) arb_set(alpha->get(), pi.get());
  else *alpha = alpha_of(pt.t, pt.rotated, prec);
}

const char* const kRankZeroCusp =
    "a cusp: dF = 0 there (rank 0, every joint aligned), so at least four direct-kinematics solutions meet";

namespace {

// cos and sin of 2 atan(t) for t = n/d exactly (d = 0: the angle pi).
void exact_cos_sin(bool infinite, const mpq_class& t, mpq_class* c, mpq_class* sn) {
  if (infinite) {
    *c = -1;
    *sn = 0;
    return;
  }
  const mpq_class den = 1 + t * t;
  *c = (1 - t * t) / den;
  *sn = 2 * t / den;
}

}  // namespace

// Rank 0 needs A1, B1, B2 aligned and A1, B1, B3 aligned (a flat platform through A1) with A2
// and A3 on that line too, so only a flat platform can have it; there the four partial
// derivatives of L2^2, L3^2 are written out from the pose, in exact rationals, independently of
// the half-angle polynomials. L2 = 0 or L3 = 0 is excluded (not a cusp, paper Sec. IV).
bool rank_zero_at(const ScaledSlice& s, const PointRef& pt) {
  if (!pt.exact || !s.flat) return false;
  mpq_class c1, s1, ca, sa;
  exact_cos_sin(pt.t1_infinite, pt.t1_value, &c1, &s1);
  exact_cos_sin(pt.t_infinite, pt.t_value, &ca, &sa);
  const mpq_class L1(s.L1), d1(s.d1), r3(s.p);  // B3 - B1 = R(alpha) (p, 0) in the scaled units
  const mpq_class b1x = L1 * c1, b1y = L1 * s1;
  const mpq_class v2x = b1x + d1 * ca - s.a2, v2y = b1y + d1 * sa;                   // B2 - A2
  const mpq_class v3x = b1x + r3 * ca - s.a3x, v3y = b1y + r3 * sa - s.a3y;          // B3 - A3
  const mpq_class dB1x = -L1 * s1, dB1y = L1 * c1;                                   // dB1/dtheta1
  const mpq_class ux = -sa, uy = ca;                                                 // d(direction)/dalpha
  const bool zero = v2x * dB1x + v2y * dB1y == 0 && d1 * (v2x * ux + v2y * uy) == 0 &&
                    v3x * dB1x + v3y * dB1y == 0 && r3 * (v3x * ux + v3y * uy) == 0;
  return zero && v2x * v2x + v2y * v2y != 0 && v3x * v3x + v3y * v3y != 0;
}

namespace {

// A Whitney polynomial at an exact point, decided exactly: evaluated in the chart turned by pi
// wherever a coordinate is infinite, so that the point is finite there and no formal degree
// enters.
bool whitney_vanishes_exactly(const ScaledSlice& s, const PointRef& pt, ZwPoly2 WhitneyEquations::*which) {
  ScaledSlice chart = pt.t1_infinite ? turned_theta1(s) : s;
  if (pt.t_infinite) chart = turned_alpha(chart);
  const ZwPoly2 P = whitney_equations(chart).*which;
  const mpq_class x = pt.t1_infinite ? mpq_class(0) : pt.t1_value, y = pt.t_infinite ? mpq_class(0) : pt.t_value;
  mpq_class a = 0, b = 0, xi = 1;
  for (int i = 0; i <= P.deg1(); ++i, xi *= x) {
    mpq_class yj = 1;
    for (int j = 0; j <= P.deg2(); ++j, yj *= y) {
      a += mpq_class(P.a.get(i, j)) * xi * yj;
      b += mpq_class(P.b.get(i, j)) * xi * yj;
    }
  }
  return s.field.is_rational() ? a + b == 0 : a == 0 && b == 0;  // a + b w, w irrational unless K = Q
}

}  // namespace

// Shows that a point where the route's condition vanishes is not a cusp, by a condition that
// does not degenerate there: Eq. 11 with another row u and column v of adj(J) (paper route),
// or the kernel taken from the other row of dF (Whitney), or L2 = 0 / L3 = 0 (not a cusp: the
// legs are not differentiable there, paper Sec. IV). Empty when it cannot be shown.
std::string refute_cusp(const RouteEquations& eq, const ScaledSlice& s, const ConstraintSystem& sys,
                        const PointRef& pt, slong prec) {
  const Arb w = s.field.generator(prec);
  Arb theta1, alpha;
  angles_of(pt, prec, &theta1, &alpha);
  Configuration c = configuration_at(s, theta1, alpha, w, prec);
  if (eq.route == Route::Whitney) {
    if (!acb_contains_zero(evaluate_at(eq.whitney_h3, pt, w, prec).get()))
      return "grad g . k with k from the second row of dF is nonzero";
  } else {
    const Eq11AtConfiguration e11(sys, c, prec);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (arb_is_nonzero(e11.value(i, j).get()))
          return "Eq. 11 with u = row " + std::to_string(i + 1) + ", v = column " + std::to_string(j + 1) +
                 " of adj(J) is nonzero";
    // adj(J) vanishes entirely (corank 2): Whitney's condition with a nonvanishing row of dF.
    const WhitneyEquations& W = eq.whitney_of(s);
    const bool row1 = !acb_contains_zero(evaluate_at(W.dL2_dtheta1, pt, w, prec).get()) ||
                      !acb_contains_zero(evaluate_at(W.dL2_dalpha, pt, w, prec).get());
    const bool row2 = !acb_contains_zero(evaluate_at(W.dL3_dtheta1, pt, w, prec).get()) ||
                      !acb_contains_zero(evaluate_at(W.dL3_dalpha, pt, w, prec).get());
    if (!acb_contains_zero(evaluate_at(W.g, pt, w, prec).get()))
      return "the pose map is regular there (det dF != 0)";
    if (row1 && !acb_contains_zero(evaluate_at(W.h2, pt, w, prec).get()))
      return "Whitney: grad(det dF) . k != 0 with k from the first row of dF";
    if (row2 && !acb_contains_zero(evaluate_at(W.h3, pt, w, prec).get()))
      return "Whitney: grad(det dF) . k != 0 with k from the second row of dF";
  }
  const Arb L2 = leg_length(s, c, 2, prec), L3 = leg_length(s, c, 3, prec);
  if (arb_contains_zero(L2.get()) || arb_contains_zero(L3.get()))
    return "L2 = 0 or L3 = 0 there (certified enclosure; the point lies on an exact L = 0 / stationary-leg locus)";
  return "";
}

// At an exact common root of the curve and the condition: it is a genuine cusp when the
// vectors the condition was built from do not vanish there (u = row 1 and v = column 1 of
// adj(J); or the first row of dF).
bool confirm_cusp(const RouteEquations& eq, const ScaledSlice& s, const ConstraintSystem& sys, const PointRef& pt,
                  slong prec) {
  const Arb w = s.field.generator(prec);
  if (eq.route == Route::Whitney) {
    if (!acb_contains_zero(evaluate_at(eq.whitney_row1[0], pt, w, prec).get()) ||
        !acb_contains_zero(evaluate_at(eq.whitney_row1[1], pt, w, prec).get()))
      return true;
    // The first row of dF vanishes (L2 stationary), so the route's condition says nothing there:
    // at an exact point, Whitney's condition with the kernel from the second row, decided exactly.
    if (!pt.exact) return false;
    const bool row2 = !whitney_vanishes_exactly(s, pt, &WhitneyEquations::dL3_dtheta1) ||
                      !whitney_vanishes_exactly(s, pt, &WhitneyEquations::dL3_dalpha);
    return row2 && whitney_vanishes_exactly(s, pt, &WhitneyEquations::h3);
  }
  Arb theta1, alpha;
  angles_of(pt, prec, &theta1, &alpha);
  Configuration c = configuration_at(s, theta1, alpha, w, prec);
  bool row = false, col = false;
  for (int i = 0; i < 3; ++i) {
    row = row || arb_is_nonzero(evaluate(sys.adjugate[0][i], c, prec).get());
    col = col || arb_is_nonzero(evaluate(sys.adjugate[i][0], c, prec).get());
  }
  return row && col;
}

PointVerdict classify_fiber_point(const RouteEquations& eq, const ScaledSlice& s, const ConstraintSystem& sys,
                                  const PointRef& pt, slong prec, bool may_confirm) {
  PointVerdict v;
  const std::string head = "fiber point " + describe(pt, prec) + ": ";
  if (may_confirm && rank_zero_at(s, pt)) {
    v.kind = PointVerdict::kCusp;
    v.line = head + kRankZeroCusp;
  } else if (const std::string how = refute_cusp(eq, s, sys, pt, prec); !how.empty()) {
    v.kind = PointVerdict::kNotCusp;
    v.line = head + "not a cusp (" + how + ")";
  } else if (may_confirm && confirm_cusp(eq, s, sys, pt, prec)) {
    v.kind = PointVerdict::kCusp;
    v.line = head + "a cusp (kept)";
  } else {
    v.line = head + "undecided";
  }
  return v;
}

std::string describe(const PointRef& pt, slong prec) {
  Arb theta1, alpha;
  angles_of(pt, prec, &theta1, &alpha);
  return "theta1 = " + decimal_string(theta1, 10) + ", alpha = " + decimal_string(alpha, 10);
}

// The exact fiber over a rational t1 = n/d (d = 0: theta1 = pi): its common real points.
bool exact_fiber_points(const RouteEquations& eq, const ScaledSlice& s, const mpz_class& n, const mpz_class& d,
                        slong prec, std::vector<PointRef>* points, std::string* why) {
  const ZwPoly g = homogeneous_fiber(eq.curve2, n, d), h = homogeneous_fiber(eq.condition2, n, d);
  std::vector<ExactCommonRoot> roots;
  if (!exact_common_roots(g, eq.curve2.deg2(), h, eq.condition2.deg2(), s.field, prec, &roots, why))
    return false;
  points->clear();
  for (const auto& r : roots) {
    if (!r.real) continue;
    PointRef pt;
    pt.t1_infinite = d == 0;
    if (d != 0) {
      mpq_class t1(n, d);
      t1.canonicalize();
      pt.t1 = ball(t1, prec);
      pt.t1_value = t1;
      pt.t1_rational = true;
    }
    pt.t_infinite = r.at_infinity;
    if (!r.at_infinity) acb_set(pt.t.get(), r.t.get());
    pt.exact = r.at_infinity || r.rational;
    if (r.rational) pt.t_value = r.value;
    pt.t_rational = r.rational;
    if (!r.at_infinity && !r.rational) pt.t_poly = r.poly;
    points->push_back(pt);
  }
  return true;
}

namespace {

// Whether P (a polynomial in t1 over K) vanishes at the real root r of the irreducible f,
// exactly: f divides both parts (P vanishes at every root of f), or f does not divide P's norm
// (at none); otherwise exactly one of P(r) and conj(P)(r) vanishes, and the one certified
// nonzero decides. Empty when that is undecided at prec.
std::optional<bool> vanishes_at_root(const ZwPoly& P, const ZPoly& f, const Arb& r, const QuadraticField& K,
                                     slong prec) {
  if (P.is_zero()) return true;
  if ((P.a.is_zero() || P.a.divisible_by(f)) && (P.b.is_zero() || P.b.divisible_by(f))) return true;
  if (!norm(P, K).divisible_by(f)) return false;
  const Arb w = K.generator(prec);
  if (arb_is_nonzero(evaluate(conjugate(P), r, w, prec).get())) return true;
  if (arb_is_nonzero(evaluate(P, r, w, prec).get())) return false;
  return std::nullopt;
}

// The fiber point over a real root r of f at t = 0 of the fiber's chart (alpha = 0, or alpha =
// pi when the fiber is rotated), when both the curve and the condition vanish there exactly:
// the chart's constant coefficients in t, polynomials in t1, decided at r.
bool exact_common_root_at_chart_zero(const RouteEquations& eq, const ScaledSlice& s, const ZPoly& f, const Arb& r,
                                     bool rotated, slong prec) {
  auto chart_zero = [&](const SlicePolynomial& P) -> const ZwPoly& {
    return P.coeff_in_t[rotated ? P.degree_in_t() : 0];
  };
  const std::optional<bool> curve = vanishes_at_root(chart_zero(eq.curve), f, r, s.field, prec);
  if (!curve.value_or(false)) return false;
  return vanishes_at_root(chart_zero(eq.condition), f, r, s.field, prec).value_or(false);
}

}  // namespace

// Over a real root of a removed factor: every real fiber point where the condition may vanish
// must be shown not to be a cusp. Rational roots get the exact fiber; algebraic ones the
// certified numerical fiber.
std::vector<std::string> reexamine(const RouteEquations& eq, const ScaledSlice& s, const ConstraintSystem& sys,
                                   ResultantFactor* factor, size_t root_index, bool* certified,
                                   std::vector<PointRef>* cusps) {
  std::vector<std::string> out;
  for (slong prec = precision::kIsolationStart; prec <= precision::kIsolationCap; prec = precision::next(prec)) {
    std::vector<PointRef> points;
    // A point may be confirmed as a cusp only where it is known to be a common root of the
    // curve and the condition: on an exact fiber (decided exactly); over an irrational t1, at
    // alpha = 0 or pi when both vanish there exactly (the special lines' crossings), or when it
    // is the one fiber root (real or not) where the condition may vanish — t1 is a root of R, so
    // the fiber holds a common root, and it can only be that one. Elsewhere a point the
    // condition's ball does not exclude may lie 1e-12 from the common root without being one
    // (12,6.001,8,6,5,5 at L1 = 5.000600031998080952754955893736 had such a "cusp" at 128 bits,
    // refuted at 256): it is refuted at a higher precision or stays undecided.
    std::vector<bool> may_confirm;
    if (factor->f.degree() == 1) {
      std::string why;
      // f = f1 t1 + f0: t1 = -f0 / f1.
      if (!exact_fiber_points(eq, s, -factor->f.coeff(0), factor->f.coeff(1), prec, &points, &why)) continue;
      may_confirm.assign(points.size(), cusps != nullptr);
    } else {
      if (!refine_factor_roots(factor, prec)) break;
      const Arb t1 = real_part(factor->roots[root_index].value);
      const Arb w = s.field.generator(prec);
      Fiber fiber = solve_fiber(eq.curve, t1, w, prec);
      if (!fiber.ok) continue;
      const FiberRestriction condition(eq.condition, t1, w, fiber.rotated, prec);
      int candidates = 0;
      for (const auto& root : fiber.roots) {
        if (!acb_contains_zero(condition.at(root.t).get())) continue;
        ++candidates;
        if (!root.real) continue;
        PointRef pt;  // a common root of the curve and the condition (or undecided)
        pt.t1 = t1;
        pt.t1_poly = factor->f;
        pt.rotated = fiber.rotated;
        pt.t = root.t;
        bool exact_common = false;
        if (acb_contains_zero(root.t.get()) &&
            exact_common_root_at_chart_zero(eq, s, factor->f, t1, fiber.rotated, prec)) {
          exact_common = true;  // t = 0 in the chart exactly: the box holding 0 holds that root
          pt.t_rational = true;
          pt.t_value = 0;
          acb_zero(pt.t.get());
        }
        points.push_back(pt);
        may_confirm.push_back(exact_common);
      }
      if (candidates == 1)
        for (size_t k = 0; k < may_confirm.size(); ++k) may_confirm[k] = true;
      for (size_t k = 0; k < may_confirm.size(); ++k) may_confirm[k] = may_confirm[k] && cusps != nullptr;
    }
    bool all_decided = true;
    out.clear();
    std::vector<PointRef> confirmed;
    for (size_t k = 0; k < points.size(); ++k) {
      const PointRef& pt = points[k];
      const PointVerdict v = classify_fiber_point(eq, s, sys, pt, prec, may_confirm[k]);
      out.push_back(v.line);
      if (v.kind == PointVerdict::kCusp) confirmed.push_back(pt);
      if (v.kind == PointVerdict::kUndecided) all_decided = false;
    }
    if (all_decided) {
      if (cusps) cusps->insert(cusps->end(), confirmed.begin(), confirmed.end());
      return out;
    }
  }
  *certified = false;
  return out;
}

}  // namespace elimination
}  // namespace cuspidal
