// Arb balls (owners in algebra/owners.hpp) and the evaluations the pipeline needs. A ball predicate is true
// only when certainly true (Arb's convention); "false" means false or undecided.
#pragma once
#include <acb.h>
#include <acb_poly.h>
#include <arb.h>
#include <arb_fmpz_poly.h>

#include <string>
#include <vector>

#include "algebra/owners.hpp"
#include "algebra/zw_poly.hpp"

namespace cuspidal {

// An integer or a rational as a ball (exact when it fits the precision).
Arb ball(const mpz_class& v, slong prec);
Arb ball(const mpq_class& v, slong prec);

// P(x) = a(x) + w b(x) at a real or complex ball.
Arb evaluate(const ZwPoly& P, const Arb& x, const Arb& w, slong prec);
Acb evaluate(const ZwPoly& P, const Acb& x, const Arb& w, slong prec);
Arb evaluate(const ZPoly& P, const Arb& x, slong prec);
Acb evaluate(const ZPoly& P, const Acb& x, slong prec);

// Decimal with `digits` significant digits of the midpoint (callers make sure the radius is
// below a unit of the last digit, so the string is faithfully rounded).
std::string decimal_string(const Arb& x, int digits);

// Relative accuracy in decimal digits (the number of digits that the radius guarantees).
double accurate_digits(const Arb& x);

// The midpoint as the nearest double: for a guide or a drawing, never a decision.
double mid_double(const Arb& x);

// The exact rational endpoints of a real ball [mid - rad, mid + rad].
void ball_endpoints(const Arb& x, mpq_class* lo, mpq_class* hi);

Arb real_part(const Acb& z);
// 2 atan(t): the angle of a half-angle tangent.
Arb two_atan(const Arb& t, slong prec);
// The ball is accurate to `digits` significant digits with two to spare (absolutely, near 0).
bool enough_digits(const Arb& x, int digits);
// A certified value as printed: decimal_string, or "0" for a ball that contains zero.
std::string format_value(const Arb& x, int digits);
// Exact check that [lo, hi] isolates a simple root of f: a sign change at rational endpoints.
bool exact_sign_change(const ZPoly& f, const mpq_class& lo, const mpq_class& hi);

}  // namespace cuspidal
