// The one precision policy of every certified computation (engine, dk, curves): where a
// computation starts, how it grows (doubling), and the caps where it stops and says so
// (certified: false with a reason), instead of looping or throwing.
#pragma once
#include <flint/flint.h>

#include <algorithm>

namespace cuspidal {
namespace precision {

// First attempt at isolating the roots of a polynomial.
constexpr slong kIsolationStart = 128;
// Isolation gives up here: the pipeline's square-free polynomials isolate far below it, so a
// failure past it means a multiple root (or a cluster no precision worth paying separates).
constexpr slong kIsolationCap = 4096;
// No computation refines beyond this.
constexpr slong kMax = 1 << 15;

constexpr slong next(slong prec) { return 2 * prec; }

// Bits for `digits` decimal digits, plus `guard` bits.
inline slong bits_for_digits(int digits, slong guard) { return slong(digits * 3.33) + guard; }

// Where a refinement that starts at `start` bits (for the digits asked) stops: precision buys
// digits, it does not separate two genuinely equal values, so a few times the start (never
// below the isolation cap) is enough when the answer exists at all.
inline slong cap_from(slong start) { return std::min(kMax, std::max(kIsolationCap, 4 * start)); }

}  // namespace precision
}  // namespace cuspidal
