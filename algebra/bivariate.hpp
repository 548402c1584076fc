// Dense bivariate polynomials in (t1, t) over Z and over Z[w], w = sqrt(D).
// Coefficient (i, j) multiplies t1^i t^j. Degrees are nominal (leading terms may be zero);
// trim() makes them exact.
#pragma once
#include <gmpxx.h>

#include <vector>

#include "algebra/quadratic_field.hpp"

namespace cuspidal {

class IntPoly2 {
 public:
  IntPoly2() : deg1_(-1), deg2_(-1) {}
  IntPoly2(int deg1, int deg2) : deg1_(deg1), deg2_(deg2), c_(size_t(deg1 + 1) * (deg2 + 1)) {}
  static IntPoly2 constant(const mpz_class& v);

  int deg1() const { return deg1_; }
  int deg2() const { return deg2_; }
  bool is_zero() const;
  mpz_class& at(int i, int j) { return c_[size_t(i) * (deg2_ + 1) + j]; }
  const mpz_class& at(int i, int j) const { return c_[size_t(i) * (deg2_ + 1) + j]; }
  // Zero outside the stored range.
  mpz_class get(int i, int j) const;

  IntPoly2 operator+(const IntPoly2& o) const;
  IntPoly2 operator-(const IntPoly2& o) const;
  IntPoly2 operator*(const IntPoly2& o) const;
  IntPoly2 operator*(const mpz_class& s) const;
  IntPoly2 operator-() const;
  bool operator==(const IntPoly2& o) const;
  // *this += sign * o; the ranges grow to contain o's (as with operator+).
  void add_in_place(const IntPoly2& o, int sign = 1);
  void scale_in_place(const mpz_class& s);

  void trim();
  // Exact quotient by (1 + t1^2) (var = 1) or (1 + t^2) (var = 2); false if not divisible.
  bool divide_by_one_plus_square(int var, IntPoly2* quotient) const;
  IntPoly2 times_one_plus_square_power(int var, int power) const;
  // The derivative in t1 (var 1) or t (var 2).
  IntPoly2 derivative(int var) const;
  // Multiply by t1 (var 1) or t (var 2).
  IntPoly2 times_variable(int var) const;
  mpz_class content() const;
  void divide_exact(const mpz_class& d);

 private:
  int deg1_, deg2_;
  std::vector<mpz_class> c_;
};

// a + w b with w^2 = D. D is the field's: whatever multiplies w-parts takes the QuadraticField.
struct ZwPoly2 {
  IntPoly2 a, b;
  bool rational() const { return b.is_zero(); }
  bool is_zero() const { return a.is_zero() && b.is_zero(); }
  int deg1() const { return std::max(a.deg1(), b.deg1()); }
  int deg2() const { return std::max(a.deg2(), b.deg2()); }
  void trim() { a.trim(); b.trim(); }
};

ZwPoly2 add(const ZwPoly2& x, const ZwPoly2& y);
ZwPoly2 sub(const ZwPoly2& x, const ZwPoly2& y);
ZwPoly2 mul(const ZwPoly2& x, const ZwPoly2& y, const QuadraticField& K);
ZwPoly2 scale(const ZwPoly2& x, const mpz_class& s);
// Removes the integer content common to both parts; returns it.
mpz_class make_primitive(ZwPoly2* x);

}  // namespace cuspidal
