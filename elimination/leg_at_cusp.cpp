#include "elimination/leg_at_cusp.hpp"

#include <flint/fmpq.h>
#include <flint/fmpq_poly.h>

#include <algorithm>
#include <stdexcept>

#include "algebra/half_angle.hpp"
#include "algebra/stop.hpp"
#include "kinematics/slice_equations.hpp"

namespace cuspidal {
namespace elimination {
namespace {

// ---------------------------------------------------------------- K = Q(w) and K[t1]

struct KNum {
  mpq_class a, b;  // a + w b
};

// a + w b over Q, in the variable t1.
struct KPoly {
  FmpqPoly a, b;
  long degree() const { return std::max(fmpq_poly_degree(a.get()), fmpq_poly_degree(b.get())); }
  bool is_zero() const { return fmpq_poly_is_zero(a.get()) && fmpq_poly_is_zero(b.get()); }
  bool rational() const { return fmpq_poly_is_zero(b.get()); }
};

mpq_class get_coeff(const FmpqPoly& p, long i) {
  Fmpq c;
  fmpq_poly_get_coeff_fmpq(c.get(), p.get(), i);
  mpq_class r;
  fmpq_get_mpq(r.get_mpq_t(), c.get());
  return r;
}

KNum coeff(const KPoly& x, long i) { return {get_coeff(x.a, i), get_coeff(x.b, i)}; }

KPoly from_zw(const ZwPoly& z) {
  KPoly k;
  fmpq_poly_set_fmpz_poly(k.a.get(), z.a.get());
  fmpq_poly_set_fmpz_poly(k.b.get(), z.b.get());
  return k;
}

KPoly constant(const mpq_class& a) {
  KPoly k;
  Fmpq c;
  fmpq_set_mpq(c.get(), a.get_mpq_t());
  fmpq_poly_set_fmpq(k.a.get(), c.get());
  return k;
}

// The arithmetic of K: D = w^2 (not used when K = Q: every b-part is then zero).
class Field {
 public:
  explicit Field(const QuadraticField& K) : D_(K.D()) {}

  KNum mul(const KNum& x, const KNum& y) const { return {x.a * y.a + mpq_class(D_) * x.b * y.b, x.a * y.b + x.b * y.a}; }
  // x != 0: its norm a^2 - D b^2 is nonzero, D not being a square.
  KNum inv(const KNum& x) const {
    const mpq_class n = x.a * x.a - mpq_class(D_) * x.b * x.b;
    return {x.a / n, -x.b / n};
  }

  KPoly add(const KPoly& x, const KPoly& y) const {
    KPoly r;
    fmpq_poly_add(r.a.get(), x.a.get(), y.a.get());
    fmpq_poly_add(r.b.get(), x.b.get(), y.b.get());
    return r;
  }
  KPoly sub(const KPoly& x, const KPoly& y) const {
    KPoly r;
    fmpq_poly_sub(r.a.get(), x.a.get(), y.a.get());
    fmpq_poly_sub(r.b.get(), x.b.get(), y.b.get());
    return r;
  }
  KPoly mul(const KPoly& x, const KPoly& y) const {
    KPoly r;
    fmpq_poly_mul(r.a.get(), x.a.get(), y.a.get());
    if (x.rational() && y.rational()) return r;
    FmpqPoly t;
    fmpq_poly_mul(t.get(), x.b.get(), y.b.get());
    fmpq_poly_scalar_mul_fmpz(t.get(), t.get(), D_fmpz().get());
    fmpq_poly_add(r.a.get(), r.a.get(), t.get());
    fmpq_poly_mul(r.b.get(), x.a.get(), y.b.get());
    fmpq_poly_mul(t.get(), x.b.get(), y.a.get());
    fmpq_poly_add(r.b.get(), r.b.get(), t.get());
    return r;
  }
  KPoly scale(const KPoly& x, const KNum& c) const {
    KPoly r;
    Fmpq q;
    FmpqPoly t;
    auto times = [&](const FmpqPoly& p, const mpq_class& s, FmpqPoly* out) {
      fmpq_set_mpq(q.get(), s.get_mpq_t());
      fmpq_poly_scalar_mul_fmpq(out->get(), p.get(), q.get());
    };
    times(x.a, c.a, &r.a);
    if (c.b == 0 && x.rational()) return r;
    times(x.b, c.b * mpq_class(D_), &t);
    fmpq_poly_add(r.a.get(), r.a.get(), t.get());
    times(x.b, c.a, &r.b);
    times(x.a, c.b, &t);
    fmpq_poly_add(r.b.get(), r.b.get(), t.get());
    return r;
  }
  KPoly monic(const KPoly& x) const { return scale(x, inv(coeff(x, x.degree()))); }

