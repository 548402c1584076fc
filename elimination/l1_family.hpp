// The cusp problem with L1 as a parameter (docs/sweep.md, "Critical values of L1"):
//  - the route's equations as polynomials in (t1, t, L1), interpolated exactly from slices at
//    integer L1 (the scale factor of an integer slice does not depend on L1, and the equations
//    keep their content, so every coefficient is a polynomial in L1), with more slices than the
//    degree bound in L1 read off their construction (so the interpolants are proved);
//  - the cusp polynomial Q(t1, L1): the part of Res_t(curve, condition) that is prime to every
//    locus of the route, computed modulo primes at many L1 (resultant, then the locus part
//    divided out by gcds), interpolated in L1, stripped of its content in L1, normalised, and
//    lifted by Chinese remaindering and rational reconstruction (elimination/modular) until a
//    reconstruction unchanged by one more prime passes the exact checks against the slice
//    resultant at fixed rational L1; then proved (elimination/cusp_polynomial_proof);
//  - the critical polynomials in L1 whose real roots are the only L1 where the number of valid
//    cusps can change (the discriminant of Q in t1, its leading coefficient, its resultants with
//    the loci, the content), each exact over Z[w].
#pragma once
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "algebra/zw_poly.hpp"
#include "elimination/route.hpp"
#include "kinematics/geometry.hpp"
#include "kinematics/scaled_slice.hpp"

