#include "roots/fiber.hpp"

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
  std::vector<Acb> c(m + 1);
  for (int j = 0; j <= m; ++j) {
    Arb v = evaluate(P.coeff_in_t[j], t1, w, prec);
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

Acb evaluate_on_fiber(const SlicePolynomial& P, const Arb& t1, const Arb& w, const Fiber& fiber,
                      const Acb& root, slong prec) {
  std::vector<Acb> c = fiber_coefficients(P, t1, w, fiber.rotated, prec);
  AcbPoly poly;
  for (size_t k = 0; k < c.size(); ++k) acb_poly_set_coeff_acb(poly.get(), slong(k), c[k].get());
  Acb v;
  acb_poly_evaluate(v.get(), poly.get(), root.get(), prec);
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
