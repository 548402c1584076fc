// The pose map of a 3-RPR written once, for doubles (a guide: planning, Newton predictors,
// figures) and for Arb balls (RealBall, algebra/real_ball.hpp: certified evaluations). A pose
// is (theta1, alpha) with leg 1 of length L1: B1 = L1 e(theta1), B2 = B1 + d1 e(alpha),
// B3 = B1 + R(alpha) (p, q), A1 = 0, A2 = (a2, 0), A3 = (a3x, a3y). From it: the legs 2 and 3,
// the two leg equations |B_i - A_i|^2 - L_i^2 and their derivatives, and det J of the
// constraint system through Eq. 6 (det J = 8 d1 q L1 L2 L3 Eq. 6 on assembled poses, and every
// pose is one: tests/test_kinematics.cpp).
//
// Conditioning: a leg is O(L), the platform and the base O(d). A quantity that is O(d) or
// O(L d) is formed from the O(d) vectors w_i = B_i - B1 - A_i, never as the difference of two
// legs, whose rounding (doubles) or width (balls over a box) would be O(L) or O(L^2): the
// certified steps would then shrink as L grows (docs/paths.md, "Cost and conditioning").
// Implemented for T = double and T = RealBall (kinematics/pose_map.cpp).
#pragma once
#include "algebra/real_ball.hpp"
#include "kinematics/geometry.hpp"

namespace cuspidal {

// The design's numbers in user units.
template <class T>
struct PoseShape {
  T a2, a3x, a3y, d1, p, q;
};
// As balls at prec bits (q = sqrt(q^2) enclosed).
PoseShape<RealBall> pose_shape(const Geometry& g, slong prec);
// The balls' midpoints, for the doubles of a guide.
PoseShape<double> midpoints(const PoseShape<RealBall>& k);
// The guide's doubles of g: the midpoints of its balls at 128 bits (a double's 53 and guard
// bits), the same for the planner, the tracker's predictor and the figures.
PoseShape<double> guide_shape(const Geometry& g);

template <class T>
struct Pose {
  T c1, s1, ca, sa;        // cos and sin of theta1 and alpha
  T B1x, B1y;              // B1 = L1 e(theta1), leg 1
  T B2x, B2y, B3x, B3y;    // the platform's other vertices
  T v2x, v2y, v3x, v3y;    // B2 - B1, B3 - B1: the platform (O(d))
  T w2x, w2y, w3x, w3y;    // B_i - B1 - A_i (O(d))
  T l2x, l2y, l3x, l3y;    // legs 2, 3: B_i - A_i (O(L))
};

template <class T>
Pose<T> pose_at(const PoseShape<T>& k, const T& theta1, const T& alpha, const T& L1);
// The same from the cosines and sines of the angles (direct kinematics knows them first).
template <class T>
Pose<T> pose_of_trig(const PoseShape<T>& k, const T& c1, const T& s1, const T& ca, const T& sa, const T& L1);

// f = (|B2 - A2|^2 - L2^2, |B3 - A3|^2 - L3^2) and its derivatives. J: in (theta1, alpha), with
// df_i/dtheta1 = 2 B1 x w_i (O(L d), from w_i: see the top); dL1: in L1 (df_i/dL2 and df_i/dL3
// are -2 L2 and -2 L3 on their own equation, 0 on the other).
template <class T>
struct LegEquations {
  T f[2];
  T J[2][2];
  T dL1[2];
};
template <class T>
LegEquations<T> leg_equations(const Pose<T>& x, const T& L2, const T& L3);

// L1 L2 L3 Eq. 6 of the pose (the paper's Eq. 6 times the leg lengths), as
// a2 l2y (B1 x w3) - (A3 x l3) (B1 x w2): every cross product pairs a leg with an O(d) vector.
template <class T>
T eq6_legs(const PoseShape<T>& k, const Pose<T>& x);
// det J = 8 d1 q eq6_legs.
template <class T>
T det_J(const PoseShape<T>& k, const Pose<T>& x);

// The rows of det J's matrix (dGamma/dtheta of kinematics/constraints.hpp: the sides |B2 - B1|,
// |B3 - B2|, |B1 - B3| in the leg angles) halved and without their zeros, each a pair of cross
// products of a leg with a side of the platform: (l1 x v2, l2 x v2), (l2 x v23, l3 x v23),
// (l1 x v3, l3 x v3), v23 = v3 - v2. Up to the factor common to all rows.
template <class T>
void jacobian_rows(const Pose<T>& x, T rows[3][2]);

}  // namespace cuspidal
