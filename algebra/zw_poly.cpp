#include "algebra/zw_poly.hpp"

#include <flint/fmpz.h>

#include <stdexcept>

#include "algebra/owners.hpp"

namespace cuspidal {

mpz_class ZPoly::coeff(long i) const {
  Fmpz c;
  fmpz_poly_get_coeff_fmpz(c.get(), get(), i);
  mpz_class r;
  fmpz_get_mpz(r.get_mpz_t(), c.get());
  return r;
}

void ZPoly::set_coeff(long i, const mpz_class& v) {
  Fmpz c;
  fmpz_set_mpz(c.get(), v.get_mpz_t());
  fmpz_poly_set_coeff_fmpz(get(), i, c.get());
}

ZPoly ZPoly::operator+(const ZPoly& o) const { ZPoly r; fmpz_poly_add(r.get(), get(), o.get()); return r; }
ZPoly ZPoly::operator-(const ZPoly& o) const { ZPoly r; fmpz_poly_sub(r.get(), get(), o.get()); return r; }
ZPoly ZPoly::operator*(const ZPoly& o) const { ZPoly r; fmpz_poly_mul(r.get(), get(), o.get()); return r; }
ZPoly ZPoly::operator*(const mpz_class& c) const {
  ZPoly r;
  Fmpz f;
  fmpz_set_mpz(f.get(), c.get_mpz_t());
  fmpz_poly_scalar_mul_fmpz(r.get(), get(), f.get());
  return r;
}

ZPoly ZPoly::derivative() const { ZPoly r; fmpz_poly_derivative(r.get(), get()); return r; }

namespace {

// Schoolbook exact division by a divisor of small degree m: O(n m) products by d's (small)
// coefficients, where FLINT's general division of a long dividend with large coefficients
// goes through multiplications of the whole quotient. r is the dividend and is destroyed (it
// ends as the zero remainder on success); q gets the quotient. Stops at the first coefficient
// the leading coefficient does not divide.
// q = 0 after a failed division, which may have written coefficients up to `written` beyond
// its length (FLINT keeps everything past the length zero).
bool fail_quotient(fmpz_poly_struct* q, slong written) {
  if (q->length < written) _fmpz_poly_set_length(q, written);
  fmpz_poly_zero(q);
  return false;
}

bool divide_by_small_destroying(fmpz_poly_struct* r, const fmpz_poly_struct* d, fmpz_poly_struct* q) {
  const slong n = fmpz_poly_degree(r), m = fmpz_poly_degree(d);
  fmpz_poly_fit_length(q, n - m + 1);
  const fmpz* dc = d->coeffs;
  const fmpz* lc = dc + m;
  for (slong k = n - m; k >= 0; --k) {
    fmpz* top = r->coeffs + k + m;
    fmpz* qk = q->coeffs + k;
    if (fmpz_is_zero(top)) {
      fmpz_zero(qk);
      continue;
    }
    if (fmpz_is_one(lc)) fmpz_set(qk, top);
    else if (fmpz_equal_si(lc, -1)) fmpz_neg(qk, top);
    else if (fmpz_divisible(top, lc)) fmpz_divexact(qk, top, lc);
    else return fail_quotient(q, n - m + 1);
    for (slong j = 0; j < m; ++j) {
      if (fmpz_is_zero(dc + j)) continue;
      fmpz* rj = r->coeffs + k + j;
      if (fmpz_is_one(dc + j)) fmpz_sub(rj, rj, qk);  // the loci's factors are mostly 0/±1
      else if (fmpz_equal_si(dc + j, -1)) fmpz_add(rj, rj, qk);
      else fmpz_submul(rj, qk, dc + j);
    }
    fmpz_zero(top);
  }
  for (slong j = 0; j < m; ++j)
    if (!fmpz_is_zero(r->coeffs + j)) return fail_quotient(q, n - m + 1);
  _fmpz_poly_set_length(q, n - m + 1);
  _fmpz_poly_normalise(q);
  return true;
}

bool divide_by_small(const fmpz_poly_struct* f, const fmpz_poly_struct* d, fmpz_poly_struct* q) {
  fmpz_poly_t r;
  fmpz_poly_init(r);
  fmpz_poly_set(r, f);
  const bool ok = divide_by_small_destroying(r, d, q);
  fmpz_poly_clear(r);
  return ok;
}

constexpr slong kSmallDivisorDegree = 8;

}  // namespace

bool ZPoly::divisible_by(const ZPoly& d, ZPoly* quotient) const {
  ZPoly q;
  if (d.is_zero()) return false;
  if (d.degree() <= kSmallDivisorDegree && degree() >= d.degree() && d.degree() >= 1) {
    if (!divide_by_small(get(), d.get(), q.get())) return false;
    if (quotient) *quotient = std::move(q);
    return true;
  }
  if (!fmpz_poly_divides(q.get(), get(), d.get())) return false;
  if (quotient) *quotient = std::move(q);
  return true;
}

long ZPoly::divide_out(const ZPoly& d, long at_most) {
  if (d.degree() < 1 || d.degree() > kSmallDivisorDegree) {
    long e = 0;
    ZPoly q;
    while (e < at_most && degree() >= d.degree() && divisible_by(d, &q)) {
      *this = std::move(q);
      ++e;
    }
    return e;
  }
  // Two buffers swapped after each division: the coefficients' limbs are reused, not copied.
  ZPoly work = *this, quotient;
  long e = 0;
  bool failed = false;
  while (e < at_most && work.degree() >= d.degree()) {
    if (!divide_by_small_destroying(work.get(), d.get(), quotient.get())) {
      failed = true;
      break;
    }
    fmpz_poly_swap(work.get(), quotient.get());
    ++e;
  }
  if (failed) {
    // The failed division destroyed its dividend: redo the e exact ones (the rare path).
    work = *this;
    for (long i = 0; i < e; ++i) {
      divide_by_small_destroying(work.get(), d.get(), quotient.get());
      fmpz_poly_swap(work.get(), quotient.get());
    }
  }
  *this = std::move(work);
  return e;
}

std::string ZPoly::to_string(const char* var) const {
  char* s = fmpz_poly_get_str_pretty(get(), var);
  std::string r(s);
  flint_free(s);
  return r;
}

ZwPoly add(const ZwPoly& x, const ZwPoly& y) { return ZwPoly{x.a + y.a, x.b + y.b}; }
ZwPoly sub(const ZwPoly& x, const ZwPoly& y) { return ZwPoly{x.a - y.a, x.b - y.b}; }
ZwPoly scale(const ZwPoly& x, const mpz_class& c) { return ZwPoly{x.a * c, x.b * c}; }
ZwPoly derivative(const ZwPoly& x) { return ZwPoly{x.a.derivative(), x.b.derivative()}; }

ZwPoly conjugate(const ZwPoly& x) { return ZwPoly{x.a, x.b * mpz_class(-1)}; }

ZwPoly mul(const ZwPoly& x, const ZwPoly& y, const QuadraticField& K) {
  ZwPoly r;
  r.a = x.a * y.a;
  if (!(x.b.is_zero() && y.b.is_zero())) {
    r.a = r.a + (x.b * y.b) * K.D();
    r.b = x.a * y.b + x.b * y.a;
  }
  return r;
}

ZPoly norm(const ZwPoly& P, const QuadraticField& K) {
  if (K.is_rational()) {
    if (!P.b.is_zero()) throw std::logic_error("norm: a w-part in Q (w does not exist there)");
    return P.a;
  }
  ZPoly aa = P.a * P.a, bb = P.b * P.b;
  Fmpz d;
  fmpz_set_mpz(d.get(), K.D().get_mpz_t());
  fmpz_poly_scalar_mul_fmpz(bb.get(), bb.get(), d.get());
  return aa - bb;
}

ZwPoly coefficient_in_t(const ZwPoly2& f, int j) {
  ZwPoly r;
  for (int i = 0; i <= f.a.deg1(); ++i) r.a.set_coeff(i, f.a.get(i, j));
  for (int i = 0; i <= f.b.deg1(); ++i) r.b.set_coeff(i, f.b.get(i, j));
  return r;
}

}  // namespace cuspidal
