// Where a cusp's leg reaches a joint limit, with L1 as a parameter (docs/limits.md, "Over L1"):
// for a bounded leg i in {2, 3} and a bound b (a lower bound > 0 or a finite upper bound),
//   P_b(t1, t, L1) = (1 + t1^2)(1 + t^2)(L_i^2 - b^2), in the family's half-angle coordinates and
//                    integer scaling (kinematics/scaled_slice: one scale factor for every integer L1),
//   R_b(L1, t1)    = Res_t(curve, P_b), exact at the integer slices and interpolated in L1 with
//                    Sylvester's bound (deg_L1 P_b <= 2: L_i^2 is quadratic in L1), as the loci are;
// the critical polynomial of kind `limit:L2=b` is then Res_t1(Q, R_b), formed by
// critical_polynomials (elimination/l1_family.hpp) beside the loci's. A collinear base with a flat
// platform has rank-0 cusp points at every L1 (its aligned configurations): where their legs reach
// a bound is linear in L1 (aligned_limit_polynomials).
#pragma once
#include <gmpxx.h>

#include <string>
#include <vector>

#include "elimination/l1_family.hpp"
#include "kinematics/geometry.hpp"

namespace cuspidal {

struct LegBound {
  int leg = 2;           // 2 or 3
  mpq_class b;           // > 0
  std::string text;      // as written ("10", "inf" never)
  std::string kind() const { return "limit:L" + std::to_string(leg) + "=" + text; }
};

// R_b for every bound: crossing.kind = LegBound::kind(), crossing.poly = R_b, and P_b itself with L1
// symbolic. The integer slices are those of L1 = 1, 2, ... where neither the curve nor P_b drops
// degree in t (so that each slice's resultant is the specialisation of R_b); their number exceeds
// the degree bound by two (both extra slices check the interpolant). Throws FamilyUndecided when
// the slices are not built like the family's (another scale factor).
struct LimitCrossing {
  LegBound bound;
  L1Crossing crossing;  // its critical polynomial Res_t1(Q, R_b): critical_polynomials
  L1Polynomial leg;     // P_b(t1, t, L1), degree 2 in t and at most 2 in L1
  // R_b's factors with no real zero t1 at L1 > 0, divided out of crossing.poly: "L1^a (1 + t1^2)^m"
  // (empty: none). Res_t1(Q, R_b) loses only roots at L1 = 0 and where Q meets t1 = +-i.
  std::string unreal;
};
struct LimitCrossingStats {
  int degree_bound = 0;  // the largest Sylvester bound in L1
  int slices = 0;        // integer slices used per bound
  double ms = 0;
};
std::vector<LimitCrossing> limit_crossings(const Geometry& g, const L1FamilyEquations& family,
                                           const std::vector<LegBound>& bounds, int threads = 1,
                                           LimitCrossingStats* stats = nullptr);

// Res_t1(Q, R_b) = G counts, over each root t1 of Q, the four points of the curve: the cusp's and
// three others. Its part that carries the cusps (docs/limits.md, "Over L1"): G' = G / L1^k,
// S = the square-free part of N(G') over Z, and
//   C = Res_t1(Q, Res_t(condition, P_b))  (formal degrees: its L1-degree is bounded by Sylvester),
// which vanishes wherever a cusp has L_i = b (the cusp is a common point of the condition and
// P_b too) but not, in general, where another point of the curve does. Modulo one split prime p
// (S mod p square-free, lc(S) nonzero), C is interpolated from its values at L1 = c = 1, 2, ...
// in both embeddings, S mod p = F_p T_p with F_p the part whose factors divide N(C) mod p, lifted
// by Hensel to S = F H over Z (checked by exact division), and gcd(H mod p, N(C) mod p) = 1 (with
// p not dividing lc(H)) proves that no root of H is a root of N(C): every L1 > 0 where a cusp of
// this platform or of the mirror's has L_i = b is a root of F. Not found (no prime within a few
// that works): the caller isolates all of N(G) instead.
struct CrossingFactor {
  bool found = false;
  ZPoly factor;             // over Z, dividing N(G)
  long norm_degree = 0;     // of N(G') (G without its power of L1)
  long cofactor_degree = 0; // of H
  ulong prime = 0;
  std::string why;          // when not found
  double ms = 0;
};
CrossingFactor crossing_factor(const CuspFamily& family, const LimitCrossing& x, const ZwPoly& G);

// A collinear base with a flat platform (aligned_leg_zero_polynomials): its aligned configurations
// have L2 = |s1 L1 + s2 d1 - a2| and L3 = |s1 L1 + s2 p - a3x| (s1, s2 = +-1), so a leg reaches
// b at L1 = s1 (+-b - s2 d1 + a2) (resp. p, a3x): one linear polynomial of kind `limit:L2=b` per
// positive value. Empty for any other design.
std::vector<CriticalPolynomial> aligned_limit_polynomials(const Geometry& g, const std::vector<LegBound>& bounds);

}  // namespace cuspidal
