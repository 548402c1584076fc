#include "apps/cusp_engine.hpp"

#include <flint/fmpq.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <sstream>

#include "elimination/common_component.hpp"
#include "elimination/exact_fiber.hpp"
#include "elimination/factors.hpp"
#include "elimination/quotient.hpp"
#include "roots/k_roots.hpp"
#include "elimination/resultant.hpp"
#include "kinematics/slice_equations.hpp"
#include "roots/configuration.hpp"
#include "roots/fiber.hpp"

namespace cuspidal {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

constexpr slong kMaxPrec = 1 << 15;

// The equations of one route, as the back-substitution needs them.
struct RouteEquations {
  std::string name;
  SlicePolynomial curve;      // the singular curve (Eq. 6, or det dF)
  SlicePolynomial condition;  // the cusp condition (Eq. 11, or grad g . k)
  ZwPoly2 curve2, condition2;
  std::vector<Locus> loci;
  ZwPoly2 whitney_h3;                    // Whitney: the condition with the kernel from row 2
  std::array<ZwPoly2, 2> whitney_row1;   // Whitney: dL2^2/dtheta1, dL2^2/dalpha
  // The paper route falls back on Whitney's conditions at points where every row and column
  // of adj(J) vanishes; they are built only when such a point turns up.
  mutable std::unique_ptr<WhitneyEquations> whitney;
  const WhitneyEquations& whitney_of(const ScaledSlice& s) const {
    if (!whitney) whitney.reset(new WhitneyEquations(whitney_equations(s)));
    return *whitney;
  }
};

Locus locus_from(const std::string& name, const std::string& reason, const ZwPoly2& f1, const ZwPoly2& f2,
                 const ScaledSlice& s) {
  Locus l;
  l.name = name;
  l.reason = reason;
  l.poly = resultant_in_t(f1, f2, s.D0, s.rational_field);
  l.norm = s.rational_field ? l.poly.a : norm(l.poly, s.D0);
  return l;
}

RouteEquations paper_route(const ScaledSlice& s, const ConstraintSystem& sys) {
  RouteEquations r;
  r.name = "paper-eq6-eq11";
  PaperEquations e = paper_equations(s, sys);
  r.curve2 = e.eq6;
  r.condition2 = e.eq11;
  r.loci.push_back(half_angle_locus());
  // u = row 1 of adj(J) = (k1 k2, -k2 k5, k3 k5) vanishes iff (k2, k5), (k2, k3) or (k1, k5) vanish;
  // v = column 1 = (k1 k2, k3 k4, -k1 k4) iff (k1, k3), (k1, k4) or (k2, k4). Either makes
  // Eq. 11 hold identically. Each k_i = 0 is a collinearity (algebra-facts: k1 (A2,B2,B3), ...).
  struct Pair { int a, b; const char* name; const char* reason; };
  const Pair pairs[] = {
      {1, 4, "row1:k2=k5=0", "k2 = k5 = 0: legs 2 and 3 both pass through B1; row 1 of adj(J) vanishes, Eq. 11 holds identically"},
      {1, 2, "row1:k2=k3=0", "k2 = k3 = 0: A3, B3, B1, B2 aligned or L3 = 0; row 1 of adj(J) vanishes, Eq. 11 holds identically"},
      {0, 4, "row1:k1=k5=0", "k1 = k5 = 0: A2, B2, B3, B1 aligned or L2 = 0; row 1 of adj(J) vanishes, Eq. 11 holds identically"},
      {0, 2, "col1:k1=k3=0", "k1 = k3 = 0: legs 2 and 3 both along the line B2B3; column 1 of adj(J) vanishes, Eq. 11 holds identically"},
      {0, 3, "col1:k1=k4=0", "k1 = k4 = 0: legs 1 and 2 both pass through B3; column 1 of adj(J) vanishes, Eq. 11 holds identically"},
      {1, 3, "col1:k2=k4=0", "k2 = k4 = 0: legs 1 and 3 both along the line B1B3; column 1 of adj(J) vanishes, Eq. 11 holds identically"},
  };
  for (const auto& p : pairs) r.loci.push_back(locus_from(p.name, p.reason, e.k[p.a], e.k[p.b], s));
  r.curve = SlicePolynomial::from(r.curve2);
  r.condition = SlicePolynomial::from(r.condition2);
  return r;
}

RouteEquations whitney_route(const ScaledSlice& s) {
  RouteEquations r;
  r.name = "whitney-pose-map";
  WhitneyEquations w = whitney_equations(s);
  r.curve2 = w.g;
  r.condition2 = w.h2;
  r.loci.push_back(half_angle_locus());
  r.loci.push_back(locus_from(
      "grad-L2=0",
      "dL2^2/dtheta1 = dL2^2/dalpha = 0 (L2 stationary, e.g. L2 = 0): the kernel vector taken from the first row "
      "of dF vanishes, so grad g . k = 0 holds identically",
      w.dL2_dtheta1, w.dL2_dalpha, s));
  r.whitney_h3 = w.h3;
  r.whitney_row1 = {w.dL2_dtheta1, w.dL2_dalpha};
  r.curve = SlicePolynomial::from(r.curve2);
  r.condition = SlicePolynomial::from(r.condition2);
  return r;
}

Arb real_part(const Acb& z) {
  Arb r;
  arb_set(r.get(), acb_realref(z.get()));
  return r;
}

Arb two_atan(const Arb& t, slong prec) {
  Arb a;
  arb_atan(a.get(), t.get(), prec);
  arb_mul_2exp_si(a.get(), a.get(), 1);
  return a;
}

bool enough_digits(const Arb& x, int digits) {
  // Near zero, relative accuracy is meaningless: accept an absolute radius below 10^-(digits+2).
  if (arb_contains_zero(x.get())) {
    mag_t m;
    mag_init(m);
    arb_get_mag(m, x.get());
    const double bound = mag_get_d(m);
    mag_clear(m);
    return bound < std::pow(10.0, -(digits + 2));
  }
  return accurate_digits(x) >= digits + 2;
}

std::string format_value(const Arb& x, int digits) {
  if (arb_contains_zero(x.get())) return "0";
  return decimal_string(x, digits);
}

// Exact check that [lo, hi] isolates a simple root of f: a sign change at rational endpoints.
bool exact_sign_change(const ZPoly& f, const mpq_class& lo, const mpq_class& hi) {
  fmpq_t a, b;
  fmpz_t fa, fb;
  fmpq_init(a); fmpq_init(b); fmpz_init(fa); fmpz_init(fb);
  fmpq_set_mpq(a, lo.get_mpq_t());
  fmpq_set_mpq(b, hi.get_mpq_t());
  fmpq_t va, vb;
  fmpq_init(va); fmpq_init(vb);
  fmpz_poly_evaluate_fmpq(va, f.get(), a);
  fmpz_poly_evaluate_fmpq(vb, f.get(), b);
  const bool ok = fmpq_sgn(va) * fmpq_sgn(vb) < 0;
  fmpq_clear(a); fmpq_clear(b); fmpq_clear(va); fmpq_clear(vb); fmpz_clear(fa); fmpz_clear(fb);
  return ok;
}

struct FiberVerdict {
  enum Kind { kCusp, kNoRealCusp, kUndecided } kind = kUndecided;
  Arb theta1, alpha, L2, L3;
  std::string why;
};

// Back-substitution over one real root t1* of a factor: the unique common root t* of the
// curve and the condition, certified (all other fiber roots have a certified nonzero
// condition), real, then theta1, alpha, L2, L3 to the requested digits.
// A real root of Q as a ball at a requested precision (false if refinement fails).
using RootAt = std::function<bool(slong prec, Arb* t1)>;

FiberVerdict back_substitute(const RouteEquations& eq, const ScaledSlice& s, const RootAt& root_at, int digits) {
  FiberVerdict v;
  slong prec = std::max<slong>(128, slong(digits * 3.33) + 64);
  for (; prec <= kMaxPrec; prec *= 2) {
    Arb t1;
    if (!root_at(prec, &t1)) { v.why = "root refinement lost track of the root"; return v; }
    const Arb w = sqrt_ball(s.rational_field ? mpz_class(1) : s.D0, prec);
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

// A point of the slice where the curve and the condition may both vanish: t1 finite (a ball)
// or infinite (theta1 = pi); t finite, in the rotated variable t' = -1/t, or infinite (alpha = pi).
struct PointRef {
  bool t1_infinite = false;
  Arb t1;
  bool rotated = false;
  bool t_infinite = false;
  Acb t;
};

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
  acb_poly_t poly;
  acb_poly_init(poly);
  for (int j = 0; j <= n; ++j) {
    const int k = pt.rotated ? n - j : j;
    Acb v = c[j];
    if (pt.rotated && (j % 2)) acb_neg(v.get(), v.get());
    acb_poly_set_coeff_acb(poly, k, v.get());
  }
  Acb r;
  acb_poly_evaluate(r.get(), poly, pt.t.get(), prec);
  acb_poly_clear(poly);
  return r;
}

void angles_of(const PointRef& pt, slong prec, Arb* theta1, Arb* alpha) {
  Arb pi;
  arb_const_pi(pi.get(), prec);
  if (pt.t1_infinite) arb_set(theta1->get(), pi.get());
  else *theta1 = two_atan(pt.t1, prec);
  if (pt.t_infinite) {
    arb_set(alpha->get(), pi.get());
  } else {
    *alpha = two_atan(real_part(pt.t), prec);
    if (pt.rotated) {
      if (arb_is_positive(alpha->get())) arb_sub(alpha->get(), alpha->get(), pi.get(), prec);
      else arb_add(alpha->get(), alpha->get(), pi.get(), prec);
    }
  }
}

// Shows that a point where the route's condition vanishes is not a cusp, by a condition that
// does not degenerate there: Eq. 11 with another row u and column v of adj(J) (paper route),
// or the kernel taken from the other row of dF (Whitney), or L2 = 0 / L3 = 0 (not a cusp: the
// legs are not differentiable there, paper Sec. IV). Empty when it cannot be shown.
std::string refute_cusp(const RouteEquations& eq, const ScaledSlice& s, const ConstraintSystem& sys,
                        const PointRef& pt, slong prec) {
  const Arb w = sqrt_ball(s.rational_field ? mpz_class(1) : s.D0, prec);
  Arb theta1, alpha;
  angles_of(pt, prec, &theta1, &alpha);
  Configuration c = configuration_at(s, theta1, alpha, w, prec);
  if (eq.name == "whitney-pose-map") {
    if (!acb_contains_zero(evaluate_at(eq.whitney_h3, pt, w, prec).get()))
      return "grad g . k with k from the second row of dF is nonzero";
  } else {
    const Eq11AtConfiguration e11(sys, c, prec);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (certain_sign(e11.value(i, j)) != 0)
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
  const Arb w = sqrt_ball(s.rational_field ? mpz_class(1) : s.D0, prec);
  if (eq.name == "whitney-pose-map")
    return !acb_contains_zero(evaluate_at(eq.whitney_row1[0], pt, w, prec).get()) ||
           !acb_contains_zero(evaluate_at(eq.whitney_row1[1], pt, w, prec).get());
  Arb theta1, alpha;
  angles_of(pt, prec, &theta1, &alpha);
  Configuration c = configuration_at(s, theta1, alpha, w, prec);
  bool row = false, col = false;
  for (int i = 0; i < 3; ++i) {
    row = row || certain_sign(evaluate(sys.adjugate[0][i], c, prec)) != 0;
    col = col || certain_sign(evaluate(sys.adjugate[i][0], c, prec)) != 0;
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
  if (!exact_common_roots(g, eq.curve2.deg2(), h, eq.condition2.deg2(), s.D0, s.rational_field, prec, &roots, why))
    return false;
  points->clear();
  for (const auto& r : roots) {
    if (!r.real) continue;
    PointRef pt;
    pt.t1_infinite = d == 0;
    if (d != 0) {
      fmpq_t q;
      fmpq_init(q);
      fmpz_set_mpz(fmpq_numref(q), n.get_mpz_t());
      fmpz_set_mpz(fmpq_denref(q), d.get_mpz_t());
      fmpq_canonicalise(q);
      arb_set_fmpq(pt.t1.get(), q, prec);
      fmpq_clear(q);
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
                                   ResultantFactor* factor, size_t root_index, bool* certified) {
  std::vector<std::string> out;
  for (slong prec = 256; prec <= 4096; prec *= 2) {
    std::vector<PointRef> points;
    if (factor->f.degree() == 1) {
      std::string why;
      // f = f1 t1 + f0: t1 = -f0 / f1.
      if (!exact_fiber_points(eq, s, -factor->f.coeff(0), factor->f.coeff(1), prec, &points, &why)) continue;
    } else {
      if (!refine_factor_roots(factor, prec)) break;
      const Arb t1 = real_part(factor->roots[root_index].value);
      const Arb w = sqrt_ball(s.rational_field ? mpz_class(1) : s.D0, prec);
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
    bool all_refuted = true;
    out.clear();
    for (const auto& pt : points) {
      const std::string how = refute_cusp(eq, s, sys, pt, prec);
      out.push_back("fiber point " + describe(pt, prec) + ": " + (how.empty() ? "undecided" : "not a cusp (" + how + ")"));
      if (how.empty()) all_refuted = false;
    }
    if (all_refuted) return out;
  }
  *certified = false;
  return out;
}

void fill_geometry(CuspReport* rep, const Geometry& g, const mpq_class& L1, const std::string& L1_text,
                   const ScaledSlice& s) {
  for (const auto& t : g.input().text) rep->geometry_text.push_back(t);
  rep->L1_text = L1_text;
  rep->D = exact_string(g.q_squared());
  rep->D_squarefree = s.D0.get_str();
  rep->rational_field = s.rational_field;
  rep->flat_platform = s.flat;
}

}  // namespace

CuspReport compute_cusps(const Geometry& g, const mpq_class& L1, const std::string& L1_text,
                         const CuspOptions& options) {
  const auto t_start = Clock::now();
  CuspReport rep;
  const ScaledSlice s = ScaledSlice::make(g, L1);
  fill_geometry(&rep, g, L1, L1_text, s);
  const ConstraintSystem sys = derive_constraints(s);

  std::string route = options.route;
  if (route == "auto") {
    route = s.flat ? "whitney" : "paper";
    rep.route_reason = s.flat ? "flat platform (q = 0): dGamma/dtheta is singular everywhere and Eq. 11 carries no "
                                "information; Whitney's condition on the pose map is used"
                              : "the paper's Eqs. 6 and 11";
  }
  if (route == "paper" && s.flat) {
    route = "whitney";
    rep.route_reason = "flat platform: the paper's route is void, switched to Whitney's condition";
  }

  auto t0 = Clock::now();
  RouteEquations eq = route == "paper" ? paper_route(s, sys) : whitney_route(s);
  rep.timings_ms.build = ms_since(t0);

  t0 = Clock::now();
  ResultantStats stats;
  ZwPoly R = resultant_in_t(eq.curve2, eq.condition2, s.D0, s.rational_field, &stats, options.threads);
  if (R.is_zero() && route == "paper" && !s.flat) {
    // The curve and the condition share a component C (e.g. a base similar to the platform:
    // the family "platform parallel to the base" is singular). Divide it out of both and look
    // for the isolated cusps on the rest; C itself is reported, and no claim is made about it.
    ZwPoly2 C, G1, H1;
    if (common_component(eq.curve2, eq.condition2, &C, &G1, &H1) && G1.deg2() > 0 && H1.deg2() > 0) {
      rep.certified = false;
      rep.uncertified_reasons.push_back(
          "the singular curve has a component of bidegree (" + std::to_string(C.deg1()) + ", " +
          std::to_string(C.deg2()) + ") in (t1, t) on which Eq. 11 holds identically (a degenerate design, e.g. a "
          "base similar to the platform); its points are not isolated cusps and no claim is made about them. "
          "The cusps listed are the isolated ones on the rest of the curve");
      rep.notes.push_back("common component of Eq. 6 and Eq. 11 divided out (bivariate gcd over Z)");
      eq.curve2 = G1;
      eq.condition2 = H1;
      eq.curve = SlicePolynomial::from(G1);
      eq.condition = SlicePolynomial::from(H1);
      eq.loci.push_back(locus_from("common-component",
                                   "the point lies on the common component as well (a crossing of two components)",
                                   G1, C, s));
      R = resultant_in_t(eq.curve2, eq.condition2, s.D0, s.rational_field, &stats, options.threads);
    }
  }
  if (R.is_zero() && route == "paper") {
    rep.notes.push_back("Res_t(Eq. 6, Eq. 11) is identically zero (the two share a component): switched to Whitney's route");
    rep.route_reason = "the paper's resultant vanished identically";
    route = "whitney";
    eq = whitney_route(s);
    R = resultant_in_t(eq.curve2, eq.condition2, s.D0, s.rational_field, &stats, options.threads);
  }
  rep.timings_ms.resultant = ms_since(t0);
  rep.route = eq.name;
  rep.resultant_primes = stats.primes;
  rep.resultant_degree_bound = long(eq.curve2.deg2()) * eq.condition2.deg1() + long(eq.condition2.deg2()) * eq.curve2.deg1();
  if (R.is_zero()) {
    rep.certified = false;
    rep.uncertified_reasons.push_back(
        "the singular curve and the cusp condition share a component (resultant identically zero on both routes), "
        "e.g. a base similar to the platform; the cusp set of this slice is not a finite set of points here");
    rep.timings_ms.total = ms_since(t_start);
    return rep;
  }
  rep.resultant_degree = R.degree();

  std::vector<ResultantFactor> factors;
  std::string why;
  FactorStats fstats;
  FactorOptions fopt;
  fopt.lazy_kept_roots = true;  // Q is isolated over K below
  if (!split_resultant(R, s.D0, s.rational_field, eq.loci, &factors, &why, fopt, &fstats)) {
    rep.certified = false;
    rep.uncertified_reasons.push_back(why);
  }
  // "factor": factoring the norm and proving each removed factor's reason; "isolate": the
  // certified root enclosures with their platform-versus-mirror decisions.
  rep.timings_ms.factor = fstats.factor_ms + fstats.loci_ms;
  rep.timings_ms.isolate = fstats.isolate_ms;

  std::vector<PointRef> cusps_at_pi;
  if (R.degree() < rep.resultant_degree_bound) {
    // A degree drop is a root at t1 = infinity: theta1 = pi, the half-angle's blind spot.
    // Its fiber is exact: examine every common real point there.
    std::vector<PointRef> points;
    std::string why;
    const std::string drop = "R(t1) drops degree (" + std::to_string(R.degree()) + " < " +
                             std::to_string(rep.resultant_degree_bound) + "): the fiber theta1 = pi was examined";
    if (!exact_fiber_points(eq, s, 1, 0, 256, &points, &why)) {
      rep.certified = false;
      rep.uncertified_reasons.push_back(drop + " but " + why);
    } else {
      RemovedFactorReport r;
      r.degree = rep.resultant_degree_bound - R.degree();
      r.multiplicity = 1;
      r.reason = "theta1 = pi (t1 = infinity): " + std::to_string(points.size()) + " common real point(s) on the exact fiber";
      r.locus = "theta1=pi";
      r.check = "exact fiber at t1 = infinity (leading coefficients in t1), common roots decided exactly";
      for (const auto& pt : points) {
        const std::string how = refute_cusp(eq, s, sys, pt, 256);
        if (!how.empty()) {
          r.reexamined.push_back("fiber point " + describe(pt, 256) + ": not a cusp (" + how + ")");
        } else if (confirm_cusp(eq, s, sys, pt, 256)) {
          r.reexamined.push_back("fiber point " + describe(pt, 256) + ": a cusp (kept)");
          cusps_at_pi.push_back(pt);
        } else {
          r.reexamined.push_back("fiber point " + describe(pt, 256) + ": undecided");
          rep.certified = false;
          rep.uncertified_reasons.push_back("a point of the theta1 = pi fiber could not be classified");
        }
      }
      rep.notes.push_back(drop);
      rep.removed.push_back(std::move(r));
    }
  }

  for (auto& F : factors) {
    if (F.removed()) continue;
    rep.q_degree += F.degree_over_K * F.multiplicity;
  }

  t0 = Clock::now();
  std::vector<ResultantFactor*> kept;
  for (auto& F : factors) {
    if (F.removed()) {
      RemovedFactorReport r;
      r.degree = F.degree_over_K;
      r.multiplicity = F.multiplicity;
      r.real_roots = F.real_platform_roots();
      for (size_t k = 0; k < F.loci.size(); ++k) {
        const Locus& L = eq.loci[F.loci[k]];
        r.reason += (k ? "; " : "") + L.reason;
        r.locus += (k ? "," : "") + L.name;
      }
      r.check = F.check;
      for (size_t i = 0; i < F.roots.size(); ++i) {
        if (!(F.roots[i].real && F.roots[i].this_platform)) continue;
        bool ok = true;
        auto lines = reexamine(eq, s, sys, &F, i, &ok);
        r.reexamined.insert(r.reexamined.end(), lines.begin(), lines.end());
        if (!ok) {
          rep.certified = false;
          rep.uncertified_reasons.push_back("a real root of a removed factor (" + r.locus +
                                            ") carries a fiber point that could not be shown not to be a cusp");
        }
      }
      rep.removed.push_back(std::move(r));
      continue;
    }
    kept.push_back(&F);
  }
  // Q over K: its real roots are this platform's by construction, and it has half the
  // degree of its norm. If Q cannot be isolated (not square-free), fall back on the roots of
  // the irreducible factors of the norm with their platform decisions.
  auto add_cusp = [&](const FiberVerdict& v, long multiplicity, const mpq_class& lo, const mpq_class& hi,
                      bool interval_checked) {
    CuspPointReport c;
    c.theta1 = format_value(v.theta1, options.digits);
    c.alpha = format_value(v.alpha, options.digits);
    c.L2 = format_value(v.L2, options.digits);
    c.L3 = format_value(v.L3, options.digits);
    c.theta1_value = arf_get_d(arb_midref(v.theta1.get()), ARF_RND_NEAR);
    c.multiplicity = multiplicity;
    if (!interval_checked) {
      rep.certified = false;
      rep.uncertified_reasons.push_back("an isolating interval failed its exact sign-change check");
    }
    c.t1_lo = exact_string(lo);
    c.t1_hi = exact_string(hi);
    rep.cusps.push_back(std::move(c));
  };
  auto handle = [&](const FiberVerdict& v) {
    if (v.kind == FiberVerdict::kNoRealCusp) {
      rep.notes.push_back("a real root of Q has a non-real common root in t: no cusp there");
      return false;
    }
    if (v.kind == FiberVerdict::kUndecided) {
      rep.certified = false;
      rep.uncertified_reasons.push_back("back-substitution undecided at a real root of Q: " + v.why);
      return false;
    }
    return true;
  };
  ZwPoly Q;
  std::string qwhy;
  std::unique_ptr<KRoots> qroots;
  const auto t_isolate = Clock::now();
  std::vector<const ZwPoly*> locus_polys;
  for (const auto& L : eq.loci) locus_polys.push_back(&L.poly);
  if (quotient_by_removed(R, factors, s.D0, s.rational_field, &Q, &qwhy, locus_polys)) {
    qroots.reset(new KRoots(Q, s.D0, s.rational_field));
    if (!qroots->isolate(128)) qroots.reset();
  }
  const double isolate_ms = ms_since(t_isolate);
  rep.timings_ms.isolate += isolate_ms;
  if (!qroots)
    rep.notes.push_back(qwhy.empty() ? "Q over K has multiple roots (not square-free); roots taken from the norm's factors"
                                     : "Q over K not formed (" + qwhy + "); roots taken from the norm's factors");
  if (qroots) {
    rep.notes.push_back("real roots isolated on Q over K (degree " + std::to_string(Q.degree()) + ")");
    for (size_t i = 0; i < qroots->roots().size(); ++i) {
      if (!qroots->real()[i]) continue;
      RootAt at = [&, i](slong prec, Arb* t1) {
        if (!qroots->refine(prec)) return false;
        *t1 = real_part(qroots->roots()[i]);
        return true;
      };
      FiberVerdict v = back_substitute(eq, s, at, options.digits);
      if (!handle(v)) continue;
      mpq_class lo, hi;
      ball_endpoints(real_part(qroots->roots()[i]), &lo, &hi);
      const int slo = sign_at(Q, lo, s.D0), shi = sign_at(Q, hi, s.D0);
      add_cusp(v, 1, lo, hi, slo * shi < 0);
    }
  } else {
    for (ResultantFactor* F : kept) {
      std::string why;
      if (!ensure_platform_roots(F, R, s.D0, 128, &why)) {
        rep.certified = false;
        rep.uncertified_reasons.push_back(why);
        continue;
      }
      for (size_t i = 0; i < F->roots.size(); ++i) {
        if (!(F->roots[i].real && F->roots[i].this_platform)) continue;
        RootAt at = [F, i](slong prec, Arb* t1) {
          if (!refine_factor_roots(F, prec)) return false;
          *t1 = real_part(F->roots[i].value);
          return true;
        };
        FiberVerdict v = back_substitute(eq, s, at, options.digits);
        if (!handle(v)) continue;
        mpq_class lo, hi;
        ball_endpoints(real_part(F->roots[i].value), &lo, &hi);
        add_cusp(v, F->multiplicity, lo, hi, exact_sign_change(F->f, lo, hi));
      }
    }
  }
  for (const auto& pt : cusps_at_pi) {
    // theta1 = pi exactly; alpha and the lengths to the requested digits.
    for (slong prec = 256; prec <= kMaxPrec; prec *= 2) {
      Arb theta1, alpha;
      PointRef p = pt;
      angles_of(p, prec, &theta1, &alpha);
      const Arb w = sqrt_ball(s.rational_field ? mpz_class(1) : s.D0, prec);
      Configuration c = configuration_at(s, theta1, alpha, w, prec);
      const Arb L2 = leg_length(s, c, 2, prec), L3 = leg_length(s, c, 3, prec);
      if (!(enough_digits(alpha, options.digits) && enough_digits(L2, options.digits) &&
            enough_digits(L3, options.digits)) && prec < kMaxPrec)
        continue;
      CuspPointReport cp;
      cp.theta1 = format_value(theta1, options.digits);
      cp.alpha = format_value(alpha, options.digits);
      cp.L2 = format_value(L2, options.digits);
      cp.L3 = format_value(L3, options.digits);
      cp.theta1_value = 3.141592653589793;
      cp.t1_lo = cp.t1_hi = "infinity";
      rep.cusps.push_back(cp);
      break;
    }
  }
  std::sort(rep.cusps.begin(), rep.cusps.end(),
            [](const CuspPointReport& a, const CuspPointReport& b) { return a.theta1_value < b.theta1_value; });
  rep.timings_ms.backsubstitute = ms_since(t0) - isolate_ms;
  rep.timings_ms.total = ms_since(t_start);
  return rep;
}

}  // namespace cuspidal
