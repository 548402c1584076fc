// Internal: the jet machinery shared by roots/box_cusps.cpp and roots/box_transitions.cpp
// (order-4 bivariate Taylor jets, the pose map of a 3-RPR with L1 in a ball, Taylor forms, ball
// helpers); its ball bounds serve roots/path_tracker.cpp too. Not a public interface. Every ball
// is an Arb of the owner family (algebra/owners.hpp): a jet's coefficients too, so nothing here
// initialises or clears an Arb object by hand.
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
// Arb helpers.

// q rounded to prec bits.
inline void set_mpq(Arb& out, const mpq_class& q, slong prec) {
  Fmpq f;
  fmpq_set_mpq(f.get(), q.get_mpq_t());
  arb_set_fmpq(out.get(), f.get(), prec);
}

// The ball containing [lo, hi] (lo, hi exact doubles).
inline void set_interval(Arb& out, double lo, double hi, slong prec) {
  Arf a, b;
  arf_set_d(a.get(), lo);
  arf_set_d(b.get(), hi);
  arb_set_interval_arf(out.get(), a.get(), b.get(), prec);
}

// The ends of x as doubles rounded outwards.
inline double lower_d(const Arb& x) {
  Arf t;
  arb_get_lbound_arf(t.get(), x.get(), 53);
  return arf_get_d(t.get(), ARF_RND_FLOOR);
}
inline double upper_d(const Arb& x) {
  Arf t;
  arb_get_ubound_arf(t.get(), x.get(), 53);
  return arf_get_d(t.get(), ARF_RND_CEIL);
}
// The midpoint as the nearest double (a guide: a preconditioner, a box's centre).
inline double mid_d(const Arb& x) { return arf_get_d(arb_midref(x.get()), ARF_RND_NEAR); }

// K strictly inside X (the open ball).
inline bool strictly_inside(const Arb& K, const Arb& X) {
  if (!arb_is_finite(K.get())) return false;
  Arf klo, khi, xlo, xhi;
  arb_get_lbound_arf(klo.get(), K.get(), ARF_PREC_EXACT);
  arb_get_ubound_arf(khi.get(), K.get(), ARF_PREC_EXACT);
  // Exact endpoints of X: mid -+ rad with rad converted exactly.
  Arf r;
  arf_set_mag(r.get(), arb_radref(X.get()));
  arf_sub(xlo.get(), arb_midref(X.get()), r.get(), ARF_PREC_EXACT, ARF_RND_DOWN);
  arf_add(xhi.get(), arb_midref(X.get()), r.get(), ARF_PREC_EXACT, ARF_RND_DOWN);
  return arf_cmp(klo.get(), xlo.get()) > 0 && arf_cmp(khi.get(), xhi.get()) < 0;
}

// ---------------------------------------------------------------------------------------------
// Truncated bivariate Taylor jets: c(i, j) is the coefficient of dtheta^i dalpha^j, i + j <= 4.
// A jet "at a box" holds balls that contain the true Taylor coefficients at every point of it.
constexpr int kMaxOrder = 4;
constexpr int kCoeffs = 15;
inline int idx(int i, int j) { int k = i + j; return k * (k + 1) / 2 + j; }

// The coefficients are owners (algebra/owners.hpp); jets are not copied (the solvers keep
// theirs as scratch space), so copying is not offered.
struct Jet {
  Arb c[kCoeffs];
  int ord = kMaxOrder;
  Jet() = default;
  Jet(const Jet&) = delete;
  Jet& operator=(const Jet&) = delete;
  Arb& at(int i, int j) { return c[idx(i, j)]; }
  const Arb& at(int i, int j) const { return c[idx(i, j)]; }
  void zero(int o) {
    ord = o;
    for (auto& a : c) arb_zero(a.get());
  }
};

