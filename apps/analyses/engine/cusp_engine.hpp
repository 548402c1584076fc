// The certified cusp points of one joint-space slice L1 = const, end to end:
// equations -> resultant in t -> split R = prod P_i^a_i Q with checked reasons ->
// certified real roots of Q (this platform's, not the mirror's) -> back-substitution.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "algebra/quadratic_field.hpp"
#include "algebra/zw_poly.hpp"
#include "elimination/leg_at_cusp.hpp"
#include "elimination/route.hpp"
#include "kinematics/geometry.hpp"
#include "roots/arb_util.hpp"

namespace cuspidal {

struct CuspOptions {
  int digits = 15;
  RouteChoice route = RouteChoice::Auto;
  // Threads inside one slice (the resultant's primes). Batch and sweep keep 1 and run slices
  // in parallel instead.
  int threads = 1;
  // Called on the calling thread as each step of the pipeline starts (step of kSteps), for a
  // progress report.
  static constexpr int kSteps = 6;
  std::function<void(const std::string& name, int step)> progress;
  // Keep the slice's exact polynomials in CuspReport::polynomials (`cusps --export`).
  bool keep_polynomials = false;
};

// The exact objects of a slice, for export (CuspOptions::keep_polynomials): in the slice's
// integer scaling (lengths times `lambda`), over Z[w], w^2 = the field's D.
struct SlicePolynomials {
  bool kept = false;
  mpz_class lambda;
  ZwPoly2 curve, condition;  // the route's curve (Eq. 6 without its special lines, or det dF) and condition, in (t1, t)
  ZwPoly R, Q;               // Res_t(curve, condition) and its cusp part (empty when Q was not formed)
  struct Removed {
    ZPoly f;                 // irreducible over Q (a factor of the norm of R)
    long multiplicity = 0;
    std::string reason;
  };
  std::vector<Removed> removed;
};

struct RemovedFactorReport {
  long degree = 0;        // over K
  long multiplicity = 0;  // in R
  int real_roots = 0;     // this platform's real roots
  std::string reason;
  std::string check;      // how the engine verified the reason
  std::string locus;      // locus key(s)
  std::vector<std::string> reexamined;  // what the fibers over its real roots showed
};

// The writers print the values with CuspReport::digits (format_value in roots/arb_util.hpp).
struct CuspPointReport {
  Arb theta1, alpha, L2, L3;  // certified enclosures, accurate to the requested digits
  bool t1_infinite = false;   // theta1 = pi: t1 = tan(theta1/2) is infinite, no interval
  mpq_class t1_lo, t1_hi;     // else the exact isolating interval of t1
  long multiplicity = 1;      // of the root's factor in R (1: transversal, ordinary cusp)
  bool rank_zero = false;     // dF = 0 (all joints aligned): at least four solutions meet
  // What the engine knows exactly about the point (its t1's polynomial and interval, the
  // polynomials vanishing there): for exact tests at it, such as a leg length equal to a joint
  // limit's bound (elimination/leg_at_cusp.hpp). Null where there is none.
  std::shared_ptr<const elimination::CuspDescription> exact;
};

// A component of the singular curve that is a whole line alpha = alpha0 (a base similar or
// congruent to the platform), and what was proved about the cusps on it.
struct SpecialComponentReport {
  std::string kind;      // "singular orientation"
  std::string equation;  // "alpha = 0", "alpha = pi", "tan(alpha/2) = p/q"
  int cusps_on_it = 0;
  bool decided = false;
  std::string reason;
  std::string self_motion_L;  // a self-motion: the line's joint point, L2 = L3 = this (exact); else empty
};

struct CuspReport {
  std::vector<std::string> geometry_text;  // the six inputs as given
  std::string L1_text;
  std::string D;            // q^2 as "p/q"
  QuadraticField field = QuadraticField::rationals();  // K of the scaled slice (its D in scaled units)
  bool flat_platform = false;
  Route route = Route::Paper;
  std::string route_reason;
  long resultant_degree = -1;
  long resultant_degree_bound = -1;
  long q_degree = 0;
  int resultant_primes = 0;
  std::vector<RemovedFactorReport> removed;
  std::vector<SpecialComponentReport> special_components;
  int digits = 15;  // significant digits the cusps' values were certified to
  std::vector<CuspPointReport> cusps;  // sorted by theta1
  bool certified = true;
  std::vector<std::string> uncertified_reasons;
  std::vector<std::string> notes;  // --explain log
  struct Timings { double build = 0, resultant = 0, factor = 0, isolate = 0, backsubstitute = 0, total = 0; } timings_ms;
  int count() const { return int(cusps.size()); }
  // Distinct (L2, L3) among the cusps, to the digits computed (not a certified figure): poses of
  // a design with a symmetry (base congruent or mirror-congruent to the platform, a collinear
  // base with a flat platform) can share one joint point; count() is of poses.
  int joint_points = 0;
  SlicePolynomials polynomials;  // only with CuspOptions::keep_polynomials
};

CuspReport compute_cusps(const Geometry& g, const mpq_class& L1, const std::string& L1_text,
                         const CuspOptions& options);

}  // namespace cuspidal
