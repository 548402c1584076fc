#include "kinematics/pose_map.hpp"

namespace cuspidal {

PoseShape<RealBall> pose_shape(const Geometry& g, slong prec) {
  PoseShape<RealBall> k;
  k.a2 = RealBall::of(g.a2(), prec);
  k.a3x = RealBall::of(g.a3x(), prec);
  k.a3y = RealBall::of(g.a3y(), prec);
  k.d1 = RealBall::of(g.d1(), prec);
  k.p = RealBall::of(g.p(), prec);
  const RealBall q2 = RealBall::of(g.q_squared(), prec);
  k.q = RealBall::zero(prec);
  arb_sqrt(k.q.get(), q2.get(), prec);  // q >= 0: the paper's orientation
  return k;
}

PoseShape<double> midpoints(const PoseShape<RealBall>& k) {
  return {k.a2.mid(), k.a3x.mid(), k.a3y.mid(), k.d1.mid(), k.p.mid(), k.q.mid()};
}

PoseShape<double> guide_shape(const Geometry& g) { return midpoints(pose_shape(g, 128)); }

template <class T>
Pose<T> pose_of_trig(const PoseShape<T>& k, const T& c1, const T& s1, const T& ca, const T& sa, const T& L1) {
  Pose<T> x;
  x.c1 = c1, x.s1 = s1, x.ca = ca, x.sa = sa;
  x.B1x = L1 * c1, x.B1y = L1 * s1;
  // B3 summed term by term (not B1 + v3): the guide's doubles, whose ties the planning's
  // simplification breaks, stay those the planner has always had.
  x.B2x = x.B1x + k.d1 * ca, x.B2y = x.B1y + k.d1 * sa;
  x.B3x = x.B1x + k.p * ca - k.q * sa, x.B3y = x.B1y + k.p * sa + k.q * ca;
  x.v2x = k.d1 * ca, x.v2y = k.d1 * sa;
  x.v3x = k.p * ca - k.q * sa, x.v3y = k.p * sa + k.q * ca;
  x.w2x = x.v2x - k.a2, x.w2y = x.v2y;
  x.w3x = x.v3x - k.a3x, x.w3y = x.v3y - k.a3y;
  x.l2x = x.B2x - k.a2, x.l2y = x.B2y;
  x.l3x = x.B3x - k.a3x, x.l3y = x.B3y - k.a3y;
  return x;
}

template <class T>
Pose<T> pose_at(const PoseShape<T>& k, const T& theta1, const T& alpha, const T& L1) {
  T c1, s1, ca, sa;
  sin_cos(theta1, &s1, &c1);
  sin_cos(alpha, &sa, &ca);
  return pose_of_trig(k, c1, s1, ca, sa, L1);
}

template <class T>
LegEquations<T> leg_equations(const Pose<T>& x, const T& L2, const T& L3) {
  LegEquations<T> e;
  e.f[0] = sqr(x.l2x) + sqr(x.l2y) - sqr(L2);
  e.f[1] = sqr(x.l3x) + sqr(x.l3y) - sqr(L3);
  // d/dtheta1 moves B1 by perp(B1), d/dalpha moves B_i - B1 = v_i by perp(v_i).
  e.J[0][0] = 2.0 * (x.B1x * x.w2y - x.B1y * x.w2x);
  e.J[0][1] = 2.0 * (x.l2x * -x.v2y + x.l2y * x.v2x);
  e.J[1][0] = 2.0 * (x.B1x * x.w3y - x.B1y * x.w3x);
  e.J[1][1] = 2.0 * (x.l3x * -x.v3y + x.l3y * x.v3x);
  e.dL1[0] = 2.0 * (x.l2x * x.c1 + x.l2y * x.s1);
  e.dL1[1] = 2.0 * (x.l3x * x.c1 + x.l3y * x.s1);
  return e;
}

namespace {
template <class T>
T cross(const T& ax, const T& ay, const T& bx, const T& by) {
  return ax * by - ay * bx;
}
}  // namespace

template <class T>
T eq6_legs(const PoseShape<T>& k, const Pose<T>& x) {
  return k.a2 * x.l2y * cross(x.B1x, x.B1y, x.w3x, x.w3y) -
         cross(k.a3x, k.a3y, x.l3x, x.l3y) * cross(x.B1x, x.B1y, x.w2x, x.w2y);
}

template <class T>
T det_J(const PoseShape<T>& k, const Pose<T>& x) {
  return 8.0 * k.d1 * k.q * eq6_legs(k, x);
}

template <class T>
void jacobian_rows(const Pose<T>& x, T rows[3][2]) {
  const T v23x = x.v3x - x.v2x, v23y = x.v3y - x.v2y;
  rows[0][0] = cross(x.B1x, x.B1y, x.v2x, x.v2y), rows[0][1] = cross(x.l2x, x.l2y, x.v2x, x.v2y);
  rows[1][0] = cross(x.l2x, x.l2y, v23x, v23y), rows[1][1] = cross(x.l3x, x.l3y, v23x, v23y);
  rows[2][0] = cross(x.B1x, x.B1y, x.v3x, x.v3y), rows[2][1] = cross(x.l3x, x.l3y, x.v3x, x.v3y);
}

#define CUSPIDAL_POSE_MAP(T)                                                                              \
  template Pose<T> pose_of_trig(const PoseShape<T>&, const T&, const T&, const T&, const T&, const T&);  \
  template Pose<T> pose_at(const PoseShape<T>&, const T&, const T&, const T&);                           \
  template LegEquations<T> leg_equations(const Pose<T>&, const T&, const T&);                            \
  template T eq6_legs(const PoseShape<T>&, const Pose<T>&);                                              \
  template T det_J(const PoseShape<T>&, const Pose<T>&);                                                 \
  template void jacobian_rows(const Pose<T>&, T[3][2]);
CUSPIDAL_POSE_MAP(double)
CUSPIDAL_POSE_MAP(RealBall)
#undef CUSPIDAL_POSE_MAP

}  // namespace cuspidal
