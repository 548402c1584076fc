#include "elimination/quotient.hpp"

#include "algebra/stop.hpp"

#include <flint/fmpq.h>
#include <flint/fmpq_poly.h>

namespace cuspidal {
namespace {

FmpqPoly to_fmpq_poly(const ZPoly& z) {
  FmpqPoly q;
  fmpq_poly_set_fmpz_poly(q.get(), z.get());
  return q;
}

// a + w b over Q.
struct KPoly {
  FmpqPoly a, b;
  long degree() const { return std::max(fmpq_poly_degree(a.get()), fmpq_poly_degree(b.get())); }
  bool is_zero() const { return fmpq_poly_is_zero(a.get()) && fmpq_poly_is_zero(b.get()); }
};

struct KNum {
  mpq_class a, b;
};

KPoly from_zw(const ZwPoly& z) { return {to_fmpq_poly(z.a), to_fmpq_poly(z.b)}; }

ZwPoly to_zw(const KPoly& k) {
  // Common denominator, then the integer content removed.
  Fmpz da, db, l;
  fmpq_poly_get_denominator(da.get(), k.a.get());
  fmpq_poly_get_denominator(db.get(), k.b.get());
  fmpz_lcm(l.get(), da.get(), db.get());
  FmpqPoly A = k.a, B = k.b;
  fmpq_poly_scalar_mul_fmpz(A.get(), A.get(), l.get());
  fmpq_poly_scalar_mul_fmpz(B.get(), B.get(), l.get());
  ZwPoly z;
  fmpq_poly_get_numerator(z.a.get(), A.get());
  fmpq_poly_get_numerator(z.b.get(), B.get());
  Fmpz ca, cb;
  fmpz_poly_content(ca.get(), z.a.get());
  fmpz_poly_content(cb.get(), z.b.get());
  fmpz_gcd(l.get(), ca.get(), cb.get());
  if (!fmpz_is_zero(l.get()) && !fmpz_is_one(l.get())) {
    fmpz_poly_scalar_divexact_fmpz(z.a.get(), z.a.get(), l.get());
    fmpz_poly_scalar_divexact_fmpz(z.b.get(), z.b.get(), l.get());
  }
  return z;
}

KNum coeff(const KPoly& x, long i) {
  Fmpq c;
  KNum k;
  fmpq_poly_get_coeff_fmpq(c.get(), x.a.get(), i);
  fmpq_get_mpq(k.a.get_mpq_t(), c.get());
  fmpq_poly_get_coeff_fmpq(c.get(), x.b.get(), i);
  fmpq_get_mpq(k.b.get_mpq_t(), c.get());
  return k;
}

KNum kmul(const KNum& x, const KNum& y, const QuadraticField& K) {
  return {x.a * y.a + mpq_class(K.D()) * x.b * y.b, x.a * y.b + x.b * y.a};
}

KNum kinv(const KNum& x, const QuadraticField& K) {
  const mpq_class n = x.a * x.a - mpq_class(K.D()) * x.b * x.b;  // nonzero for x != 0 (D is not a square)
  return {x.a / n, -x.b / n};
}

// x - c t^k y
void submul_shift(KPoly* x, const KNum& c, long k, const KPoly& y, const QuadraticField& K) {
  KPoly cy;
  // c y = (ca + w cb)(ya + w yb)
  Fmpq q;
  FmpqPoly t1, t2;
  auto scale = [&](const FmpqPoly& p, const mpq_class& s, FmpqPoly* out) {
    fmpq_set_mpq(q.get(), s.get_mpq_t());
    fmpq_poly_scalar_mul_fmpq(out->get(), p.get(), q.get());
  };
  scale(y.a, c.a, &t1);
  scale(y.b, c.b * mpq_class(K.D()), &t2);
  fmpq_poly_add(cy.a.get(), t1.get(), t2.get());
  scale(y.b, c.a, &t1);
  scale(y.a, c.b, &t2);
  fmpq_poly_add(cy.b.get(), t1.get(), t2.get());
  fmpq_poly_shift_left(cy.a.get(), cy.a.get(), k);
  fmpq_poly_shift_left(cy.b.get(), cy.b.get(), k);
  fmpq_poly_sub(x->a.get(), x->a.get(), cy.a.get());
  fmpq_poly_sub(x->b.get(), x->b.get(), cy.b.get());
}

KPoly rem(KPoly x, const KPoly& y, const QuadraticField& K) {
  const long dy = y.degree();
  const KNum inv = kinv(coeff(y, dy), K);
  for (long dx = x.degree(); dx >= dy && !x.is_zero(); dx = x.degree()) {
    stop_point();  // a step of a Euclid over K can take seconds when the coefficients grow
    submul_shift(&x, kmul(coeff(x, dx), inv, K), dx - dy, y, K);
  }
  return x;
}

KPoly monic(const KPoly& x, const QuadraticField& K) {
  KPoly r;  // zero
  const KNum inv = kinv(coeff(x, x.degree()), K);
  submul_shift(&r, KNum{-inv.a, -inv.b}, 0, x, K);  // r = 0 - (-inv) x = inv x
  return r;
}

KPoly kgcd(KPoly x, KPoly y, const QuadraticField& K) {
  while (!y.is_zero()) {
    KPoly r = rem(x, y, K);
    x = y;
    y = r;
  }
  return monic(x, K);
}

}  // namespace

ZwPoly gcd_over_K(const ZwPoly& x, const ZwPoly& y, const QuadraticField& K) {
  return to_zw(kgcd(from_zw(x), from_zw(y), K));
}

ZwPoly gcd_with_rational(const ZPoly& f, const ZwPoly& P, const QuadraticField& K) {
  const FmpqPoly fq = to_fmpq_poly(f);
  KPoly r = from_zw(P), quotient;
  fmpq_poly_divrem(quotient.a.get(), r.a.get(), r.a.get(), fq.get());
  fmpq_poly_divrem(quotient.b.get(), r.b.get(), r.b.get(), fq.get());
  ZwPoly f_zw;
  f_zw.a = f;
  // r made primitive over Z[w] first: the same gcd with smaller rationals in Euclid's steps.
  return to_zw(kgcd(from_zw(f_zw), from_zw(to_zw(r)), K));
}

bool quotient_by_removed(const ZwPoly& R, const std::vector<ResultantFactor>& factors, const QuadraticField& K,
                         ZwPoly* Q, std::string* why, const std::vector<const ZwPoly*>& loci) {
  auto locus_polys = [&](const ResultantFactor& F) {
    std::vector<const ZwPoly*> out;
    for (int j : F.loci)
      if (j >= 0 && size_t(j) < loci.size()) out.push_back(loci[j]);
    return out;
  };
  // Everything stays over Z[w]: num = R prod conj(g)^m (g made integral), den = prod f^m with
  // f primitive, so den | num over Q implies den | num over Z (Gauss) and Q = num / den up to
  // a rational scalar, removed by taking the primitive part.
  ZwPoly num = R;
  ZPoly den;
  den.set_coeff(0, 1);
  Fmpz d;
  fmpz_set_mpz(d.get(), K.D().get_mpz_t());
  for (const auto& F : factors) {
    if (!F.removed()) continue;
    if ((F.divides_R || K.is_rational()) && F.f.degree() <= 8) {
      // A small rational factor of R: divided out of both parts at once, by schoolbook
      // divisions, instead of joining the denominator's one long division.
      const long m = F.multiplicity;
      if ((!num.a.is_zero() && num.a.divide_out(F.f, m) != m) || (!num.b.is_zero() && num.b.divide_out(F.f, m) != m)) {
        *why = "R is not divisible by the product of its removed factors over K";
        return false;
      }
      continue;
    }
    ZPoly fm;
    fmpz_poly_pow(fm.get(), F.f.get(), ulong(F.multiplicity));
    den = den * fm;
    if (F.divides_R || K.is_rational()) continue;
    // The K-factor g: known with the factor when R holds both g and conj(g); otherwise R holds
    // g alone, and g = gcd_K(f, P) for a P that g divides but conj(g) does not: the proved locus
    // polynomial first (small coefficients), R itself (reduced mod f part by part) otherwise.
    ZwPoly g = F.k_factor;
    if (g.is_zero())
      for (const ZwPoly* P : locus_polys(F)) {
        g = gcd_with_rational(F.f, *P, K);
        if (g.degree() == F.degree_over_K) break;
      }
    if (g.degree() != F.degree_over_K) g = gcd_with_rational(F.f, R, K);
    if (g.degree() != F.degree_over_K) {
      *why = "the K-factor of a removed factor has degree " + std::to_string(g.degree()) + ", expected " +
             std::to_string(F.degree_over_K);
      return false;
    }
    for (long k = 0; k < F.multiplicity; ++k) {
      // num *= conj(g) = g.a - w g.b
      ZPoly bb = num.b * g.b;
      fmpz_poly_scalar_mul_fmpz(bb.get(), bb.get(), d.get());
      ZwPoly next{num.a * g.a - bb, num.b * g.a - num.a * g.b};
      num = std::move(next);
    }
  }
  ZwPoly q;
  if (!num.a.divisible_by(den, &q.a) || !num.b.divisible_by(den, &q.b)) {
    *why = "R is not divisible by the product of its removed factors over K";
    return false;
  }
  *Q = to_zw(from_zw(q));  // primitive
  return true;
}

}  // namespace cuspidal
