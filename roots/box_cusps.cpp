// Certified interval branch-and-bound for the cusps of a 3-RPR slice; see box_cusps.hpp and
// docs/box-solver.md. Everything is evaluated on Arb balls; doubles only name box corners
// (exactly representable) and the preconditioner of the Krawczyk operator (any matrix works).
#include "roots/box_cusps.hpp"

#include <arb.h>
#include <flint/fmpq.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <sstream>

namespace cuspidal {
namespace {

// ---------------------------------------------------------------------------------------------
// Small RAII ball (kept local: this file is meant to depend on nothing of the engine).
struct Ball {
  arb_t x;
  Ball() { arb_init(x); }
  Ball(const Ball& o) { arb_init(x); arb_set(x, o.x); }
  Ball& operator=(const Ball& o) { arb_set(x, o.x); return *this; }
  ~Ball() { arb_clear(x); }
  arb_ptr p() { return x; }
  arb_srcptr p() const { return x; }
};

void set_mpq(arb_t out, const mpq_class& q, slong prec) {
  fmpq_t f;
  fmpq_init(f);
  fmpq_set_mpq(f, q.get_mpq_t());
  arb_set_fmpq(out, f, prec);
  fmpq_clear(f);
}

// The ball containing [lo, hi] (lo, hi exact doubles).
void set_interval(arb_t out, double lo, double hi, slong prec) {
  arf_t a, b;
  arf_init(a);
  arf_init(b);
  arf_set_d(a, lo);
  arf_set_d(b, hi);
  arb_set_interval_arf(out, a, b, prec);
  arf_clear(a);
  arf_clear(b);
}

double lower_d(const arb_t x) {
  arf_t t;
  arf_init(t);
  arb_get_lbound_arf(t, x, 53);
  double d = arf_get_d(t, ARF_RND_FLOOR);
  arf_clear(t);
  return d;
}
double upper_d(const arb_t x) {
  arf_t t;
  arf_init(t);
  arb_get_ubound_arf(t, x, 53);
  double d = arf_get_d(t, ARF_RND_CEIL);
  arf_clear(t);
  return d;
}
double mid_d(const arb_t x) { return arf_get_d(arb_midref(x), ARF_RND_NEAR); }

// K strictly inside X (the open ball).
bool strictly_inside(const arb_t K, const arb_t X) {
  if (!arb_is_finite(K)) return false;
  arf_t klo, khi, xlo, xhi;
  arf_init(klo); arf_init(khi); arf_init(xlo); arf_init(xhi);
  arb_get_lbound_arf(klo, K, ARF_PREC_EXACT);
  arb_get_ubound_arf(khi, K, ARF_PREC_EXACT);
  // Exact endpoints of X: mid -+ rad with rad converted exactly.
  arf_t r;
  arf_init(r);
  arf_set_mag(r, arb_radref(X));
  arf_sub(xlo, arb_midref(X), r, ARF_PREC_EXACT, ARF_RND_DOWN);
  arf_add(xhi, arb_midref(X), r, ARF_PREC_EXACT, ARF_RND_DOWN);
  bool ok = arf_cmp(klo, xlo) > 0 && arf_cmp(khi, xhi) < 0;
  arf_clear(r);
  arf_clear(klo); arf_clear(khi); arf_clear(xlo); arf_clear(xhi);
  return ok;
}

// ---------------------------------------------------------------------------------------------
// Truncated bivariate Taylor jets: c(i, j) is the coefficient of dtheta^i dalpha^j, i + j <= 4.
// A jet "at a box" holds balls that contain the true Taylor coefficients at every point of it.
constexpr int kMaxOrder = 4;
constexpr int kCoeffs = 15;
inline int idx(int i, int j) { int k = i + j; return k * (k + 1) / 2 + j; }

struct Jet {
  arb_struct c[kCoeffs];
  int ord = kMaxOrder;
  Jet() { for (auto& a : c) arb_init(&a); }
  ~Jet() { for (auto& a : c) arb_clear(&a); }
  Jet(const Jet&) = delete;
  Jet& operator=(const Jet&) = delete;
  arb_ptr at(int i, int j) { return &c[idx(i, j)]; }
  arb_srcptr at(int i, int j) const { return &c[idx(i, j)]; }
  void zero(int o) { ord = o; for (auto& a : c) arb_zero(&a); }
};

void jet_dtheta(Jet& out, const Jet& x) {
  out.zero(x.ord - 1);
  for (int k = 0; k <= out.ord; ++k)
    for (int j = 0; j <= k; ++j) {
      int i = k - j;
      arb_mul_si(out.at(i, j), x.at(i + 1, j), i + 1, 1000);
    }
}
void jet_dalpha(Jet& out, const Jet& x) {
  out.zero(x.ord - 1);
  for (int k = 0; k <= out.ord; ++k)
    for (int j = 0; j <= k; ++j) {
      int i = k - j;
      arb_mul_si(out.at(i, j), x.at(i, j + 1), j + 1, 1000);
    }
}
// out = x*y - z*w truncated at order `ord` (out must not alias the inputs).
void jet_mul_sub(Jet& out, const Jet& x, const Jet& y, const Jet& z, const Jet& w, int ord, slong prec) {
  out.zero(ord);
  for (int k = 0; k <= ord; ++k)
    for (int j = 0; j <= k; ++j) {
      int i = k - j;
      arb_ptr o = out.at(i, j);
      for (int i1 = 0; i1 <= i; ++i1)
        for (int j1 = 0; j1 <= j; ++j1) {
          arb_addmul(o, x.at(i1, j1), y.at(i - i1, j - j1), prec);
          arb_submul(o, z.at(i1, j1), w.at(i - i1, j - j1), prec);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The pose map. With phi in {theta1, alpha, theta1 - alpha},
//   f2 = L1^2 + d1^2 + a2^2 - 2 a2 L1 cos(theta1) - 2 a2 d1 cos(alpha) + 2 L1 d1 cos(theta1 - alpha)
//   f3 = L1^2 + d3^2 + |A3|^2 - 2 L1 (a3x cos theta1 + a3y sin theta1)
//        - 2 (a3x p + a3y q) cos(alpha) + 2 (a3x q - a3y p) sin(alpha)
//        + 2 L1 (p cos(theta1 - alpha) + q sin(theta1 - alpha))
// (expanding |B_i - A_i|^2 with B1 = L1 e(theta1), B2 = B1 + d1 e(alpha), B3 = B1 + R(alpha)(p, q)).
struct Term {  // C cos(m theta + n alpha) + S sin(m theta + n alpha)
  Ball C, S;
};
constexpr int kM[3] = {1, 0, 1}, kN[3] = {0, 1, -1};  // phi = theta1, alpha, theta1 - alpha

// The coefficients of f2 and f3 for L1 in a ball (or their derivatives in L1).
struct Coefs {
  Ball K2, K3;
  Term f2[3], f3[3];
};

struct Values {
  Jet g;         // order 3
  Jet h[2];      // order 2: h[0] = grad g . (b, -a), h[1] = grad g . (d, -c)
  Ball f2, f3;   // values
  Ball a, b, c, d;
};

class PoseMap {
 public:
  PoseMap(const Geometry& geo, const mpq_class& L_lo, const mpq_class& L_hi, slong prec)
      : prec_(prec), interval_(L_lo != L_hi) {
    Ball L, lo, hi, Lm;
    set_mpq(lo.p(), L_lo, prec);
    set_mpq(hi.p(), L_hi, prec);
    arb_union(L.p(), lo.p(), hi.p(), prec);
    set_mpq(Lm.p(), mpq_class((L_lo + L_hi) / 2), prec);
    arb_sub(dL_.p(), L.p(), Lm.p(), prec);
    make(iv_, geo, L, false);
    make(mid_, geo, Lm, false);
    make(dcoef_, geo, L, true);
  }
  bool interval() const { return interval_; }

  // All quantities at the box (theta in T, alpha in A), for every L1 of the interval
  // (a naive interval evaluation in L1).
  void evaluate(Values& v, const arb_t T, const arb_t A) { eval(v, nullptr, iv_, T, A); }

  // The same at a point (or small box) with the L1 dependence in mean-value form:
  // c(y, L) in c(y, Lm) + dc/dL(y, [L]) (L - Lm) for every Taylor coefficient c.
  void evaluate_tight(Values& v, const arb_t T, const arb_t A) {
    if (!interval_) return eval(v, nullptr, iv_, T, A);
    eval(v, nullptr, mid_, T, A);
    eval(scratch_, &dv_, iv_, T, A);
    auto fix = [&](Jet& x, const Jet& dx) {
      for (int k = 0; k <= x.ord; ++k)
        for (int j = 0; j <= k; ++j) arb_addmul(x.at(k - j, j), dx.at(k - j, j), dL_.p(), prec_);
    };
    fix(v.g, dv_.g);
    fix(v.h[0], dv_.h[0]);
    fix(v.h[1], dv_.h[1]);
    arb_addmul(v.f2.p(), dv_.f2.p(), dL_.p(), prec_);
    arb_addmul(v.f3.p(), dv_.f3.p(), dL_.p(), prec_);
    arb_addmul(v.a.p(), dv_.a.p(), dL_.p(), prec_);
    arb_addmul(v.b.p(), dv_.b.p(), dL_.p(), prec_);
    arb_addmul(v.c.p(), dv_.c.p(), dL_.p(), prec_);
    arb_addmul(v.d.p(), dv_.d.p(), dL_.p(), prec_);
  }

 private:
  //   f2 = L1^2 + d1^2 + a2^2 - 2 a2 L1 cos(theta1) - 2 a2 d1 cos(alpha) + 2 L1 d1 cos(theta1 - alpha)
  //   f3 = L1^2 + d3^2 + |A3|^2 - 2 L1 (a3x cos theta1 + a3y sin theta1)
  //        - 2 (a3x p + a3y q) cos(alpha) + 2 (a3x q - a3y p) sin(alpha)
  //        + 2 L1 (p cos(theta1 - alpha) + q sin(theta1 - alpha))
  // (expanding |B_i - A_i|^2 with B1 = L1 e(theta1), B2 = B1 + d1 e(alpha),
  // B3 = B1 + R(alpha)(p, q)). With derivative = true: the coefficients' derivatives in L1.
  void make(Coefs& cf, const Geometry& geo, const Ball& L, bool derivative) {
    const slong prec = prec_;
    Ball t, a2, a3x, a3y, d1, p, q, q2, one;
    set_mpq(a2.p(), geo.a2(), prec);
    set_mpq(a3x.p(), geo.a3x(), prec);
    set_mpq(a3y.p(), geo.a3y(), prec);
    set_mpq(d1.p(), geo.d1(), prec);
    set_mpq(p.p(), geo.p(), prec);
    set_mpq(q2.p(), geo.q_squared(), prec);
    if (geo.q_squared() == 0)
      arb_zero(q.p());
    else
      arb_sqrt(q.p(), q2.p(), prec);  // q >= 0: the paper's orientation
    // "l" multiplies the terms linear in L1: L1 itself, or 1 for the derivative.
    Ball l;
    if (derivative) arb_one(l.p()); else arb_set(l.p(), L.p());
    if (derivative) {
      arb_mul_2exp_si(cf.K2.p(), L.p(), 1);
      arb_set(cf.K3.p(), cf.K2.p());
    } else {
      Ball L2;
      arb_sqr(L2.p(), L.p(), prec);
      set_mpq(cf.K2.p(), geo.d1() * geo.d1() + geo.a2() * geo.a2(), prec);
      arb_add(cf.K2.p(), cf.K2.p(), L2.p(), prec);
      set_mpq(cf.K3.p(), geo.d3() * geo.d3() + geo.a3x() * geo.a3x() + geo.a3y() * geo.a3y(), prec);
      arb_add(cf.K3.p(), cf.K3.p(), L2.p(), prec);
    }
    // theta1 terms (linear in L1)
    arb_mul(t.p(), a2.p(), l.p(), prec); arb_mul_si(cf.f2[0].C.p(), t.p(), -2, prec);
    arb_zero(cf.f2[0].S.p());
    arb_mul(t.p(), a3x.p(), l.p(), prec); arb_mul_si(cf.f3[0].C.p(), t.p(), -2, prec);
    arb_mul(t.p(), a3y.p(), l.p(), prec); arb_mul_si(cf.f3[0].S.p(), t.p(), -2, prec);
    // alpha terms (independent of L1)
    if (derivative) {
      arb_zero(cf.f2[1].C.p());
      arb_zero(cf.f3[1].C.p());
      arb_zero(cf.f3[1].S.p());
    } else {
      arb_mul(t.p(), a2.p(), d1.p(), prec); arb_mul_si(cf.f2[1].C.p(), t.p(), -2, prec);
      arb_mul(t.p(), a3x.p(), p.p(), prec);
      arb_addmul(t.p(), a3y.p(), q.p(), prec);
      arb_mul_si(cf.f3[1].C.p(), t.p(), -2, prec);
      arb_mul(t.p(), a3x.p(), q.p(), prec);
      arb_submul(t.p(), a3y.p(), p.p(), prec);
      arb_mul_si(cf.f3[1].S.p(), t.p(), 2, prec);
    }
    arb_zero(cf.f2[1].S.p());
    // theta1 - alpha terms (linear in L1)
    arb_mul(t.p(), l.p(), d1.p(), prec); arb_mul_si(cf.f2[2].C.p(), t.p(), 2, prec);
    arb_zero(cf.f2[2].S.p());
    arb_mul(t.p(), l.p(), p.p(), prec); arb_mul_si(cf.f3[2].C.p(), t.p(), 2, prec);
    arb_mul(t.p(), l.p(), q.p(), prec); arb_mul_si(cf.f3[2].S.p(), t.p(), 2, prec);
  }

  // Evaluates with the coefficients cf; with dv != nullptr also the L1-derivatives of every
  // quantity (product rule through the same formulas, the f-jets' derivatives from dcoef_).
  void eval(Values& v, Values* dv, const Coefs& cf, const arb_t T, const arb_t A) {
    const slong prec = prec_;
    arb_t phi[3], s[3], c[3];
    for (int i = 0; i < 3; ++i) { arb_init(phi[i]); arb_init(s[i]); arb_init(c[i]); }
    arb_set(phi[0], T);
    arb_set(phi[1], A);
    arb_sub(phi[2], T, A, prec);
    for (int i = 0; i < 3; ++i) arb_sin_cos(s[i], c[i], phi[i], prec);
    build(F2_, cf.K2, cf.f2, s, c);
    build(F3_, cf.K3, cf.f3, s, c);
    if (dv) {
      build(F2L_, dcoef_.K2, dcoef_.f2, s, c);
      build(F3L_, dcoef_.K3, dcoef_.f3, s, c);
    }
    for (int i = 0; i < 3; ++i) { arb_clear(phi[i]); arb_clear(s[i]); arb_clear(c[i]); }

    jet_dtheta(a_, F2_);
    jet_dalpha(b_, F2_);
    jet_dtheta(c_, F3_);
    jet_dalpha(d_, F3_);
    jet_mul_sub(v.g, a_, d_, b_, c_, 3, prec);  // g = a d - b c
    jet_dtheta(gt_, v.g);
    jet_dalpha(ga_, v.g);
    jet_mul_sub(v.h[0], gt_, b_, ga_, a_, 2, prec);  // grad g . (b, -a)
    jet_mul_sub(v.h[1], gt_, d_, ga_, c_, 2, prec);  // grad g . (d, -c)
    arb_set(v.f2.p(), F2_.at(0, 0));
    arb_set(v.f3.p(), F3_.at(0, 0));
    arb_set(v.a.p(), a_.at(0, 0));
    arb_set(v.b.p(), b_.at(0, 0));
    arb_set(v.c.p(), c_.at(0, 0));
    arb_set(v.d.p(), d_.at(0, 0));
    if (!dv) return;
    jet_dtheta(aL_, F2L_);
    jet_dalpha(bL_, F2L_);
    jet_dtheta(cL_, F3L_);
    jet_dalpha(dL_j_, F3L_);
    // g_L = a_L d + a d_L - b_L c - b c_L
    jet_mul_sub(t1_, aL_, d_, bL_, c_, 3, prec);
    jet_mul_sub(t2_, a_, dL_j_, b_, cL_, 3, prec);
    jet_add(dv->g, t1_, t2_, prec);
    jet_dtheta(gtL_, dv->g);
    jet_dalpha(gaL_, dv->g);
    // h1_L = gt_L b + gt b_L - ga_L a - ga a_L ; h2_L likewise with (d, c)
    jet_mul_sub(t1_, gtL_, b_, gaL_, a_, 2, prec);
    jet_mul_sub(t2_, gt_, bL_, ga_, aL_, 2, prec);
    jet_add(dv->h[0], t1_, t2_, prec);
    jet_mul_sub(t1_, gtL_, d_, gaL_, c_, 2, prec);
    jet_mul_sub(t2_, gt_, dL_j_, ga_, cL_, 2, prec);
    jet_add(dv->h[1], t1_, t2_, prec);
    arb_set(dv->f2.p(), F2L_.at(0, 0));
    arb_set(dv->f3.p(), F3L_.at(0, 0));
    arb_set(dv->a.p(), aL_.at(0, 0));
    arb_set(dv->b.p(), bL_.at(0, 0));
    arb_set(dv->c.p(), cL_.at(0, 0));
    arb_set(dv->d.p(), dL_j_.at(0, 0));
  }

  static void jet_add(Jet& out, const Jet& x, const Jet& y, slong prec) {
    out.zero(std::min(x.ord, y.ord));
    for (int k = 0; k <= out.ord; ++k)
      for (int j = 0; j <= k; ++j) arb_add(out.at(k - j, j), x.at(k - j, j), y.at(k - j, j), prec);
  }

  void build(Jet& F, const Ball& K, const Term* terms, arb_t* s, arb_t* c) {
    const slong prec = prec_;
    static const int fact[5] = {1, 1, 2, 6, 24};
    F.zero(kMaxOrder);
    arb_set(F.at(0, 0), K.p());
    Ball D[5], t;
    for (int e = 0; e < 3; ++e) {
      const Term& tm = terms[e];
      const int m = kM[e], n = kN[e];
      // D_k = k-th derivative of C cos + S sin at phi.
      arb_mul(D[0].p(), tm.C.p(), c[e], prec);
      arb_addmul(D[0].p(), tm.S.p(), s[e], prec);
      arb_mul(D[1].p(), tm.S.p(), c[e], prec);
      arb_submul(D[1].p(), tm.C.p(), s[e], prec);
      arb_neg(D[2].p(), D[0].p());
      arb_neg(D[3].p(), D[1].p());
      arb_set(D[4].p(), D[0].p());
      for (int k = 0; k <= kMaxOrder; ++k)
        for (int j = 0; j <= k; ++j) {
          int i = k - j;
          if ((m == 0 && i > 0) || (n == 0 && j > 0)) continue;
          int sign = ((m < 0 && (i & 1)) ? -1 : 1) * ((n < 0 && (j & 1)) ? -1 : 1);
          // Taylor coefficient: m^i n^j D_{i+j} / (i! j!).
          arb_div_si(t.p(), D[k].p(), fact[i] * fact[j], prec);
          if (sign < 0) arb_neg(t.p(), t.p());
          arb_add(F.at(i, j), F.at(i, j), t.p(), prec);
        }
    }
  }

  slong prec_;
  bool interval_;
  Ball dL_;  // L - Lm
  Coefs iv_, mid_, dcoef_;
  Values scratch_, dv_;
  Jet F2_, F3_, a_, b_, c_, d_, gt_, ga_;
  Jet F2L_, F3L_, aL_, bL_, cL_, dL_j_, gtL_, gaL_, t1_, t2_;
};

// The gradient of the function with point jet `p` (at y) and box jet `b` (on X) over the box,
// naive (from b) intersected with grad(y) + Hessian(X) (X - y).
void centred_gradient(Ball out[2], const Jet& p, const Jet& b, const arb_t d0, const arb_t d1, slong prec) {
  Ball t, h;
  // d/dtheta: c10; its derivatives: 2 c20 (theta), c11 (alpha)
  arb_set(t.p(), p.at(1, 0));
  arb_mul_2exp_si(h.p(), b.at(2, 0), 1);
  arb_addmul(t.p(), h.p(), d0, prec);
  arb_addmul(t.p(), b.at(1, 1), d1, prec);
  if (!arb_intersection(out[0].p(), t.p(), b.at(1, 0), prec)) arb_set(out[0].p(), b.at(1, 0));
  // d/dalpha: c01; its derivatives: c11 (theta), 2 c02 (alpha)
  arb_set(t.p(), p.at(0, 1));
  arb_addmul(t.p(), b.at(1, 1), d0, prec);
  arb_mul_2exp_si(h.p(), b.at(0, 2), 1);
  arb_addmul(t.p(), h.p(), d1, prec);
  if (!arb_intersection(out[1].p(), t.p(), b.at(0, 1), prec)) arb_set(out[1].p(), b.at(0, 1));
}

// Range of the function over the box by its second-order Taylor form around y.
void taylor2(arb_t out, const Jet& p, const Jet& b, const arb_t d0, const arb_t d1, slong prec) {
  Ball u;
  arb_set(out, p.at(0, 0));
  arb_addmul(out, p.at(1, 0), d0, prec);
  arb_addmul(out, p.at(0, 1), d1, prec);
  arb_sqr(u.p(), d0, prec);
  arb_addmul(out, b.at(2, 0), u.p(), prec);
  arb_mul(u.p(), d0, d1, prec);
  arb_addmul(out, b.at(1, 1), u.p(), prec);
  arb_sqr(u.p(), d1, prec);
  arb_addmul(out, b.at(0, 2), u.p(), prec);
}

// ---------------------------------------------------------------------------------------------
struct Box {
  double t_lo, t_hi, a_lo, a_hi;
  int depth;
};

struct Solution {
  Ball T[2];  // tight enclosure (for every L1)
  Ball U[2];  // uniqueness region of the zero of (g, h_row)
  int row;
};

class Solver {
 public:
  Solver(const Geometry& geo, const mpq_class& L_lo, const mpq_class& L_hi, const BoxCuspOptions& opt)
      : opt_(opt), prec_(std::max<long>(opt.precision_bits, 53)), map_(geo, L_lo, L_hi, prec_) {
    arb_const_pi(twopi_.p(), prec_);
    arb_mul_2exp_si(twopi_.p(), twopi_.p(), 1);
  }

  BoxCuspResult run();

 private:
  enum class Kraw { Success, Empty, Fail };

  // Krawczyk operator of (g, h_row) on the box (X0, X1); K receives the image.
  Kraw krawczyk(const arb_t X0, const arb_t X1, int row, Ball K[2]);
  // Validates and records the zero proved unique in X by a Krawczyk success. Returns false with
  // `reason` when the zero cannot be shown to be a cusp (then the caller subdivides).
  bool record(const arb_t X0, const arb_t X1, int row, std::string* reason);
  // Is the ball box B (shifted by 2 pi k) inside a known uniqueness region?
  bool inside_known(const arb_t B0, const arb_t B1);
  // vp_ at the midpoint and vb_ on the box (kept while the box does not change).
  void eval_box(const arb_t X0, const arb_t X1) {
    if (cache_valid_ && arb_equal(cache_[0].p(), X0) && arb_equal(cache_[1].p(), X1)) return;
    Ball y0, y1;
    arb_get_mid_arb(y0.p(), X0);
    arb_get_mid_arb(y1.p(), X1);
    map_.evaluate_tight(vp_, y0.p(), y1.p());
    map_.evaluate_tight(vb_, X0, X1);
    arb_set(cache_[0].p(), X0);
    arb_set(cache_[1].p(), X1);
    cache_valid_ = true;
  }
  void fail(const std::string& why) {
    if (why_.empty()) why_ = why;
  }
  static std::string box_text(const Box& b) {
    std::ostringstream s;
    s.precision(17);
    s << "theta1 in [" << b.t_lo << ", " << b.t_hi << "], alpha in [" << b.a_lo << ", " << b.a_hi << "]";
    return s.str();
  }

  const BoxCuspOptions& opt_;
  slong prec_;
  PoseMap map_;
  Ball twopi_;
  Values vp_, vb_;  // scratch: point and box evaluations
  Ball cache_[2];   // the box vp_, vb_ belong to
  bool cache_valid_ = false;
  std::vector<Solution> sols_;
  std::string why_;
  bool ambiguous_ = false;
  long kraw_ok_ = 0;
  double last_spread_ = 0;  // radius of C G(y, [L1]) in the last Krawczyk call
};

Solver::Kraw Solver::krawczyk(const arb_t X0, const arb_t X1, int row, Ball K[2]) {
  const slong prec = prec_;
  Ball y0, y1;
  arb_get_mid_arb(y0.p(), X0);
  arb_get_mid_arb(y1.p(), X1);
  eval_box(X0, X1);
  const Jet& hp = vp_.h[row - 1];
  double j11 = mid_d(vp_.g.at(1, 0)), j12 = mid_d(vp_.g.at(0, 1));
  double j21 = mid_d(hp.at(1, 0)), j22 = mid_d(hp.at(0, 1));
  double det = j11 * j22 - j12 * j21;
  if (!std::isfinite(det) || det == 0) return Kraw::Fail;
  double C[2][2] = {{j22 / det, -j12 / det}, {-j21 / det, j11 / det}};
  if (!std::isfinite(C[0][0] + C[0][1] + C[1][0] + C[1][1])) return Kraw::Fail;
  Ball G[2], CG;
  arb_set(G[0].p(), vp_.g.at(0, 0));
  arb_set(G[1].p(), hp.at(0, 0));
  const Jet& hb = vb_.h[row - 1];
  Ball dx[2], m, Cij;
  arb_sub(dx[0].p(), X0, y0.p(), prec);
  arb_sub(dx[1].p(), X1, y1.p(), prec);
  // Interval Jacobian of (g, h) on the box: naive, intersected with the centred form
  // grad(y) + Hessian(X) (X - y).
  Ball Jb[2][2];
  centred_gradient(Jb[0], vp_.g, vb_.g, dx[0].p(), dx[1].p(), prec);
  centred_gradient(Jb[1], hp, hb, dx[0].p(), dx[1].p(), prec);
  arb_srcptr J[2][2] = {{Jb[0][0].p(), Jb[0][1].p()}, {Jb[1][0].p(), Jb[1][1].p()}};
  const arb_srcptr y[2] = {y0.p(), y1.p()};
  const arb_srcptr X[2] = {X0, X1};
  bool empty = false;
  last_spread_ = 0;
  for (int i = 0; i < 2; ++i) {
    arb_zero(CG.p());
    for (int j = 0; j < 2; ++j) {
      arb_set_d(Cij.p(), C[i][j]);
      arb_addmul(CG.p(), Cij.p(), G[j].p(), prec);
    }
    last_spread_ = std::max(last_spread_, mag_get_d(arb_radref(CG.p())));
    arb_sub(K[i].p(), y[i], CG.p(), prec);
    for (int j = 0; j < 2; ++j) {
      // m = delta_ij - sum_k C_ik J_kj
      arb_set_si(m.p(), i == j ? 1 : 0);
      for (int k = 0; k < 2; ++k) {
        arb_set_d(Cij.p(), C[i][k]);
        arb_submul(m.p(), Cij.p(), J[k][j], prec);
      }
      arb_addmul(K[i].p(), m.p(), dx[j].p(), prec);
    }
    if (!arb_overlaps(K[i].p(), X[i])) empty = true;
  }
  if (empty) return Kraw::Empty;
  if (strictly_inside(K[0].p(), X0) && strictly_inside(K[1].p(), X1)) return Kraw::Success;
  return Kraw::Fail;
}

bool Solver::inside_known(const arb_t B0, const arb_t B1) {
  Ball s0, s1;
  for (const Solution& S : sols_)
    for (int k0 = -1; k0 <= 1; ++k0)
      for (int k1 = -1; k1 <= 1; ++k1) {
        arb_mul_si(s0.p(), twopi_.p(), k0, prec_);
        arb_add(s0.p(), s0.p(), B0, prec_);
        arb_mul_si(s1.p(), twopi_.p(), k1, prec_);
        arb_add(s1.p(), s1.p(), B1, prec_);
        if (arb_contains(S.U[0].p(), s0.p()) && arb_contains(S.U[1].p(), s1.p())) return true;
      }
  return false;
}

bool Solver::record(const arb_t X0, const arb_t X1, int row, std::string* reason) {
  const slong prec = prec_;
  Solution S;
  S.row = row;
  arb_set(S.T[0].p(), X0);
  arb_set(S.T[1].p(), X1);
  // Tighten: T <- K(T) ∩ T (every zero in T stays in K(T)).
  Ball K[2];
  for (int it = 0; it < 100; ++it) {
    double w_before = mag_get_d(arb_radref(S.T[0].p())) + mag_get_d(arb_radref(S.T[1].p()));
    Kraw k = krawczyk(S.T[0].p(), S.T[1].p(), row, K);
    if (k == Kraw::Empty) {  // cannot happen after a success on a superset; be safe
      *reason = "Krawczyk image left its box while tightening";
      return false;
    }
    for (int i = 0; i < 2; ++i)
      if (!arb_intersection(S.T[i].p(), S.T[i].p(), K[i].p(), prec)) {
        *reason = "empty intersection while tightening";
        return false;
      }
    double w_after = mag_get_d(arb_radref(S.T[0].p())) + mag_get_d(arb_radref(S.T[1].p()));
    if (w_after > 0.9 * w_before) break;  // converged (quadratically, once small)
  }
  // The zero is a cusp: kernel row nonzero, L2 > 0, L3 > 0 on T (for every L1).
  cache_valid_ = false;
  map_.evaluate_tight(vb_, S.T[0].p(), S.T[1].p());
  const bool row_ok = row == 1 ? !(arb_contains_zero(vb_.a.p()) && arb_contains_zero(vb_.b.p()))
                               : !(arb_contains_zero(vb_.c.p()) && arb_contains_zero(vb_.d.p()));
  if (!row_ok) {
    *reason = "a zero of (g, h) where row " + std::to_string(row) + " of dF cannot be shown nonzero";
    return false;
  }
  if (!arb_is_positive(vb_.f2.p()) || !arb_is_positive(vb_.f3.p())) {
    *reason = "a solution box cannot be separated from a point with L2 = 0 or L3 = 0";
    return false;
  }
  // Uniqueness region centred on the zero (so that a neighbour's copy falls inside it).
  double c0 = mid_d(S.T[0].p()), c1 = mid_d(S.T[1].p());
  double tr = std::max(mag_get_d(arb_radref(S.T[0].p())), mag_get_d(arb_radref(S.T[1].p())));
  double r = std::max(mag_get_d(arb_radref(X0)), mag_get_d(arb_radref(X1)));
  bool have_u = false;
  for (int tries = 0; tries < 30 && r > 4 * tr; ++tries, r *= 0.5) {
    set_interval(S.U[0].p(), c0 - r, c0 + r, prec);
    set_interval(S.U[1].p(), c1 - r, c1 + r, prec);
    if (!arb_contains(S.U[0].p(), S.T[0].p()) || !arb_contains(S.U[1].p(), S.T[1].p())) continue;
    if (krawczyk(S.U[0].p(), S.U[1].p(), row, K) == Kraw::Success) {
      have_u = true;
      break;
    }
  }
  if (!have_u) {
    arb_set(S.U[0].p(), X0);
    arb_set(S.U[1].p(), X1);
  }
  // Merge with the known cusps (torus: compare modulo 2 pi in each coordinate).
  Ball s0, s1;
  bool overlap = false;
  for (const Solution& E : sols_)
    for (int k0 = -1; k0 <= 1; ++k0)
      for (int k1 = -1; k1 <= 1; ++k1) {
        arb_mul_si(s0.p(), twopi_.p(), k0, prec);
        arb_add(s0.p(), s0.p(), S.T[0].p(), prec);
        arb_mul_si(s1.p(), twopi_.p(), k1, prec);
        arb_add(s1.p(), s1.p(), S.T[1].p(), prec);
        // Each cusp is a zero of both (g, h_1) and (g, h_2), so E's uniqueness applies.
        if (arb_contains(E.U[0].p(), s0.p()) && arb_contains(E.U[1].p(), s1.p())) return true;
        Ball f0, f1;  // E.T shifted by -2 pi k
        arb_mul_si(f0.p(), twopi_.p(), -k0, prec);
        arb_add(f0.p(), f0.p(), E.T[0].p(), prec);
        arb_mul_si(f1.p(), twopi_.p(), -k1, prec);
        arb_add(f1.p(), f1.p(), E.T[1].p(), prec);
        if (arb_contains(S.U[0].p(), f0.p()) && arb_contains(S.U[1].p(), f1.p())) return true;
        if (arb_overlaps(E.T[0].p(), s0.p()) && arb_overlaps(E.T[1].p(), s1.p())) overlap = true;
      }
  if (overlap) {
    ambiguous_ = true;
    fail("two certified cusp enclosures overlap but neither lies in the other's uniqueness region");
  }
  sols_.push_back(S);
  return true;
}

BoxCuspResult Solver::run() {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  BoxCuspResult res;
  const slong prec = prec_;

  // The domain [-P, P]^2 with P the double just above pi: it covers a full period, and the
  // duplicates this overlap can create are merged modulo 2 pi.
  const double P = std::nextafter(M_PI, 4.0);
  {
    Ball pi, Pb;
    arb_const_pi(pi.p(), prec);
    arb_set_d(Pb.p(), P);
    if (!arb_lt(pi.p(), Pb.p())) {
      res.why = "internal: the domain bound is not above pi";
      return res;
    }
  }
  const int N = std::max(1, opt_.initial_grid);
  std::vector<double> e(N + 1);
  for (int i = 0; i <= N; ++i) e[i] = -P + (2 * P) * i / N;
  e[0] = -P;
  e[N] = P;
  std::deque<Box> queue;  // breadth first: large boxes (and their proofs) come first
  for (int i = N - 1; i >= 0; --i)
    for (int j = N - 1; j >= 0; --j) queue.push_back(Box{e[i], e[i + 1], e[j], e[j + 1], 0});

  Ball X0, X1, y0, y1, dx0, dx1, t;
  bool budget_hit = false;
  while (!queue.empty()) {
    Box bx = queue.front();
    queue.pop_front();
    ++res.boxes;
    res.max_depth = std::max(res.max_depth, bx.depth);
    if (res.boxes > opt_.max_boxes) {
      budget_hit = true;
      fail("box budget exhausted (" + std::to_string(opt_.max_boxes) + " boxes)");
      break;
    }
    if ((res.boxes & 63) == 0) {
      double ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
      if (ms > opt_.time_budget_ms) {
        budget_hit = true;
        fail("time budget exhausted (" + std::to_string(opt_.time_budget_ms) + " ms)");
        break;
      }
    }
    set_interval(X0.p(), bx.t_lo, bx.t_hi, prec);
    set_interval(X1.p(), bx.a_lo, bx.a_hi, prec);
    if (inside_known(X0.p(), X1.p())) continue;  // its only possible cusp is already recorded

    // Exclusion: g, h_1 or h_2 certainly nonzero on the box (for every L1).
    arb_get_mid_arb(y0.p(), X0.p());
    arb_get_mid_arb(y1.p(), X1.p());
    arb_sub(dx0.p(), X0.p(), y0.p(), prec);
    arb_sub(dx1.p(), X1.p(), y1.p(), prec);
    eval_box(X0.p(), X1.p());
    bool excluded = !arb_contains_zero(vb_.g.at(0, 0));
    if (!excluded) {
      taylor2(t.p(), vp_.g, vb_.g, dx0.p(), dx1.p(), prec);
      excluded = !arb_contains_zero(t.p());
    }
    for (int r = 0; r < 2 && !excluded; ++r) {
      if (!arb_contains_zero(vb_.h[r].at(0, 0))) { excluded = true; break; }
      taylor2(t.p(), vp_.h[r], vb_.h[r], dx0.p(), dx1.p(), prec);
      if (!arb_contains_zero(t.p())) excluded = true;
    }
    if (excluded) {
      ++res.excluded;
      continue;
    }

    const double wt = bx.t_hi - bx.t_lo, wa = bx.a_hi - bx.a_lo;
    bool resolved = false;
    std::string reason;
    // How far a zero of (g, h_r) can move across the L1 interval, as seen by the Krawczyk calls
    // on the box (the smaller over both rows: the box is hopeless only if it is for both).
    double spread = 0;
    bool spread_set = false;
    if (std::max(wt, wa) <= opt_.krawczyk_width) {
      // Row order: a row certainly nonzero on the box first.
      const bool r1 = !(arb_contains_zero(vb_.a.p()) && arb_contains_zero(vb_.b.p()));
      const bool r2 = !(arb_contains_zero(vb_.c.p()) && arb_contains_zero(vb_.d.p()));
      int rows[2] = {1, 2};
      if (r2 && !r1) std::swap(rows[0], rows[1]);
      Ball K[2], Z0, Z1;
      for (int inflate = 0; inflate < 2 && !resolved; ++inflate) {
        if (inflate == 0) {
          arb_set(Z0.p(), X0.p());
          arb_set(Z1.p(), X1.p());
        } else {  // the zero may sit on the box's edge: try a 1.5x box around it
          set_interval(Z0.p(), bx.t_lo - 0.25 * wt, bx.t_hi + 0.25 * wt, prec);
          set_interval(Z1.p(), bx.a_lo - 0.25 * wa, bx.a_hi + 0.25 * wa, prec);
        }
        for (int ri = 0; ri < 2 && !resolved; ++ri) {
          Kraw k = krawczyk(Z0.p(), Z1.p(), rows[ri], K);
          if (inflate == 0) {
            spread = spread_set ? std::min(spread, last_spread_) : last_spread_;
            spread_set = true;
          }
          if (k == Kraw::Empty) {  // no zero in Z, which contains the box
            ++res.excluded;
            resolved = true;
          } else if (k == Kraw::Success) {
            ++kraw_ok_;
            // Z contains the box, so the box's only possible cusp is Z's zero.
            if (record(Z0.p(), Z1.p(), rows[ri], &reason)) resolved = true;
          }
        }
      }
    }
    if (resolved) continue;
    if (map_.interval() && spread > std::max(wt, wa) && std::max(wt, wa) < opt_.krawczyk_width / 16) {
      // The image C G(y, [L1]) alone is wider than the box: neither this box nor its parts can
      // pass Krawczyk for the whole L1 interval (the zero moves by more than the box).
      ++res.unresolved;
      res.interval_too_wide = true;
      fail("the L1 interval is too wide: a solution of the cusp equations moves by more than the box " +
           box_text(bx) + " across it");
      if (!opt_.keep_going) break;
      continue;
    }
    if (std::max(wt, wa) < opt_.min_width) {
      ++res.unresolved;
      fail("undecided box at the minimum width: " + box_text(bx) + (reason.empty() ? "" : " (" + reason + ")"));
      if (!opt_.keep_going) break;
      continue;
    }
    if (wt >= wa) {
      double m = 0.5 * (bx.t_lo + bx.t_hi);
      queue.push_back(Box{m, bx.t_hi, bx.a_lo, bx.a_hi, bx.depth + 1});
      queue.push_back(Box{bx.t_lo, m, bx.a_lo, bx.a_hi, bx.depth + 1});
    } else {
      double m = 0.5 * (bx.a_lo + bx.a_hi);
      queue.push_back(Box{bx.t_lo, bx.t_hi, m, bx.a_hi, bx.depth + 1});
      queue.push_back(Box{bx.t_lo, bx.t_hi, bx.a_lo, m, bx.depth + 1});
    }
  }
  res.unresolved += long(queue.size());  // left when a budget ran out or on an early stop

  // Report: tight boxes shifted so that their midpoints lie in [-pi, pi].
  for (const Solution& S : sols_) {
    BoxCusp c;
    c.kernel_row = S.row;
    Ball s[2];
    for (int i = 0; i < 2; ++i) {
      double m = mid_d(S.T[i].p());
      long k = 0;
      if (m > M_PI) k = -1;
      if (m < -M_PI) k = 1;
      arb_mul_si(s[i].p(), twopi_.p(), k, prec);
      arb_add(s[i].p(), s[i].p(), S.T[i].p(), prec);
    }
    c.theta1_lo = lower_d(s[0].p());
    c.theta1_hi = upper_d(s[0].p());
    c.alpha_lo = lower_d(s[1].p());
    c.alpha_hi = upper_d(s[1].p());
    res.cusps.push_back(c);
  }
  std::sort(res.cusps.begin(), res.cusps.end(),
            [](const BoxCusp& a, const BoxCusp& b) { return a.theta1_mid() < b.theta1_mid(); });
  res.krawczyk_proofs = kraw_ok_;
  res.complete = !budget_hit && res.unresolved == 0 && !ambiguous_;
  res.why = res.complete ? "" : why_;
  res.elapsed_ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
  return res;
}

}  // namespace

BoxCuspResult box_cusps(const Geometry& g, const mpq_class& L1_lo, const mpq_class& L1_hi,
                        const BoxCuspOptions& opt) {
  if (L1_lo > L1_hi) {
    BoxCuspResult r;
    r.why = "empty L1 interval (L1_lo > L1_hi)";
    return r;
  }
  if (L1_lo <= 0) {
    BoxCuspResult r;
    r.why = "L1 must be positive on the whole interval (at L1 = 0 theta1 is not a coordinate)";
    return r;
  }
  Solver s(g, L1_lo, L1_hi, opt);
  return s.run();
}

}  // namespace cuspidal
