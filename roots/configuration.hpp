// Certified evaluation at one configuration (theta1, alpha) of a slice: the leg coordinates
// X_i, Y_i as balls, and any polynomial of the constraint system there (adjugate rows and
// columns, Eq. 11 with any choice of u and v, leg lengths).
#pragma once
#include <array>

#include "kinematics/constraints.hpp"
#include "roots/arb_util.hpp"

namespace cuspidal {

struct Configuration {
  std::array<Arb, 6> legs;  // X1, Y1, X2, Y2, X3, Y3 in the scaled units of the slice
};

Configuration configuration_at(const ScaledSlice& s, const Arb& theta1, const Arb& alpha, const Arb& w,
                               slong prec);

Arb evaluate(const LegPolynomial& p, const Configuration& c, slong prec);

// u = row `row` and v = column `col` of the adjugate: v^T (sum_k u_k H_k) v.
Arb eq11_value(const ConstraintSystem& sys, const Configuration& c, int row, int col, slong prec);

// L2 and L3 in the user's units (the scaled values divided by lambda).
Arb leg_length(const ScaledSlice& s, const Configuration& c, int leg, slong prec);

}  // namespace cuspidal