  // x = q y + r with deg r < deg y (y != 0).
  void divrem(const KPoly& x, const KPoly& y, KPoly* q, KPoly* r) const {
    if (y.rational()) {  // both parts divided by the rational y
      fmpq_poly_divrem(q->a.get(), r->a.get(), x.a.get(), y.a.get());
      fmpq_poly_divrem(q->b.get(), r->b.get(), x.b.get(), y.a.get());
      return;
    }
    const KNum lead_inv = inv(coeff(y, y.degree()));
    const KPoly ym = scale(y, lead_inv);
    KPoly rem = x, quo;
    const long dy = ym.degree();
    for (long dx = rem.degree(); dx >= dy && !rem.is_zero(); dx = rem.degree()) {
      stop_point();
      const KNum c = coeff(rem, dx);
      KPoly term = scale(ym, c);
      fmpq_poly_shift_left(term.a.get(), term.a.get(), dx - dy);
      fmpq_poly_shift_left(term.b.get(), term.b.get(), dx - dy);
      rem = sub(rem, term);
      // The leading term cancels exactly (ym is monic); the parts' degrees follow.
      Fmpq cq;
      fmpq_set_mpq(cq.get(), c.a.get_mpq_t());
      fmpq_poly_set_coeff_fmpq(quo.a.get(), dx - dy, cq.get());
      fmpq_set_mpq(cq.get(), c.b.get_mpq_t());
      fmpq_poly_set_coeff_fmpq(quo.b.get(), dx - dy, cq.get());
    }
    *q = scale(quo, lead_inv);
    *r = std::move(rem);
  }
  KPoly rem(const KPoly& x, const KPoly& y) const {
    if (x.degree() < y.degree()) return x;
    if (y.rational()) {
      KPoly r;
      fmpq_poly_rem(r.a.get(), x.a.get(), y.a.get());
      fmpq_poly_rem(r.b.get(), x.b.get(), y.a.get());
      return r;
    }
    KPoly q, r;
    divrem(x, y, &q, &r);
    return r;
  }
  // Monic gcd over K (zero when both are zero).
  KPoly gcd(KPoly x, KPoly y) const {
    if (x.rational() && y.rational()) {
      KPoly g;
      fmpq_poly_gcd(g.a.get(), x.a.get(), y.a.get());
      return g;
    }
    while (!y.is_zero()) {
      KPoly r = rem(x, y);
      x = std::move(y);
      y = std::move(r);
    }
    return x.is_zero() ? x : monic(x);
  }
  // The inverse of x modulo f (x and f coprime, deg f >= 1).
  KPoly inverse_mod(const KPoly& x, const KPoly& f) const {
    KPoly r0 = f, r1 = rem(x, f), s0, s1 = constant(1);
    while (r1.degree() > 0) {
      stop_point();
      KPoly q, r;
      divrem(r0, r1, &q, &r);
      KPoly s = rem(sub(s0, mul(q, s1)), f);
      r0 = std::move(r1);
      r1 = std::move(r);
      s0 = std::move(s1);
      s1 = std::move(s);
    }
    // r1 is a nonzero constant (x and f coprime): x s1 = r1 mod f.
    if (r1.is_zero()) throw std::logic_error("inverse_mod: not coprime");
    return scale(s1, inv(coeff(r1, 0)));
  }

