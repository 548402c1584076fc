#include "algebra/half_angle.hpp"

namespace cuspidal {
namespace {

IntPoly2 univariate(int var, std::initializer_list<long> coeffs) {
  const int deg = int(coeffs.size()) - 1;
  IntPoly2 p = var == 1 ? IntPoly2(deg, 0) : IntPoly2(0, deg);
  int k = 0;
  for (long c : coeffs) (var == 1 ? p.at(k, 0) : p.at(0, k)) = c, ++k;
  return p;
}

HalfAngleForm form(IntPoly2 a, int m, int n) {
  HalfAngleForm f;
  f.num = {std::move(a), IntPoly2::constant(0)};
  f.m = m;
  f.n = n;
  return f;
}

}  // namespace

HalfAngleForm HalfAngleForm::constant(const mpz_class& a, const mpz_class& b) {
  HalfAngleForm f;
  f.num = {IntPoly2::constant(a), IntPoly2::constant(b)};
  return f;
}
HalfAngleForm HalfAngleForm::cos_theta1() { return form(univariate(1, {1, 0, -1}), 1, 0); }
HalfAngleForm HalfAngleForm::sin_theta1() { return form(univariate(1, {0, 2}), 1, 0); }
HalfAngleForm HalfAngleForm::cos_alpha() { return form(univariate(2, {1, 0, -1}), 0, 1); }
HalfAngleForm HalfAngleForm::sin_alpha() { return form(univariate(2, {0, 2}), 0, 1); }

namespace {

// x's numerator over the denominators (1 + t1^2)^m (1 + t^2)^n, m >= x.m, n >= x.n.
ZwPoly2 lifted_num(const HalfAngleForm& x, int m, int n) {
  ZwPoly2 r = m > x.m ? ZwPoly2{x.num.a.times_one_plus_square_power(1, m - x.m),
                                x.num.b.times_one_plus_square_power(1, m - x.m)}
                      : x.num;
  if (n > x.n) r = {r.a.times_one_plus_square_power(2, n - x.n), r.b.times_one_plus_square_power(2, n - x.n)};
  return r;
}

}  // namespace

HalfAngleForm HalfAngleAlgebra::lift(const HalfAngleForm& x, int m, int n) const {
  HalfAngleForm r;
  r.m = std::max(m, x.m);
  r.n = std::max(n, x.n);
  r.num = lifted_num(x, r.m, r.n);
  return r;
}

void HalfAngleAlgebra::add_to(HalfAngleForm* acc, const HalfAngleForm& y, int sign) const {
  const int m = std::max(acc->m, y.m), n = std::max(acc->n, y.n);
  if (m > acc->m || n > acc->n) *acc = lift(*acc, m, n);
  if (m > y.m || n > y.n) {
    const ZwPoly2 ly = lifted_num(y, m, n);
    acc->num.a.add_in_place(ly.a, sign);
    acc->num.b.add_in_place(ly.b, sign);
  } else {
    acc->num.a.add_in_place(y.num.a, sign);
    acc->num.b.add_in_place(y.num.b, sign);
  }
}

HalfAngleForm HalfAngleAlgebra::add(const HalfAngleForm& x, const HalfAngleForm& y) const {
  HalfAngleForm r = lift(x, y.m, y.n);
  add_to(&r, y, 1);
  return r;
}

HalfAngleForm HalfAngleAlgebra::sub(const HalfAngleForm& x, const HalfAngleForm& y) const {
  HalfAngleForm r = lift(x, y.m, y.n);
  add_to(&r, y, -1);
  return r;
}

HalfAngleForm HalfAngleAlgebra::mul(const HalfAngleForm& x, const HalfAngleForm& y) const {
  HalfAngleForm r;
  r.num = cuspidal::mul(x.num, y.num, K_);
  r.m = x.m + y.m;
  r.n = x.n + y.n;
  return r;
}

HalfAngleForm HalfAngleAlgebra::scale(const HalfAngleForm& x, const mpz_class& s) const {
  HalfAngleForm r;
  r.num = cuspidal::scale(x.num, s);
  r.m = x.m;
  r.n = x.n;
  return r;
}

HalfAngleForm HalfAngleAlgebra::twice_derivative(const HalfAngleForm& x, int var) const {
  // d/dtheta = (1 + t^2)/2 d/dt, and d/dt [N (1+t^2)^-k] = (N' (1+t^2) - 2k t N) (1+t^2)^-(k+1),
  // so 2 d/dtheta [N / (1+t^2)^k] = (N' (1+t^2) - 2k t N) / (1+t^2)^k.
  const int k = var == 1 ? x.m : x.n;
  auto part = [&](const IntPoly2& N) {
    IntPoly2 d = N.derivative(var).times_one_plus_square_power(var, 1);
    return d - N.times_variable(var) * mpz_class(2 * k);
  };
  HalfAngleForm r = x;
  r.num = {part(x.num.a), part(x.num.b)};
  return r;
}

void HalfAngleAlgebra::reduce(HalfAngleForm* x) const {
  for (int var = 1; var <= 2; ++var) {
    int& power = var == 1 ? x->m : x->n;
    for (;;) {
      IntPoly2 qa, qb;
      if (power == 0 || x->num.is_zero()) break;
      if (!x->num.a.divide_by_one_plus_square(var, &qa)) break;
      if (!x->num.b.divide_by_one_plus_square(var, &qb)) break;
      x->num = {std::move(qa), std::move(qb)};
      --power;
    }
  }
  x->num.trim();
}

}  // namespace cuspidal
