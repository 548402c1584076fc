// Internal: the jet machinery shared by roots/box_cusps.cpp and roots/box_transitions.cpp (balls,
// order-4 bivariate Taylor jets, the pose map of a 3-RPR with L1 in a ball, Taylor forms); its
// ball bounds serve roots/path_tracker.cpp too. Not a public interface. Moved verbatim from
// box_cusps.cpp.
#pragma once
#include <arb.h>
#include <flint/fmpq.h>
#include <gmpxx.h>

#include <algorithm>
#include <cmath>

#include "algebra/owners.hpp"
#include "kinematics/geometry.hpp"

namespace cuspidal {
namespace boxjets {

// ---------------------------------------------------------------------------------------------
// A ball of the project's owner family (algebra/owners.hpp), with the short accessor this
// solver's arithmetic uses.
struct Ball {
  Arb v;
  arb_ptr p() { return v.get(); }
  arb_srcptr p() const { return v.get(); }
};

inline void set_mpq(arb_t out, const mpq_class& q, slong prec) {
  Fmpq f;
  fmpq_set_mpq(f.get(), q.get_mpq_t());
  arb_set_fmpq(out, f.get(), prec);
}

// The ball containing [lo, hi] (lo, hi exact doubles).
inline void set_interval(arb_t out, double lo, double hi, slong prec) {
  Arf a, b;
  arf_set_d(a.get(), lo);
  arf_set_d(b.get(), hi);
  arb_set_interval_arf(out, a.get(), b.get(), prec);
}

inline double lower_d(const arb_t x) {
  Arf t;
  arb_get_lbound_arf(t.get(), x, 53);
  return arf_get_d(t.get(), ARF_RND_FLOOR);
}
inline double upper_d(const arb_t x) {
  Arf t;
  arb_get_ubound_arf(t.get(), x, 53);
  return arf_get_d(t.get(), ARF_RND_CEIL);
}
inline double mid_d(const arb_t x) { return arf_get_d(arb_midref(x), ARF_RND_NEAR); }

// K strictly inside X (the open ball).
inline bool strictly_inside(const arb_t K, const arb_t X) {
  if (!arb_is_finite(K)) return false;
  Arf klo, khi, xlo, xhi;
  arb_get_lbound_arf(klo.get(), K, ARF_PREC_EXACT);
  arb_get_ubound_arf(khi.get(), K, ARF_PREC_EXACT);
  // Exact endpoints of X: mid -+ rad with rad converted exactly.
  Arf r;
  arf_set_mag(r.get(), arb_radref(X));
  arf_sub(xlo.get(), arb_midref(X), r.get(), ARF_PREC_EXACT, ARF_RND_DOWN);
  arf_add(xhi.get(), arb_midref(X), r.get(), ARF_PREC_EXACT, ARF_RND_DOWN);
  return arf_cmp(klo.get(), xlo.get()) > 0 && arf_cmp(khi.get(), xhi.get()) < 0;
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

inline void jet_dtheta(Jet& out, const Jet& x) {
  out.zero(x.ord - 1);
  for (int k = 0; k <= out.ord; ++k)
    for (int j = 0; j <= k; ++j) {
      int i = k - j;
      arb_mul_si(out.at(i, j), x.at(i + 1, j), i + 1, 1000);
    }
}
inline void jet_dalpha(Jet& out, const Jet& x) {
  out.zero(x.ord - 1);
  for (int k = 0; k <= out.ord; ++k)
    for (int j = 0; j <= k; ++j) {
      int i = k - j;
      arb_mul_si(out.at(i, j), x.at(i, j + 1), j + 1, 1000);
    }
}
// out = x*y - z*w truncated at order `ord` (out must not alias the inputs).
inline void jet_mul_sub(Jet& out, const Jet& x, const Jet& y, const Jet& z, const Jet& w, int ord, slong prec) {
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
inline void centred_gradient(Ball out[2], const Jet& p, const Jet& b, const arb_t d0, const arb_t d1, slong prec) {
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
inline void taylor2(arb_t out, const Jet& p, const Jet& b, const arb_t d0, const arb_t d1, slong prec) {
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

// True when g, h_1 or h_2 is certainly nonzero on the box (naive, then second-order Taylor
// form around the midpoint): no zero of the cusp system there. vp at the midpoint, vb on the box.
inline bool excludes_cusp_system(const Values& vp, const Values& vb, const arb_t d0, const arb_t d1, slong prec) {
  Ball t;
  if (!arb_contains_zero(vb.g.at(0, 0))) return true;
  taylor2(t.p(), vp.g, vb.g, d0, d1, prec);
  if (!arb_contains_zero(t.p())) return true;
  for (int r = 0; r < 2; ++r) {
    if (!arb_contains_zero(vb.h[r].at(0, 0))) return true;
    taylor2(t.p(), vp.h[r], vb.h[r], d0, d1, prec);
    if (!arb_contains_zero(t.p())) return true;
  }
  return false;
}

}  // namespace boxjets
}  // namespace cuspidal
