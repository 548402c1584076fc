// An independent, certified cusp finder for one joint-space slice L1 = const (or a whole
// interval of slices): interval branch-and-bound on the torus (theta1, alpha) in [-pi, pi]^2
// with a Krawczyk existence-and-uniqueness test. No resultant, no polynomial elimination, and
// none of the engine's kinematics code: the pose map is written here from its definition.
//
//   F(theta1, alpha) = (f2, f3) = (|B2 - A2|^2, |B3 - A3|^2),  dF = [[a, b], [c, d]],
//   g = a d - b c (singular curve),  h_r = grad g . k_r with k_1 = (b, -a), k_2 = (d, -c).
//
// A cusp is a zero of (g, h_r) with row r of dF nonzero, L2 > 0, L3 > 0, and a nonsingular
// Jacobian of (g, h_r) there (Whitney's ordinary cusp). See docs/box-solver.md.
#pragma once
#include <gmpxx.h>

#include <string>
#include <vector>

#include "kinematics/geometry.hpp"

namespace cuspidal {

struct BoxCuspOptions {
  long max_boxes = 400000;         // boxes examined (each one is one interval evaluation)
  long precision_bits = 80;        // Arb working precision
  double time_budget_ms = 30000;   // wall clock; exceeded -> complete = false
  int initial_grid = 16;           // the torus starts as grid x grid boxes
  double min_width = 1e-9;         // a box narrower than this that is still undecided -> incomplete
  double krawczyk_width = 0.4;     // Krawczyk is tried on boxes at most this wide
  bool keep_going = false;         // false: stop at the first box that cannot be decided (the
                                   // answer is incomplete anyway); true: examine every box
};

// A certified box containing exactly one cusp (for every L1 of the interval). The box is the
// tight Krawczyk enclosure, shifted by a multiple of 2 pi so that its midpoint lies in [-pi, pi];
// it may therefore poke out of [-pi, pi] by its own width.
struct BoxCusp {
  double theta1_lo, theta1_hi, alpha_lo, alpha_hi;
  int kernel_row = 1;  // which row of dF gave the kernel vector (1: k = (b, -a), 2: k = (d, -c))
  double theta1_mid() const { return 0.5 * (theta1_lo + theta1_hi); }
  double alpha_mid() const { return 0.5 * (alpha_lo + alpha_hi); }
  bool contains(double theta1, double alpha) const {
    return theta1_lo <= theta1 && theta1 <= theta1_hi && alpha_lo <= alpha && alpha <= alpha_hi;
  }
};

struct BoxCuspResult {
  bool complete = false;       // true: cusps.size() is the exact count (for every L1 in the interval)
  std::string why;             // when incomplete: the first reason
  std::vector<BoxCusp> cusps;  // sorted by theta1
  long boxes = 0;              // boxes examined
  long excluded = 0;           // boxes discarded by an exclusion test
  long krawczyk_proofs = 0;    // successful Krawczyk tests (before merging duplicates)
  long unresolved = 0;         // boxes left undecided (complete = false when > 0)
  int max_depth = 0;           // deepest bisection level reached
  bool interval_too_wide = false;  // some box failed only because a zero moves too far across
                                   // the L1 interval: splitting the interval may help
  double elapsed_ms = 0;
  bool stopped_by_time = false;  // the wall-clock budget, not the mathematics, ended the search
};

// Geometry numbers are exact and only rounded into balls. L1 may be an interval [L1_lo, L1_hi]
// (L1_lo = L1_hi for one slice): then `complete` means that for EVERY L1 in the interval the
// slice has exactly cusps.size() cusps, each alone in its box.
BoxCuspResult box_cusps(const Geometry& g, const mpq_class& L1_lo, const mpq_class& L1_hi,
                        const BoxCuspOptions& opt = BoxCuspOptions{});

inline BoxCuspResult box_cusps(const Geometry& g, const mpq_class& L1,
                               const BoxCuspOptions& opt = BoxCuspOptions{}) {
  return box_cusps(g, L1, L1, opt);
}

}  // namespace cuspidal
