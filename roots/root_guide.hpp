// Approximate roots in double precision, to start a certified root finder close to the roots.
// A guide only decides where Arb's iteration starts: the boxes it returns are validated at the
// working precision as before, so a poor or failed guide costs time, never correctness.
#pragma once
#include <complex>
#include <vector>

#include "roots/arb_util.hpp"

namespace cuspidal {

// Aberth-Ehrlich iteration in double precision on the midpoints of p's coefficients, started
// on circles from the Newton polygon of |coefficients| (Bini's start). Coefficients are
// scaled by a power of two and the iteration works on the reversed polynomial outside the unit
// disc, so degree-50 polynomials with 1000-bit coefficients neither overflow nor lose roots.
// False when the iteration does not settle (a cluster closer than double precision resolves,
// a leading coefficient with zero midpoint, a non-finite value): then use no guide.
bool approximate_roots(const AcbPoly& p, std::vector<std::complex<double>>* roots);

}  // namespace cuspidal
