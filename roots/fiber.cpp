#include "roots/fiber.hpp"

#include <acb_mat.h>

#include <algorithm>

#include "roots/univariate_kernel.hpp"

namespace cuspidal {

SlicePolynomial SlicePolynomial::from(const ZwPoly2& f) {
  SlicePolynomial s;
  for (int j = 0; j <= f.deg2(); ++j) s.coeff_in_t.push_back(coefficient_in_t(f, j));
  return s;
}

std::vector<Acb> fiber_coefficients(const SlicePolynomial& P, const Arb& t1, const Arb& w, bool rotated,
                                    slong prec) {
  const int m = P.degree_in_t();
  // The powers of t1 once for every coefficient, each coefficient one dot product of them with
  // its integer coefficients (Arb's arb_dot_fmpz: one rounding per sum instead of one per
  // Horner step, the long integers never rounded on their own).
  slong top = 0;
  for (const auto& c : P.coeff_in_t) top = std::max(top, std::max(c.a.degree(), c.b.degree()));
  ArbVec power(top + 1);
  arb_one(power.get());
  for (slong k = 1; k <= top; ++k) arb_mul(power.get() + k, power.get() + k - 1, t1.get(), prec);
  auto dot = [&](const ZPoly& q, Arb* out) {
    const slong len = q.get()->length;
    if (len == 0) arb_zero(out->get());
    else arb_dot_fmpz(out->get(), nullptr, 0, power.get(), 1, q.get()->coeffs, 1, len, prec);
  };
  std::vector<Acb> c(m + 1);
  for (int j = 0; j <= m; ++j) {
    Arb v, b;
    dot(P.coeff_in_t[j].a, &v);
    if (!P.coeff_in_t[j].b.is_zero()) {
      dot(P.coeff_in_t[j].b, &b);
      arb_addmul(v.get(), b.get(), w.get(), prec);
    }
    // t = -1/t': t'^m P(-1/t') has coefficient (-1)^j c_j at t'^(m-j).
    const int k = rotated ? m - j : j;
    acb_set_arb(c[k].get(), v.get());
    if (rotated && (j % 2)) acb_neg(c[k].get(), c[k].get());
  }
  return c;
}

Fiber solve_fiber(const SlicePolynomial& G, const Arb& t1, const Arb& w, slong prec) {
  Fiber fiber;
  const int m = G.degree_in_t();
  for (int attempt = 0; attempt < 2; ++attempt) {
    const bool rotated = attempt == 1;
    std::vector<Acb> c = fiber_coefficients(G, t1, w, rotated, prec);
    if (acb_contains_zero(c[m].get())) continue;
    AcbPoly poly;
    for (int k = 0; k <= m; ++k) acb_poly_set_coeff_acb(poly.get(), k, c[k].get());
    const Isolation iso = isolate_once(poly, prec);
    if (!iso.ok()) {
      fiber.why = "the roots in t of the fiber: " + iso.why;
      return fiber;
    }
    fiber.rotated = rotated;
    fiber.roots.resize(m);
    for (int i = 0; i < m; ++i) {
      fiber.roots[i].t = iso.roots[i];
      fiber.roots[i].real = iso.real[i];
    }
    fiber.ok = true;
    return fiber;
  }
  fiber.why = "both alpha = 0 and alpha = pi may lie on the fiber (leading and constant coefficients undecided)";
  return fiber;
}

namespace {

// Coefficient of t^k in the first subresultant of f (degree m) and g (degree n): the determinant
// of the Sylvester rows t^i f (i < n - 1) and t^i g (i < m - 1), on the columns of t^(m+n-2) ..
// t^2 and t^k.
Acb first_subresultant_coefficient(const std::vector<Acb>& f, const std::vector<Acb>& g, int k, slong prec) {
  const int m = int(f.size()) - 1, n = int(g.size()) - 1, N = m + n - 2;
  acb_mat_t M;
  acb_mat_init(M, N, N);
  auto column_of = [&](int power) { return power == k ? N - 1 : (power >= 2 ? N - 1 - (power - 1) : -1); };
  int row = 0;
  auto put = [&](const std::vector<Acb>& p, int shift) {
    for (size_t e = 0; e < p.size(); ++e) {
      const int col = column_of(int(e) + shift);
      if (col >= 0) acb_set(acb_mat_entry(M, row, col), p[e].get());
    }
    ++row;
  };
  for (int i = 0; i < n - 1; ++i) put(f, i);
  for (int i = 0; i < m - 1; ++i) put(g, i);
  Acb d;
  acb_mat_det(d.get(), M, prec);
  acb_mat_clear(M);
  return d;
}

}  // namespace

bool unique_common_root(const SlicePolynomial& G, const SlicePolynomial& H, const Arb& t1, const Arb& w, slong prec,
                        Arb* root, bool* rotated) {
  if (G.degree_in_t() < 2 || H.degree_in_t() < 1) return false;
  for (int attempt = 0; attempt < 2; ++attempt) {
    const bool turn = attempt == 1;
    const std::vector<Acb> f = fiber_coefficients(G, t1, w, turn, prec), g = fiber_coefficients(H, t1, w, turn, prec);
    // One leading coefficient nonzero: no common root at infinity of this chart, and the
    // subresultants specialise to t1.
    if (acb_contains_zero(f.back().get()) && acb_contains_zero(g.back().get())) continue;
    const Acb s1 = first_subresultant_coefficient(f, g, 1, prec);
    if (acb_contains_zero(s1.get())) continue;
    const Acb s0 = first_subresultant_coefficient(f, g, 0, prec);
    Acb t;
    acb_div(t.get(), s0.get(), s1.get(), prec);
    acb_neg(t.get(), t.get());
    arb_set(root->get(), acb_realref(t.get()));  // real: the entries are real balls
    *rotated = turn;
    return true;
  }
  return false;
}

FiberRestriction::FiberRestriction(const SlicePolynomial& P, const Arb& t1, const Arb& w, bool rotated, slong prec)
    : prec_(prec) {
  std::vector<Acb> c = fiber_coefficients(P, t1, w, rotated, prec);
  for (size_t k = 0; k < c.size(); ++k) acb_poly_set_coeff_acb(poly_.get(), slong(k), c[k].get());
}

Acb FiberRestriction::at(const Acb& root) const {
  Acb v;
  acb_poly_evaluate(v.get(), poly_.get(), root.get(), prec_);
  return v;
}

Arb alpha_of(const Fiber& fiber, const Acb& root, slong prec) { return alpha_of(root, fiber.rotated, prec); }

Arb alpha_of(const Acb& root, bool rotated, slong prec) {
  Arb a;
  arb_atan(a.get(), acb_realref(root.get()), prec);
  arb_mul_2exp_si(a.get(), a.get(), 1);
  if (rotated) {
    // alpha = 2 atan(t') + pi, brought back into (-pi, pi].
    Arb pi;
    arb_const_pi(pi.get(), prec);
    if (arb_is_positive(a.get())) arb_sub(a.get(), a.get(), pi.get(), prec);
    else arb_add(a.get(), a.get(), pi.get(), prec);
  }
  return a;
}

}  // namespace cuspidal
