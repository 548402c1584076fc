#include "kinematics/slice_equations.hpp"

#include "algebra/parallel.hpp"

namespace cuspidal {
namespace {

using F = HalfAngleForm;

}  // namespace

SliceForms::SliceForms(const ScaledSlice& s) : algebra(s.field) {
  const HalfAngleAlgebra& A = algebra;
  const F c1 = F::cos_theta1(), s1 = F::sin_theta1(), ca = F::cos_alpha(), sa = F::sin_alpha();
  // q = s w, or the rational s itself when K = Q.
  const F q = s.field.is_rational() ? F::constant(s.s) : F::constant(0, s.s);
  const F X1 = A.scale(c1, s.L1), Y1 = A.scale(s1, s.L1);
  const F X2 = A.sub(A.add(X1, A.scale(ca, s.d1)), F::constant(s.a2));
  const F Y2 = A.add(Y1, A.scale(sa, s.d1));
  // B3 - B1 = (p cos a - q sin a, p sin a + q cos a).
  const F X3 = A.sub(A.sub(A.add(X1, A.scale(ca, s.p)), A.mul(q, sa)), F::constant(s.a3x));
  const F Y3 = A.sub(A.add(A.add(Y1, A.scale(sa, s.p)), A.mul(q, ca)), F::constant(s.a3y));
  legs = {X1, Y1, X2, Y2, X3, Y3};
}

HalfAngleForm SliceForms::evaluate(const LegPolynomial& p) const {
  const HalfAngleAlgebra& A = algebra;
  F r = p.evaluate<F>(
      legs, [](const mpz_class& c) { return F::constant(c); },
      [&](const F& x, const F& y) { return A.add(x, y); }, [&](const F& x, const F& y) { return A.mul(x, y); });
  A.reduce(&r);
  return r;
}

ZwPoly2 finish(const HalfAngleAlgebra& algebra, HalfAngleForm f, Content content) {
  algebra.reduce(&f);
  // A nonzero numerator may still carry (1 + t^2) beyond the nominal denominator: it has
  // no real zeros, so strip it too.
  for (int var = 1; var <= 2; ++var)
    for (;;) {
      IntPoly2 qa, qb;
      if (f.num.is_zero() || !f.num.a.divide_by_one_plus_square(var, &qa) ||
          !f.num.b.divide_by_one_plus_square(var, &qb))
        break;
      f.num = {std::move(qa), std::move(qb)};
    }
  f.num.trim();
  if (content == Content::Primitive) make_primitive(&f.num);
  return f.num;
}

namespace {

std::array<F, 6> k_forms(const SliceForms& forms, const ConstraintSystem& c) {
  std::array<F, 6> k;
  for (int i = 0; i < 6; ++i) k[i] = forms.evaluate(c.k[i]);
  return k;
}

// An adjugate entry: one product of two k forms where Eq. 9 holds (always, for the derived
// system), else the evaluation of the entry itself. Reduced either way, so both give the same
// form.
F adjugate_form(const SliceForms& forms, const ConstraintSystem& c, const std::array<F, 6>& k, int i, int j) {
  const KProduct& f = c.adjugate_in_k[i][j];
  if (f.sign == 0) return forms.evaluate(c.adjugate[i][j]);
  const HalfAngleAlgebra& A = forms.algebra;
  F r = A.mul(k[f.a], k[f.b]);
  if (f.sign < 0) r = A.scale(r, -1);
  A.reduce(&r);
  return r;
}

ZwPoly2 eq11_with(const SliceForms& forms, const ConstraintSystem& c, const std::array<F, 6>& k, int row, int col,
                  Content content) {
  const HalfAngleAlgebra& A = forms.algebra;
  std::array<F, 3> u, v;
  for (int i = 0; i < 3; ++i) {
    u[i] = adjugate_form(forms, c, k, row, i);
    v[i] = i == row && col == row ? u[i] : adjugate_form(forms, c, k, i, col);
  }
  // v^T (sum_k u_k H_k) v = sum_k u_k (v^T H_k v); H_k symmetric.
  std::array<std::array<F, 3>, 3> vv;
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) vv[i][j] = A.mul(v[i], v[j]);
  F total = F::constant(0);
  for (int m = 0; m < 3; ++m) {
    F quad = F::constant(0);
    for (int i = 0; i < 3; ++i)
      for (int j = i; j < 3; ++j) {
        if (c.hessian[m][i][j].is_zero()) continue;
        F term = A.mul(vv[i][j], forms.evaluate(c.hessian[m][i][j]));
        if (i != j) term.num = scale(term.num, 2);
        A.add_to(&quad, term);
      }
    A.reduce(&quad);
    A.add_to(&total, A.mul(u[m], quad));
  }
  return finish(A, total, content);
}

}  // namespace

ZwPoly2 eq11_form(const SliceForms& forms, const ConstraintSystem& c, int row, int col, Content content) {
  return eq11_with(forms, c, k_forms(forms, c), row, col, content);
}

PaperEquations paper_equations(const ScaledSlice& s, const ConstraintSystem& c, Content content, int threads,
                               const std::vector<AlongsideTask>& alongside) {
  SliceForms forms(s);
  const HalfAngleAlgebra& A = forms.algebra;
  // The k_i and Eq. 6: seven independent evaluations.
  std::array<F, 6> k;
  PaperEquations e;
  parallel_for(threads, 7, [&](size_t i) {
    if (i < 6) {
      k[i] = forms.evaluate(c.k[i]);
      e.k[i] = finish(A, k[i], content);
    } else {
      e.eq6 = finish(A, forms.evaluate(c.eq6_times_L1L2L3), content);
    }
  });
  // Independent parts: Eq. 11 (first, the largest) writes e.eq11 only; the tasks read eq6 and k.
  parallel_for(threads, 1 + alongside.size(), [&](size_t part) {
    if (part == 0) e.eq11 = eq11_with(forms, c, k, 0, 0, content);
    else alongside[part - 1](e);
  });
  return e;
}

WhitneyEquations whitney_equations(const ScaledSlice& s, Content content) {
  SliceForms forms(s);
  const HalfAngleAlgebra& A = forms.algebra;
  const auto& L = forms.legs;
  F l2 = A.add(A.mul(L[2], L[2]), A.mul(L[3], L[3]));
  F l3 = A.add(A.mul(L[4], L[4]), A.mul(L[5], L[5]));
  A.reduce(&l2);
  A.reduce(&l3);
  const F l2_1 = A.twice_derivative(l2, 1), l2_a = A.twice_derivative(l2, 2);
  const F l3_1 = A.twice_derivative(l3, 1), l3_a = A.twice_derivative(l3, 2);
  F g = A.sub(A.mul(l2_1, l3_a), A.mul(l2_a, l3_1));
  A.reduce(&g);
  const F g_1 = A.twice_derivative(g, 1), g_a = A.twice_derivative(g, 2);
  const F h2 = A.sub(A.mul(g_1, l2_a), A.mul(g_a, l2_1));
  const F h3 = A.sub(A.mul(g_1, l3_a), A.mul(g_a, l3_1));
  WhitneyEquations w;
  w.g = finish(A, g, content);
  w.h2 = finish(A, h2, content);
  w.h3 = finish(A, h3, content);
  w.dL2_dtheta1 = finish(A, l2_1, content);
  w.dL2_dalpha = finish(A, l2_a, content);
  w.dL3_dtheta1 = finish(A, l3_1, content);
  w.dL3_dalpha = finish(A, l3_a, content);
  return w;
}

}  // namespace cuspidal
