// A real Arb ball (algebra/owners.hpp) that carries its working precision, so that a formula
// written once as a template runs on doubles and on balls (kinematics/pose_map, the certified
// path tracker): each operation rounds at the larger precision of its operands. A ball made from
// a double or a rational at precision p is exact or rounded once and carries p; only two
// precision-less operands (p = 0, e.g. default zeros) combine exactly.
#pragma once
#include <arb.h>
#include <flint/fmpq.h>
#include <gmpxx.h>

#include <algorithm>
#include <cmath>

#include "algebra/owners.hpp"

namespace cuspidal {

class RealBall {
 public:
  RealBall() = default;  // exactly 0, no precision of its own
  RealBall(const Arb& v, slong prec) : v_(v), prec_(prec) {}
  // The double d exactly (every double is a dyadic rational), at precision prec.
  RealBall(double d, slong prec) : prec_(prec) { arb_set_d(v_.get(), d); }
  // q rounded once to prec bits.
  static RealBall of(const mpq_class& q, slong prec) {
    RealBall r;
    r.prec_ = prec;
    Fmpq f;
    fmpq_set_mpq(f.get(), q.get_mpq_t());
    arb_set_fmpq(r.v_.get(), f.get(), prec);
    return r;
  }
  // The ball centred at c with radius at least rad.
  static RealBall around(double c, double rad, slong prec) {
    RealBall r(c, prec);
    mag_set_d(arb_radref(r.v_.get()), rad);
    return r;
  }

  arb_ptr get() { return v_.get(); }
  arb_srcptr get() const { return v_.get(); }
  const Arb& arb() const { return v_; }
  slong prec() const { return prec_; }
  // Exactly 0 at precision prec (the result of an operation, before it is set).
  static RealBall zero(slong prec) {
    RealBall r;
    r.prec_ = prec;
    return r;
  }
  // The midpoint as the nearest double: a guide, never a decision.
  double mid() const { return arf_get_d(arb_midref(v_.get()), ARF_RND_NEAR); }
  // The precision of an operation on a and b.
  static slong joint(const RealBall& a, const RealBall& b) {
    const slong p = std::max(a.prec_, b.prec_);
    return p > 0 ? p : ARF_PREC_EXACT;
  }

 private:
  Arb v_;
  slong prec_ = 0;
};

inline RealBall operator+(const RealBall& a, const RealBall& b) {
  const slong p = RealBall::joint(a, b);
  RealBall r = RealBall::zero(p);
  arb_add(r.get(), a.get(), b.get(), p);
  return r;
}
inline RealBall operator-(const RealBall& a, const RealBall& b) {
  const slong p = RealBall::joint(a, b);
  RealBall r = RealBall::zero(p);
  arb_sub(r.get(), a.get(), b.get(), p);
  return r;
}
inline RealBall operator*(const RealBall& a, const RealBall& b) {
  const slong p = RealBall::joint(a, b);
  RealBall r = RealBall::zero(p);
  arb_mul(r.get(), a.get(), b.get(), p);
  return r;
}
inline RealBall operator-(const RealBall& a) {
  RealBall r = RealBall::zero(a.prec());
  arb_neg(r.get(), a.get());
  return r;
}
// A double factor is exact: it takes the ball's precision.
inline RealBall operator*(double d, const RealBall& b) { return RealBall(d, b.prec()) * b; }

inline RealBall sqr(const RealBall& a) {
  RealBall r = RealBall::zero(a.prec());
  arb_sqr(r.get(), a.get(), a.prec());
  return r;
}
// The smallest ball Arb finds holding both.
inline RealBall hull(const RealBall& a, const RealBall& b) {
  const slong p = RealBall::joint(a, b);
  RealBall r = RealBall::zero(p);
  arb_union(r.get(), a.get(), b.get(), p);
  return r;
}
inline void sin_cos(const RealBall& x, RealBall* s, RealBall* c) {
  *s = RealBall::zero(x.prec());
  *c = RealBall::zero(x.prec());
  arb_sin_cos(s->get(), c->get(), x.get(), x.prec());
}

// The same operations on doubles, for the templates.
inline double sqr(double a) { return a * a; }
inline void sin_cos(double x, double* s, double* c) {
  *s = std::sin(x);
  *c = std::cos(x);
}

}  // namespace cuspidal
