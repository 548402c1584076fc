#include "elimination/quotient.hpp"

#include <flint/fmpq.h>
#include <flint/fmpq_poly.h>

namespace cuspidal {
namespace {

// An owned fmpq_poly.
class QPoly {
 public:
  QPoly() { fmpq_poly_init(p_); }
  QPoly(const QPoly& o) { fmpq_poly_init(p_); fmpq_poly_set(p_, o.p_); }
  QPoly& operator=(const QPoly& o) { fmpq_poly_set(p_, o.p_); return *this; }
  ~QPoly() { fmpq_poly_clear(p_); }
  explicit QPoly(const ZPoly& z) { fmpq_poly_init(p_); fmpq_poly_set_fmpz_poly(p_, z.get()); }
  fmpq_poly_struct* get() { return p_; }
  const fmpq_poly_struct* get() const { return p_; }
  long degree() const { return fmpq_poly_degree(p_); }
  bool is_zero() const { return fmpq_poly_is_zero(p_); }

 private:
  fmpq_poly_t p_;
};

// a + w b over Q.
struct KPoly {
  QPoly a, b;
  long degree() const { return std::max(a.degree(), b.degree()); }
  bool is_zero() const { return a.is_zero() && b.is_zero(); }
};

struct KNum {
  mpq_class a, b;
};

KPoly from_zw(const ZwPoly& z) { return {QPoly(z.a), QPoly(z.b)}; }

ZwPoly to_zw(const KPoly& k) {
  // Common denominator, then the integer content removed.
  fmpz_t da, db, l;
  fmpz_init(da); fmpz_init(db); fmpz_init(l);
  fmpq_poly_get_denominator(da, k.a.get());
  fmpq_poly_get_denominator(db, k.b.get());
  fmpz_lcm(l, da, db);
  QPoly A = k.a, B = k.b;
  fmpq_poly_scalar_mul_fmpz(A.get(), A.get(), l);
  fmpq_poly_scalar_mul_fmpz(B.get(), B.get(), l);
  ZwPoly z;
  fmpq_poly_get_numerator(z.a.get(), A.get());
  fmpq_poly_get_numerator(z.b.get(), B.get());
  fmpz_t ca, cb;
  fmpz_init(ca); fmpz_init(cb);
  fmpz_poly_content(ca, z.a.get());
  fmpz_poly_content(cb, z.b.get());
  fmpz_gcd(l, ca, cb);
  if (!fmpz_is_zero(l) && !fmpz_is_one(l)) {
    fmpz_poly_scalar_divexact_fmpz(z.a.get(), z.a.get(), l);
    fmpz_poly_scalar_divexact_fmpz(z.b.get(), z.b.get(), l);
  }
  fmpz_clear(da); fmpz_clear(db); fmpz_clear(l); fmpz_clear(ca); fmpz_clear(cb);
  return z;
}

KNum coeff(const KPoly& x, long i) {
  fmpq_t c;
  fmpq_init(c);
  KNum k;
  fmpq_poly_get_coeff_fmpq(c, x.a.get(), i);
  fmpq_get_mpq(k.a.get_mpq_t(), c);
  fmpq_poly_get_coeff_fmpq(c, x.b.get(), i);
  fmpq_get_mpq(k.b.get_mpq_t(), c);
  fmpq_clear(c);
  return k;
}

KNum kmul(const KNum& x, const KNum& y, const mpz_class& D) {
  return {x.a * y.a + mpq_class(D) * x.b * y.b, x.a * y.b + x.b * y.a};
}

KNum kinv(const KNum& x, const mpz_class& D) {
  const mpq_class n = x.a * x.a - mpq_class(D) * x.b * x.b;  // nonzero for x != 0 (D not a square)
  return {x.a / n, -x.b / n};
}

// x - c t^k y
void submul_shift(KPoly* x, const KNum& c, long k, const KPoly& y, const mpz_class& D) {
  KPoly cy;
  // c y = (ca + w cb)(ya + w yb)
  fmpq_t q;
  fmpq_init(q);
  QPoly t1, t2;
  auto scale = [&](const QPoly& p, const mpq_class& s, QPoly* out) {
    fmpq_set_mpq(q, s.get_mpq_t());
    fmpq_poly_scalar_mul_fmpq(out->get(), p.get(), q);
  };
  scale(y.a, c.a, &t1);
  scale(y.b, c.b * mpq_class(D), &t2);
  fmpq_poly_add(cy.a.get(), t1.get(), t2.get());
  scale(y.b, c.a, &t1);
  scale(y.a, c.b, &t2);
  fmpq_poly_add(cy.b.get(), t1.get(), t2.get());
  fmpq_poly_shift_left(cy.a.get(), cy.a.get(), k);
  fmpq_poly_shift_left(cy.b.get(), cy.b.get(), k);
  fmpq_poly_sub(x->a.get(), x->a.get(), cy.a.get());
  fmpq_poly_sub(x->b.get(), x->b.get(), cy.b.get());
  fmpq_clear(q);
}

KPoly rem(KPoly x, const KPoly& y, const mpz_class& D) {
  const long dy = y.degree();
  const KNum inv = kinv(coeff(y, dy), D);
  for (long dx = x.degree(); dx >= dy && !x.is_zero(); dx = x.degree())
    submul_shift(&x, kmul(coeff(x, dx), inv, D), dx - dy, y, D);
  return x;
}

KPoly monic(const KPoly& x, const mpz_class& D) {
  KPoly r;
  const KNum inv = kinv(coeff(x, x.degree()), D);
  KPoly zero;
  r = zero;
  submul_shift(&r, KNum{-inv.a, -inv.b}, 0, x, D);  // r = inv * x
  return r;
}

KPoly kgcd(KPoly x, KPoly y, const mpz_class& D) {
  while (!y.is_zero()) {
    KPoly r = rem(x, y, D);
    x = y;
    y = r;
  }
  return monic(x, D);
}

}  // namespace

ZwPoly gcd_over_K(const ZwPoly& x, const ZwPoly& y, const mpz_class& D) {
  return to_zw(kgcd(from_zw(x), from_zw(y), D));
}

bool quotient_by_removed(const ZwPoly& R, const std::vector<ResultantFactor>& factors, const mpz_class& D,
                         bool rational, ZwPoly* Q, std::string* why, const std::vector<const ZwPoly*>& loci) {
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
  fmpz_t d;
  fmpz_init(d);
  fmpz_set_mpz(d, D.get_mpz_t());
  for (const auto& F : factors) {
    if (!F.removed()) continue;
    ZPoly fm;
    fmpz_poly_pow(fm.get(), F.f.get(), ulong(F.multiplicity));
    den = den * fm;
    if (F.divides_R || rational) continue;
    // g = gcd_K(f, P) for a small P that g divides but conj(g) does not: the proved locus
    // polynomial first (small coefficients), R itself (reduced mod f part by part) otherwise.
    ZwPoly f_zw;
    f_zw.a = F.f;
    ZwPoly g;
    auto k_factor = [&](const ZwPoly& P) {
      QPoly f(F.f);
      KPoly r = from_zw(P), quotient;
      fmpq_poly_divrem(quotient.a.get(), r.a.get(), r.a.get(), f.get());
      fmpq_poly_divrem(quotient.b.get(), r.b.get(), r.b.get(), f.get());
      return to_zw(kgcd(from_zw(f_zw), from_zw(to_zw(r)), D));
    };
    for (const ZwPoly* P : locus_polys(F)) {
      g = k_factor(*P);
      if (g.degree() == F.degree_over_K) break;
    }
    if (g.degree() != F.degree_over_K) g = k_factor(R);
    if (g.degree() != F.degree_over_K) {
      *why = "the K-factor of a removed factor has degree " + std::to_string(g.degree()) + ", expected " +
             std::to_string(F.degree_over_K);
      fmpz_clear(d);
      return false;
    }
    for (long k = 0; k < F.multiplicity; ++k) {
      // num *= conj(g) = g.a - w g.b
      ZPoly bb = num.b * g.b;
      fmpz_poly_scalar_mul_fmpz(bb.get(), bb.get(), d);
      ZwPoly next{num.a * g.a - bb, num.b * g.a - num.a * g.b};
      num = std::move(next);
    }
  }
  fmpz_clear(d);
  ZwPoly q;
  if (!num.a.divisible_by(den, &q.a) || !num.b.divisible_by(den, &q.b)) {
    *why = "R is not divisible by the product of its removed factors over K";
    return false;
  }
  *Q = to_zw(from_zw(q));  // primitive
  return true;
}

}  // namespace cuspidal