// d/dtheta and d/dalpha of a jet (one order less). The small integer factors are applied at
// 1000 bits, above the solvers' working precision (80 bits by default).
inline void jet_dtheta(Jet& out, const Jet& x) {
  out.zero(x.ord - 1);
  for (int k = 0; k <= out.ord; ++k)
    for (int j = 0; j <= k; ++j) {
      int i = k - j;
      arb_mul_si(out.at(i, j).get(), x.at(i + 1, j).get(), i + 1, 1000);
    }
}
inline void jet_dalpha(Jet& out, const Jet& x) {
  out.zero(x.ord - 1);
  for (int k = 0; k <= out.ord; ++k)
    for (int j = 0; j <= k; ++j) {
      int i = k - j;
      arb_mul_si(out.at(i, j).get(), x.at(i, j + 1).get(), j + 1, 1000);
    }
}
// out = x*y - z*w truncated at order `ord` (out must not alias the inputs).
inline void jet_mul_sub(Jet& out, const Jet& x, const Jet& y, const Jet& z, const Jet& w, int ord, slong prec) {
  out.zero(ord);
  for (int k = 0; k <= ord; ++k)
    for (int j = 0; j <= k; ++j) {
      int i = k - j;
      arb_ptr o = out.at(i, j).get();
      for (int i1 = 0; i1 <= i; ++i1)
        for (int j1 = 0; j1 <= j; ++j1) {
          arb_addmul(o, x.at(i1, j1).get(), y.at(i - i1, j - j1).get(), prec);
          arb_submul(o, z.at(i1, j1).get(), w.at(i - i1, j - j1).get(), prec);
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
  Arb C, S;
};
constexpr int kM[3] = {1, 0, 1}, kN[3] = {0, 1, -1};  // phi = theta1, alpha, theta1 - alpha

// The coefficients of f2 and f3 for L1 in a ball (or their derivatives in L1).
struct Coefs {
  Arb K2, K3;
  Term f2[3], f3[3];
};

// What the solvers evaluate at a point or on a box, with dF = [[a, b], [c, d]] the Jacobian of
// (f2, f3) in (theta1, alpha).
struct Values {
  Jet g;         // g = det dF = a d - b c, order 3
  Jet h[2];      // order 2: h[0] = grad g . (b, -a), h[1] = grad g . (d, -c)
  Arb f2, f3;    // the values of f2 = L2^2 and f3 = L3^2
  Arb a, b, c, d;
};

class PoseMap {
 public:
  PoseMap(const Geometry& geo, const mpq_class& L_lo, const mpq_class& L_hi, slong prec)
      : prec_(prec), interval_(L_lo != L_hi) {
    Arb L, lo, hi, Lm;
    set_mpq(lo, L_lo, prec);
    set_mpq(hi, L_hi, prec);
    arb_union(L.get(), lo.get(), hi.get(), prec);
    set_mpq(Lm, mpq_class((L_lo + L_hi) / 2), prec);
    arb_sub(dL_.get(), L.get(), Lm.get(), prec);
    make(iv_, geo, L, false);
    make(mid_, geo, Lm, false);
    make(dcoef_, geo, L, true);
  }
  bool interval() const { return interval_; }

  // All quantities at the box (theta in T, alpha in A), for every L1 of the interval
  // (a naive interval evaluation in L1).
  void evaluate(Values& v, const Arb& T, const Arb& A) { eval(v, nullptr, iv_, T, A); }

  // The same at a point (or small box) with the L1 dependence in mean-value form:
  // c(y, L) in c(y, Lm) + dc/dL(y, [L]) (L - Lm) for every Taylor coefficient c.
  void evaluate_tight(Values& v, const Arb& T, const Arb& A) {
    if (!interval_) return eval(v, nullptr, iv_, T, A);
    eval(v, nullptr, mid_, T, A);
    eval(scratch_, &dv_, iv_, T, A);
    auto fix = [&](Jet& x, const Jet& dx) {
      for (int k = 0; k <= x.ord; ++k)
        for (int j = 0; j <= k; ++j) arb_addmul(x.at(k - j, j).get(), dx.at(k - j, j).get(), dL_.get(), prec_);
    };
    fix(v.g, dv_.g);
    fix(v.h[0], dv_.h[0]);
    fix(v.h[1], dv_.h[1]);
    arb_addmul(v.f2.get(), dv_.f2.get(), dL_.get(), prec_);
    arb_addmul(v.f3.get(), dv_.f3.get(), dL_.get(), prec_);
    arb_addmul(v.a.get(), dv_.a.get(), dL_.get(), prec_);
    arb_addmul(v.b.get(), dv_.b.get(), dL_.get(), prec_);
    arb_addmul(v.c.get(), dv_.c.get(), dL_.get(), prec_);
    arb_addmul(v.d.get(), dv_.d.get(), dL_.get(), prec_);
  }

 private:
  // The coefficients of f2 and f3 (the formulas above Term) for L1 in the ball L; with
  // derivative = true, their derivatives in L1.
  void make(Coefs& cf, const Geometry& geo, const Arb& L, bool derivative) {
    const slong prec = prec_;
    Arb t, a2, a3x, a3y, d1, p, q, q2;
    set_mpq(a2, geo.a2(), prec);
    set_mpq(a3x, geo.a3x(), prec);
    set_mpq(a3y, geo.a3y(), prec);
    set_mpq(d1, geo.d1(), prec);
    set_mpq(p, geo.p(), prec);
    set_mpq(q2, geo.q_squared(), prec);
    if (geo.q_squared() == 0)
      arb_zero(q.get());
    else
      arb_sqrt(q.get(), q2.get(), prec);  // q >= 0: the paper's orientation
    // "l" multiplies the terms linear in L1: L1 itself, or 1 for the derivative.
    Arb l;
    if (derivative) arb_one(l.get()); else arb_set(l.get(), L.get());
    if (derivative) {
      arb_mul_2exp_si(cf.K2.get(), L.get(), 1);
      arb_set(cf.K3.get(), cf.K2.get());
    } else {
      Arb L2;
      arb_sqr(L2.get(), L.get(), prec);
      set_mpq(cf.K2, geo.d1() * geo.d1() + geo.a2() * geo.a2(), prec);
      arb_add(cf.K2.get(), cf.K2.get(), L2.get(), prec);
      set_mpq(cf.K3, geo.d3() * geo.d3() + geo.a3x() * geo.a3x() + geo.a3y() * geo.a3y(), prec);
      arb_add(cf.K3.get(), cf.K3.get(), L2.get(), prec);
    }
    // theta1 terms (linear in L1)
    arb_mul(t.get(), a2.get(), l.get(), prec); arb_mul_si(cf.f2[0].C.get(), t.get(), -2, prec);
    arb_zero(cf.f2[0].S.get());
    arb_mul(t.get(), a3x.get(), l.get(), prec); arb_mul_si(cf.f3[0].C.get(), t.get(), -2, prec);
    arb_mul(t.get(), a3y.get(), l.get(), prec); arb_mul_si(cf.f3[0].S.get(), t.get(), -2, prec);
    // alpha terms (independent of L1)
    if (derivative) {
      arb_zero(cf.f2[1].C.get());
      arb_zero(cf.f3[1].C.get());
      arb_zero(cf.f3[1].S.get());
    } else {
      arb_mul(t.get(), a2.get(), d1.get(), prec); arb_mul_si(cf.f2[1].C.get(), t.get(), -2, prec);
      arb_mul(t.get(), a3x.get(), p.get(), prec);
      arb_addmul(t.get(), a3y.get(), q.get(), prec);
      arb_mul_si(cf.f3[1].C.get(), t.get(), -2, prec);
      arb_mul(t.get(), a3x.get(), q.get(), prec);
      arb_submul(t.get(), a3y.get(), p.get(), prec);
      arb_mul_si(cf.f3[1].S.get(), t.get(), 2, prec);
    }
    arb_zero(cf.f2[1].S.get());
    // theta1 - alpha terms (linear in L1)
    arb_mul(t.get(), l.get(), d1.get(), prec); arb_mul_si(cf.f2[2].C.get(), t.get(), 2, prec);
    arb_zero(cf.f2[2].S.get());
    arb_mul(t.get(), l.get(), p.get(), prec); arb_mul_si(cf.f3[2].C.get(), t.get(), 2, prec);
    arb_mul(t.get(), l.get(), q.get(), prec); arb_mul_si(cf.f3[2].S.get(), t.get(), 2, prec);
  }

  // Evaluates with the coefficients cf; with dv != nullptr also the L1-derivatives of every
  // quantity (product rule through the same formulas, the f-jets' derivatives from dcoef_).
  void eval(Values& v, Values* dv, const Coefs& cf, const Arb& T, const Arb& A) {
    const slong prec = prec_;
    Arb phi[3], s[3], c[3];
    arb_set(phi[0].get(), T.get());
    arb_set(phi[1].get(), A.get());
    arb_sub(phi[2].get(), T.get(), A.get(), prec);
    for (int i = 0; i < 3; ++i) arb_sin_cos(s[i].get(), c[i].get(), phi[i].get(), prec);
    build(F2_, cf.K2, cf.f2, s, c);
    build(F3_, cf.K3, cf.f3, s, c);
    if (dv) {
      build(F2L_, dcoef_.K2, dcoef_.f2, s, c);
      build(F3L_, dcoef_.K3, dcoef_.f3, s, c);
    }

    jet_dtheta(a_, F2_);
    jet_dalpha(b_, F2_);
    jet_dtheta(c_, F3_);
    jet_dalpha(d_, F3_);
    jet_mul_sub(v.g, a_, d_, b_, c_, 3, prec);  // g = a d - b c
    jet_dtheta(gt_, v.g);
    jet_dalpha(ga_, v.g);
    jet_mul_sub(v.h[0], gt_, b_, ga_, a_, 2, prec);  // grad g . (b, -a)
    jet_mul_sub(v.h[1], gt_, d_, ga_, c_, 2, prec);  // grad g . (d, -c)
    arb_set(v.f2.get(), F2_.at(0, 0).get());
    arb_set(v.f3.get(), F3_.at(0, 0).get());
    arb_set(v.a.get(), a_.at(0, 0).get());
    arb_set(v.b.get(), b_.at(0, 0).get());
    arb_set(v.c.get(), c_.at(0, 0).get());
    arb_set(v.d.get(), d_.at(0, 0).get());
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
    arb_set(dv->f2.get(), F2L_.at(0, 0).get());
    arb_set(dv->f3.get(), F3L_.at(0, 0).get());
    arb_set(dv->a.get(), aL_.at(0, 0).get());
    arb_set(dv->b.get(), bL_.at(0, 0).get());
    arb_set(dv->c.get(), cL_.at(0, 0).get());
    arb_set(dv->d.get(), dL_j_.at(0, 0).get());
  }

  static void jet_add(Jet& out, const Jet& x, const Jet& y, slong prec) {
    out.zero(std::min(x.ord, y.ord));
    for (int k = 0; k <= out.ord; ++k)
      for (int j = 0; j <= k; ++j) arb_add(out.at(k - j, j).get(), x.at(k - j, j).get(), y.at(k - j, j).get(), prec);
  }

  void build(Jet& F, const Arb& K, const Term* terms, const Arb* s, const Arb* c) {
    const slong prec = prec_;
    static const int fact[5] = {1, 1, 2, 6, 24};
    F.zero(kMaxOrder);
    arb_set(F.at(0, 0).get(), K.get());
    Arb D[5], t;
    for (int e = 0; e < 3; ++e) {
      const Term& tm = terms[e];
      const int m = kM[e], n = kN[e];
      // D_k = k-th derivative of C cos + S sin at phi.
      arb_mul(D[0].get(), tm.C.get(), c[e].get(), prec);
      arb_addmul(D[0].get(), tm.S.get(), s[e].get(), prec);
      arb_mul(D[1].get(), tm.S.get(), c[e].get(), prec);
      arb_submul(D[1].get(), tm.C.get(), s[e].get(), prec);
      arb_neg(D[2].get(), D[0].get());
      arb_neg(D[3].get(), D[1].get());
      arb_set(D[4].get(), D[0].get());
      for (int k = 0; k <= kMaxOrder; ++k)
        for (int j = 0; j <= k; ++j) {
          int i = k - j;
          if ((m == 0 && i > 0) || (n == 0 && j > 0)) continue;
          int sign = ((m < 0 && (i & 1)) ? -1 : 1) * ((n < 0 && (j & 1)) ? -1 : 1);
          // Taylor coefficient: m^i n^j D_{i+j} / (i! j!).
          arb_div_si(t.get(), D[k].get(), fact[i] * fact[j], prec);
          if (sign < 0) arb_neg(t.get(), t.get());
          arb_add(F.at(i, j).get(), F.at(i, j).get(), t.get(), prec);
        }
    }
  }

  slong prec_;
  bool interval_;
  Arb dL_;  // L - Lm
  Coefs iv_, mid_, dcoef_;
  Values scratch_, dv_;
  Jet F2_, F3_, a_, b_, c_, d_, gt_, ga_;
  Jet F2L_, F3L_, aL_, bL_, cL_, dL_j_, gtL_, gaL_, t1_, t2_;
};

// The gradient of the function with point jet `p` (at y) and box jet `b` (on X) over the box,
// naive (from b) intersected with grad(y) + Hessian(X) (X - y).
inline void centred_gradient(Arb out[2], const Jet& p, const Jet& b, const Arb& d0, const Arb& d1, slong prec) {
  Arb t, h;
  // d/dtheta: c10; its derivatives: 2 c20 (theta), c11 (alpha)
  arb_set(t.get(), p.at(1, 0).get());
  arb_mul_2exp_si(h.get(), b.at(2, 0).get(), 1);
  arb_addmul(t.get(), h.get(), d0.get(), prec);
  arb_addmul(t.get(), b.at(1, 1).get(), d1.get(), prec);
  if (!arb_intersection(out[0].get(), t.get(), b.at(1, 0).get(), prec)) arb_set(out[0].get(), b.at(1, 0).get());
  // d/dalpha: c01; its derivatives: c11 (theta), 2 c02 (alpha)
  arb_set(t.get(), p.at(0, 1).get());
  arb_addmul(t.get(), b.at(1, 1).get(), d0.get(), prec);
  arb_mul_2exp_si(h.get(), b.at(0, 2).get(), 1);
  arb_addmul(t.get(), h.get(), d1.get(), prec);
  if (!arb_intersection(out[1].get(), t.get(), b.at(0, 1).get(), prec)) arb_set(out[1].get(), b.at(0, 1).get());
}

// An enclosure of the function's range over the box: its second-order Taylor form around y,
// the second-order coefficients taken from the box jet `b` (the remainder's form).
inline void taylor2(Arb& out, const Jet& p, const Jet& b, const Arb& d0, const Arb& d1, slong prec) {
  Arb u;
  arb_set(out.get(), p.at(0, 0).get());
  arb_addmul(out.get(), p.at(1, 0).get(), d0.get(), prec);
  arb_addmul(out.get(), p.at(0, 1).get(), d1.get(), prec);
  arb_sqr(u.get(), d0.get(), prec);
  arb_addmul(out.get(), b.at(2, 0).get(), u.get(), prec);
  arb_mul(u.get(), d0.get(), d1.get(), prec);
  arb_addmul(out.get(), b.at(1, 1).get(), u.get(), prec);
  arb_sqr(u.get(), d1.get(), prec);
  arb_addmul(out.get(), b.at(0, 2).get(), u.get(), prec);
}

// True when g, h_1 or h_2 is certainly nonzero on the box (naive, then second-order Taylor
// form around the midpoint): no zero of the cusp system there. vp at the midpoint, vb on the box.
inline bool excludes_cusp_system(const Values& vp, const Values& vb, const Arb& d0, const Arb& d1, slong prec) {
  Arb t;
  if (!arb_contains_zero(vb.g.at(0, 0).get())) return true;
  taylor2(t, vp.g, vb.g, d0, d1, prec);
  if (!arb_contains_zero(t.get())) return true;
  for (int r = 0; r < 2; ++r) {
    if (!arb_contains_zero(vb.h[r].at(0, 0).get())) return true;
    taylor2(t, vp.h[r], vb.h[r], d0, d1, prec);
    if (!arb_contains_zero(t.get())) return true;
  }
  return false;
}

}  // namespace boxjets
}  // namespace cuspidal
