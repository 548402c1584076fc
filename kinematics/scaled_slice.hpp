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

// The same slice in a chart turned by pi, so that a point at the half-angle's infinity becomes
// the origin: in alpha (B2 - B1 = -d1 (cos a, sin a), B3 - B1 = -R(a)(p, q)), or in theta1
// (B1 = -L1 (cos t, sin t)).
ScaledSlice turned_alpha(const ScaledSlice& s);
ScaledSlice turned_theta1(const ScaledSlice& s);

// The seven lengths a2, a3x, a3y, d1, d2, d3, L1 times lambda = lcm(their denominators and
// `extra`): integers. The first step of every exact computation on a slice (the engine's
// ScaledSlice, the direct kinematics, whose `extra` clears the denominators of L2^2, L3^2).
// The input limit on the design's scale (algebra/exact_number.hpp): every nonzero length and
// L1 within a factor 10^12 of the others. InputError naming the smallest one otherwise. Checked
// where a user's slice enters (cusps, dk, curves), not on the engine's own sample slices (the
// L1 family interpolates at L1 = 1, 2, ... whatever the design's scale).
void check_length_ratio(const Geometry& g, const mpq_class& L1, const char* L1_name = "L1");

// The L1 that check_length_ratio accepts for g (an accepted geometry): [lo, hi], the largest
// length over 10^12 to the smallest nonzero one times 10^12. The engine's own sample slices
// (design, sweep) are chosen inside it.
struct AdmissibleL1 {
  mpq_class lo, hi;
};
AdmissibleL1 admissible_L1(const Geometry& g);

struct IntegerLengths {
  mpz_class lambda;
  mpz_class a2, a3x, a3y, d1, d2, d3, L1;
  static IntegerLengths make(const Geometry& g, const mpq_class& L1, const mpz_class& extra = 1);
};

// The platform side B1B3 in the frame of B1B2, for integer side lengths d1, d2, d3:
// B3 - B1 = R(alpha) (p, q) / (2 d1) with p = d1^2 + d3^2 - d2^2 and q = s w, w^2 = D where
// s^2 D = 4 d1^2 d3^2 - p^2 (split by split_square up to `trial_limit`). flat: q = 0.
struct PlatformSide {
  mpz_class p, s;
  QuadraticField field = QuadraticField::rationals();
  bool flat = false;
  static PlatformSide make(const mpz_class& d1, const mpz_class& d2, const mpz_class& d3, unsigned long trial_limit);
};

// Largest square dividing n found by trial division up to `limit`, and the perfect-square
// test of what is left: n = s^2 * core. core is square-free when n's large prime factors
// are simple; either way Q(sqrt(core)) is the same field as Q(sqrt(n)).
void split_square(const mpz_class& n, mpz_class* s, mpz_class* core, unsigned long limit = 100000);

}  // namespace cuspidal
