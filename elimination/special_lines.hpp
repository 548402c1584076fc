// Lines alpha = alpha0 contained in the singular curve of a slice. For a base similar to the
// platform (same orientation), at alpha = 0 and alpha = pi the platform is homothetic to the
// base and every leg line passes through the centre of the homothety; for a congruent base the
// leg lines are parallel there. Every position of such an orientation is singular, so
// {alpha = alpha0} is a component of the singular curve, and the cusp condition of the paper
// (Eq. 11) either vanishes identically on it or picks points that the back-substitution cannot
// separate from the line.
//
// The line is found exactly, as a factor free of t1 of Whitney's det dF (in the chart t =
// tan(alpha/2), and in the chart turned by pi for alpha = pi). On it the cusps are decided by
// Whitney's conditions, written out for a component {t = t0}: det dF = (t - t0) g~ with g~ != 0
// (the singular curve is the line there, smooth), the kernel of dF is the line's direction
// (1, 0), i.e. dL2^2/dtheta1 = dL3^2/dtheta1 = 0, with the row used nonzero (rank 1), and that
// entry has a simple zero along the line (the tangency is of first order): an ordinary cusp.
#pragma once
#include <string>
#include <vector>

#include "algebra/bivariate.hpp"
#include "algebra/zw_poly.hpp"
#include "kinematics/scaled_slice.hpp"
#include "roots/arb_util.hpp"

namespace cuspidal {

struct LineCusp {
  Arb theta1, alpha, L2, L3;
  bool t1_infinite = false;  // theta1 = pi
  mpq_class t1_lo, t1_hi;    // else the isolating interval of t1
  ZwPoly t1_poly;            // whose root t1 is (square-free over K), when finite
};

struct SpecialLine {
  bool at_pi = false;        // alpha = pi
  mpq_class t0;              // else t = tan(alpha0 / 2) = t0
  std::string equation;      // "alpha = 0", "alpha = pi", "t = 3/4"
  std::vector<LineCusp> cusps;
  bool decided = false;      // every point of the line classified
  bool self_motion = false;  // the pose map is constant on the line: one joint point, L2 = L3 = L1
  std::string reason;        // what was proved, or why not
};

struct SpecialLines {
  std::vector<SpecialLine> lines;
  std::vector<std::string> unhandled;  // t1-free factors this code does not decide (irrational alpha0, ...)
  bool any() const { return !lines.empty() || !unhandled.empty(); }
};

// Where the lines are (no decision about their points): rational t0 in the chart t, and
// alpha = pi; what is not handled goes to *unhandled.
struct LineEquation {
  bool at_pi = false;
  mpq_class t0;
  std::string equation;
};
std::vector<LineEquation> find_special_lines(const ScaledSlice& s, std::vector<std::string>* unhandled);

// dL2^2/dtheta1 and dL3^2/dtheta1 on a line, as polynomials in t1 (their common real roots are
// where the kernel of dF lies along the line). keep_content: the integer content kept, so that
// the coefficients are polynomials in L1 over the integer slices of one geometry.
void kernel_entries_on_line(const ScaledSlice& s, const LineEquation& line, bool keep_content, ZwPoly* a, ZwPoly* c);

// The lines of the slice and their cusps (digits: the accuracy of the reported values).
SpecialLines special_lines(const ScaledSlice& s, int digits);

// The factor of f free of t1 (the gcd over K of its rows, polynomials in t), primitive over Z with
// a positive leading coefficient; constant when there is none.
ZwPoly t1_free_factor(const ZwPoly2& f, const QuadraticField& K);

// Whether f has a factor free of t1 (a line t = const).
bool has_t_content(const ZwPoly2& f, const QuadraticField& K);

// f without its factors free of t1 (the lines t = const and, by the trimmed degree, t = inf):
// false when they cannot be divided out exactly here (a factor with a w part).
bool divide_out_t_content(const ZwPoly2& f, const QuadraticField& K, ZwPoly2* rest);

}  // namespace cuspidal
