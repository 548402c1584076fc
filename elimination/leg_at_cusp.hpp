// Whether a leg length takes an exact value at a cusp point: L_i^2 = c (i = 2, 3; c rational),
// decided exactly, where certified enclosures cannot tell (a cusp's L2 that equals a joint
// limit's bound b: every ball around L2 contains b). docs/limits.md, "A slice".
//
// The cusp is a point (t1*, t*) of the slice, t1 = tan(theta1/2), t = tan(alpha/2), known by an
// exact description (CuspDescription): t1* is a real root of a square-free polynomial f over
// K = Q(w) isolated by a rational interval (or t1* is rational, or infinite), and some
// polynomials in (t1, t) over Z[w] vanish at the cusp (the singular curve and the cusp condition
// of the engine's route). L_i^2 is a rational function of (t1, t) (kinematics/slice_equations):
// L_i^2 = N(t1, t) / ((1 + t1^2)^m (1 + t^2)^n) in the slice's integer units (lengths times
// lambda), so L_i^2 = c at the cusp iff P_c = N - lambda^2 c (1 + t1^2)^m (1 + t^2)^n vanishes
// there (the denominators are positive on the real torus).
//
// The method. Arithmetic in A = K[t1]/(f), with f split lazily (dynamic evaluation, "D5"): an
// element x of A is tested by g = gcd_K(x mod f, f); g = 1: x is a unit (nonzero at every root
// of f, t1* included); g = f: x = 0; otherwise f = g (f/g) with coprime factors (f is
// square-free), and the factor having t1* as a root replaces f — decided exactly by the signs
// of g at the rational ends of the isolating interval, which holds no other real root of f and
// hence none of g (g(t1*) = 0 iff g changes sign there). Every pivot of the computations below
// is then a unit at every root of the current f, so each result (a gcd, a quotient) maps to the
// same result of the polynomials specialised at t1 = t1* (with w = +sqrt D).
//   1. C = the curve's fiber over t1* (the first vanishing polynomial, as a polynomial in t over
//      A, leading coefficient a unit), made square-free: C / gcd(C, C').
//   2. G = gcd(C, V_2, ...): the common roots in t of every vanishing polynomial over t1*. The
//      cusp's t* is one of them.
//   3. H = gcd(G, P_c): the roots of G where L_i^2 = c.
//      deg H = 0: L_i^2 != c at every candidate, so at the cusp (Differs);
//      H = G: L_i^2 = c at every candidate, so at the cusp (Equal);
//      otherwise G = H (G/H) with coprime factors, and exactly one of them vanishes at t*:
//      certified enclosures of (t1*, t*) tell which when one of the two values excludes 0
//      (Differs when H's does, Equal when G/H's does); else Undecided, with the reason.
// The chart: t = tan(alpha/2) when alpha is certainly in (-2, 2), else s = -1/t =
// tan((alpha - pi)/2) (alpha = pi is s = 0), each polynomial homogenised in t by its degree
// (P_c by its nominal 2n, the vanishing ones by their stored deg2(), the convention the engine
// found the cusp with: elimination/exact_fiber.hpp); theta1 = pi likewise in t1' = -1/t1.
#pragma once
#include <gmpxx.h>

#include <memory>
#include <string>
#include <vector>

#include "algebra/bivariate.hpp"
#include "algebra/zw_poly.hpp"
#include "kinematics/scaled_slice.hpp"
#include "roots/arb_util.hpp"

namespace cuspidal {
namespace elimination {

// What the engine knows exactly about one cusp point (t1*, t*) of a slice.
struct CuspDescription {
  bool t1_infinite = false;  // theta1 = pi (t1 = infinity)
  // Otherwise t1* is a real root of t1_poly (square-free over K) with t1_lo <= t1* <= t1_hi and
  // no other real root of t1_poly in [t1_lo, t1_hi]; t1_lo == t1_hi: t1* is that rational.
  ZwPoly t1_poly;
  mpq_class t1_lo, t1_hi;
  // Polynomials in (t1, t) over Z[w] that vanish at the cusp, the singular curve first; each
  // homogenised in t by its stored deg2() (alpha = pi is t = infinity) and in t1 by deg1().
  std::shared_ptr<const std::vector<ZwPoly2>> vanishing;
};

enum class Equality { Equal, Differs, Undecided };

struct EqualityTest {
  Equality verdict = Equality::Undecided;
  std::string why;  // how it was decided, or why not
};

// Whether L_leg^2 = c at the cusp (leg 2 or 3, c >= 0 in the design's units), decided exactly.
// theta1, alpha: certified enclosures of the cusp's angles; they choose the chart in t and, only
// when several points of the fiber are candidates, tell them apart.
EqualityTest leg_squared_equals(const ScaledSlice& s, const CuspDescription& cusp, const Arb& theta1,
                                const Arb& alpha, int leg, const mpq_class& c);

// P_c = N - lambda^2 c (1 + t1^2)^m (1 + t^2)^n for leg 2 or 3 (integer coefficients: c's
// denominator cleared), with the nominal degrees 2m in t1 and 2n in t of its half-angle form.
ZwPoly2 leg_squared_minus(const ScaledSlice& s, int leg, const mpq_class& c, int* nominal_deg1, int* nominal_deg2);

}  // namespace elimination
}  // namespace cuspidal
