// The equations of one slice L1 = const in half-angle form over Z[w]:
// leg coordinates as functions of (theta1, alpha) (Eq. 7), then
//   eq6  = L1 L2 L3 x Eq. 6 (the singular curve),
//   eq11 = Eq. 11 with u = first row and v = first column of the derived adjugate,
//   k[i] = the paper's k_i, and the pose-map forms of Whitney's route.
// Every polynomial is reduced (the (1 + t^2), (1 + t1^2) artefacts divided out) and primitive.
#pragma once
#include <array>
#include <functional>
#include <vector>

#include "algebra/half_angle.hpp"
#include "kinematics/constraints.hpp"

namespace cuspidal {

struct SliceForms {
  HalfAngleAlgebra algebra;
  std::array<HalfAngleForm, 6> legs;  // X1, Y1, X2, Y2, X3, Y3
  explicit SliceForms(const ScaledSlice& s);
  HalfAngleForm evaluate(const LegPolynomial& p) const;
};

// Primitive: each polynomial divided by its integer content (the slice engine). Keep: the
// content kept, so that every coefficient is a polynomial in L1 (the family over L1 of
// elimination/l1_family.hpp interpolates the slices of one geometry).
enum class Content { Primitive, Keep };

struct PaperEquations {
  ZwPoly2 eq6, eq11;
  std::array<ZwPoly2, 6> k;
};

// Eq. 11 with a chosen row of the adjugate as u and column as v (the paper: row 0, column 0).
ZwPoly2 eq11_form(const SliceForms& forms, const ConstraintSystem& c, int row, int col,
                  Content content = Content::Primitive);

// Eq. 6 and the k_i first, then Eq. 11. The `alongside` tasks run beside Eq. 11's construction
// (on the other threads when threads >= 2, each task taken as a thread becomes free) with the
// equations so far: eq6 and k, not eq11.
using AlongsideTask = std::function<void(const PaperEquations&)>;
PaperEquations paper_equations(const ScaledSlice& s, const ConstraintSystem& c,
                               Content content = Content::Primitive, int threads = 1,
                               const std::vector<AlongsideTask>& alongside = {});

// Whitney's route on the pose map F(theta1, alpha) = (L2^2, L3^2):
//   g  = det dF (singular curve),
//   h2 = grad g . (dL2^2/dalpha, -dL2^2/dtheta1)  (kernel from the first row of dF),
//   h3 = grad g . (dL3^2/dalpha, -dL3^2/dtheta1)  (kernel from the second row).
// A cusp has g = h2 = h3 = 0 (with dF != 0 and grad g != 0).
struct WhitneyEquations {
  ZwPoly2 g, h2, h3;
  ZwPoly2 dL2_dtheta1, dL2_dalpha, dL3_dtheta1, dL3_dalpha;
};

WhitneyEquations whitney_equations(const ScaledSlice& s, Content content = Content::Primitive);

// Reduces, trims and (Content::Primitive) makes primitive.
ZwPoly2 finish(const HalfAngleAlgebra& algebra, HalfAngleForm f, Content content = Content::Primitive);

}  // namespace cuspidal