namespace cuspidal {

// sum_k L1^k by_power[k](t1, t).
struct L1Polynomial {
  std::vector<ZwPoly2> by_power;
  int degree() const { return int(by_power.size()) - 1; }
  // The polynomial in (t1, t) at the integer L1 = c: sum_k c^k by_power[k].
  ZwPoly2 at(long c) const;
  // Its degree in t, over every power of L1.
  int t_degree() const;
};

// f(t1, t, L1) modulo p in the embedding w -> root: [power of L1][power of t] -> a polynomial in
// t1, every power of t up to t_degree present; and that image at L1 = c (one polynomial in t1 per
// power of t). Shared by the family's Q and the joint limits' crossings.
std::vector<std::vector<NmodPoly>> image_family(const L1Polynomial& f, ulong p, ulong root, int t_degree);
std::vector<NmodPoly> at_L1(const std::vector<std::vector<NmodPoly>>& f, ulong c, ulong p);

// A locus of the route (elimination/cusp_routes.hpp) with L1 symbolic: Res_t of the pair, as a
// polynomial in (L1, t1) (first variable L1, second t1).
struct L1Locus {
  std::string name, reason;
  ZwPoly2 poly;
  bool has_real_points = true;  // false for 1 + t1^2
};

// A special line alpha = alpha0 of the singular curve (elimination/special_lines.hpp) with L1
// symbolic: dL2^2/dtheta1 and dL3^2/dtheta1 on it, in (L1, t1). Their common real roots are the
// line's own cusps.
struct L1Line {
  std::string equation;
  ZwPoly2 a, c;
};

struct L1FamilyEquations {
  Route route = Route::Paper;
  QuadraticField field = QuadraticField::rationals();
  L1Polynomial curve, condition;  // in (t1, t, L1); the curve without its special lines
  std::vector<L1Locus> loci;
  std::vector<L1Line> lines;
  // The interpolants are the slices' equations for every L1 (docs/sweep.md, "What is proved"):
  // the degree in L1 of each is at most a bound read off its construction (degree_bound, the
  // largest), the slices used (slices) exceed it, and every slice is the same construction (one
  // scale factor, one special-line factor, the loci's pairs of one degree in t).
  bool proved = false;
  std::string unproved_reason;
  int degree_bound = 0, slices = 0;
};

// Where the mathematics of the family is not decided for a design (special lines this route does
// not handle, Q(t1, L1) not reconstructed, a polynomial of the family vanishing identically): not
// a bug. The message says what is not decided; the callers report it as `certified: false` with
// it. Internal errors are std::logic_error.
struct FamilyUndecided : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A family of slices polynomial in one variable u (docs/families.md, "Columns"): u = L1 (the
// classification over L1), or a design parameter at a fixed L1 (elimination/parameter_family.hpp).
// Everything built from it (the equations in (t1, t, u), Q(t1, u), its proof, the critical
// polynomials) is the same code whatever u is; "L1" in the names below is the historical u.
struct SliceFamily {
  std::string variable = "L1";
  // The slice at an integer u = c, scaled to integers with one scale factor for every c, every
  // length an integer polynomial of degree <= 1 in c: the equations' coefficients (their content
  // kept) are then integer polynomials in c.
  std::function<ScaledSlice(long c)> integer_slice;
  // The member's own slice at a rational u (any scale: the exact checks of Q look at roots only).
  std::function<ScaledSlice(const mpq_class& u)> rational_slice;
  // Where the degree bounds in u come from: AlongL1, Taylor's formula in the direction of L1 (L1
  // enters the leg coordinates only); Homogeneous, the degree of each equation in all the lengths
  // together (every equation is a homogeneous polynomial in the lengths, each length of degree <= 1
  // in u), which bounds its degree in any u that moves lengths linearly.
  enum class Bounds { AlongL1, Homogeneous };
  Bounds bounds = Bounds::AlongL1;
  // Special slices (special lines, a degree drop in t) are not the same construction: the L1
  // family says so (unproved); a parameter family skips such integer nodes (a special member sits
  // at single values of a parameter) and interpolates at the others.
  bool skip_special_nodes = false;
};

// L1 as the variable (the classification over L1): ScaledSlice::make(g, c).
SliceFamily l1_slice_family(const Geometry& g);

// Throws FamilyUndecided for a geometry the family route does not handle.
L1FamilyEquations l1_family_equations(const Geometry& g, Route route);
L1FamilyEquations family_equations(const SliceFamily& family, Route route);

struct CuspFamilyStats {
  int primes = 0;          // primes used by the reconstruction
  int points_per_prime = 0;
  long resultant_degree = 0;      // deg_t1 of Res_t (generic)
  long resultant_L1_degree = 0;   // deg_L1 of the interpolated quotient before its content is removed
  int checks = 0;                 // exact checks against slices at rational L1
  bool squarefree_reduced = false;  // Q had a repeated factor, replaced by its square-free part
  double equations_ms = 0, modular_ms = 0, check_ms = 0;
};

// What Q(t1, L1) rests on (elimination/cusp_polynomial_proof.hpp): the family's equations are the
// slices' own (a degree bound in L1 from their construction, and more slices than it allows), and
// the identity tying Q to their resultant holds identically.
struct CuspPolynomialProof {
  bool proved = false;
  std::string reason;        // when not proved: the step that failed
  long L1_degree_bound = 0;  // Sylvester's bound on deg_L1 Res_t: the slices needed are one more
  int slices = 0;            // integer slices L1 = 0, 1, -1, 2, ... where R = Q Lambda was checked
  int skipped = 0;           // slices left out: the curve or the condition drops degree in t
  int locus_factors = 0;     // irreducible factors (over Q, of norms) of the loci found in Lambda
  int equations_degree_bound = 0, equations_slices = 0;  // L1FamilyEquations::degree_bound, slices
  ZwPoly content;            // lc_t1(Lambda), in L1 over Z[w]: proved when `proved`
  double ms = 0;
};

struct CuspFamily {
  L1FamilyEquations equations;
  ZwPoly2 Q;        // first variable L1, second t1; primitive over Z
  ZwPoly2 Q_proved; // Q as the proof takes it: before the square-free reduction (Q = its square-free part)
  ZwPoly content;   // in L1 over Z[w]: the content in L1 of the quotient (degenerate slices)
  CuspFamilyStats stats;
  CuspPolynomialProof proof;
};

// Q(t1, L1) for the route: the equations, the modular reconstruction, the exact checks, the proof
// (CuspFamily::proof; an unproved Q claims nothing). threads > 1 computes primes in parallel (the
// result does not depend on it). Throws FamilyUndecided when no reconstruction passes the exact
// checks (or the equations are undecided).
// progress(phase, done, total), when given, is called as the work goes on (total 0: not known).
using StepProgress = std::function<void(const std::string& phase, int done, int total)>;
CuspFamily cusp_family(const Geometry& g, Route route, int threads = 1, const StepProgress& progress = {});
CuspFamily cusp_family(const SliceFamily& slices, Route route, int threads = 1, const StepProgress& progress = {});

// A polynomial in L1 whose real roots are candidate events, with its meaning.
struct CriticalPolynomial {
  std::string kind;    // "discriminant", "seam-theta1-pi", "locus:<name>", "content", "limit:L2=<b>", ...
  std::string meaning;
  ZwPoly poly;         // in L1 over Z[w]
  double ms = 0;
  // When set: a factor of N(poly) over Z that holds every root of this kind's events (the rest of
  // N(poly) is proved to hold none: elimination/limit_crossings, crossing_factor); its roots are
  // the ones isolated. poly still tells this platform's roots from the mirror platform's.
  bool has_part = false;
  ZPoly part;
};

// A polynomial in (L1, t1) whose common roots with Q are events of their own kind, beside the
// loci's (a cusp's leg reaching a joint limit, elimination/limit_crossings.hpp): its critical
// polynomial is Res_t1(Q, poly), formed exactly as a locus's.
struct L1Crossing {
  std::string kind, meaning;
  ZwPoly2 poly;  // first variable L1, second t1
};

// Throws FamilyUndecided for a degenerate design (a polynomial of the family vanishing
// identically, a special line contracted to a point or carrying cusps over a range of L1).
// The crossings' critical polynomials come after the loci's and the lines', before the content.
std::vector<CriticalPolynomial> critical_polynomials(const CuspFamily& family, int threads = 1,
                                                     const StepProgress& progress = {},
                                                     const std::vector<L1Crossing>& crossings = {});

// A collinear base with a flat platform: its aligned configurations (theta1, alpha in {0, pi})
// are rank-0 cusp points for every L1 except where one of their legs has length 0, i.e. at
// L1 = |+-a2 +- d1| and |+-a3x +- p|: one linear polynomial each (so that the critical values stay
// exact rationals). Empty for any other design.
std::vector<CriticalPolynomial> aligned_leg_zero_polynomials(const Geometry& g);

// Q(t1, c) at a rational L1 = c is homogeneous_fiber(Q, num(c), den(c)) (elimination/exact_fiber.hpp).

}  // namespace cuspidal
