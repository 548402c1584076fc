#include "algebra/bivariate.hpp"

#include <algorithm>
#include <stdexcept>

namespace cuspidal {

IntPoly2 IntPoly2::constant(const mpz_class& v) {
  IntPoly2 p(0, 0);
  p.at(0, 0) = v;
  return p;
}

bool IntPoly2::is_zero() const {
  for (const auto& x : c_)
    if (x != 0) return false;
  return true;
}

mpz_class IntPoly2::get(int i, int j) const {
  if (i < 0 || j < 0 || i > deg1_ || j > deg2_) return 0;
  return at(i, j);
}

namespace {

// r += sign * o, r's ranges containing o's.
void accumulate(IntPoly2* r, const IntPoly2& o, int sign) {
  for (int i = 0; i <= o.deg1(); ++i)
    for (int j = 0; j <= o.deg2(); ++j) {
      const mpz_class& y = o.at(i, j);
      if (y == 0) continue;
      const mpz_ptr x = r->at(i, j).get_mpz_t();
      if (sign > 0) mpz_add(x, x, y.get_mpz_t());
      else mpz_sub(x, x, y.get_mpz_t());
    }
}

}  // namespace

IntPoly2 IntPoly2::operator+(const IntPoly2& o) const {
  IntPoly2 r = *this;
  r.add_in_place(o, 1);
  return r;
}

IntPoly2 IntPoly2::operator-() const {
  IntPoly2 r = *this;
  for (auto& x : r.c_) mpz_neg(x.get_mpz_t(), x.get_mpz_t());
  return r;
}

IntPoly2 IntPoly2::operator-(const IntPoly2& o) const {
  IntPoly2 r = *this;
  r.add_in_place(o, -1);
  return r;
}

IntPoly2 IntPoly2::operator*(const IntPoly2& o) const {
  if (deg1_ < 0 || o.deg1_ < 0) return IntPoly2();
  IntPoly2 r(deg1_ + o.deg1_, deg2_ + o.deg2_);
  // Each product coefficient is summed in one scratch integer and then stored at its exact size:
  // one allocation per nonzero coefficient, where adding into the result would grow each one
  // several times (the allocator was the largest cost of building Eq. 11).
  mpz_class acc;
  for (int p = 0; p <= r.deg1_; ++p)
    for (int q = 0; q <= r.deg2_; ++q) {
      acc = 0;
      const int i0 = std::max(0, p - o.deg1_), i1 = std::min(p, deg1_);
      const int j0 = std::max(0, q - o.deg2_), j1 = std::min(q, deg2_);
      for (int i = i0; i <= i1; ++i)
        for (int j = j0; j <= j1; ++j) {
          const mpz_class& x = at(i, j);
          if (x == 0) continue;
          const mpz_class& y = o.at(p - i, q - j);
          if (y != 0) mpz_addmul(acc.get_mpz_t(), x.get_mpz_t(), y.get_mpz_t());
        }
      if (acc != 0) r.at(p, q) = acc;
    }
  return r;
}

IntPoly2 IntPoly2::operator*(const mpz_class& s) const {
  IntPoly2 r(deg1_, deg2_);
  for (size_t k = 0; k < c_.size(); ++k)
    if (c_[k] != 0) mpz_mul(r.c_[k].get_mpz_t(), c_[k].get_mpz_t(), s.get_mpz_t());
  return r;
}

void IntPoly2::scale_in_place(const mpz_class& s) {
  for (auto& x : c_)
    if (x != 0) mpz_mul(x.get_mpz_t(), x.get_mpz_t(), s.get_mpz_t());
}

void IntPoly2::add_in_place(const IntPoly2& o, int sign) {
  if (o.deg1_ < 0) return;
  if (deg1_ < o.deg1_ || deg2_ < o.deg2_) {
    // Grow to the union of the two ranges, moving (not copying) the coefficients.
    IntPoly2 r(std::max(deg1_, o.deg1_), std::max(deg2_, o.deg2_));
    for (int i = 0; i <= deg1_; ++i)
      for (int j = 0; j <= deg2_; ++j) mpz_swap(r.at(i, j).get_mpz_t(), at(i, j).get_mpz_t());
    *this = std::move(r);
  }
  accumulate(this, o, sign);
}

bool IntPoly2::operator==(const IntPoly2& o) const {
  const int d1 = std::max(deg1_, o.deg1_), d2 = std::max(deg2_, o.deg2_);
  for (int i = 0; i <= d1; ++i)
    for (int j = 0; j <= d2; ++j)
      if (get(i, j) != o.get(i, j)) return false;
  return true;
}

void IntPoly2::trim() {
  int n1 = -1, n2 = -1;
  for (int i = 0; i <= deg1_; ++i)
    for (int j = 0; j <= deg2_; ++j)
      if (at(i, j) != 0) { n1 = std::max(n1, i); n2 = std::max(n2, j); }
  if (n1 == deg1_ && n2 == deg2_) return;
  IntPoly2 r(n1, n2);
  for (int i = 0; i <= n1; ++i)
    for (int j = 0; j <= n2; ++j) r.at(i, j) = at(i, j);
  *this = std::move(r);
}

bool IntPoly2::divide_by_one_plus_square(int var, IntPoly2* quotient) const {
  // Synthetic division along the chosen variable, column by column.
  const int n = var == 1 ? deg1_ : deg2_;
  if (n < 2) return is_zero() ? (*quotient = IntPoly2(), true) : false;
  IntPoly2 q = var == 1 ? IntPoly2(n - 2, deg2_) : IntPoly2(deg1_, n - 2);
  const int other = var == 1 ? deg2_ : deg1_;
  for (int o = 0; o <= other; ++o) {
    auto P = [&](int k) -> const mpz_class& { return var == 1 ? at(k, o) : at(o, k); };
    auto Q = [&](int k) -> mpz_class& { return var == 1 ? q.at(k, o) : q.at(o, k); };
    // From the top: Q(k) = P(k + 2) - Q(k + 2); the remainder P(1) - Q(1), P(0) - Q(0) is zero.
    for (int k = n - 2; k >= 0; --k) {
      if (k + 2 <= n - 2) mpz_sub(Q(k).get_mpz_t(), P(k + 2).get_mpz_t(), Q(k + 2).get_mpz_t());
      else Q(k) = P(k + 2);
    }
    if (n - 2 >= 1 ? P(1) != Q(1) : P(1) != 0) return false;
    if (P(0) != Q(0)) return false;
  }
  *quotient = std::move(q);
  return true;
}

IntPoly2 IntPoly2::times_one_plus_square_power(int var, int power) const {
  if (power <= 0 || deg1_ < 0) return *this;
  IntPoly2 r = var == 1 ? IntPoly2(deg1_ + 2 * power, deg2_) : IntPoly2(deg1_, deg2_ + 2 * power);
  for (int i = 0; i <= deg1_; ++i)
    for (int j = 0; j <= deg2_; ++j) r.at(i, j) = at(i, j);
  // In place, one factor at a time: c_e += c_(e-2) from the top down along the variable.
  const int n = var == 1 ? deg1_ : deg2_, other = var == 1 ? deg2_ : deg1_;
  for (int k = 0; k < power; ++k)
    for (int o = 0; o <= other; ++o)
      for (int e = n + 2 * k + 2; e >= 2; --e) {
        mpz_class& hi = var == 1 ? r.at(e, o) : r.at(o, e);
        const mpz_class& lo = var == 1 ? r.at(e - 2, o) : r.at(o, e - 2);
        if (lo != 0) mpz_add(hi.get_mpz_t(), hi.get_mpz_t(), lo.get_mpz_t());
      }
  return r;
}

IntPoly2 IntPoly2::derivative(int var) const {
  const int n = var == 1 ? deg1_ : deg2_;
  if (n <= 0) return IntPoly2::constant(0);
  IntPoly2 r = var == 1 ? IntPoly2(n - 1, deg2_) : IntPoly2(deg1_, n - 1);
  for (int i = 0; i <= r.deg1_; ++i)
    for (int j = 0; j <= r.deg2_; ++j)
      r.at(i, j) = var == 1 ? at(i + 1, j) * (i + 1) : at(i, j + 1) * (j + 1);
  return r;
}

IntPoly2 IntPoly2::times_variable(int var) const {
  if (deg1_ < 0) return *this;
  IntPoly2 r = var == 1 ? IntPoly2(deg1_ + 1, deg2_) : IntPoly2(deg1_, deg2_ + 1);
  for (int i = 0; i <= deg1_; ++i)
    for (int j = 0; j <= deg2_; ++j) (var == 1 ? r.at(i + 1, j) : r.at(i, j + 1)) = at(i, j);
  return r;
}

mpz_class IntPoly2::content() const {
  mpz_class g = 0;
  for (const auto& x : c_) mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), x.get_mpz_t());
  return g;
}

