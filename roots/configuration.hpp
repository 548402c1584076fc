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

// The adjugate and the Hessians evaluated once at a configuration, so that Eq. 11 with every
// choice of u = row `row` and v = column `col` of adj(J), v^T (sum_k u_k H_k) v, is cheap.
class Eq11AtConfiguration {
 public:
  Eq11AtConfiguration(const ConstraintSystem& sys, const Configuration& c, slong prec);
  Arb value(int row, int col) const;
  const Arb& adjugate(int i, int j) const { return adj_[i][j]; }

 private:
  slong prec_;
  std::array<std::array<Arb, 3>, 3> adj_;
  std::array<std::array<std::array<Arb, 3>, 3>, 3> hessian_;
  std::array<std::array<std::array<bool, 3>, 3>, 3> hessian_zero_;
};

// L2 and L3 in the user's units (the scaled values divided by lambda).
Arb leg_length(const ScaledSlice& s, const Configuration& c, int leg, slong prec);

}  // namespace cuspidal
