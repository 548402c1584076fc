// The certified path tracker (docs/paths.md, "Certification"): a direct-kinematics solution
// followed along a joint-space polyline, every step a parametric Krawczyk proof. Along a segment
// L(s) = (1 - s) P + s Q (P, Q exact) the pose (theta1, alpha) solving the leg equations of legs 2
// and 3 (kinematics/pose_map) is tracked in steps [s0, s1]; a step is proved when, on a box X of
// poses and S = [s0, s1],
//   K = c - Y f(c, S) + (I - Y df(X, S)) (X - c)
// lies in the interior of X (for every s in S exactly one solution in X) and det J over X
// excludes 0 with the sign of the start. Consecutive boxes are chained (the enclosure at s1 lies
// in the next box); at the end the requested direct-kinematics solution must lie in the last box.
// Doubles (a Newton predictor) only choose the boxes; every decision is an Arb test, at the
// precision of roots/precision.hpp: from its start, doubled while the rounding takes a visible
// share of a box, up to its cap.
#pragma once
#include <gmpxx.h>

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "algebra/owners.hpp"
#include "kinematics/geometry.hpp"
#include "roots/direct_kinematics.hpp"
#include "roots/precision.hpp"

namespace cuspidal {

struct TrackedVertex {
  mpq_class L1, L2, L3;           // exact joint values of the vertex
  Arb theta1, alpha;              // certified enclosure of the tracked pose there
};

struct TrackedPath {
  bool certified = false;
  std::string why;                // when not certified
  std::vector<TrackedVertex> vertices;
  double min_abs_det_normalized = 0;  // certified lower bound of |det J| / (|J_1| |J_2| |J_3|)
  long steps = 0;                 // certified tracking steps
  bool changes_L1 = false;
  slong max_prec = 0;             // the highest working precision a step needed (bits)
  // Poses along the tracked path (steps' midpoints, doubles, evenly spaced in the steps), for
  // figures: at most kMaxSamples, thinned out as the steps grow.
  static constexpr size_t kMaxSamples = 4096;
  std::vector<std::array<double, 5>> samples;  // L1, L2, L3, theta1, alpha
  // Certified enclosures of the three legs along the tracked path: the hull over every step of
  // |B_i - A_i| on the step's Krawczyk image (the box that holds the tracked pose for every s of
  // the step), mapped through kinematics/pose_map with balls (leg 1: L1(s) over the step, since
  // |B1 - A1| = L1 by the pose map's construction). They hold the leg lengths of the
  // tracked motion at every point (which are the polyline's joint values L_i(s): the tracked pose
  // solves the leg equations), wider than them by the boxes' widths (docs/limits.md).
  std::array<Arb, 3> leg_enclosures;
  bool has_leg_enclosures = false;  // false until a step is proved
};

struct TrackOptions {
  // Certified steps allowed (past them: uncertified, with the reason): a bound on the time of an
  // ill-conditioned path; the memory does not grow with the steps.
  long max_steps = 200000;
  // progress(segment, segments, steps) after each certified step.
  std::function<void(size_t segment, size_t segments, long steps)> progress;
  // Where the working precision starts (the policy's; lower only to test the policy itself).
  slong start_prec = precision::kIsolationStart;
};

// Tracks the solution `start` of dk(P) along the polyline `joints` (joints.front() ==
// joints.back() == P when it is a loop), with vertices' joint values exact. certified = true iff
// every step is proved and the end pose is certified to be the direct-kinematics solution
// `expect_end` (0-based index into end_dk.poses; -1: not checked). start_sign: the certified
// sign of det J at the start, which every box must keep. Throws Stopped (algebra/stop.hpp) when
// asked to stop.
TrackedPath track_polyline(const Geometry& g, const std::vector<std::array<mpq_class, 3>>& joints,
                           const DkPose& start, int start_sign, const DkResult& end_dk, int expect_end,
                           const TrackOptions& options = {});

// The certified sign of det J at a direct-kinematics pose of the slice L1 (0 when undecided).
int det_sign_at(const Geometry& g, const mpq_class& L1, const DkPose& pose);

}  // namespace cuspidal
