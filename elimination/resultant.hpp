// Res_t(f, g) for f, g in Z[w][t1, t] (w^2 = D), by evaluation/interpolation modulo word-size
// primes and Chinese remaindering up to a proven bound.
//
// For each prime p with D a square mod p (w -> +-sqrt(D) mod p gives the two embeddings of
// Z[w] into F_p), the resultant of both images is interpolated from values at points where
// neither leading coefficient in t vanishes (so no degree drop changes the Sylvester
// resultant); (R+ + R-)/2 and (R+ - R-)/(2 sqrt D) are the a and b parts mod p.
// The number of primes comes from Hadamard's bound on the Sylvester determinant at |t1| = 1,
// computed exactly in integers, so the result is exact, not "stable with high probability"
// (elimination/modular: images_for_bound, combine_images).
#pragma once
#include <flint/nmod_poly.h>

#include <vector>

#include "algebra/owners.hpp"
#include "algebra/zw_poly.hpp"
#include "elimination/modular.hpp"  // the primes, images, Chinese remaindering (next_prime_above)

namespace cuspidal {

struct ResultantStats {
  int primes = 0;
  int points = 0;
  long bound_bits = 0;
};

// Formal degrees in t are the actual degrees of f and g in t (both must be >= 1 unless one is
// constant). For K = Q, w does not occur (b parts zero).
// threads > 1 computes the images modulo different primes in parallel (the result does not
// depend on it).
ZwPoly resultant_in_t(const ZwPoly2& f, const ZwPoly2& g, const QuadraticField& K, ResultantStats* stats = nullptr,
                      int threads = 1);

// Hadamard bound (bits) for the coefficients of Res_t(f, g) in either real embedding.
long resultant_bound_bits(const ZwPoly2& f, const ZwPoly2& g, const QuadraticField& K);

// The modular kernel of the above, for other evaluation/interpolation schemes (the family over
// L1 of elimination/l1_family.hpp): Res_t of two images modulo p (image_mod of
// elimination/modular: one polynomial in t1 per power of t; their last entries are the formal
// leading coefficients in t, which must be nonzero) as a polynomial in t1 of degree <= N,
// interpolated from N + 1 points where neither leading coefficient vanishes. False when they
// vanish identically or too few points exist.
bool resultant_image(const std::vector<NmodPoly>& f, const std::vector<NmodPoly>& g, long N, NmodPoly* out);

// The kernel of resultant_image: Res(A[k], B[k]) mod p for every k, the coefficient vectors
// (lowest first) with nonzero last entries and A[k].size() >= B[k].size() >= 2, all of the same
// two sizes; A and B are consumed. Exact: the Euclidean algorithm run for all k in lockstep.
void lockstep_resultants(std::vector<std::vector<ulong>>* A, std::vector<std::vector<ulong>>* B, nmod_t mod,
                         std::vector<ulong>* out);

}  // namespace cuspidal
