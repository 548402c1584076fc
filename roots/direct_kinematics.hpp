// Certified direct kinematics of a 3-RPR at a joint point (L1, L2, L3): the real assembly
// modes (poses) from an exact univariate in t1 = tan(theta1/2), with isolating intervals.
// (Interface fixed here; implementation in roots/direct_kinematics.cpp.)
#pragma once
#include <string>
#include <vector>

#include "kinematics/geometry.hpp"
#include "algebra/zw_poly.hpp"
#include "roots/arb_util.hpp"

namespace cuspidal {

struct DkPose {
  Arb theta1, alpha;             // radians, alpha in (-pi, pi]
  Arb B[3][2];                   // platform vertices B1, B2, B3 (x, y), user units
  std::string t1_lo, t1_hi;      // exact isolating interval of t1 ("infinity" for theta1 = pi)
  int multiplicity = 1;          // 2 on a fold (double solution), 3 at a cusp
};

struct DkResult {
  int count = 0;                 // distinct real assembly modes (-1: not a finite set, a self-motion)
  bool on_singular_curve = false;  // some pose is a multiple solution, or a self-motion
  bool certified = true;
  // A self-motion point, decided exactly: the DK polynomial vanishes identically while Delta
  // does not, so every theta1 but finitely many carries a real pose (a continuum of assembly
  // modes, every one of them singular). Then count = -1, poses is empty, on_singular_curve and
  // certified are true, and self_motion_reason says what was proved.
  bool self_motion = false;
  std::string self_motion_reason;
  std::vector<std::string> notes;  // degenerate cases named (degree drop, a leg of length 0, ...)
  std::vector<DkPose> poses;       // sorted by theta1
};

DkResult direct_kinematics(const Geometry& g, const mpq_class& L1, const mpq_class& L2, const mpq_class& L3,
                           int digits = 15);

// For a joint point known only as balls (a cusp's L2, L3): the number of direct-kinematics
// solutions, counted with multiplicity, within `radius` of the pose (theta1, alpha); -1 when
// it cannot be certified. A cusp has 3 there for small radius.
int dk_solutions_near(const Geometry& g, const mpq_class& L1, const Arb& L2, const Arb& L3, const Arb& theta1,
                      const Arb& radius, slong prec);

// --- Additions (the signatures above are fixed) ---------------------------------------------

// The same with the squared lengths of legs 2 and 3, which are all the equations use: lets a
// caller pose exact joint points whose L2, L3 are irrational (e.g. a constructed singular
// configuration with rational coordinates). L2_squared, L3_squared >= 0.
DkResult direct_kinematics_squared(const Geometry& g, const mpq_class& L1, const mpq_class& L2_squared,
                                   const mpq_class& L3_squared, int digits = 15);

// The exact DK polynomial f(t1) = a(t1) + w b(t1), w = sqrt(D) (b = 0 when the field is Q),
// in the integer units of the scaling `lambda` (lengths_scaled = lambda * lengths), with the
// (1 + t1^2) artefact removed. nominal_degree (6 for a generic design) minus degree() is the
// multiplicity of the root t1 = infinity (theta1 = pi). Identically zero for a self-motion.
struct DkPolynomial {
  ZwPoly f;
  mpz_class D = 1;          // w^2 (1: rational field, w unused)
  mpz_class lambda = 1;
  int nominal_degree = 6;
  int artefact_power = 1;   // how many (1 + t1^2) factors were removed
};
DkPolynomial dk_polynomial(const Geometry& g, const mpq_class& L1, const mpq_class& L2_squared,
                           const mpq_class& L3_squared);

}  // namespace cuspidal
