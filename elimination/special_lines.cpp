#include "elimination/special_lines.hpp"

#include <flint/fmpz_poly_factor.h>
#include <flint/nmod_poly.h>

#include "algebra/owners.hpp"

#include "elimination/modular.hpp"
#include "elimination/quotient.hpp"
#include "kinematics/slice_equations.hpp"
#include "roots/configuration.hpp"
#include "roots/precision.hpp"
#include "roots/univariate_kernel.hpp"

namespace cuspidal {
namespace {

// P(t1, t0) for a rational t0, denominators cleared.
ZwPoly restrict_t(const ZwPoly2& P, const mpq_class& t0) {
  const int E = std::max(P.deg2(), 0);
  const mpz_class num = t0.get_num(), den = t0.get_den();
  ZwPoly out;
  for (int i = 0; i <= P.deg1(); ++i) {
    mpz_class va = 0, vb = 0, np = 1;
    std::vector<mpz_class> dp(E + 1, 1);
    for (int k = 1; k <= E; ++k) dp[k] = dp[k - 1] * den;
    for (int j = 0; j <= E; ++j) {
      const mpz_class m = np * dp[E - j];
      va += P.a.get(i, j) * m;
      vb += P.b.get(i, j) * m;
      np *= num;
    }
    out.a.set_coeff(i, va);
    out.b.set_coeff(i, vb);
  }
  return out;
}

ZwPoly row_in_t(const ZwPoly2& g, int i) {
  ZwPoly r;
  for (int j = 0; j <= g.deg2(); ++j) {
    r.a.set_coeff(j, g.a.get(i, j));
    r.b.set_coeff(j, g.b.get(i, j));
  }
  return r;
}

// The factor of g free of t1: the gcd over K of its rows (polynomials in t).
ZwPoly t_content(const ZwPoly2& g, const QuadraticField& K) {
  ZwPoly c;
  bool first = true;
  for (int i = 0; i <= g.deg1(); ++i) {
    const ZwPoly r = row_in_t(g, i);
    if (r.is_zero()) continue;
    c = first ? r : gcd_over_K(c, r, K);
    first = false;
    if (c.degree() <= 0) break;
  }
  return c;
}

bool vanishes_at_zero(const ZwPoly& c) { return c.a.coeff(0) == 0 && c.b.coeff(0) == 0; }

// x / y over K when y divides x, made primitive (false when it does not divide).
bool divide_over_K(const ZwPoly& x, const ZwPoly& y, const QuadraticField& K, ZwPoly* q) {
  auto pseudo = [](const ZPoly& a, const ZPoly& b, ZPoly* out) {
    if (a.is_zero()) { *out = ZPoly(); return true; }
    ZPoly r;
    ulong d;
    fmpz_poly_pseudo_divrem(out->get(), r.get(), &d, a.get(), b.get());
    return r.is_zero();
  };
  if (K.is_rational()) {
    if (!pseudo(x.a, y.a, &q->a)) return false;
    q->b = ZPoly();
  } else {
    const ZwPoly T = mul(x, conjugate(y), K);
    const ZPoly N = norm(y, K);
    ZPoly qa, qb;
    if (!pseudo(T.a, N, &qa) || !pseudo(T.b, N, &qb)) return false;
    q->a = qa;
    q->b = qb;
  }
  // A common integer content does not change the roots.
  Fmpz ca, cb, g;
  fmpz_poly_content(ca.get(), q->a.get());
  fmpz_poly_content(cb.get(), q->b.get());
  fmpz_gcd(g.get(), ca.get(), cb.get());
  if (!fmpz_is_zero(g.get()) && !fmpz_is_one(g.get())) {
    fmpz_poly_scalar_divexact_fmpz(q->a.get(), q->a.get(), g.get());
    fmpz_poly_scalar_divexact_fmpz(q->b.get(), q->b.get(), g.get());
  }
  return true;
}

Sign sign_at_ball(const ZwPoly& p, const Arb& x, const QuadraticField& K, slong prec) {
  return KPolynomial(p, K).sign_at(x, prec);
}
bool nonzero(Sign s) { return s == Sign::Positive || s == Sign::Negative; }

struct LineData {
  ZwPoly a, b, c, d, gt;  // dL2^2/dtheta1, dL2^2/dalpha, dL3^2/dtheta1, dL3^2/dalpha, d(det dF)/dt on the line
  std::string why;
};

LineData line_data(const ScaledSlice& chart, const mpq_class& t0) {
  const WhitneyEquations w = whitney_equations(chart);
  LineData L;
  L.a = restrict_t(w.dL2_dtheta1, t0);
  L.b = restrict_t(w.dL2_dalpha, t0);
  L.c = restrict_t(w.dL3_dtheta1, t0);
  L.d = restrict_t(w.dL3_dalpha, t0);
  L.gt = restrict_t(ZwPoly2{w.g.a.derivative(2), w.g.b.derivative(2)}, t0);
  return L;
}

// Whitney's conditions at a point tau of the line (a root of a and c); the cusp when they hold.
bool classify_point(const ScaledSlice& chart, const LineData& L, const Arb& tau, const Arb& theta1,
                    const Arb& alpha_chart, const Arb& alpha_true, slong prec, LineCusp* out, std::string* why) {
  const QuadraticField& K = chart.field;
  if (!nonzero(sign_at_ball(L.gt, tau, K, prec))) {
    *why = "the rest of the singular curve may pass through the point (a crossing of two components)";
    return false;
  }
  const bool row1 = nonzero(sign_at_ball(L.b, tau, K, prec));
  const bool row2 = !row1 && nonzero(sign_at_ball(L.d, tau, K, prec));
  if (!row1 && !row2) {
    *why = "dF may vanish at the point (rank 0)";
    return false;
  }
  if (!nonzero(sign_at_ball(derivative(row1 ? L.a : L.c), tau, K, prec))) {
    *why = "the kernel may be tangent to the line to second order (a degenerate cusp)";
    return false;
  }
  const Configuration conf = configuration_at(chart, theta1, alpha_chart, K.generator(prec), prec);
  out->L2 = leg_length(chart, conf, 2, prec);
  out->L3 = leg_length(chart, conf, 3, prec);
  if (!arb_is_positive(out->L2.get()) || !arb_is_positive(out->L3.get())) {
    *why = "L2 or L3 may be 0 at the point";
    return false;
  }
  out->theta1 = theta1;
  out->alpha = alpha_true;
  return true;
}

void decide_line(const ScaledSlice& chart, const mpq_class& t0, const Arb& alpha_true, int digits, SpecialLine* line) {
  const QuadraticField& K = chart.field;
  const slong prec = precision::bits_for_digits(digits, 64);
  const LineData L = line_data(chart, t0);
  line->decided = false;
  if (L.gt.is_zero()) {
    line->reason = "the line is a multiple component of det dF: Whitney's conditions do not apply";
    return;
  }
  if (L.a.is_zero() && L.c.is_zero()) {
    // dF (1, 0) = 0 all along the line: F is constant on it. With v = B1 - A1 on the circle
    // |v| = L1, |v + c_i|^2 constant forces c_i = 0: the base is the platform turned by alpha0
    // (a congruent design), B_i - A_i = B1 - A1 for every leg, and the line is the joint point
    // L2 = L3 = L1 with a continuum of direct-kinematics solutions (a self-motion).
    line->self_motion = true;
    line->decided = true;
    line->reason =
        "a self-motion: the whole line maps to the one joint point L2 = L3 = L1 (dL2^2/dtheta1 = dL3^2/dtheta1 = 0 "
        "along it, so the base is congruent to the platform turned by alpha0 and B_i - A_i = B1 - A1 for every leg). "
        "At that joint point the direct kinematics has a continuum of solutions (the platform translates on a "
        "circle): it is not an isolated cusp point and is not counted; the cusps of nearby designs gather there";
    return;
  }
  ZwPoly G = L.a.is_zero() ? L.c : L.c.is_zero() ? L.a : gcd_over_K(L.a, L.c, K);
  if (G.degree() > 0) {
    const ZwPoly h = gcd_over_K(G, derivative(G), K);
    if (h.degree() > 0) {
      ZwPoly q;
      if (!divide_over_K(G, h, K, &q)) {
        line->reason = "internal: an exact division failed";
        return;
      }
      G = q;
    }
  }
  Arb alpha_chart;
  if (t0 == 0) arb_zero(alpha_chart.get());
  else alpha_chart = two_atan(ball(t0, prec), prec);
  std::string why;
  if (G.degree() > 0) {
    KRoots roots(KPolynomial(G, K));
    if (!roots.isolate(precision::kIsolationStart) || !roots.refine(prec)) {
      line->reason = "the points of the line where the kernel is tangent could not be isolated: " + roots.why();
      return;
    }
    for (size_t k = 0; k < roots.roots().size(); ++k) {
      if (!roots.real()[k]) continue;
      const Arb tau = real_part(roots.roots()[k]);
      LineCusp cusp;
      if (!classify_point(chart, L, tau, two_atan(tau, prec), alpha_chart, alpha_true, prec, &cusp, &why)) {
        line->reason = why;
        return;
      }
      ball_endpoints(tau, &cusp.t1_lo, &cusp.t1_hi);
      cusp.t1_poly = G;
      line->cusps.push_back(std::move(cusp));
    }
  }
  // theta1 = pi (t1 = infinity): the point t1' = 0 of the chart turned by pi in theta1.
  const ScaledSlice turned = turned_theta1(chart);
  const LineData T = line_data(turned, t0);
  if (vanishes_at_zero(T.a) && vanishes_at_zero(T.c)) {
    Arb zero, pi;
    arb_zero(zero.get());
    arb_const_pi(pi.get(), prec);
    LineCusp cusp;
    if (!classify_point(turned, T, zero, zero, alpha_chart, alpha_true, prec, &cusp, &why)) {
      line->reason = "at theta1 = pi: " + why;
      return;
    }
    cusp.theta1 = pi;
    cusp.t1_infinite = true;
    line->cusps.push_back(std::move(cusp));
  }
  line->decided = true;
  line->reason = std::to_string(line->cusps.size()) +
                 " ordinary cusps on the line (Whitney: det dF = (t - t0) g~ with g~ != 0, kernel of dF along the "
                 "line, first-order tangency, L2, L3 > 0), every other point of it a fold";
}

}  // namespace

ZwPoly t1_free_factor(const ZwPoly2& f, const QuadraticField& K) {
  ZwPoly c = t_content(f, K);
  mpz_class g = 0;
  for (long i = 0; i <= c.degree(); ++i) {
    g = gcd(g, c.a.coeff(i));
    g = gcd(g, c.b.coeff(i));
  }
  if (g == 0) return c;
  const long top = c.degree();
  const bool negative = c.a.coeff(top) < 0 || (c.a.coeff(top) == 0 && c.b.coeff(top) < 0);
  if (negative) g = -g;
  ZwPoly out;
  for (long i = 0; i <= top; ++i) {
    out.a.set_coeff(i, c.a.coeff(i) / g);
    out.b.set_coeff(i, c.b.coeff(i) / g);
  }
  return out;
}

bool has_t_content(const ZwPoly2& f, const QuadraticField& K) {
  // Quick proof of "no": the gcd of the rows modulo a prime p where D is a square (w -> a root
  // of D mod p) has at least the degree of the true gcd when no leading coefficient vanishes
  // mod p, so a constant gcd there settles it. Otherwise the exact gcd over K decides.
  const SplitPrime q = SplitPrimes(K, UWORD(1) << 61).next();
  nmod_t mod;
  nmod_init(&mod, q.p);
  NmodPoly g(q.p), row(q.p);
  bool degree_kept = true;
  for (int i = 0; i <= f.deg1() && degree_kept; ++i) {
    nmod_poly_zero(row.get());
    int top = -1;
    for (int j = 0; j <= f.deg2(); ++j) {
      if (f.a.get(i, j) != 0 || f.b.get(i, j) != 0) top = j;
      const ulong v = image_mod(f.a.get(i, j), f.b.get(i, j), q.root, mod);
      if (v) nmod_poly_set_coeff_ui(row.get(), j, v);
    }
    if (top < 0) continue;
    degree_kept = nmod_poly_degree(row.get()) == top;
    nmod_poly_gcd(g.get(), g.get(), row.get());
  }
  if (degree_kept && nmod_poly_degree(g.get()) == 0) return false;
  return t_content(f, K).degree() > 0;
}

bool divide_out_t_content(const ZwPoly2& f, const QuadraticField& K, ZwPoly2* rest) {
  ZwPoly c = t_content(f, K);
  if (c.degree() <= 0) {
    *rest = f;
    return true;
  }
  // Over Q: the primitive content divides every row over Z (Gauss). Over Q(w): only t^m here.
  int shift = 0;
  if (!K.is_rational() || !c.b.is_zero()) {
    while (shift <= c.degree() && c.a.coeff(shift) == 0 && c.b.coeff(shift) == 0) ++shift;
    if (shift != c.degree()) return false;
  }
  fmpz_poly_primitive_part(c.a.get(), c.a.get());
  const int d1 = f.deg1();
  const int d2 = f.deg2() - int(c.degree());
  ZwPoly2 out{IntPoly2(d1, std::max(d2, 0)), IntPoly2(d1, std::max(d2, 0))};
  for (int i = 0; i <= d1; ++i) {
    const ZwPoly r = row_in_t(f, i);
    ZwPoly q;
    if (shift > 0) {
      fmpz_poly_shift_right(q.a.get(), r.a.get(), shift);
      fmpz_poly_shift_right(q.b.get(), r.b.get(), shift);
    } else {
      if (!r.a.is_zero() && !r.a.divisible_by(c.a, &q.a)) return false;
    }
    for (long j = 0; j <= q.a.degree(); ++j) out.a.at(i, int(j)) = q.a.coeff(j);
    for (long j = 0; j <= q.b.degree(); ++j) out.b.at(i, int(j)) = q.b.coeff(j);
  }
  out.trim();
  *rest = std::move(out);
  return true;
}

std::vector<LineEquation> find_special_lines(const ScaledSlice& s, std::vector<std::string>* unhandled) {
  std::vector<LineEquation> out;
  const QuadraticField& K = s.field;
  const ZwPoly c0 = t_content(whitney_equations(s).g, K);
  if (c0.degree() > 0) {
    if (K.is_rational()) {
      fmpz_poly_factor_t fac;
      fmpz_poly_factor_init(fac);
      fmpz_poly_factor(fac, c0.a.get());
      for (slong i = 0; i < fac->num; ++i) {
        const slong deg = fmpz_poly_degree(fac->p + i);
        if (deg != 1) {
          unhandled->push_back("det dF has a factor of degree " + std::to_string(deg) +
                               " free of theta1 (singular orientations with irrational tan(alpha/2)): not decided");
          continue;
        }
        mpz_class f0, f1;
        fmpz_poly_get_coeff_mpz(f0.get_mpz_t(), fac->p + i, 0);
        fmpz_poly_get_coeff_mpz(f1.get_mpz_t(), fac->p + i, 1);
        LineEquation line;
        line.t0 = mpq_class(-f0, f1);
        line.t0.canonicalize();
        line.equation = line.t0 == 0 ? "alpha = 0" : "tan(alpha/2) = " + line.t0.get_str();
        out.push_back(line);
      }
      fmpz_poly_factor_clear(fac);
    } else if (vanishes_at_zero(c0)) {
      LineEquation line;
      line.equation = "alpha = 0";
      out.push_back(line);
      if (c0.degree() > 1) unhandled->push_back("det dF has further factors free of theta1: not decided");
    } else {
      unhandled->push_back("det dF has a factor free of theta1 over Q(sqrt D): not decided");
    }
  }
  const ZwPoly cp = t_content(whitney_equations(turned_alpha(s)).g, K);
  if (cp.degree() > 0 && vanishes_at_zero(cp)) {
    LineEquation line;
    line.at_pi = true;
    line.equation = "alpha = pi";
    out.push_back(line);
  }
  return out;
}

void kernel_entries_on_line(const ScaledSlice& s, const LineEquation& line, bool keep_content, ZwPoly* a, ZwPoly* c) {
  const ScaledSlice chart = line.at_pi ? turned_alpha(s) : s;
  const WhitneyEquations w = whitney_equations(chart, keep_content ? Content::Keep : Content::Primitive);
  const mpq_class t0 = line.at_pi ? mpq_class(0) : line.t0;
  *a = restrict_t(w.dL2_dtheta1, t0);
  *c = restrict_t(w.dL3_dtheta1, t0);
}

SpecialLines special_lines(const ScaledSlice& s, int digits) {
  SpecialLines out;
  const slong prec = precision::bits_for_digits(digits, 64);
  for (const auto& eq : find_special_lines(s, &out.unhandled)) {
    SpecialLine line;
    line.at_pi = eq.at_pi;
    line.t0 = eq.t0;
    line.equation = eq.equation;
    Arb alpha;
    if (eq.at_pi) arb_const_pi(alpha.get(), prec);
    else if (eq.t0 == 0) arb_zero(alpha.get());
    else alpha = two_atan(ball(eq.t0, prec), prec);
    decide_line(eq.at_pi ? turned_alpha(s) : s, eq.at_pi ? mpq_class(0) : eq.t0, alpha, digits, &line);
    out.lines.push_back(std::move(line));
  }
  return out;
}

}  // namespace cuspidal
