#include "roots/configuration.hpp"

#include <flint/fmpz.h>

#include <algorithm>
#include <array>
#include <vector>

namespace cuspidal {

Configuration configuration_at(const ScaledSlice& s, const Arb& theta1, const Arb& alpha, const Arb& w,
                               slong prec) {
  Arb c1, s1, ca, sa;
  arb_sin_cos(s1.get(), c1.get(), theta1.get(), prec);
  arb_sin_cos(sa.get(), ca.get(), alpha.get(), prec);
  Arb q = ball(s.s, prec);
  if (!s.field.is_rational()) arb_mul(q.get(), q.get(), w.get(), prec);
  const Arb L1 = ball(s.L1, prec), d1 = ball(s.d1, prec), p = ball(s.p, prec);
  Configuration c;
  auto& X = c.legs;
  arb_mul(X[0].get(), L1.get(), c1.get(), prec);
  arb_mul(X[1].get(), L1.get(), s1.get(), prec);
  Arb tmp;
  // X2 = X1 + d1 ca - a2, Y2 = Y1 + d1 sa.
  arb_mul(tmp.get(), d1.get(), ca.get(), prec);
  arb_add(X[2].get(), X[0].get(), tmp.get(), prec);
  arb_sub(X[2].get(), X[2].get(), ball(s.a2, prec).get(), prec);
  arb_mul(tmp.get(), d1.get(), sa.get(), prec);
  arb_add(X[3].get(), X[1].get(), tmp.get(), prec);
  // X3 = X1 + p ca - q sa - a3x, Y3 = Y1 + p sa + q ca - a3y.
  arb_mul(tmp.get(), p.get(), ca.get(), prec);
  arb_add(X[4].get(), X[0].get(), tmp.get(), prec);
  arb_mul(tmp.get(), q.get(), sa.get(), prec);
  arb_sub(X[4].get(), X[4].get(), tmp.get(), prec);
  arb_sub(X[4].get(), X[4].get(), ball(s.a3x, prec).get(), prec);
  arb_mul(tmp.get(), p.get(), sa.get(), prec);
  arb_add(X[5].get(), X[1].get(), tmp.get(), prec);
  arb_mul(tmp.get(), q.get(), ca.get(), prec);
  arb_add(X[5].get(), X[5].get(), tmp.get(), prec);
  arb_sub(X[5].get(), X[5].get(), ball(s.a3y, prec).get(), prec);
  return c;
}

Arb evaluate(const LegPolynomial& poly, const Configuration& c, slong prec) {
  // The powers of each leg coordinate once, then every term in place: the generic evaluation
  // makes a temporary ball per operation, which cost more than the arithmetic here.
  std::array<int, LegPolynomial::kVars> top{};
  for (const auto& [e, coeff] : poly.terms())
    for (int v = 0; v < LegPolynomial::kVars; ++v) top[v] = std::max(top[v], int(e[v]));
  std::array<std::vector<Arb>, LegPolynomial::kVars> power;
  for (int v = 0; v < LegPolynomial::kVars; ++v) {
    power[v].resize(size_t(top[v]) + 1);
    arb_one(power[v][0].get());
    for (int k = 1; k <= top[v]; ++k) arb_mul(power[v][k].get(), power[v][k - 1].get(), c.legs[v].get(), prec);
  }
  Arb sum, term;
  fmpz_t coefficient;
  fmpz_init(coefficient);
  for (const auto& [e, coeff] : poly.terms()) {
    fmpz_set_mpz(coefficient, coeff.get_mpz_t());
    arb_set_round_fmpz(term.get(), coefficient, prec);
    for (int v = 0; v < LegPolynomial::kVars; ++v)
      if (e[v]) arb_mul(term.get(), term.get(), power[v][e[v]].get(), prec);
    arb_add(sum.get(), sum.get(), term.get(), prec);
  }
  fmpz_clear(coefficient);
  return sum;
}

Eq11AtConfiguration::Eq11AtConfiguration(const ConstraintSystem& sys, const Configuration& c, slong prec)
    : prec_(prec) {
  // The adjugate from the six k_i where Eq. 9 holds (one product each), as in the exact forms.
  std::array<Arb, 6> k_values;
  for (int i = 0; i < 6; ++i) k_values[i] = evaluate(sys.k[i], c, prec);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const KProduct& f = sys.adjugate_in_k[i][j];
      if (f.sign == 0) {
        adj_[i][j] = evaluate(sys.adjugate[i][j], c, prec);
      } else {
        arb_mul(adj_[i][j].get(), k_values[f.a].get(), k_values[f.b].get(), prec);
        if (f.sign < 0) arb_neg(adj_[i][j].get(), adj_[i][j].get());
      }
      for (int k = 0; k < 3; ++k) {
        hessian_zero_[k][i][j] = sys.hessian[k][i][j].is_zero();
        if (!hessian_zero_[k][i][j]) hessian_[k][i][j] = evaluate(sys.hessian[k][i][j], c, prec);
      }
    }
}

Arb Eq11AtConfiguration::value(int row, int col) const {
  Arb total, term;
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        if (hessian_zero_[k][i][j]) continue;
        // u_k v_i v_j H_k[i][j] with u = adj row `row`, v = adj column `col`.
        arb_mul(term.get(), adj_[row][k].get(), adj_[i][col].get(), prec_);
        arb_mul(term.get(), term.get(), adj_[j][col].get(), prec_);
        arb_addmul(total.get(), term.get(), hessian_[k][i][j].get(), prec_);
      }
  return total;
}

Arb leg_length(const ScaledSlice& s, const Configuration& c, int leg, slong prec) {
  const Arb& X = c.legs[2 * (leg - 1)];
  const Arb& Y = c.legs[2 * (leg - 1) + 1];
  Arb r, t;
  arb_mul(r.get(), X.get(), X.get(), prec);
  arb_mul(t.get(), Y.get(), Y.get(), prec);
  arb_add(r.get(), r.get(), t.get(), prec);
  arb_sqrt(r.get(), r.get(), prec);
  arb_div(r.get(), r.get(), ball(s.lambda, prec).get(), prec);
  return r;
}

}  // namespace cuspidal
