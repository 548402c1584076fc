// The tests' own route to "how many cusps of a slice lie inside a joint-limit box": the unbounded
// slice engine's cusps (compute_cusps, no limits), each cusp's L2 and L3 evaluated here from its
// (theta1, alpha) and the design's six numbers in MPFR at 256 bits (the platform written out, not
// the engine's slice, not judge_limits), compared with the bounds. A leg that this route cannot
// tell from a bound (within `closeness` plus what the angles' enclosures allow) is counted apart,
// never guessed. Shared by tests/test_design_limits.cpp and tests/test_design_limits_catalogue.cpp.
#pragma once
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "algebra/exact_number.hpp"
#include "apps/analyses/engine/cusp_engine.hpp"
#include "apps/analyses/sweep/sweep.hpp"
#include "kinematics/joint_limits.hpp"
#include "mpfr_real.hpp"
#include "roots/real_roots.hpp"

namespace cuspidal_test {

inline M arb_mid(const cuspidal::Arb& x) {
  M m;
  arf_get_mpfr(m.v, arb_midref(x.get()), MPFR_RNDN);
  return m;
}

inline M arb_rad(const cuspidal::Arb& x) {
  arf_t r;
  arf_init(r);
  arf_set_mag(r, arb_radref(x.get()));
  M m;
  arf_get_mpfr(m.v, r, MPFR_RNDU);
  arf_clear(r);
  return m;
}

struct FilteredCusps {
  bool certified = false;           // the engine's report
  std::vector<double> L2, L3;       // to choose boxes (a double guides, never decides)
  int within = 0;                   // cusps with L2 and L3 in the closed ranges
  int near_bound = 0;               // cusps with a leg this route cannot tell from a bound
};

// -1 / +1: x below / above b; 0: within `margin` of b (not told).
inline int side_of_bound(const M& x, const mpq_class& b, const M& margin) {
  const M d = x - of(b);
  if (mabs(d) <= margin) return 0;
  return mpfr_sgn(d.v) < 0 ? -1 : 1;
}

// The cusps of the unbounded engine at L1 (`digits` digits) against the box (L2, L3 only): B1 = L1
// (cos theta1, sin theta1), B2 = B1 + d1 (cos alpha, sin alpha), B3 = B1 + R(alpha) (p, q), q >= 0
// (the paper's orientation); L2 = |B2 - A2|, L3 = |B3 - A3|. A leg moves by at most L1 |dtheta1| +
// max(d1, d3) |dalpha| within the angles' enclosures: a leg within 10^closeness_exp plus that of a
// bound is near it.
inline FilteredCusps filtered_cusps(const cuspidal::Geometry& g, const mpq_class& L1,
                                    const cuspidal::JointLimits& limits, int digits, long closeness_exp) {
  cuspidal::CuspOptions o;
  o.digits = digits;
  const cuspidal::CuspReport r = cuspidal::compute_cusps(g, L1, cuspidal::exact_string(L1), o);
  FilteredCusps out;
  out.certified = r.certified;
  if (!r.certified) return out;
  MpfrBits bits(256);
  const M L = of(L1), d1 = of(g.d1()), a2 = of(g.a2()), a3x = of(g.a3x()), a3y = of(g.a3y());
  const mpq_class pq = (g.d1() * g.d1() + g.d3() * g.d3() - g.d2() * g.d2()) / (2 * g.d1());
  const M p = of(pq), q = msqrt(mabs(of(g.d3() * g.d3() - pq * pq)));
  const M reach = of(std::max(g.d1(), g.d3()));
  for (const auto& c : r.cusps) {
    const M th = arb_mid(c.theta1), al = arb_mid(c.alpha);
    const M margin = pow10(closeness_exp) + L * arb_rad(c.theta1) + reach * arb_rad(c.alpha);
    const M ca = mcos(al), sa = msin(al);
    const M b1x = L * mcos(th), b1y = L * msin(th);
    const M u2 = b1x + d1 * ca - a2, v2 = b1y + d1 * sa;
    const M u3 = b1x + p * ca - q * sa - a3x, v3 = b1y + p * sa + q * ca - a3y;
    const M leg[2] = {msqrt(u2 * u2 + v2 * v2), msqrt(u3 * u3 + v3 * v3)};
    out.L2.push_back(leg[0].d());
    out.L3.push_back(leg[1].d());
    bool in = true, near = false;
    for (int i = 0; i < 2; ++i) {
      const auto& range = limits.leg[size_t(i + 1)];
      if (!range) continue;
      if (range->lo > 0) {  // a lower bound 0 always holds
        const int s = side_of_bound(leg[i], range->lo, margin);
        if (s == 0) near = true;
        if (s < 0) in = false;
      }
      if (range->hi) {
        const int s = side_of_bound(leg[i], *range->hi, margin);
        if (s == 0) near = true;
        if (s > 0) in = false;
      }
    }
    if (near) ++out.near_bound;
    else if (in) ++out.within;
  }
  return out;
}

// The values sorted, those within 1e-9 of the previous one left out (symmetric designs have
// pairs of cusps with the same legs).
inline std::vector<double> distinct_values(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end(), [](double a, double b) { return b - a < 1e-9; }), v.end());
  return v;
}

// A bound just above the k-th smallest of the distinct values (a short decimal 0.01 to 0.05 above
// it, or a quarter to a half of the way to the next one when that is nearer): the cusps it comes
// from cross it as L1 moves, unless their leg stands still. Empty when the next value is within
// 1e-6.
inline std::string bound_above(const std::vector<double>& values, size_t k) {
  const std::vector<double> v = distinct_values(values);
  if (k >= v.size()) return "";
  const double gap = k + 1 < v.size() ? v[k + 1] - v[k] : 1;
  if (gap < 1e-6) return "";
  const mpq_class lo(v[k] + std::min(0.01, gap / 4)), hi(v[k] + std::min(0.05, gap / 2));
  return cuspidal::sweep_number(cuspidal::shortest_decimal_between(lo, hi));
}

}  // namespace cuspidal_test
