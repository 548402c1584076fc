// Points of a slice where the curve and the condition of a route both vanish: certified
// back-substitution over a real root of Q, and the classification of fiber points over the
// roots of removed factors (refuted by a condition that does not degenerate there, or
// confirmed as cusps), with exact fibers over rational t1 and over theta1 = pi.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "elimination/cusp_routes.hpp"
#include "roots/arb_util.hpp"
#include "roots/fiber.hpp"

namespace cuspidal {
namespace elimination {

struct FiberVerdict {
  enum Kind { kCusp, kNoRealCusp, kUndecided } kind = kUndecided;
  Arb theta1, alpha, L2, L3;
  std::string why;
};

// A real root of Q as a ball at a requested precision (false if refinement fails).
using RootAt = std::function<bool(slong prec, Arb* t1)>;

// Back-substitution over one real root t1* of Q: the unique common root t* of the curve and
// the condition, certified (all other fiber roots have a certified nonzero condition), real,
// then theta1, alpha, L2, L3 to the requested digits.
FiberVerdict back_substitute(const RouteEquations& eq, const ScaledSlice& s, const RootAt& root_at, int digits);

// A point of the slice where the curve and the condition may both vanish: t1 finite (a ball)
// or infinite (theta1 = pi); t finite, in the rotated variable t' = -1/t, or infinite (alpha = pi).
struct PointRef {
  bool t1_infinite = false;
  Arb t1;
  bool rotated = false;
  bool t_infinite = false;
  Acb t;
  // Both coordinates exact (from an exact fiber): t1 = t1_value unless infinite, t = t_value
  // unless infinite.
  bool exact = false;
  mpq_class t1_value, t_value;
  // The exact description the balls come from, so that the point can be recomputed to any
  // precision (refine_point): t1 = t1_value when t1_rational, else (finite) a root of t1_poly
  // (irreducible over Q) inside the ball t1; t = t_value when t_rational, else a root of t_poly
  // (an irreducible factor over Q of an exact fiber's norm) inside the box t, else a root of the
  // curve's fiber over t1 (in the rotated variable when `rotated`) inside the box t.
  bool t1_rational = false, t_rational = false;
  ZPoly t1_poly, t_poly;
};

// The point recomputed at `prec` bits from its exact description: each coordinate's new
// enclosure is the one root of its polynomial whose box lies inside (or alone meets) the old
// enclosure, which holds exactly one root. False when that cannot be decided at this precision
// (the caller keeps the old balls).
bool refine_point(const RouteEquations& eq, const ScaledSlice& s, const PointRef& pt, slong prec, PointRef* out);

// A bivariate polynomial at the point, up to a nonzero factor (only its zero-ness counts).
Acb evaluate_at(const ZwPoly2& P, const PointRef& pt, const Arb& w, slong prec);
void angles_of(const PointRef& pt, slong prec, Arb* theta1, Arb* alpha);
std::string describe(const PointRef& pt, slong prec);

// At an exact point: dF = 0 (rank 0), decided exactly. It happens only when all six joints are
// aligned (a collinear base with a flat platform, docs/method.md), and there at least four
// direct-kinematics solutions meet: a cusp point (intersection multiplicity >= 2 x 2).
bool rank_zero_at(const ScaledSlice& s, const PointRef& pt);
// The verdict on a rank-0 point, as written in the report.
extern const char* const kRankZeroCusp;

// Why the point is not a cusp, or empty when that cannot be shown (see cusp_points.cpp).
std::string refute_cusp(const RouteEquations& eq, const ScaledSlice& s, const ConstraintSystem& sys,
                        const PointRef& pt, slong prec);
// At an exact common root: a genuine cusp when the vectors the condition is built from do not vanish.
bool confirm_cusp(const RouteEquations& eq, const ScaledSlice& s, const ConstraintSystem& sys, const PointRef& pt,
                  slong prec);
// One fiber point where the curve and the condition may both vanish, decided: a rank-0 point
// (a cusp), refuted, confirmed (only when may_confirm), or undecided; `line` says which and why
// ("fiber point theta1 = ..., alpha = ...: ..."), as the reports print it.
struct PointVerdict {
  enum Kind { kCusp, kNotCusp, kUndecided } kind = kUndecided;
  std::string line;
};
PointVerdict classify_fiber_point(const RouteEquations& eq, const ScaledSlice& s, const ConstraintSystem& sys,
                                  const PointRef& pt, slong prec, bool may_confirm = true);

// The exact fiber over t1 = n/d (d = 0: theta1 = pi): its common real points.
bool exact_fiber_points(const RouteEquations& eq, const ScaledSlice& s, const mpz_class& n, const mpz_class& d,
                        slong prec, std::vector<PointRef>* points, std::string* why);
// Over a real root of a removed factor: every real fiber point where the condition may vanish,
// refuted, or confirmed as a genuine cusp (a cusp can sit on a removed factor for special
// geometries: it is then returned in *cusps); *certified = false when one is neither.
std::vector<std::string> reexamine(const RouteEquations& eq, const ScaledSlice& s, const ConstraintSystem& sys,
                                   ResultantFactor* factor, size_t root_index, bool* certified,
                                   std::vector<PointRef>* cusps = nullptr);

}  // namespace elimination
}  // namespace cuspidal