  // The sign of x at the rational r, w = +sqrt(D): exact.
  int sign_at(const KPoly& x, const mpq_class& r) const {
    Fmpq at, va, vb;
    fmpq_set_mpq(at.get(), r.get_mpq_t());
    fmpq_poly_evaluate_fmpq(va.get(), x.a.get(), at.get());
    fmpq_poly_evaluate_fmpq(vb.get(), x.b.get(), at.get());
    const int sa = fmpq_sgn(va.get()), sb = fmpq_sgn(vb.get());
    if (sb == 0 || sa == sb) return sa != 0 ? sa : sb;
    if (sa == 0) return sb;
    // a + w b with a, b of opposite signs: the sign of the larger of a^2 and D b^2.
    mpq_class a, b;
    fmpq_get_mpq(a.get_mpq_t(), va.get());
    fmpq_get_mpq(b.get_mpq_t(), vb.get());
    return a * a > mpq_class(D_) * b * b ? sa : sb;
  }

  // x(t1) as a ball, w = +sqrt(D).
  Arb evaluate(const KPoly& x, const Arb& t1, const Arb& w, slong prec) const {
    ArbPoly pa, pb;
    arb_poly_set_fmpq_poly(pa.get(), x.a.get(), prec);
    arb_poly_set_fmpq_poly(pb.get(), x.b.get(), prec);
    Arb va, vb;
    arb_poly_evaluate(va.get(), pa.get(), t1.get(), prec);
    arb_poly_evaluate(vb.get(), pb.get(), t1.get(), prec);
    arb_addmul(va.get(), vb.get(), w.get(), prec);
    return va;
  }

 private:
  Fmpz D_fmpz() const {
    Fmpz d;
    fmpz_set_mpz(d.get(), D_.get_mpz_t());
    return d;
  }
  mpz_class D_;
};

// ---------------------------------------------------------------- A = K[t1]/(f), split at t1*

// K[t1] modulo a square-free f with the real root t1* in [lo, hi] (no other real root of f
// there; lo == hi: t1* = lo). f is replaced by a factor of itself (the one t1* is a root of)
// whenever an element turns out to be a zero divisor, so that every element is either zero or
// a unit modulo the current f.
class Branch {
 public:
  Branch(const Field& k, const KPoly& f, const mpq_class& lo, const mpq_class& hi)
      : k_(k), f_(k.monic(f)), lo_(lo), hi_(hi) {}

  const KPoly& modulus() const { return f_; }
  int splits() const { return splits_; }
  KPoly reduce(const KPoly& x) const { return k_.rem(x, f_); }
  KPoly mul(const KPoly& x, const KPoly& y) const { return reduce(k_.mul(x, y)); }
  KPoly sub(const KPoly& x, const KPoly& y) const { return reduce(k_.sub(x, y)); }

  // Whether x vanishes at t1* (f split when x is a zero divisor; afterwards x is zero or a unit
  // modulo f).
  bool is_zero(const KPoly& x) {
    const KPoly r = reduce(x);
    if (r.is_zero()) return true;
    const KPoly g = k_.gcd(r, f_);
    if (g.degree() <= 0) return false;
    ++splits_;
    if (root_of(g)) {
      f_ = g;  // g | r: x = 0 modulo g
      return true;
    }
    KPoly q, rest;
    k_.divrem(f_, g, &q, &rest);
    f_ = k_.monic(q);  // gcd(r, f/g) = 1, f being square-free
    return false;
  }
  // The inverse of x modulo f, x a unit (is_zero(x) was false).
  KPoly inverse(const KPoly& x) const {
    if (f_.degree() == 1 || reduce(x).degree() == 0) {
      const KPoly r = reduce(x);
      return constant_inverse(r);
    }
    return k_.inverse_mod(x, f_);
  }
  // Exact: whether t1* is a root of g, a factor of f.
  bool root_of(const KPoly& g) const {
    if (lo_ == hi_) return k_.sign_at(g, lo_) == 0;
    return k_.sign_at(g, lo_) != k_.sign_at(g, hi_);
  }

