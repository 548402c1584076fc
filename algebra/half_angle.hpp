// Trigonometric polynomials in (theta1, alpha) held in half-angle form:
//   f = N(t1, t) / ((1 + t1^2)^m (1 + t^2)^n),  t1 = tan(theta1/2), t = tan(alpha/2),
// with N over Z[w], w^2 = D. cos = (1 - t^2)/(1 + t^2), sin = 2t/(1 + t^2).
// Every operation is exact; reduce() strips the (1 + t^2) factors that the nominal
// denominators carry (the half-angle artefact), which never changes the real zero set.
#pragma once
#include "algebra/bivariate.hpp"

namespace cuspidal {

struct HalfAngleForm {
  ZwPoly2 num;
  int m = 0, n = 0;  // denominator exponents of (1 + t1^2) and (1 + t^2)

  static HalfAngleForm constant(const mpz_class& a, const mpz_class& b = 0);
  static HalfAngleForm cos_theta1();
  static HalfAngleForm sin_theta1();
  static HalfAngleForm cos_alpha();
  static HalfAngleForm sin_alpha();
};

// Arithmetic needs the field for products of w-parts.
class HalfAngleAlgebra {
 public:
  explicit HalfAngleAlgebra(QuadraticField K) : K_(std::move(K)) {}

  HalfAngleForm add(const HalfAngleForm& x, const HalfAngleForm& y) const;
  HalfAngleForm sub(const HalfAngleForm& x, const HalfAngleForm& y) const;
  HalfAngleForm mul(const HalfAngleForm& x, const HalfAngleForm& y) const;
  HalfAngleForm scale(const HalfAngleForm& x, const mpz_class& s) const;
  // *acc += sign * y, in place (acc lifted to the common denominators first).
  void add_to(HalfAngleForm* acc, const HalfAngleForm& y, int sign = 1) const;
  // 2 d/dtheta1 (var 1) or 2 d/dalpha (var 2). The factor 2 keeps coefficients integral;
  // callers combine only terms with equally many derivatives, so it is a common scalar.
  HalfAngleForm twice_derivative(const HalfAngleForm& x, int var) const;
  // Lifts x to denominators (m, n) >= its own.
  HalfAngleForm lift(const HalfAngleForm& x, int m, int n) const;
  // Divides N by (1 + t1^2) and (1 + t^2) while exact.
  void reduce(HalfAngleForm* x) const;

 private:
  QuadraticField K_;
};

}  // namespace cuspidal
