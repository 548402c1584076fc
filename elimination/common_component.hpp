// The greatest common factor of two bivariate polynomials over Z (FLINT fmpz_mpoly), for the
// degenerate designs where the singular curve and the cusp condition share a component (a base
// similar to the platform: the whole family "platform parallel to the base" is singular). Such
// designs have q rational (the base's coordinates are), so K = Q here.
#pragma once
#include "algebra/bivariate.hpp"

namespace cuspidal {

// g = gcd(f, h) over Z[t1, t] (primitive, positive leading term); f = g f1, h = g h1 exactly.
// Returns false when a part has a w component (K != Q): not handled.
bool common_component(const ZwPoly2& f, const ZwPoly2& h, ZwPoly2* g, ZwPoly2* f1, ZwPoly2* h1);

}  // namespace cuspidal
