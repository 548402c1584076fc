// The constraint equations (Eq. 1) and everything the paper derives from them, written in the
// leg coordinates X_i = L_i c_i, Y_i = L_i s_i and derived by the engine's own differentiation:
// the distance Jacobian dGamma/dtheta (Eq. 5), its adjugate (Eq. 9), the Hessians (Eq. 12).
// The paper's printed k_i (Eq. 10) and Eq. 6 are written out separately so that the derived
// objects can be checked against them.
#pragma once
#include <array>

#include "algebra/leg_polynomial.hpp"
#include "kinematics/scaled_slice.hpp"

namespace cuspidal {

using LegMatrix = std::array<std::array<LegPolynomial, 3>, 3>;

// An adjugate entry as sign * k[a] * k[b] (sign 0: no such factorisation).
struct KProduct {
  int a = 0, b = 0, sign = 0;
};

struct ConstraintSystem {
  std::array<LegPolynomial, 3> gamma;       // Eq. 1
  LegMatrix jacobian;                       // dGamma_i / dtheta_j (Eq. 5)
  LegMatrix adjugate;                       // adj(J): J adj(J) = det(J) I (Eq. 9, derived)
  std::array<LegMatrix, 3> hessian;         // d^2 Gamma_i / dtheta_j dtheta_k (Eq. 12)
  LegPolynomial determinant;                // det(J)
  LegPolynomial eq6_times_L1L2L3;           // L1 L2 L3 x Eq. 6 (concurrent leg lines)
  std::array<LegPolynomial, 6> k;           // Eq. 10 as printed, k[0] = k1 ... k[5] = k6
  // adj(J) entry by entry as the paper's Eq. 9 (sign corrected) in the k_i, where the exact
  // polynomial identity holds (checked when derived): evaluators form one product of two
  // degree-2 values instead of evaluating a degree-4 polynomial.
  std::array<std::array<KProduct, 3>, 3> adjugate_in_k;
};

// Uses the scaled integer geometry (a2, a3x, a3y, d1, d2, d3) of the slice.
ConstraintSystem derive_constraints(const ScaledSlice& g);

// The adjugate as the paper prints it (Eq. 9) from the k_i, with its sign as printed
// (entry (2, 3) = +k3 k6) or corrected (-k3 k6).
LegMatrix paper_adjugate(const std::array<LegPolynomial, 6>& k, bool corrected);

}  // namespace cuspidal
