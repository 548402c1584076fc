#include "apps/analyses/engine/cusp_limits.hpp"

#include <algorithm>

#include "roots/arb_util.hpp"

namespace cuspidal {
namespace {

// -1: x < b certainly, +1: x > b certainly, 0: the enclosure contains b.
int compare_ball(const Arb& x, const mpq_class& b) {
  const slong prec = std::max<slong>(64, arb_rel_accuracy_bits(x.get()) + 64);
  Arb d;
  arb_sub(d.get(), x.get(), ball(b, prec).get(), prec);
  if (arb_is_positive(d.get())) return 1;
  if (arb_is_negative(d.get())) return -1;
  return 0;
}

// One coordinate against its range: No with the bound passed, Undecided with the bound touched.
CuspWithin judge_leg(const Arb& x, const char* leg, const LegRange& range, int digits) {
  CuspWithin w;
  const int lo = compare_ball(x, range.lo);
  const int hi = range.hi ? compare_ball(x, *range.hi) : -1;
  if (lo < 0 || hi > 0) {
    w.within = Within::No;
    w.reason = std::string(leg) + (lo < 0 ? " < " + range.lo_text : " > " + range.hi_text);
  } else if (lo > 0 && hi < 0) {
    w.within = Within::Yes;
  } else {
    w.within = Within::Undecided;
    w.reason = std::string(leg) + " equals " + (lo == 0 ? range.lo_text : range.hi_text) + " to " +
               std::to_string(digits) + " digits: inside or outside not decided";
  }
  return w;
}

}  // namespace

LimitsJudgement judge_limits(const CuspReport& r, const JointLimits& limits) {
  LimitsJudgement j;
  for (size_t k = 0; k < r.cusps.size(); ++k) {
    const CuspPointReport& c = r.cusps[k];
    CuspWithin w;
    w.within = Within::Yes;
    for (int leg = 1; leg <= 2 && w.within != Within::No; ++leg) {
      if (!limits.leg[leg]) continue;
      const CuspWithin v = judge_leg(leg == 1 ? c.L2 : c.L3, JointLimits::kLegs[leg], *limits.leg[leg], r.digits);
      if (v.within != Within::Yes) w = v;  // No wins over Undecided
    }
    if (w.within == Within::Yes) ++j.count_within;
    if (w.within == Within::Undecided) {
      ++j.undecided;
      j.reasons.push_back("cusp " + std::to_string(k + 1) + ": " + w.reason);
    }
    j.cusps.push_back(w);
  }
  return j;
}

BoundedCuspReport compute_cusps_within_limits(const Geometry& g, const mpq_class& L1, const std::string& L1_text,
                                              const CuspOptions& options, const JointLimits& limits) {
  BoundedCuspReport b;
  CuspOptions opt = options;
  for (;;) {
    b.report = compute_cusps(g, L1, L1_text, opt);
    b.limits = judge_limits(b.report, limits);
    if (b.limits.decided() || !b.report.certified || opt.digits >= kMaxLimitDigits) return b;
    opt.digits = std::min(kMaxLimitDigits, 2 * opt.digits);
  }
}

}  // namespace cuspidal
