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
// Roots that have not settled after a fixed number of sweeps (ill-conditioned in double
// precision) are still returned as starts. False, and then no guide is used, when the
// polynomial does not fit (a leading coefficient with zero midpoint, a non-finite value) or
// two starts coincide to rounding (a cluster doubles cannot separate).
bool approximate_roots(const AcbPoly& p, std::vector<std::complex<double>>* roots);

}  // namespace cuspidal
