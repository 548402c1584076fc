// Fibers over an exact t1: a rational t1 = n/d, or t1 = infinity (theta1 = pi, the
// half-angle's blind spot) given as (n, d) = (1, 0). The fiber polynomials in t are exact
// (homogeneous evaluation of the bivariate polynomial), so their common roots are decided
// exactly: each root of the curve's fiber polynomial is classified by the irreducible factor of
// its norm that it belongs to, and the condition vanishes there iff that factor divides the
// condition's norm (and, for a factor split over K, this platform's side is the one).
#pragma once
#include <vector>

#include "algebra/bivariate.hpp"
#include "algebra/zw_poly.hpp"
#include "roots/arb_util.hpp"

namespace cuspidal {

// f(n/d, t) * d^deg1(f) as a polynomial in t (the t1^deg1 coefficient when d = 0).
ZwPoly homogeneous_fiber(const ZwPoly2& f, const mpz_class& n, const mpz_class& d);

struct ExactCommonRoot {
  Acb t;                 // enclosure (exactly real when real)
  bool real = false;
  bool at_infinity = false;  // t = infinity: alpha = pi
  bool rational = false;     // t is the exact rational `value` (a root of a linear factor)
  mpq_class value;
  ZPoly poly;                // the irreducible factor over Q whose root t is (for a finite t)
};

// Distinct common roots (in P^1) of g and h over K, g and h with formal degrees m, n in t.
// Returns false (with *why) if a decision could not be certified.
bool exact_common_roots(const ZwPoly& g, int m, const ZwPoly& h, int n, const QuadraticField& K, slong prec, std::vector<ExactCommonRoot>* out, std::string* why);

}  // namespace cuspidal
