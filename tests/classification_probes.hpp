// Where the classification over L1 claims a count, and the points where the consistency tests
// check it against the slice engine (tests/test_design_consistency.cpp without limits,
// tests/test_design_limits_catalogue.cpp with them): points the classification did not use.
#pragma once
#include <algorithm>
#include <vector>

#include "apps/analyses/sweep/classification.hpp"

namespace cuspidal_test {

// The count the classification claims at L1 = x: the interval that holds x (its ends only when
// included), unless x is one of that interval's undecided critical values, or an end of L1's
// joint range the interval holds whose own count is undecided. -1: nothing claimed.
inline int claimed_count(const cuspidal::Classification& c, const mpq_class& x) {
  for (const auto& iv : c.intervals) {
    if (!iv.certified) continue;
    const bool above_lo = iv.lo < x || (iv.lo == x && iv.lo_included);
    const bool below_hi = !iv.hi || x < *iv.hi || (*iv.hi == x && iv.hi_included);
    if (!above_lo || !below_hi) continue;
    for (size_t k : iv.undecided) {
      const cuspidal::CriticalValue& cv = c.critical[k];
      if (cv.exact() && cv.lo == x) return -1;
    }
    if (iv.low_end_inside && c.low_end && c.low_end->lo == x && !c.low_end->certified) return -1;
    if (iv.high_end_inside && c.high_end && c.high_end->lo == x && !c.high_end->certified) return -1;
    return iv.count;
  }
  return -1;
}

// Points of an interval other than the classification's samples: the included ends, and the
// thirds of its first and last gaps (one more point each for an unbounded gap).
inline std::vector<mpq_class> probe_points(const cuspidal::Classification& c, const cuspidal::ClassInterval& iv) {
  std::vector<mpq_class> pts;
  if (iv.gaps.empty()) return {iv.lo};
  if (iv.lo_included) pts.push_back(iv.lo);
  if (iv.hi && iv.hi_included) pts.push_back(*iv.hi);
  for (size_t k : {iv.gaps.front(), iv.gaps.back()}) {
    const cuspidal::Gap& gap = c.gaps[k];
    if (gap.hi) {
      const mpq_class w = (*gap.hi - gap.lo) / 3;
      pts.push_back(gap.lo + w);
      pts.push_back(gap.lo + 2 * w);
    } else {
      pts.push_back(gap.lo + mpq_class(1, 3));
      pts.push_back(gap.lo * 2 + 7);
    }
  }
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  return pts;
}

// Every point the consistency tests probe: each certified interval's probe points, every exact
// critical value, and the ends of L1's joint range.
inline std::vector<mpq_class> all_probe_points(const cuspidal::Classification& c) {
  std::vector<mpq_class> pts;
  for (const auto& iv : c.intervals)
    if (iv.certified)
      for (const auto& x : probe_points(c, iv)) pts.push_back(x);
  for (const auto& cv : c.critical)
    if (cv.exact()) pts.push_back(cv.lo);
  for (const auto* end : {&c.low_end, &c.high_end})
    if (*end) pts.push_back((*end)->lo);
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  return pts;
}

}  // namespace cuspidal_test
