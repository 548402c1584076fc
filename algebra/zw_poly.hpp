// Univariate polynomials over Z (FLINT fmpz_poly, owned) and over Z[w], w^2 = D, as a + w b.
#pragma once
#include <flint/fmpz_poly.h>
#include <gmpxx.h>

#include <string>
#include <utility>

#include "algebra/bivariate.hpp"
#include "algebra/owners.hpp"
#include "algebra/quadratic_field.hpp"

namespace cuspidal {

// An fmpz_poly (held by the owner family: copies and moves come from FmpzPoly) with operators.
class ZPoly {
 public:
  fmpz_poly_struct* get() { return p_.get(); }
  const fmpz_poly_struct* get() const { return p_.get(); }
  long degree() const { return fmpz_poly_degree(get()); }
  bool is_zero() const { return fmpz_poly_is_zero(get()); }
  mpz_class coeff(long i) const;
  void set_coeff(long i, const mpz_class& c);
  bool operator==(const ZPoly& o) const { return fmpz_poly_equal(get(), o.get()); }

  ZPoly operator+(const ZPoly& o) const;
  ZPoly operator-(const ZPoly& o) const;
  ZPoly operator*(const ZPoly& o) const;
  ZPoly operator*(const mpz_class& c) const;
  ZPoly derivative() const;
  // True when *this = d * quotient exactly (quotient may be null).
  bool divisible_by(const ZPoly& d, ZPoly* quotient = nullptr) const;
  // Divides d out as often as it goes exactly, at most `at_most` times; returns how often.
  long divide_out(const ZPoly& d, long at_most);
  std::string to_string(const char* var = "x") const;

 private:
  FmpzPoly p_;
};

struct ZwPoly {
  ZPoly a, b;  // a + w b
  long degree() const { return std::max(a.degree(), b.degree()); }
  bool is_zero() const { return a.is_zero() && b.is_zero(); }
};

// Arithmetic in Z[w][x], w^2 = K.D() (for K = Q, D = 1: a polynomial over Q has no b-part, or
// reads w = 1 as QuadraticField::generator does).
ZwPoly add(const ZwPoly& x, const ZwPoly& y);
ZwPoly sub(const ZwPoly& x, const ZwPoly& y);
ZwPoly mul(const ZwPoly& x, const ZwPoly& y, const QuadraticField& K);
ZwPoly scale(const ZwPoly& x, const mpz_class& c);
// a - w b: the image under w -> -w (the mirror platform's polynomial).
ZwPoly conjugate(const ZwPoly& x);
// d/dx of both parts.
ZwPoly derivative(const ZwPoly& x);

// N(P) = P * conj(P) = a^2 - D b^2 in Z[x]: its roots are this platform's and the mirror's.
// For K = Q the norm is P itself (P must have no w-part).
ZPoly norm(const ZwPoly& P, const QuadraticField& K);

// The coefficient of t^j of a bivariate polynomial, as a polynomial in t1.
ZwPoly coefficient_in_t(const ZwPoly2& f, int j);

}  // namespace cuspidal
