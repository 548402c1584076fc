#include "kinematics/constraints.hpp"

namespace cuspidal {
namespace {

using P = LegPolynomial;

P cofactor(const LegMatrix& m, int row, int col) {
  int r[2], c[2];
  for (int i = 0, a = 0, b = 0; i < 3; ++i) {
    if (i != row) r[a++] = i;
    if (i != col) c[b++] = i;
  }
  P minor = m[r[0]][c[0]] * m[r[1]][c[1]] - m[r[0]][c[1]] * m[r[1]][c[0]];
  return (row + col) % 2 ? -minor : minor;
}

}  // namespace

ConstraintSystem derive_constraints(const ScaledSlice& g) {
  ConstraintSystem s;
  const P X1 = P::X(1), Y1 = P::Y(1), X2 = P::X(2), Y2 = P::Y(2), X3 = P::X(3), Y3 = P::Y(3);
  const P a2 = P::constant(g.a2), a3x = P::constant(g.a3x), a3y = P::constant(g.a3y);
  // b1 = (X1, Y1), b2 = (a2 + X2, Y2), b3 = (a3x + X3, a3y + Y3).
  const P b21x = a2 + X2 - X1, b21y = Y2 - Y1;
  const P b32x = a3x + X3 - a2 - X2, b32y = a3y + Y3 - Y2;
  const P b13x = X1 - a3x - X3, b13y = Y1 - a3y - Y3;
  s.gamma[0] = b21x * b21x + b21y * b21y - P::constant(g.d1 * g.d1);
  s.gamma[1] = b32x * b32x + b32y * b32y - P::constant(g.d2 * g.d2);
  s.gamma[2] = b13x * b13x + b13y * b13y - P::constant(g.d3 * g.d3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) s.jacobian[i][j] = s.gamma[i].d_theta(j + 1);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) s.adjugate[i][j] = cofactor(s.jacobian, j, i);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) s.hessian[i][j][k] = s.jacobian[i][j].d_theta(k + 1);
  s.determinant = s.jacobian[0][0] * s.adjugate[0][0] + s.jacobian[0][1] * s.adjugate[1][0] +
                  s.jacobian[0][2] * s.adjugate[2][0];
  // Eq. 6: a2 s2 s31 + (a3x s3 - a3y c3) s12, times L1 L2 L3, with L_i L_j s_ij = Y_i X_j - X_i Y_j.
  s.eq6_times_L1L2L3 = a2 * Y2 * (Y3 * X1 - X3 * Y1) + (a3x * Y3 - a3y * X3) * (Y1 * X2 - X1 * Y2);
  // Eq. 10 as printed, multiplied out (L1 L2 s12 = Y1 X2 - X1 Y2 and so on).
  const P two = P::constant(2);
  const P L2L3s23 = Y2 * X3 - X2 * Y3, L1L3s13 = Y1 * X3 - X1 * Y3, L1L2s12 = Y1 * X2 - X1 * Y2;
  s.k[0] = two * ((a3x - a2) * Y2 + L2L3s23 - a3y * X2);
  s.k[1] = -two * (L1L3s13 + a3x * Y3 - a3y * X3);
  s.k[2] = -two * ((a3x - a2) * Y3 + L2L3s23 - a3y * X3);
  s.k[3] = two * (L1L3s13 + a3x * Y1 - a3y * X1);
  s.k[4] = -two * (L1L2s12 + a2 * Y2);
  s.k[5] = two * (L1L2s12 + a2 * Y1);
  // Eq. 9 with the sign of entry (2, 3) corrected; each entry is kept only if it is the derived one.
  const KProduct eq9[3][3] = {{{0, 1, 1}, {1, 4, -1}, {2, 4, 1}},
                              {{2, 3, 1}, {1, 5, 1}, {2, 5, -1}},
                              {{0, 3, -1}, {3, 4, 1}, {0, 5, 1}}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const KProduct& f = eq9[i][j];
      const P product = s.k[f.a] * s.k[f.b];
      if (s.adjugate[i][j] == (f.sign > 0 ? product : -product)) s.adjugate_in_k[i][j] = f;
    }
  return s;
}

LegMatrix paper_adjugate(const std::array<LegPolynomial, 6>& k, bool corrected) {
  const P &k1 = k[0], &k2 = k[1], &k3 = k[2], &k4 = k[3], &k5 = k[4], &k6 = k[5];
  LegMatrix m;
  m[0] = {k1 * k2, -(k2 * k5), k3 * k5};
  m[1] = {k3 * k4, k2 * k6, corrected ? -(k3 * k6) : k3 * k6};
  m[2] = {-(k1 * k4), k4 * k5, k1 * k6};
  return m;
}

}  // namespace cuspidal