void IntPoly2::divide_exact(const mpz_class& d) {
  for (auto& x : c_) mpz_divexact(x.get_mpz_t(), x.get_mpz_t(), d.get_mpz_t());
}

ZwPoly2 add(const ZwPoly2& x, const ZwPoly2& y) { return {x.a + y.a, x.b + y.b}; }
ZwPoly2 sub(const ZwPoly2& x, const ZwPoly2& y) { return {x.a - y.a, x.b - y.b}; }

ZwPoly2 mul(const ZwPoly2& x, const ZwPoly2& y, const QuadraticField& K) {
  const bool xr = x.rational(), yr = y.rational();
  if (xr && yr) return {x.a * y.a, IntPoly2::constant(0)};
  if (xr) return {x.a * y.a, x.a * y.b};
  if (yr) return {x.a * y.a, x.b * y.a};
  if (K.is_rational()) throw std::logic_error("mul: two w-parts multiplied in Q (w does not exist there)");
  const mpz_class& D = K.D();
  // Karatsuba: three products instead of four, the sums taken in place.
  IntPoly2 aa = x.a * y.a, bb = x.b * y.b;
  IntPoly2 cross = (x.a + x.b) * (y.a + y.b);
  cross.add_in_place(aa, -1);
  cross.add_in_place(bb, -1);
  bb.scale_in_place(D);
  aa.add_in_place(bb, 1);
  return {std::move(aa), std::move(cross)};
}

ZwPoly2 scale(const ZwPoly2& x, const mpz_class& s) { return {x.a * s, x.b * s}; }

mpz_class make_primitive(ZwPoly2* x) {
  mpz_class g = x->a.content();
  const mpz_class gb = x->b.content();
  mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), gb.get_mpz_t());
  if (g > 1) {
    x->a.divide_exact(g);
    x->b.divide_exact(g);
  }
  return g;
}

}  // namespace cuspidal
