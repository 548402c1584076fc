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

// Bits of the largest numerator plus those of the common denominator.
ulong fmpq_poly_max_bits(const FmpqPoly& p) {
  if (fmpq_poly_is_zero(p.get())) return 0;
  const slong n = fmpq_poly_length(p.get());
  const slong b = _fmpz_vec_max_bits(fmpq_poly_numref(p.get()), n);
  return ulong(b < 0 ? -b : b) + fmpz_bits(fmpq_poly_denref(p.get()));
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
  static KPoly add_to(const KPoly& x, const KPoly& y) {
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

// ---------------------------------------------------------------- A = K[t1]/(f) at t1*

// The ring K[t1]/(F), F = N(f) = f conj(f) in Q[t1] (f itself when f is rational), where f is
// square-free over K with the real root t1* in [lo, hi] (no other real root of f there; lo == hi:
// t1* = lo). F(t1*) = 0, so t1 -> t1*, w -> +sqrt D is a ring homomorphism from K[t1]/(F) to R:
// every value computed with ring operations (no inverses are used) maps to its value at t1*, and
// reductions are divisions by a rational polynomial (fast, where f over K would need the
// arithmetic of K at every step). The zero test at t1* that the computations below branch on:
// x = 0 modulo F, or x(t1*) != 0 shown by a certified enclosure (t1* refined by bisection on the
// exact sign of f), or f | x (x vanishes at every root of f: F divides x conj(f), a rational
// test), or else g = gcd_K(x mod F, f): g = 1 means x(t1*) != 0; otherwise f splits
// into the coprime factors g and f/g, and the one t1* is a root of (g changes sign on [lo, hi]
// iff it is) replaces f, and F its norm.
class Branch {
 public:
  Branch(const Field& k, const KPoly& f, const mpq_class& lo, const mpq_class& hi, const QuadraticField& K)
      : k_(k), K_(K), lo_(lo), hi_(hi) {
    set_modulus(f);
  }

  long degree() const { return f_.degree(); }
  KPoly reduce(const KPoly& x) const {
    if (fmpq_poly_degree(x.a.get()) < fmpq_poly_degree(F_.get()) &&
        fmpq_poly_degree(x.b.get()) < fmpq_poly_degree(F_.get()))
      return x;
    KPoly r;
    fmpq_poly_rem(r.a.get(), x.a.get(), F_.get());
    fmpq_poly_rem(r.b.get(), x.b.get(), F_.get());
    return r;
  }
  KPoly mul(const KPoly& x, const KPoly& y) const { return reduce(k_.mul(x, y)); }
  KPoly sub(const KPoly& x, const KPoly& y) const { return reduce(k_.sub(x, y)); }

  // Narrows [lo, hi] by an enclosure of t1* when both its ends keep the sign change.
  void narrow(const mpq_class& lo, const mpq_class& hi) {
    if (lo_ == hi_ || lo <= lo_ || hi >= hi_ || lo >= hi) return;
    if (k_.sign_at(f_, lo) == sign_lo_ && k_.sign_at(f_, hi) == -sign_lo_) {
      lo_ = lo;
      hi_ = hi;
    }
  }

  // t1* as a ball of width below 2^-bits (relative to 1 + |t1*|): Newton steps guided by balls,
  // each accepted only where the exact signs of f at the new ends keep the change (else one
  // bisection step), so the interval always holds t1*.
  Arb root_ball(slong bits) {
    mpq_class tol = abs(lo_) + 1;
    mpz_class two_k = 1;
    two_k <<= bits;
    tol /= two_k;
    while (lo_ != hi_ && hi_ - lo_ > tol) {
      stop_point();
      if (newton_step()) continue;
      const mpq_class mid = (lo_ + hi_) / 2;
      const int sm = k_.sign_at(f_, mid);
      if (sm == 0) lo_ = hi_ = mid;  // t1* = mid, f being square-free
      else if (sm == sign_lo_) lo_ = mid;
      else hi_ = mid;
    }
    const slong prec = bits + 64;
    Arb l = ball(lo_, prec), h = ball(hi_, prec), u;
    arb_union(u.get(), l.get(), h.get(), prec);
    return u;
  }

  // Whether x vanishes at t1* (f may be split on the way).
  bool is_zero(const KPoly& x) {
    const KPoly r = reduce(x);
    if (r.is_zero()) return true;
    // The enclosure's precision follows the size of r's coefficients (their cancellation).
    const slong size = slong(std::max(fmpq_poly_max_bits(r.a), fmpq_poly_max_bits(r.b)));
    auto nonzero_at = [&](slong bits) {
      const slong prec = bits + size + 64;
      return !arb_contains_zero(k_.evaluate(r, root_ball(bits + size), K_.generator(prec), prec).get());
    };
    if (nonzero_at(128)) return false;
    // f | r (r vanishes at every root of f) iff F = f conj(f) divides r conj(f): a rational test.
    if (!f_.rational() && reduce(k_.mul(r, conj_f_)).is_zero()) return true;
    if (nonzero_at(1024) || nonzero_at(8192)) return false;
    const KPoly g = k_.gcd(r, f_);
    if (g.degree() <= 0) return false;  // coprime to f: nonzero at every root of f
    if (root_of(g)) {
      set_modulus(g);  // x(t1*) = 0
      return true;
    }
    KPoly q, rest;
    k_.divrem(f_, g, &q, &rest);
    set_modulus(q);  // gcd(r, f/g) = 1, f being square-free
    return false;
  }

  // Exact: whether t1* is a root of g, a factor of f.
  bool root_of(const KPoly& g) const {
    if (lo_ == hi_) return k_.sign_at(g, lo_) == 0;
    return k_.sign_at(g, lo_) != k_.sign_at(g, hi_);
  }

 private:
  // An interval Newton step on [lo, hi], guided by balls: N = m - f(m) / f'([lo, hi]) around the
  // middle m; its ends, rounded outwards to dyadic rationals, are kept only where f changes sign
  // between them (exactly), so the interval always holds t1*.
  bool newton_step() {
    const mpq_class width = hi_ - lo_;
    const slong have = std::max<slong>(0, slong(mpz_sizeinbase(width.get_den().get_mpz_t(), 2)) -
                                              slong(mpz_sizeinbase(width.get_num().get_mpz_t(), 2)));
    const slong want = 2 * have + 8;
    const slong prec = 2 * want + slong(std::max(fmpq_poly_max_bits(f_.a), fmpq_poly_max_bits(f_.b))) + 128;
    const Arb m = ball((lo_ + hi_) / 2, prec), w = K_.generator(prec);
    Arb X;
    {
      const Arb l = ball(lo_, prec), h = ball(hi_, prec);
      arb_union(X.get(), l.get(), h.get(), prec);
    }
    KPoly df;
    fmpq_poly_derivative(df.a.get(), f_.a.get());
    fmpq_poly_derivative(df.b.get(), f_.b.get());
    const Arb fv = k_.evaluate(f_, m, w, prec), dv = k_.evaluate(df, X, w, prec);
    if (arb_contains_zero(dv.get())) return false;
    Arb x;
    arb_div(x.get(), fv.get(), dv.get(), prec);
    arb_sub(x.get(), m.get(), x.get(), prec);
    if (!arb_is_finite(x.get())) return false;
    // The ends of N, outwards, with `want` bits after the point.
    auto dyadic = [&](bool upper) {
      Arf e;
      if (upper) arb_get_ubound_arf(e.get(), x.get(), prec);
      else arb_get_lbound_arf(e.get(), x.get(), prec);
      arf_mul_2exp_si(e.get(), e.get(), want);
      Fmpz n;
      arf_get_fmpz(n.get(), e.get(), upper ? ARF_RND_CEIL : ARF_RND_FLOOR);
      mpz_class num, den = 1;
      fmpz_get_mpz(num.get_mpz_t(), n.get());
      den <<= want;
      mpq_class q(num, den);
      q.canonicalize();
      return q;
    };
    mpq_class lo = dyadic(false), hi = dyadic(true);
    if (lo < lo_) lo = lo_;
    if (hi > hi_) hi = hi_;
    if (lo >= hi || (hi - lo) * 2 > width) return false;
    const int sl = lo == lo_ ? sign_lo_ : k_.sign_at(f_, lo), sh = hi == hi_ ? -sign_lo_ : k_.sign_at(f_, hi);
    if (sl == 0 || sh == 0) {  // an exact root: t1*, the only root of f in [lo_, hi_]
      lo_ = hi_ = sl == 0 ? lo : hi;
      return true;
    }
    if (sl != sign_lo_ || sh != -sign_lo_) return false;
    lo_ = lo;
    hi_ = hi;
    return true;
  }

  void set_modulus(const KPoly& f) {
    f_ = f;
    conj_f_ = f;
    fmpq_poly_neg(conj_f_.b.get(), conj_f_.b.get());
    if (f.rational()) {
      F_ = f.a;
    } else {  // a^2 - D b^2
      FmpqPoly bb;
      fmpq_poly_mul(F_.get(), f.a.get(), f.a.get());
      fmpq_poly_mul(bb.get(), f.b.get(), f.b.get());
      Fmpz d;
      fmpz_set_mpz(d.get(), K_.D().get_mpz_t());
      fmpq_poly_scalar_mul_fmpz(bb.get(), bb.get(), d.get());
      fmpq_poly_sub(F_.get(), F_.get(), bb.get());
    }
    sign_lo_ = lo_ == hi_ ? 0 : k_.sign_at(f_, lo_);
  }

  const Field& k_;
  const QuadraticField& K_;
  KPoly f_, conj_f_;
  FmpqPoly F_;
  mpq_class lo_, hi_;
  int sign_lo_ = 0;
};

// ---------------------------------------------------------------- A[t], fraction-free

using TPoly = std::vector<KPoly>;  // coefficient j multiplies t^j

// Leading coefficients that vanish at t1* dropped: afterwards the leading one does not.
void normalize(TPoly* p, Branch& B) {
  for (auto& c : *p) c = B.reduce(c);
  while (!p->empty() && B.is_zero(p->back())) p->pop_back();
}

// p divided by the positive rational content of all its coefficients (keeps numbers small; a
// nonzero rational factor changes no zero).
void remove_content(TPoly* p) {
  Fmpq g, c;
  fmpq_zero(g.get());
  for (const auto& x : *p)
    for (const FmpqPoly* part : {&x.a, &x.b}) {
      if (fmpq_poly_is_zero(part->get())) continue;
      fmpq_poly_content(c.get(), part->get());
      fmpq_gcd(g.get(), g.get(), c.get());
    }
  if (fmpq_is_zero(g.get()) || fmpq_is_one(g.get())) return;
  for (auto& x : *p) {
    fmpq_poly_scalar_div_fmpq(x.a.get(), x.a.get(), g.get());
    fmpq_poly_scalar_div_fmpq(x.b.get(), x.b.get(), g.get());
  }
}

// The pseudo-remainder of a by b (b normalized: its leading coefficient is nonzero at t1*):
// lc(b)^k a = q b + r, deg r < deg b; q too when asked. At t1* it is a nonzero multiple of the
// remainder.
TPoly prem(TPoly a, const TPoly& b, Branch& B, TPoly* quotient = nullptr) {
  normalize(&a, B);
  const KPoly& lb = b.back();
  if (quotient) quotient->clear();
  while (!a.empty() && a.size() >= b.size()) {
    stop_point();
    const KPoly la = a.back();
    const size_t k = a.size() - b.size();
    for (size_t j = 0; j < a.size(); ++j) a[j] = B.mul(lb, a[j]);
    for (size_t j = 0; j < b.size(); ++j) a[k + j] = B.sub(a[k + j], B.mul(la, b[j]));
    a.pop_back();  // lb la - la lb
    if (quotient) {
      for (auto& q : *quotient) q = B.mul(lb, q);
      if (quotient->size() <= k) quotient->resize(k + 1);
      (*quotient)[k] = B.reduce(Field::add_to((*quotient)[k], la));
    }
    normalize(&a, B);
  }
  remove_content(&a);
  return a;
}

// A gcd at t1* (up to a factor nonzero there; empty when both are zero there), normalized.
TPoly gcd(TPoly a, TPoly b, Branch& B) {
  normalize(&a, B);
  normalize(&b, B);
  if (a.size() < b.size()) std::swap(a, b);
  while (!b.empty()) {
    TPoly r = prem(std::move(a), b, B);
    a = std::move(b);
    b = std::move(r);
  }
  remove_content(&a);
  return a;
}

// a / b at t1*, b dividing a there (up to a factor nonzero there); false when it does not.
bool divide(const TPoly& a, const TPoly& b, Branch& B, TPoly* quotient) {
  const TPoly r = prem(a, b, B, quotient);
  normalize(quotient, B);
  remove_content(quotient);
  return r.empty();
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
  Branch B(k, f, lo, hi, s.field);
  if (!cusp.t1_infinite && lo != hi) {  // the engine's enclosure of theta1 narrows the interval
    Arb x, half;
    arb_set_d(half.get(), 0.5);
    arb_mul(x.get(), theta1.get(), half.get(), prec);
    arb_tan(x.get(), x.get(), prec);
    if (arb_is_finite(x.get())) {
      mpq_class l, h;
      ball_endpoints(x, &l, &h);
      B.narrow(l, h);
    }
  }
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
  remove_content(&C);
  {
    const TPoly g = gcd(C, derivative(C, k), B);
    TPoly q;
    if (g.size() > 1) {
      if (!divide(C, g, B, &q)) {
        out.why = "internal: an exact division failed";
        return out;
      }
      C = std::move(q);
    }
  }
  // 2. The points of the curve over t1* where L_i^2 = c.
  int deg1 = 0, deg2 = 0;
  const ZwPoly2 P = leg_squared_minus(s, leg, c, &deg1, &deg2);
  if (std::max(true_degree(P.a, 1), true_degree(P.b, 1)) > deg1 ||
      std::max(true_degree(P.a, 2), true_degree(P.b, 2)) > deg2) {
    out.why = "internal: the leg's polynomial exceeds its nominal degrees";
    return out;
  }
  const long deg_f = B.degree();
  const std::string over =
      deg_f == 1 ? "over the exact t1" : "over t1 modulo its polynomial (degree " + std::to_string(deg_f) + ")";
  const std::string points = std::to_string(C.size() - 1) + " point(s) of the curve " + over;
  TPoly H = gcd(C, fiber(P, deg1, deg2), B);
  if (H.size() <= 1) {
    out.verdict = Equality::Differs;
    out.why = Li2 + " at none of the " + points + " (exact)";
    return out;
  }
  // 3. Those where the other vanishing polynomials vanish too (the cusp is one of the common
  // points of them all).
  for (size_t v = 1; v < V.size() && H.size() > 1; ++v) H = gcd(H, fiber(V[v], V[v].deg1(), V[v].deg2()), B);
  if (H.size() <= 1) {
    out.verdict = Equality::Differs;
    out.why = Li2 + " at none of the common points of the curve and the condition " + over + " (exact)";
    return out;
  }
  if (H.size() == C.size()) {
    out.verdict = Equality::Equal;
    out.why = Li2 + " at every one of the " + points + " (exact)";
    return out;
  }
  // Some points only: which one is the cusp, by its enclosures (C = H (C/H) square-free at t1*,
  // so exactly one of the two factors vanishes at the cusp).
  const std::string candidates = std::to_string(H.size() - 1) + " of the " + points;
  TPoly Q;
  if (!divide(C, H, B, &Q)) {
    out.why = "internal: an exact division failed";
    return out;
  }
  Arb t1b, tb, half;
  arb_set_d(half.get(), 0.5);
  if (cusp.t1_infinite) arb_zero(t1b.get());
  else t1b = B.root_ball(prec);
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
  const slong wp = 2 * prec;
  const Arb w = s.field.generator(wp);
  const Arb h_at = evaluate(H, k, t1b, tb, w, wp), q_at = evaluate(Q, k, t1b, tb, w, wp);
  if (!arb_contains_zero(h_at.get())) {
    out.verdict = Equality::Differs;
    out.why = Li2 + " at " + candidates + ", and the cusp's enclosure excludes them (exact factors, certified values)";
  } else if (!arb_contains_zero(q_at.get())) {
    out.verdict = Equality::Equal;
    out.why = Li2 + " at " + candidates + ", and the cusp's enclosure is one of them (exact factors, certified values)";
  } else {
    out.why = Li2 + " at " + candidates + ", and the cusp's enclosure does not tell whether it is one of them";
  }
  return out;
}

}  // namespace elimination
}  // namespace cuspidal
