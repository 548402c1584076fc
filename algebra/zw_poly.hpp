// Univariate polynomials over Z (FLINT fmpz_poly, owned) and over Z[w], w^2 = D, as a + w b.
#pragma once
#include <flint/fmpz_poly.h>
#include <gmpxx.h>

#include <string>
#include <utility>

#include "algebra/bivariate.hpp"

namespace cuspidal {

class ZPoly {
 public:
  ZPoly() { fmpz_poly_init(p_); }
  ZPoly(const ZPoly& o) { fmpz_poly_init(p_); fmpz_poly_set(p_, o.p_); }
  ZPoly(ZPoly&& o) noexcept { fmpz_poly_init(p_); fmpz_poly_swap(p_, o.p_); }
  ZPoly& operator=(const ZPoly& o) { if (this != &o) fmpz_poly_set(p_, o.p_); return *this; }
  ZPoly& operator=(ZPoly&& o) noexcept { fmpz_poly_swap(p_, o.p_); return *this; }
  ~ZPoly() { fmpz_poly_clear(p_); }

  fmpz_poly_struct* get() { return p_; }
  const fmpz_poly_struct* get() const { return p_; }
  long degree() const { return fmpz_poly_degree(p_); }
  bool is_zero() const { return fmpz_poly_is_zero(p_); }
  mpz_class coeff(long i) const;
  void set_coeff(long i, const mpz_class& c);
  bool operator==(const ZPoly& o) const { return fmpz_poly_equal(p_, o.p_); }

  ZPoly operator+(const ZPoly& o) const;
  ZPoly operator-(const ZPoly& o) const;
  ZPoly operator*(const ZPoly& o) const;
  ZPoly operator*(const mpz_class& c) const;
  ZPoly derivative() const;
  // True when *this = d * quotient exactly (quotient may be null).
  bool divisible_by(const ZPoly& d, ZPoly* quotient = nullptr) const;
  ZPoly primitive_part() const;
  std::string to_string(const char* var = "x") const;

 private:
  fmpz_poly_t p_;
};

struct ZwPoly {
  ZPoly a, b;  // a + w b
  long degree() const { return std::max(a.degree(), b.degree()); }
  bool is_zero() const { return a.is_zero() && b.is_zero(); }
};

// Arithmetic in Z[w][x], w^2 = D (for K = Q every b-part is zero and D is not used).
ZwPoly add(const ZwPoly& x, const ZwPoly& y);
ZwPoly sub(const ZwPoly& x, const ZwPoly& y);
ZwPoly mul(const ZwPoly& x, const ZwPoly& y, const mpz_class& D);
ZwPoly scale(const ZwPoly& x, const mpz_class& c);
// a - w b: the image under w -> -w (the mirror platform's polynomial).
ZwPoly conjugate(const ZwPoly& x);

// N(P) = P * conj(P) = a^2 - D b^2 in Z[x]: its roots are this platform's and the mirror's.
ZPoly norm(const ZwPoly& P, const mpz_class& D);

// The coefficient of t^j of a bivariate polynomial, as a polynomial in t1 (or the t1^i slice in t).
ZwPoly coefficient_in_t(const ZwPoly2& f, int j);
ZwPoly coefficient_in_t1(const ZwPoly2& f, int i);

}  // namespace cuspidal