 private:
  KPoly constant_inverse(const KPoly& r) const {
    // f linear: r reduced is a constant of K.
    const KNum c = k_.inv(coeff(r, 0));
    KPoly out;
    Fmpq q;
    fmpq_set_mpq(q.get(), c.a.get_mpq_t());
    fmpq_poly_set_fmpq(out.a.get(), q.get());
    fmpq_set_mpq(q.get(), c.b.get_mpq_t());
    fmpq_poly_set_fmpq(out.b.get(), q.get());
    return out;
  }
  const Field& k_;
  KPoly f_;
  mpq_class lo_, hi_;
  int splits_ = 0;
};

// ---------------------------------------------------------------- A[t]

using TPoly = std::vector<KPoly>;  // coefficient j multiplies t^j

// Leading coefficients that vanish at t1* dropped: afterwards the leading one is a unit.
void normalize(TPoly* p, Branch& B) {
  for (auto& c : *p) c = B.reduce(c);
  while (!p->empty() && B.is_zero(p->back())) p->pop_back();
}

TPoly monic(TPoly p, Branch& B) {
  normalize(&p, B);
  if (p.empty()) return p;
  const KPoly inv = B.inverse(p.back());
  for (size_t j = 0; j + 1 < p.size(); ++j) p[j] = B.mul(p[j], inv);
  p.back() = constant(1);
  return p;
}

// a mod b, b monic (and normalized).
TPoly rem(TPoly a, const TPoly& b, Branch& B, TPoly* quotient = nullptr) {
  normalize(&a, B);
  if (quotient) quotient->assign(a.size() >= b.size() ? a.size() - b.size() + 1 : 0, KPoly());
  while (!a.empty() && a.size() >= b.size()) {
    stop_point();
    const KPoly c = a.back();
    const size_t k = a.size() - b.size();
    if (quotient) (*quotient)[k] = c;
    for (size_t j = 0; j + 1 < b.size(); ++j) a[k + j] = B.sub(a[k + j], B.mul(c, b[j]));
    a.pop_back();  // c - c * 1
    normalize(&a, B);
  }
  return a;
}

// The monic gcd (empty when both are zero).
TPoly gcd(TPoly a, TPoly b, Branch& B) {
  normalize(&a, B);
  normalize(&b, B);
  if (a.size() < b.size()) std::swap(a, b);
  while (!b.empty()) {
    TPoly bm = monic(std::move(b), B);
    TPoly r = rem(std::move(a), bm, B);
    a = std::move(bm);
    b = std::move(r);
  }
  return monic(std::move(a), B);
}

TPoly derivative(const TPoly& p, const Field& k) {
  TPoly d;
  for (size_t j = 1; j < p.size(); ++j) d.push_back(k.scale(p[j], KNum{mpq_class(long(j)), 0}));
  return d;
}

Arb evaluate(const TPoly& p, const Field& k, const Arb& t1, const Arb& t, const Arb& w, slong prec) {
  Arb v;
  for (size_t j = p.size(); j-- > 0;) {
    arb_mul(v.get(), v.get(), t.get(), prec);
    arb_add(v.get(), v.get(), k.evaluate(p[j], t1, w, prec).get(), prec);
  }
  return v;
}

// ---------------------------------------------------------------- charts

// P with variable `var` (1: t1, 2: t) replaced by -1/x and the denominator x^degree cleared:
// the homogenisation of degree `degree` seen from infinity (x = 0 there).
IntPoly2 reversed(const IntPoly2& P, int var, int degree) {
  IntPoly2 r = var == 1 ? IntPoly2(degree, std::max(P.deg2(), 0)) : IntPoly2(std::max(P.deg1(), 0), degree);
  for (int i = 0; i <= P.deg1(); ++i)
    for (int j = 0; j <= P.deg2(); ++j) {
      const mpz_class& c = P.at(i, j);
      if (c == 0) continue;
      const int e = var == 1 ? i : j;  // e <= degree (the caller's homogenisation)
      const mpz_class v = e % 2 ? mpz_class(-c) : c;
      if (var == 1) r.at(degree - e, j) = v;
      else r.at(i, degree - e) = v;
    }
  return r;
}

ZwPoly2 reversed(const ZwPoly2& P, int var, int degree) {
  return {reversed(P.a, var, degree), reversed(P.b, var, degree)};
}

// The largest exponent of `var` with a nonzero coefficient (-1 for zero).
int true_degree(const IntPoly2& P, int var) {
  int d = -1;
  for (int i = 0; i <= P.deg1(); ++i)
    for (int j = 0; j <= P.deg2(); ++j)
      if (P.at(i, j) != 0) d = std::max(d, var == 1 ? i : j);
  return d;
}

std::string leg_name(int leg) { return "L" + std::to_string(leg); }

}  // namespace

ZwPoly2 leg_squared_minus(const ScaledSlice& s, int leg, const mpq_class& c, int* nominal_deg1, int* nominal_deg2) {
  const SliceForms forms(s);
  const HalfAngleAlgebra& A = forms.algebra;
  const int x = leg == 2 ? 2 : 4;
  HalfAngleForm l = A.add(A.mul(forms.legs[x], forms.legs[x]), A.mul(forms.legs[x + 1], forms.legs[x + 1]));
  A.reduce(&l);
  // den(c) N - lambda^2 num(c) (1 + t1^2)^m (1 + t^2)^n
  mpq_class cc = c;
  cc.canonicalize();
  const mpz_class scaled = s.lambda * s.lambda * cc.get_num();
  const IntPoly2 denominator =
      IntPoly2::constant(scaled).times_one_plus_square_power(1, l.m).times_one_plus_square_power(2, l.n);
  ZwPoly2 P = sub(scale(l.num, cc.get_den()), ZwPoly2{denominator, IntPoly2::constant(0)});
  *nominal_deg1 = 2 * l.m;
  *nominal_deg2 = 2 * l.n;
  return P;
}

EqualityTest leg_squared_equals(const ScaledSlice& s, const CuspDescription& cusp, const Arb& theta1,
                                const Arb& alpha, int leg, const mpq_class& c) {
  EqualityTest out;
  const std::string Li2 = leg_name(leg) + "^2 = " + c.get_str();
  if (!cusp.vanishing || cusp.vanishing->empty()) {
    out.why = "no exact description of the cusp";
    return out;
  }
  // The working precision of the enclosures (an exact ball counts for nothing).
  auto bits = [](const Arb& x) {
    const slong b = arb_rel_accuracy_bits(x.get());
    return b < 0 || b > 100000 ? slong(0) : b;
  };
  const slong prec = std::max<slong>(128, std::max(bits(alpha), bits(theta1)) + 64);
  // The chart in t: t = tan(alpha/2) where alpha is certainly inside (-2, 2), else s = -1/t
  // where |alpha| is certainly above 1.
  Arb two, one, abs_alpha;
  arb_set_si(two.get(), 2);
  arb_one(one.get());
  arb_abs(abs_alpha.get(), alpha.get());
  const bool s_chart = !arb_lt(abs_alpha.get(), two.get());
  if (s_chart && !arb_gt(abs_alpha.get(), one.get())) {
    out.why = "alpha is not known well enough to choose a chart";
    return out;
  }
  const Field k(s.field);
  KPoly f;
  mpq_class lo, hi;
  if (cusp.t1_infinite) {
    fmpq_poly_set_coeff_si(f.a.get(), 1, 1);  // t1' = -1/t1 = 0
    lo = hi = 0;
  } else {
    f = from_zw(cusp.t1_poly);
    lo = cusp.t1_lo;
    hi = cusp.t1_hi;
  }
  if (f.degree() < 1 || lo > hi ||
      (lo == hi ? k.sign_at(f, lo) != 0 : k.sign_at(f, lo) * k.sign_at(f, hi) >= 0)) {
    out.why = "the isolating interval of t1 does not check (no sign change of its polynomial)";
    return out;
  }
  Branch B(k, f, lo, hi);
  // A polynomial of (t1, t) in the chart, as a polynomial in t over A.
  auto fiber = [&](const ZwPoly2& P, int deg1, int deg2) {
    ZwPoly2 X = P;
    if (cusp.t1_infinite) X = reversed(X, 1, deg1);
    if (s_chart) X = reversed(X, 2, deg2);
    TPoly T;
    for (int j = 0; j <= X.deg2(); ++j) T.push_back(B.reduce(from_zw(coefficient_in_t(X, j))));
    return T;
  };
  const std::vector<ZwPoly2>& V = *cusp.vanishing;
  // 1. The curve's fiber, square-free.
  TPoly C = fiber(V[0], V[0].deg1(), V[0].deg2());
  normalize(&C, B);
  if (C.empty()) {
    out.why = "the whole fiber over t1 lies on the singular curve";
    return out;
  }
  if (C.size() == 1) {
    out.why = "internal: the singular curve has no point over the cusp's t1 in this chart";
    return out;
  }
  C = monic(std::move(C), B);
  {
    const TPoly g = gcd(C, derivative(C, k), B);
    if (g.size() > 1) {
      TPoly q;
      rem(C, g, B, &q);
      C = monic(std::move(q), B);
    }
  }
  // 2. The candidates: the common roots of every vanishing polynomial over t1*.
  TPoly G = C;
  for (size_t v = 1; v < V.size() && G.size() > 1; ++v) G = gcd(G, rem(fiber(V[v], V[v].deg1(), V[v].deg2()), G, B), B);
  if (G.size() <= 1) {
    out.why = "internal: the vanishing polynomials have no common point over the cusp's t1";
    return out;
  }
  // 3. Where L_i^2 = c among them.
  int deg1 = 0, deg2 = 0;
  const ZwPoly2 P = leg_squared_minus(s, leg, c, &deg1, &deg2);
  if (std::max(true_degree(P.a, 1), true_degree(P.b, 1)) > deg1 ||
      std::max(true_degree(P.a, 2), true_degree(P.b, 2)) > deg2) {
    out.why = "internal: the leg's polynomial exceeds its nominal degrees";
    return out;
  }
  const TPoly H = gcd(G, rem(fiber(P, deg1, deg2), G, B), B);
  const std::string over = B.modulus().degree() == 1 ? "over the exact t1" : "over t1 modulo its polynomial (degree " + std::to_string(B.modulus().degree()) + ")";
  const std::string candidates = std::to_string(G.size() - 1) + " candidate point(s) of the fiber " + over;
  if (H.size() <= 1) {
    out.verdict = Equality::Differs;
    out.why = Li2 + " at none of the " + candidates + " (exact)";
    return out;
  }
  if (H.size() == G.size()) {
    out.verdict = Equality::Equal;
    out.why = Li2 + " at every one of the " + candidates + " (exact)";
    return out;
  }
  // Some candidates only: which one is the cusp, by its enclosures (H and G/H are coprime, so
  // exactly one of them vanishes there).
  TPoly Q;
  rem(G, H, B, &Q);
  Q = monic(std::move(Q), B);
  Arb t1b, tb, half;
  arb_set_d(half.get(), 0.5);
  if (cusp.t1_infinite) {
    arb_zero(t1b.get());
  } else {
    Arb x;
    arb_mul(x.get(), theta1.get(), half.get(), prec);
    arb_tan(t1b.get(), x.get(), prec);
    Arb interval;  // the isolating interval as a ball, when narrower
    const Arb l = ball(lo, prec), h = ball(hi, prec);
    arb_union(interval.get(), l.get(), h.get(), prec);
    if (!arb_is_finite(t1b.get()) || mag_cmp(arb_radref(interval.get()), arb_radref(t1b.get())) < 0) t1b = interval;
  }
  {
    Arb a = alpha;
    if (s_chart) {
      Arb pi;
      arb_const_pi(pi.get(), prec);
      arb_sub(a.get(), a.get(), pi.get(), prec);
    }
    arb_mul(a.get(), a.get(), half.get(), prec);
    arb_tan(tb.get(), a.get(), prec);
  }
  const Arb w = s.field.generator(prec);
  const Arb h_at = evaluate(H, k, t1b, tb, w, prec), q_at = evaluate(Q, k, t1b, tb, w, prec);
  if (!arb_contains_zero(h_at.get())) {
    out.verdict = Equality::Differs;
    out.why = Li2 + " at " + std::to_string(H.size() - 1) + " of the " + candidates +
              ", and the cusp's enclosure excludes them (exact factors, certified values)";
  } else if (!arb_contains_zero(q_at.get())) {
    out.verdict = Equality::Equal;
    out.why = Li2 + " at " + std::to_string(H.size() - 1) + " of the " + candidates +
              ", and the cusp's enclosure is one of them (exact factors, certified values)";
  } else {
    out.why = Li2 + " at " + std::to_string(H.size() - 1) + " of the " + candidates +
              ", and the cusp's enclosure does not tell whether it is one of them";
  }
  return out;
}

}  // namespace elimination
}  // namespace cuspidal
