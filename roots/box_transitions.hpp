// A certified proof that the number of cusps of a 3-RPR slice L1 = const does not change on an
// interval [L1_lo, L1_hi]: interval branch-and-bound in (theta1, alpha, L1) on the torus times the
// interval, showing that the system {g = 0, h = 0, J = 0} has no solution, with
//   g = det dF, h_r = grad g . k_r (k_1 = (b, -a), k_2 = (d, -c)), J_r = det d(g, h_r)/d(theta1, alpha)
// (J_r only on boxes where row r of dF is certainly nonzero), and that no zero of (g, h_1, h_2)
// comes near L2 = 0 or L3 = 0. Then the cusp curve C = {g = h = 0} is a finite covering of the
// L1 interval and every slice has the same number of cusps. See docs/box-solver.md.
#pragma once
#include <gmpxx.h>

#include <string>

#include "kinematics/geometry.hpp"

namespace cuspidal {

struct TransitionOptions {
  long max_boxes = 4000000;       // boxes examined (deterministic budget)
  long precision_bits = 80;       // Arb working precision
  double time_budget_ms = 30000;  // wall clock; exceeded -> proved = false
  int initial_grid = 16;          // the torus starts as grid x grid boxes (times the whole interval)
  double min_width = 1e-7;        // an undecided box whose widest (weighted) side is below this -> fail
  double l1_weight = 0.1;         // an L1 width w counts as the angle width w * l1_weight when
                                  // choosing which side to bisect
};

struct TransitionProof {
  bool proved = false;     // true: no cusp event in [L1_lo, L1_hi] (the count is constant)
  std::string why;         // when not proved: the reason (budget, minimum width, L2/L3 = 0, ...)
  long boxes = 0;          // boxes examined
  long excluded_gh = 0;    // discarded because g, h_1 or h_2 excludes 0
  long excluded_J = 0;     // discarded because J_r excludes 0 (row r of dF nonzero)
  long near_leg_zero = 0;  // boxes met where L2 or L3 may vanish (only g, h may discard them)
  long l1_pieces = 0;      // distinct L1 sub-intervals used
  int max_depth = 0;       // deepest bisection level
  double min_l1_width = 0; // narrowest L1 sub-interval used
  double elapsed_ms = 0;
  bool stopped_by_time = false;  // the wall-clock budget, not the mathematics, ended the proof
  // When the proof stopped at an undecided box at the minimum width (a likely cusp event):
  // that box (outward-rounded doubles). has_event = false otherwise (budget, ...).
  bool has_event = false;
  double event_theta1_lo = 0, event_theta1_hi = 0, event_alpha_lo = 0, event_alpha_hi = 0;
  double event_L1_lo = 0, event_L1_hi = 0;
};

TransitionProof prove_no_cusp_events(const Geometry& g, const mpq_class& L1_lo, const mpq_class& L1_hi,
                                     const TransitionOptions& opt = TransitionOptions{});

}  // namespace cuspidal
