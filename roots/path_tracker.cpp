#include "roots/path_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "algebra/real_ball.hpp"
#include "algebra/stop.hpp"
#include "kinematics/pose_map.hpp"
#include "roots/arb_util.hpp"
#include "roots/box_jets.hpp"
#include "roots/univariate_kernel.hpp"

namespace cuspidal {
namespace {

using R = RealBall;
using boxjets::lower_d;

const double kTwoPi = 2 * M_PI;

int sign_int(const R& a) {
  const Sign s = sign_of(a.arb());
  return s == Sign::Positive ? 1 : s == Sign::Negative ? -1 : 0;
}

// An upper bound of |(a, b)| (from the bounds of |a| and |b|: the square of a ball holding 0 is
// not one that the square root can take).
double norm_upper(const R& a, const R& b) {
  Arf ua, ub;
  arb_get_abs_ubound_arf(ua.get(), a.get(), 64);
  arb_get_abs_ubound_arf(ub.get(), b.get(), 64);
  arf_mul(ua.get(), ua.get(), ua.get(), 64, ARF_RND_UP);
  arf_addmul(ua.get(), ub.get(), ub.get(), 64, ARF_RND_UP);
  arf_sqrt(ua.get(), ua.get(), 64, ARF_RND_UP);
  return arf_get_d(ua.get(), ARF_RND_UP);
}

// det J over a box of poses (kinematics/pose_map: 8 d1 q L1 L2 L3 Eq. 6, every cross product
// pairing a leg with an O(d) vector), and a lower bound of its Hadamard normalisation
// |det J| / (|J_1| |J_2| |J_3|) rounded down to a double (0 when none is shown). The row norms
// are bounded from upper bounds of the entries: the ball of J_i1^2 + ... itself may reach below
// 0 when an entry's ball is wide (midpoint-radius squaring), and its square root is then NaN.
R det_on_box(const PoseShape<R>& k, const R& t1, const R& al, const R& L1, double* normalized_lower) {
  const Pose<R> x = pose_at(k, t1, al, L1);
  R det = det_J(k, x);
  R rows[3][2];
  jacobian_rows(x, rows);
  double prod = 1;
  for (const auto& row : rows) prod *= 2 * norm_upper(row[0], row[1]);
  Arb a;
  arb_abs(a.get(), det.get());
  const double lo = std::max(0.0, lower_d(a));
  *normalized_lower = prod > 0 ? lo / prod * (1 - 1e-12) : 0;
  return det;
}

// Newton in doubles at joint L: a guide only. False when it does not converge.
bool newton_d(const PoseShape<double>& k, double* x, double L1, double L2, double L3) {
  for (int it = 0; it < 30; ++it) {
    const LegEquations<double> e = leg_equations(pose_at(k, x[0], x[1], L1), L2, L3);
    const double det = e.J[0][0] * e.J[1][1] - e.J[0][1] * e.J[1][0];
    if (!std::isfinite(det) || det == 0) return false;
    const double dx = (e.J[1][1] * e.f[0] - e.J[0][1] * e.f[1]) / det;
    const double dy = (-e.J[1][0] * e.f[0] + e.J[0][0] * e.f[1]) / det;
    x[0] -= dx;
    x[1] -= dy;
    if (std::abs(dx) + std::abs(dy) > 0.5) return false;  // jumped: not the branch we follow
    if (std::abs(dx) + std::abs(dy) < 1e-14) return true;
  }
  const LegEquations<double> e = leg_equations(pose_at(k, x[0], x[1], L1), L2, L3);
  return std::abs(e.f[0]) + std::abs(e.f[1]) < 1e-9 * (1 + L2 * L2 + L3 * L3);
}

// The inverse of the guide's Jacobian at a pose, as exact balls (any matrix is a valid Krawczyk
// preconditioner: doubles choose it). False when it is singular.
bool preconditioner(const LegEquations<double>& e, slong prec, R Y[2][2]) {
  const double d = e.J[0][0] * e.J[1][1] - e.J[0][1] * e.J[1][0];
  if (d == 0 || !std::isfinite(d)) return false;
  Y[0][0] = R(e.J[1][1] / d, prec), Y[0][1] = R(-e.J[0][1] / d, prec);
  Y[1][0] = R(-e.J[1][0] / d, prec), Y[1][1] = R(e.J[0][0] / d, prec);
  return true;
}

// K = c - Y f(c) [- Y f_s(c, S) (S - sm)] + (I - Y df(X)) (X - c): the parametric Krawczyk
// operator (f_s given) or the point one (f_s null).
void krawczyk(const R Y[2][2], const LegEquations<R>& at_c, const LegEquations<R>& on_box, const R* box,
              const R* centre, const R* f_s, const R& Sd, R K[2]) {
  const slong prec = Y[0][0].prec();
  for (int i = 0; i < 2; ++i) {
    R acc = centre[i] - (Y[i][0] * at_c.f[0] + Y[i][1] * at_c.f[1]);
    if (f_s) acc = acc - (Y[i][0] * f_s[0] + Y[i][1] * f_s[1]) * Sd;
    for (int j = 0; j < 2; ++j) {
      R m = R(i == j ? 1.0 : 0.0, prec) - (Y[i][0] * on_box.J[0][j] + Y[i][1] * on_box.J[1][j]);
      acc = acc + m * (box[j] - centre[j]);
    }
    K[i] = acc;
  }
}

// A failed Krawczyk test is the precision's fault when the rounding alone takes a visible share
// (1/16) of the box: the centre's image c - Y f(c) has exact inputs but for the design's numbers
// and the leg lengths, each rounded once, so its radius is the rounding's.
bool rounding_visible(const R Y[2][2], const LegEquations<R>& at_c, const R* box, const R* centre) {
  for (int i = 0; i < 2; ++i) {
    const R image = centre[i] - (Y[i][0] * at_c.f[0] + Y[i][1] * at_c.f[1]);
    Mag r;
    mag_mul_2exp_si(r.get(), arb_radref(image.get()), 4);
    if (mag_cmp(r.get(), arb_radref(box[i].get())) > 0) return true;
  }
  return false;
}

// Both sides of the enclosure below 2^-60: the pose to 15 digits and more.
bool tight(const R E[2]) {
  return mag_cmp_2exp_si(arb_radref(E[0].get()), -60) < 0 && mag_cmp_2exp_si(arb_radref(E[1].get()), -60) < 0;
}

// The enclosure is as narrow as prec bits let it be (within 2^16 of their rounding, the angles
// being O(1)): more contractions at this precision cannot make it tight.
bool rounding_bound(const R E[2], slong prec) {
  return mag_cmp_2exp_si(arb_radref(E[0].get()), 16 - prec) <= 0 && mag_cmp_2exp_si(arb_radref(E[1].get()), 16 - prec) <= 0;
}

R shift_2pi(const Arb& a, long k, slong prec) {
  R r(a, prec);
  if (k == 0) return r;
  R pi = R::zero(prec);
  arb_const_pi(pi.get(), prec);
  return r + R(double(2 * k), prec) * pi;
}

std::string describe_s(int segment, double s) {
  std::ostringstream o;
  o << "segment " << segment + 1 << " at s = " << s;
  return o.str();
}

// The legs over the box K of poses (L1 the ball of L1(s) over the step), hulled into the path's
// leg enclosures: |B1 - A1| = L1 exactly (B1 = L1 e(theta1)), |B2 - A2| and |B3 - A3| from the
// pose map's legs on K.
void hull_legs(const PoseShape<R>& k, const R K[2], const R& L1, TrackedPath* out) {
  const Pose<R> x = pose_at(k, K[0], K[1], L1);
  const slong prec = K[0].prec();
  const R* legs[3][2] = {{nullptr, nullptr}, {&x.l2x, &x.l2y}, {&x.l3x, &x.l3y}};
  for (int i = 0; i < 3; ++i) {
    Arb len;
    if (i == 0) arb_set(len.get(), L1.get());
    else arb_hypot(len.get(), legs[i][0]->get(), legs[i][1]->get(), prec);
    if (out->has_leg_enclosures) arb_union(out->leg_enclosures[i].get(), out->leg_enclosures[i].get(), len.get(), prec);
    else out->leg_enclosures[i] = len;
  }
  out->has_leg_enclosures = true;
}

}  // namespace

int det_sign_at(const Geometry& g, const mpq_class& L1, const DkPose& pose) {
  // Only the rounding can leave the sign undecided on a nonsingular pose's tight enclosure.
  for (slong prec = precision::kIsolationStart;; prec = precision::next(prec)) {
    const PoseShape<R> k = pose_shape(g, prec);
    const int s = sign_int(det_J(k, pose_at(k, R(pose.theta1, prec), R(pose.alpha, prec), R::of(L1, prec))));
    if (s != 0 || prec >= precision::cap_from(precision::kIsolationStart)) return s;
  }
}

TrackedPath track_polyline(const Geometry& g, const std::vector<std::array<mpq_class, 3>>& joints,
                           const DkPose& start, int start_sign, const DkResult& end_dk, int expect_end,
                           const TrackOptions& options) {
  TrackedPath out;
  long sample_every = 1;  // a sample every this many steps (doubled as the samples are thinned)
  const PoseShape<double> kd = guide_shape(g);
  // The working precision: the policy's start, doubled while a failed step shows the rounding
  // (rounding_visible), never above its cap. It stays raised for the rest of the polyline.
  slong prec = options.start_prec;
  const slong cap = precision::cap_from(options.start_prec);
  PoseShape<R> kb = pose_shape(g, prec);
  out.max_prec = prec;
  out.min_abs_det_normalized = 1;
  R E[2] = {R(start.theta1, prec), R(start.alpha, prec)};  // enclosure of the tracked pose at the current s
  double x[2] = {E[0].mid(), E[1].mid()};
  R X_last[2];
  TrackedVertex v0;
  v0.L1 = joints[0][0], v0.L2 = joints[0][1], v0.L3 = joints[0][2];
  v0.theta1 = E[0].arb(), v0.alpha = E[1].arb();
  out.vertices.push_back(v0);
  for (size_t seg = 0; seg + 1 < joints.size(); ++seg) {
    const auto& P = joints[seg];
    const auto& Q = joints[seg + 1];
    double Pd[3], Dd[3];
    R Pr[3], Dr[3];
    auto segment_balls = [&] {
      for (int i = 0; i < 3; ++i) Pr[i] = R::of(P[i], prec), Dr[i] = R::of(Q[i] - P[i], prec);
    };
    segment_balls();
    auto raise_precision = [&] {
      prec = precision::next(prec);
      out.max_prec = std::max(out.max_prec, prec);
      kb = pose_shape(g, prec);
      segment_balls();
    };
    for (int i = 0; i < 3; ++i) {
      Pd[i] = P[i].get_d();
      Dd[i] = mpq_class(Q[i] - P[i]).get_d();
    }
    if (P[0] != Q[0]) out.changes_L1 = true;
    auto Ld = [&](double s, int i) { return Pd[i] + s * Dd[i]; };
    // L(s) as balls, exactly rounded once (s a dyadic double: exact as a rational)
    auto L_at = [&](double s, R L[3]) {
      mpq_class sq;
      sq = s;
      for (int i = 0; i < 3; ++i) L[i] = R::of(P[i] + sq * (Q[i] - P[i]), prec);
    };
    double s0 = 0, h = 0.125;
    while (s0 < 1) {
      stop_point();
      if (out.steps >= options.max_steps) {
        out.why = "more than " + std::to_string(options.max_steps) + " certified steps, stopped at " +
                  describe_s(int(seg), s0) + " (the tracked pose stays close to a singularity all along: an "
                  "ill-conditioned path; --max-steps raises the bound)";
        return out;
      }
      if (h < 1e-9) {
        out.why = "the certified step became too small at " + describe_s(int(seg), s0) +
                  " (the tracked pose comes too close to a singularity, or the guide lost the branch)";
        return out;
      }
      const double s1 = std::min(1.0, s0 + h);
      const double sm = 0.5 * (s0 + s1);
      // predictor / corrector in doubles
      double xm[2] = {x[0], x[1]}, x1[2];
      bool ok = newton_d(kd, xm, Ld(sm, 0), Ld(sm, 1), Ld(sm, 2));
      x1[0] = xm[0] + (xm[0] - x[0]), x1[1] = xm[1] + (xm[1] - x[1]);
      ok = ok && newton_d(kd, x1, Ld(s1, 0), Ld(s1, 1), Ld(s1, 2));
      if (!ok || std::abs(x1[0] - x[0]) + std::abs(x1[1] - x[1]) > 0.2) {
        h *= 0.5;
        continue;
      }
      // The box X around the midpoint, holding the enclosure E of the previous step's end. Each
      // side at least a quarter of the step's largest move: a box flat in one coordinate (the
      // pose moving along theta1 only, say) cannot hold K, whose every side also takes a share
      // of the other sides through the spread of J over the box.
      R X[2];
      const double move[2] = {std::max(std::abs(x[0] - xm[0]), std::abs(x1[0] - xm[0])),
                              std::max(std::abs(x[1] - xm[1]), std::abs(x1[1] - xm[1]))};
      for (int i = 0; i < 2; ++i) {
        const double rad = 1.5 * move[i] + 0.25 * std::max(move[0], move[1]) + 1e-9;
        X[i] = hull(R::around(xm[i], rad, prec), E[i]);
        // inflated by 10 % so that K can fall strictly inside
        Mag m;
        mag_set_d(m.get(), 1.1);
        mag_mul(arb_radref(X[i].get()), arb_radref(X[i].get()), m.get());
      }
      const R S = hull(R(s0, prec), R(s1, prec));  // contains [s0, s1] (s0, s1 exact doubles)
      R Ls[3];
      for (int i = 0; i < 3; ++i) Ls[i] = Pr[i] + S * Dr[i];
      const R c[2] = {R(X[0].mid(), prec), R(X[1].mid(), prec)};
      // f(c, S) enclosed by the mean value form in s around sm: f(c, sm) + f_s(c, S) (S - sm), so
      // that Y f keeps the correlation of the two equations' variations over S
      R Lm[3];
      L_at(sm, Lm);
      const LegEquations<R> fc = leg_equations(pose_at(kb, c[0], c[1], Lm[0]), Lm[1], Lm[2]);
      const LegEquations<R> fcS = leg_equations(pose_at(kb, c[0], c[1], Ls[0]), Ls[1], Ls[2]);
      // f_s = df/dL . dL/ds, with df_i/dL_{i+1} = -2 L_{i+1}
      R fs[2];
      fs[0] = fcS.dL1[0] * Dr[0] + -(2.0 * Ls[1]) * Dr[1];
      fs[1] = fcS.dL1[1] * Dr[0] + -(2.0 * Ls[2]) * Dr[2];
      const R Sd = S - R(sm, prec);  // S - sm, sm the exact double at which Lm was taken
      const LegEquations<R> fX = leg_equations(pose_at(kb, X[0], X[1], Ls[0]), Ls[1], Ls[2]);
      R Y[2][2];
      if (!preconditioner(leg_equations(pose_at(kd, c[0].mid(), c[1].mid(), Ld(sm, 0)), Ld(sm, 1), Ld(sm, 2)), prec,
                          Y)) {
        h *= 0.5;
        continue;
      }
      R K[2];
      krawczyk(Y, fc, fX, X, c, fs, Sd, K);
      bool proved = boxjets::strictly_inside(K[0].arb(), X[0].arb()) && boxjets::strictly_inside(K[1].arb(), X[1].arb());
      if (!proved && prec < cap && rounding_visible(Y, fc, X, c)) {
        raise_precision();  // and the same step again
        continue;
      }
      double nlow = 0;
      if (proved) {
        // det J over the whole box (K holds the branch, but X is the box proved); the reported
        // bound must be a positive double too (it is, whenever det excludes 0 and the ratio is
        // above 1e-308)
        const R det = det_on_box(kb, X[0], X[1], Ls[0], &nlow);
        proved = sign_int(det) == start_sign && start_sign != 0 && nlow > 0;
      }
      if (!proved) {
        h *= 0.5;
        continue;
      }
      // enclosure at s1: every solution in X at s = s1 lies in K(X) at s1 (and in X)
      R L1b[3];
      L_at(s1, L1b);
      {
        const R c1[2] = {R(x1[0], prec), R(x1[1], prec)};
        const LegEquations<R> f1c = leg_equations(pose_at(kb, c1[0], c1[1], L1b[0]), L1b[1], L1b[2]);
        const LegEquations<R> f1X = leg_equations(pose_at(kb, X[0], X[1], L1b[0]), L1b[1], L1b[2]);
        R K1[2];
        krawczyk(Y, f1c, f1X, X, c1, nullptr, Sd, K1);
        for (int i = 0; i < 2; ++i) {
          if (!arb_contains(X[i].get(), K1[i].get())) arb_intersection(K1[i].get(), K1[i].get(), X[i].get(), prec);
          E[i] = K1[i];
        }
      }
      // contractions on the small box (more at a vertex, whose pose is reported), each with a
      // preconditioner at its centre: the contraction is then quadratic
      auto contract = [&](int rounds) {
        for (int it = 0; it < rounds; ++it) {
          const R c2[2] = {R(E[0].mid(), prec), R(E[1].mid(), prec)};
          const LegEquations<R> f2c = leg_equations(pose_at(kb, c2[0], c2[1], L1b[0]), L1b[1], L1b[2]);
          const LegEquations<R> f2X = leg_equations(pose_at(kb, E[0], E[1], L1b[0]), L1b[1], L1b[2]);
          preconditioner(leg_equations(pose_at(kd, c2[0].mid(), c2[1].mid(), Ld(s1, 0)), Ld(s1, 1), Ld(s1, 2)), prec,
                         Y);
          R K2[2];
          krawczyk(Y, f2c, f2X, E, c2, nullptr, Sd, K2);
          for (int i = 0; i < 2; ++i) arb_intersection(E[i].get(), E[i].get(), K2[i].get(), prec);
          if (tight(E)) break;
        }
      };
      contract(s1 == 1.0 ? 8 : 1);
      // A vertex's pose is printed with the digits its enclosure guarantees (15 when tight): when
      // the contraction stalls at the rounding of this precision, the precision is raised.
      while (s1 == 1.0 && !tight(E) && prec < cap && rounding_bound(E, prec)) {
        raise_precision();
        L_at(s1, L1b);
        contract(8);
      }
      out.min_abs_det_normalized = std::min(out.min_abs_det_normalized, nlow);
      hull_legs(kb, K, Ls[0], &out);
      ++out.steps;
      if (out.steps % sample_every == 0) {
        out.samples.push_back({Ld(sm, 0), Ld(sm, 1), Ld(sm, 2), xm[0], xm[1]});
        if (out.samples.size() >= TrackedPath::kMaxSamples) {
          // every other one kept: still evenly spaced, half as dense
          size_t kept = 0;
          for (size_t i = 0; i < out.samples.size(); i += 2) out.samples[kept++] = out.samples[i];
          out.samples.resize(kept);
          sample_every *= 2;
        }
      }
      if (options.progress) options.progress(seg, joints.size() - 1, out.steps);
      X_last[0] = X[0], X_last[1] = X[1];
      x[0] = x1[0], x[1] = x1[1];
      s0 = s1;
      h = std::min(0.5, h * 1.6);
    }
    TrackedVertex v;
    v.L1 = Q[0], v.L2 = Q[1], v.L3 = Q[2];
    v.theta1 = E[0].arb(), v.alpha = E[1].arb();
    out.vertices.push_back(v);
  }
  if (expect_end < 0) {
    out.certified = true;
    return out;
  }
  // The end: the expected direct-kinematics pose (shifted by multiples of 2 pi) inside the last
  // proved box, where the solution is unique, is the tracked one.
  auto inside = [&](int m) {
    const DkPose& p = end_dk.poses[m];
    const long kt = std::lround((E[0].mid() - mid_double(p.theta1)) / kTwoPi);
    const long ka = std::lround((E[1].mid() - mid_double(p.alpha)) / kTwoPi);
    const R t = shift_2pi(p.theta1, kt, prec), a = shift_2pi(p.alpha, ka, prec);
    return arb_contains(X_last[0].get(), t.get()) && arb_contains(X_last[1].get(), a.get());
  };
  if (inside(expect_end)) {
    out.certified = true;
    return out;
  }
  int ended = -1;
  for (int m = 0; m < int(end_dk.poses.size()); ++m)
    if (inside(m)) ended = m;
  out.why = ended >= 0 ? "the tracked path ends at mode " + std::to_string(ended + 1) + ", not the requested one"
                       : "the end of the tracked path could not be matched to a direct-kinematics solution";
  return out;
}

}  // namespace cuspidal
