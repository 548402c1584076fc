// A slice L1 = const of a geometry, rescaled to integers. The cusp problem is invariant
// under a common scaling of all lengths (angles do not change), so the engine multiplies
// every length by Lambda = lcm(denominators) * 2 d1' and works over Z[w], w = sqrt(D) of the
// slice's field K:  p = d1'^2 + d3'^2 - d2'^2,  q = s w,  s^2 D = 4 d1'^2 d3'^2 - p^2.
#pragma once
#include <gmpxx.h>

#include "algebra/quadratic_field.hpp"
#include "kinematics/geometry.hpp"

namespace cuspidal {

struct ScaledSlice {
  mpz_class lambda;                   // the scale factor (lengths_scaled = lambda * lengths)
  mpz_class a2, a3x, a3y, d1, d2, d3, L1;
  mpz_class p, s;                     // B3 - B1 = R(alpha) (p, s w)
  QuadraticField field = QuadraticField::rationals();  // K: Q when q is rational or zero
  bool flat = false;                  // q = 0

  static ScaledSlice make(const Geometry& g, const mpq_class& L1);
};

// Largest square dividing n found by trial division up to `limit`, and the perfect-square
// test of what is left: n = s^2 * core. core is square-free when n's large prime factors
// are simple; either way Q(sqrt(core)) is the same field as Q(sqrt(n)).
void split_square(const mpz_class& n, mpz_class* s, mpz_class* core, unsigned long limit = 100000);

}  // namespace cuspidal
