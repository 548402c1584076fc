#include "elimination/cusp_points.hpp"

#include "elimination/exact_fiber.hpp"
#include "roots/configuration.hpp"
#include "roots/precision.hpp"
#include "roots/univariate_kernel.hpp"

namespace cuspidal {
namespace engine {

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
    if (!fiber.ok) { v.why = fiber.why; continue; }
    std::vector<size_t> zero;
    for (size_t i = 0; i < fiber.roots.size(); ++i) {
      Acb h = evaluate_on_fiber(eq.condition, t1, w, fiber, fiber.roots[i].t, prec);
      if (acb_contains_zero(h.get())) zero.push_back(i);
    }
    if (zero.size() != 1) {
      v.why = zero.empty() ? "no common root found on the fiber at this precision"
                           : "several fiber roots may satisfy the cusp condition";
      continue;
    }
    const FiberRoot& root = fiber.roots[zero[0]];
    if (!root.real) {
      v.kind = FiberVerdict::kNoRealCusp;
      v.why = "the common root in t is not real";
      return v;
    }
    v.theta1 = two_atan(t1, prec);
    v.alpha = alpha_of(fiber, root.t, prec);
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

void angles_of(const PointRef& pt, slong prec, Arb* theta1, Arb* alpha) {
  Arb pi;
  arb_const_pi(pi.get(), prec);
  if (pt.t1_infinite) arb_set(theta1->get(), pi.get());
  else *theta1 = two_atan(pt.t1, prec);
  if (pt.t_infinite) arb_set(alpha->get(), pi.get());
  else *alpha = alpha_of(pt.t, pt.rotated, prec);
}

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
  if (eq.route == Route::Whitney)
    return !acb_contains_zero(evaluate_at(eq.whitney_row1[0], pt, w, prec).get()) ||
           !acb_contains_zero(evaluate_at(eq.whitney_row1[1], pt, w, prec).get());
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
    }
    pt.t_infinite = r.at_infinity;
    if (!r.at_infinity) acb_set(pt.t.get(), r.t.get());
    points->push_back(pt);
  }
  return true;
}

// Over a real root of a removed factor: every real fiber point where the condition may vanish
// must be shown not to be a cusp. Rational roots get the exact fiber; algebraic ones the
// certified numerical fiber.
std::vector<std::string> reexamine(const RouteEquations& eq, const ScaledSlice& s, const ConstraintSystem& sys,
                                   ResultantFactor* factor, size_t root_index, bool* certified,
                                   std::vector<PointRef>* cusps) {
  std::vector<std::string> out;
  for (slong prec = 2 * precision::kIsolationStart; prec <= precision::kIsolationCap; prec = precision::next(prec)) {
    std::vector<PointRef> points;
    if (factor->f.degree() == 1) {
      std::string why;
      // f = f1 t1 + f0: t1 = -f0 / f1.
      if (!exact_fiber_points(eq, s, -factor->f.coeff(0), factor->f.coeff(1), prec, &points, &why)) continue;
    } else {
      if (!refine_factor_roots(factor, prec)) break;
      const Arb t1 = real_part(factor->roots[root_index].value);
      const Arb w = s.field.generator(prec);
      Fiber fiber = solve_fiber(eq.curve, t1, w, prec);
      if (!fiber.ok) continue;
      for (const auto& root : fiber.roots) {
        if (!root.real) continue;
        if (!acb_contains_zero(evaluate_on_fiber(eq.condition, t1, w, fiber, root.t, prec).get())) continue;
        PointRef pt;  // a common root of the curve and the condition (or undecided)
        pt.t1 = t1;
        pt.rotated = fiber.rotated;
        pt.t = root.t;
        points.push_back(pt);
      }
    }
    bool all_decided = true;
    out.clear();
    std::vector<PointRef> confirmed;
    for (const auto& pt : points) {
      const std::string how = refute_cusp(eq, s, sys, pt, prec);
      if (!how.empty()) {
        out.push_back("fiber point " + describe(pt, prec) + ": not a cusp (" + how + ")");
      } else if (cusps && confirm_cusp(eq, s, sys, pt, prec)) {
        out.push_back("fiber point " + describe(pt, prec) + ": a cusp (kept)");
        confirmed.push_back(pt);
      } else {
        out.push_back("fiber point " + describe(pt, prec) + ": undecided");
        all_decided = false;
      }
    }
    if (all_decided) {
      if (cusps) cusps->insert(cusps->end(), confirmed.begin(), confirmed.end());
      return out;
    }
  }
  *certified = false;
  return out;
}

}  // namespace engine
}  // namespace cuspidal
