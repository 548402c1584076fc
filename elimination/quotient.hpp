// Q = R / prod P_i^a_i over K = Q(w), exactly: the removed factors' K-parts are divided out
// of the resultant. A factor f that divides R is divided out as is; for f = g conj(g) the
// K-factor g (the factor's own when R holds both g and conj(g), else g = gcd_K(f, R)) is found
// by Euclid's algorithm over K on small degrees, and
// R / g^m is computed as R conj(g)^m / (g conj(g))^m, a division by a rational polynomial.
#pragma once
#include <string>
#include <vector>

#include "elimination/factors.hpp"

namespace cuspidal {

// loci[j] is the polynomial of locus j (ResultantFactor::loci indexes it): g divides it, and
// its small coefficients make gcd_K(f, locus) cheap. Returns false (with *why) if an exact
// division fails (which would be a bug).
bool quotient_by_removed(const ZwPoly& R, const std::vector<ResultantFactor>& factors, const QuadraticField& K,
                         ZwPoly* Q, std::string* why, const std::vector<const ZwPoly*>& loci = {});

// gcd over K of two polynomials over Z[w] (monic over K, returned primitive over Z[w]).
ZwPoly gcd_over_K(const ZwPoly& x, const ZwPoly& y, const QuadraticField& K);
// gcd over K of a rational f and P, P reduced modulo f first (P may be far larger than f): the
// K-factor of f that P holds.
ZwPoly gcd_with_rational(const ZPoly& f, const ZwPoly& P, const QuadraticField& K);

}  // namespace cuspidal
