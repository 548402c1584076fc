// The field K = Q(w) of a slice: w = +sqrt(D) for an integer D > 1 that is not a square, or
// K = Q (then w never occurs: every b-part of a + w b is zero). One value passed to every
// function that computes in K, instead of a loose (D, rational) pair. Elements (ZwPoly, ZwPoly2) do
// not carry their field: every computation on a slice takes the slice's one QuadraticField.
#pragma once
#include <gmpxx.h>

#include <string>

#include "algebra/owners.hpp"

namespace cuspidal {

class QuadraticField {
 public:
  // K = Q.
  static QuadraticField rationals() { return QuadraticField(); }
  // K = Q(sqrt D); D must be an integer > 1 that is not a perfect square (std::invalid_argument).
  static QuadraticField adjoin_sqrt(const mpz_class& D);
  // Q when D = 1, Q(sqrt D) otherwise (D > 0).
  static QuadraticField from_radicand(const mpz_class& D);

  bool is_rational() const { return rational_; }
  // w^2: the integer under the root (1 for K = Q, where w is never used).
  const mpz_class& D() const { return D_; }
  // w = +sqrt(D) as a ball at `prec` bits (exactly 1 for K = Q).
  Arb generator(long prec) const;
  // "Q" or "Q(sqrt(D))".
  std::string describe() const;

  bool operator==(const QuadraticField& o) const { return rational_ == o.rational_ && D_ == o.D_; }
  bool operator!=(const QuadraticField& o) const { return !(*this == o); }

 private:
  QuadraticField() = default;
  mpz_class D_ = 1;
  bool rational_ = true;
};

}  // namespace cuspidal
