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
// The method. Arithmetic in A = K[t1]/(F), F = N(f) = f conj(f) in Q[t1] (f when f is rational):
// F(t1*) = 0, so t1 -> t1*, w -> +sqrt D is a ring homomorphism from A to R, and every value
// computed with ring operations maps to its value at t1*. No inverses are used: the gcds in t
// are fraction-free (pseudo-remainders), and their only decisions are zero tests at t1*: x = 0
// modulo F; or x(t1*) != 0 shown by a certified enclosure (t1* refined inside its interval by
// Newton steps whose ends are kept only where f changes sign, exactly); or f | x (F divides
// x conj(f)); or else g = gcd_K(x, f), and f splits into the coprime factors g and f/g (f is
// square-free), of which the one t1* is a root of replaces f — decided exactly by the signs of
// g at the rational ends of the interval, which holds no other real root of f and hence none of
// g (g(t1*) = 0 iff g changes sign there). So each leading coefficient kept is nonzero at t1*,
// each pseudo-remainder is there a nonzero multiple of the remainder, and each gcd computed is
// there a nonzero multiple of the gcd of the specialised polynomials.
//   1. C = the curve's fiber over t1* (the first vanishing polynomial, a polynomial in t), made
//      square-free: C / gcd(C, C'). The cusp's t* is a root of it.
//   2. H = gcd(C, P_c): the points of the curve over t1* where L_i^2 = c. deg H = 0: L_i^2 != c
//      at the cusp (Differs).
//   3. H = gcd(H, V_2, ...): those where the other vanishing polynomials vanish too. deg H = 0:
//      Differs (the cusp is such a point); H = C: every point of the curve over t1* has
//      L_i^2 = c, the cusp too (Equal).
//   4. Otherwise C = H (C/H) with coprime factors, exactly one of which vanishes at t*: certified
//      enclosures of (t1*, t*) tell which when one of the two values excludes 0 (Differs when
//      H's does, Equal when C/H's does); else Undecided, with the reason.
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
