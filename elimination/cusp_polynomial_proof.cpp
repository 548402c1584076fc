#include "elimination/cusp_polynomial_proof.hpp"
#include "algebra/stopwatch.hpp"

#include <flint/fmpq_poly.h>
#include <flint/fmpz_mpoly.h>
#include <flint/fmpz_mpoly_factor.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <stdexcept>

#include "algebra/bivariate_mpoly.hpp"
#include "algebra/owners.hpp"
#include "algebra/parallel.hpp"
#include "algebra/stop.hpp"
#include "elimination/exact_fiber.hpp"
#include "elimination/resultant.hpp"

namespace cuspidal {
namespace {

// ---- exact division over K at a slice ----------------------------------------------------

std::vector<mpq_class> coefficients(const FmpqPoly& p) {
  std::vector<mpq_class> out(size_t(std::max<slong>(fmpq_poly_length(p.get()), 0)));
  Fmpq c;
  for (size_t i = 0; i < out.size(); ++i) {
    fmpq_poly_get_coeff_fmpq(c.get(), p.get(), slong(i));
    fmpq_get_mpq(out[i].get_mpq_t(), c.get());
  }
  return out;
}

// num / den over Q; false when it is not exact.
bool divide_exactly(const ZPoly& num, const ZPoly& den, std::vector<mpq_class>* out) {
  FmpqPoly n, d, q, r;
  fmpq_poly_set_fmpz_poly(n.get(), num.get());
  fmpq_poly_set_fmpz_poly(d.get(), den.get());
  fmpq_poly_divrem(q.get(), r.get(), n.get(), d.get());
  if (!fmpq_poly_is_zero(r.get())) return false;
  *out = coefficients(q);
  return true;
}

// R / Q over K, exact: R conj(Q) / N(Q), part by part. a, b: the coefficients of a + w b.
bool divide_over_K(const ZwPoly& R, const ZwPoly& Q, const QuadraticField& K, std::vector<mpq_class>* a,
                   std::vector<mpq_class>* b) {
  if (K.is_rational()) {
    b->clear();
    return divide_exactly(R.a, Q.a, a);
  }
  const ZwPoly T = mul(R, conjugate(Q), K);
  const ZPoly NQ = norm(Q, K);
  return divide_exactly(T.a, NQ, a) && divide_exactly(T.b, NQ, b);
}

// Newton's interpolant over Q at the integer nodes, as coefficients (lowest first).
std::vector<mpq_class> interpolate(const std::vector<long>& nodes, std::vector<mpq_class> dd) {
  const size_t n = nodes.size();
  for (size_t j = 1; j < n; ++j)
    for (size_t i = n - 1; i >= j; --i) dd[i] = (dd[i] - dd[i - 1]) / mpq_class(nodes[i] - nodes[i - j]);
  std::vector<mpq_class> poly(1, dd[n - 1]);
  for (size_t k = n - 1; k-- > 0;) {  // Horner on the Newton form
    std::vector<mpq_class> next(poly.size() + 1, 0);
    for (size_t i = 0; i < poly.size(); ++i) {
      next[i + 1] += poly[i];
      next[i] -= poly[i] * nodes[k];
    }
    next[0] += dd[k];
    poly = std::move(next);
  }
  return poly;
}

mpq_class value_at(const std::vector<mpq_class>& p, long x) {
  mpq_class v = 0;
  for (size_t i = p.size(); i-- > 0;) v = v * x + p[i];
  return v;
}

// ---- bivariate polynomials over Z and over K in (L1, t1): FLINT's fmpz_mpoly -------------

using MPoly = FmpzMpoly;

const fmpz_mpoly_ctx_struct* ctx_of(const MPoly& x) { return x.context().get(); }
bool is_zero(const MPoly& x) { return fmpz_mpoly_is_zero(x.get(), ctx_of(x)); }
slong degree_t1(const MPoly& x) { return fmpz_mpoly_degree_si(x.get(), 1, ctx_of(x)); }
MPoly operator*(const MPoly& x, const MPoly& y) {
  MPoly r(x.context());
  fmpz_mpoly_mul(r.get(), x.get(), y.get(), ctx_of(x));
  return r;
}
MPoly operator+(const MPoly& x, const MPoly& y) {
  MPoly r(x.context());
  fmpz_mpoly_add(r.get(), x.get(), y.get(), ctx_of(x));
  return r;
}
MPoly operator-(const MPoly& x, const MPoly& y) {
  MPoly r(x.context());
  fmpz_mpoly_sub(r.get(), x.get(), y.get(), ctx_of(x));
  return r;
}
MPoly times(const MPoly& x, const mpz_class& s) {
  MPoly r(x.context());
  Fmpz f;
  fmpz_set_mpz(f.get(), s.get_mpz_t());
  fmpz_mpoly_scalar_mul_fmpz(r.get(), x.get(), f.get(), ctx_of(x));
  return r;
}
bool operator==(const MPoly& x, const MPoly& y) { return fmpz_mpoly_equal(x.get(), y.get(), ctx_of(x)); }
// f | x exactly (0 is divisible by everything); the quotient when asked.
bool divisible(const MPoly& x, const MPoly& f, MPoly* quotient = nullptr) {
  if (is_zero(x)) return true;
  MPoly q(x.context());
  const bool yes = fmpz_mpoly_divides(q.get(), x.get(), f.get(), ctx_of(x));
  if (yes && quotient) *quotient = std::move(q);
  return yes;
}

// a + w b over K.
struct KPoly {
  MPoly a, b;
};

KPoly to_kpoly(const ZwPoly2& f, const FmpzMpolyCtx& c) { return {to_mpoly(f.a, c), to_mpoly(f.b, c)}; }
KPoly mul(const KPoly& x, const KPoly& y, const mpz_class& D) {
  return {x.a * y.a + times(x.b * y.b, D), x.a * y.b + x.b * y.a};
}
KPoly conjugate(const KPoly& x) { return {x.a, times(x.b, -1)}; }
MPoly norm(const KPoly& x, const mpz_class& D) { return x.a * x.a - times(x.b * x.b, D); }
bool divides(const MPoly& f, const KPoly& x) { return divisible(x.a, f) && divisible(x.b, f); }

// The irreducible factors over Q of f with t1 in them.
std::vector<MPoly> factors_in_t1(const MPoly& f) {
  std::vector<MPoly> out;
  fmpz_mpoly_factor_t fac;
  fmpz_mpoly_factor_init(fac, ctx_of(f));
  const bool ok = fmpz_mpoly_factor(fac, f.get(), ctx_of(f));
  for (slong i = 0; ok && i < fac->num; ++i) {
    MPoly g(f.context());
    fmpz_mpoly_set(g.get(), fac->poly + i, ctx_of(f));
    if (degree_t1(g) > 0) out.push_back(std::move(g));
  }
  fmpz_mpoly_factor_clear(fac, ctx_of(f));
  if (!ok) throw std::runtime_error("FLINT's bivariate factoring failed");
  return out;
}

struct Slice {
  long c = 0;
  bool exact = false;                  // Q(t1, c) divides R(t1, c) over K
  std::vector<mpq_class> lambda_a, lambda_b;  // R / Q at c
};

}  // namespace

CuspPolynomialProof prove_cusp_polynomial(const L1FamilyEquations& eq, const ZwPoly2& Q, int threads,
                                          const StepProgress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  CuspPolynomialProof out;
  const QuadraticField& K = eq.field;
  const mpz_class D = K.is_rational() ? mpz_class(0) : K.D();
  const int m = eq.curve.t_degree(), n = eq.condition.t_degree();
  auto done = [&](const std::string& why) {
    out.reason = why;
    out.proved = why.empty();
    out.ms = ms_since(t0);
    return out;
  };
  if (m < 1 || n < 1) return done("the curve or the condition does not depend on t");
  out.equations_degree_bound = eq.degree_bound;
  out.equations_slices = eq.slices;
  if (!eq.proved) return done("the family's equations are not proved: " + eq.unproved_reason);
  if (Q.is_zero()) return done("Q(t1, L1) vanishes");

  // The slices, small numbers first, where neither equation drops degree in t: there R(t1, c)
  // is the resultant of the equations at c.
  out.L1_degree_bound = long(n) * eq.curve.degree() + long(m) * eq.condition.degree();
  const long lambda_bound = out.L1_degree_bound - Q.deg1();
  if (lambda_bound < 0) return done("Q(t1, L1) has a larger degree in L1 than the resultant allows");
  std::vector<long> usable;
  for (long k = 0; long(usable.size()) < out.L1_degree_bound + 1; ++k) {
    const long c = (k % 2 ? 1 : -1) * ((k + 1) / 2);  // 0, 1, -1, 2, -2, ...
    if (eq.curve.at(c).deg2() == m && eq.condition.at(c).deg2() == n) usable.push_back(c);
    else ++out.skipped;
    if (out.skipped > 1000) return done("too few slices where the equations keep their degree in t");
  }

  std::vector<Slice> slices(usable.size());
  auto compute = [&](size_t k) {
    stop_point();
    Slice& s = slices[k];
    s.c = usable[k];
    const ZwPoly R = resultant_in_t(eq.curve.at(s.c), eq.condition.at(s.c), K, nullptr, 1);
    const ZwPoly Qc = homogeneous_fiber(Q, mpz_class(s.c), mpz_class(1));
    s.exact = !Qc.is_zero() && divide_over_K(R, Qc, K, &s.lambda_a, &s.lambda_b);
  };
  // In batches, so that the progress report (from this thread) moves.
  const size_t batch = size_t(std::max(1, threads)) * 4;
  for (size_t first = 0; first < usable.size(); first += batch) {
    if (progress) progress("Q(t1, L1): proof at integer slices", int(first), int(usable.size()));
    const size_t count = std::min(batch, usable.size() - first);
    parallel_for(std::max(1, threads), count, [&](size_t k) { compute(first + k); });
  }
  out.slices = int(slices.size());
  for (const auto& s : slices)
    if (!s.exact) return done("Q(t1, c) does not divide the resultant at L1 = " + std::to_string(s.c));

  // Lambda, coefficient by coefficient in t1, from the first lambda_bound + 1 slices; the others
  // check it. Lambda with its denominators cleared, part by part.
  size_t width = 0;
  for (const auto& s : slices) width = std::max({width, s.lambda_a.size(), s.lambda_b.size()});
  if (width == 0) return done("the resultant vanishes identically at every slice checked");
  const size_t fit = size_t(lambda_bound + 1);
  std::vector<long> nodes(usable.begin(), usable.begin() + long(fit));
  std::vector<std::vector<mpq_class>> part_a(width), part_b(width);  // [power of t1] -> in L1
  mpz_class den = 1;
  for (size_t j = 0; j < width; ++j)
    for (int part = 0; part < 2; ++part) {
      auto coefficient = [&](const Slice& s) {
        const auto& v = part == 0 ? s.lambda_a : s.lambda_b;
        return j < v.size() ? v[j] : mpq_class(0);
      };
      std::vector<mpq_class> values;
      for (size_t k = 0; k < fit; ++k) values.push_back(coefficient(slices[k]));
      std::vector<mpq_class> p = interpolate(nodes, values);
      for (size_t k = fit; k < slices.size(); ++k)
        if (value_at(p, slices[k].c) != coefficient(slices[k]))
          return done("R / Q is not a polynomial of degree <= " + std::to_string(lambda_bound) + " in L1 (L1 = " +
                      std::to_string(slices[k].c) + ")");
      for (const auto& x : p) mpz_lcm(den.get_mpz_t(), den.get_mpz_t(), x.get_den_mpz_t());
      (part == 0 ? part_a : part_b)[j] = std::move(p);
    }
  ZwPoly2 lambda{IntPoly2(int(fit) - 1, int(width) - 1), IntPoly2(int(fit) - 1, int(width) - 1)};
  for (size_t j = 0; j < width; ++j)
    for (size_t i = 0; i < fit; ++i) {
      if (i < part_a[j].size()) lambda.a.at(int(i), int(j)) = mpz_class(part_a[j][i] * den);
      if (i < part_b[j].size()) lambda.b.at(int(i), int(j)) = mpz_class(part_b[j][i] * den);
    }
  lambda.trim();
  stop_point();

  // Every factor of Lambda lies on this platform's loci.
  const FmpzMpolyCtx ctx(2, ORD_LEX);
  const KPoly L = [&] {
    KPoly product{to_mpoly(IntPoly2::constant(1), ctx), MPoly(ctx)};
    for (const auto& l : eq.loci) product = mul(product, to_kpoly(l.poly, ctx), D);
    return product;
  }();
  const KPoly Lam = to_kpoly(lambda, ctx);
  std::vector<MPoly> candidates;
  for (const auto& l : eq.loci) {
    const KPoly li = to_kpoly(l.poly, ctx);
    for (auto& f : factors_in_t1(K.is_rational() ? li.a : norm(li, D))) {
      bool seen = false;
      for (const auto& g : candidates) seen = seen || g == f;
      if (!seen) candidates.push_back(std::move(f));
    }
  }
  MPoly rest = K.is_rational() ? Lam.a : norm(Lam, D);
  const KPoly L_conj_Lam = K.is_rational() ? L : mul(L, conjugate(Lam), D);
  for (const auto& f : candidates) {
    stop_point();
    int e = 0;
    for (MPoly q(ctx); degree_t1(rest) > 0 && divisible(rest, f, &q); ++e) rest = std::move(q);
    if (e == 0) continue;
    ++out.locus_factors;
    // f | Lambda: f's factors over K are factors of Lambda, each on a locus when f | L. Otherwise
    // f = g conj(g) with g | Lambda alone: g is on a locus when f | L conj(Lambda).
    const bool on_this_platform = divides(f, Lam) ? divides(f, L) : divides(f, L_conj_Lam);
    if (!on_this_platform) return done("a factor of the resultant outside Q(t1, L1) lies on the mirror platform's loci only");
  }
  if (degree_t1(rest) > 0)
    return done("the resultant has a factor that is neither in Q(t1, L1) nor on a locus");

  out.content = coefficient_in_t(lambda, lambda.deg2());
  return done("");
}

}  // namespace cuspidal
