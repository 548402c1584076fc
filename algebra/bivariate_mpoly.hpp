// Dense bivariate polynomials (algebra/bivariate.hpp) as FLINT's sparse fmpz_mpoly in two
// variables (0: the first, 1: the second), for FLINT's exact bivariate gcd, division and
// factoring.
#pragma once
#include "algebra/bivariate.hpp"
#include "algebra/owners.hpp"

namespace cuspidal {

FmpzMpoly to_mpoly(const IntPoly2& p, const FmpzMpolyCtx& ctx);
IntPoly2 from_mpoly(const FmpzMpoly& p);

}  // namespace cuspidal
