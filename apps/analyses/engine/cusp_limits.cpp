#include "apps/analyses/engine/cusp_limits.hpp"

#include <algorithm>
#include <optional>

#include "roots/arb_util.hpp"

namespace cuspidal {
namespace {

// -1: x < b certainly, +1: x > b certainly, 0: the enclosure contains b. b's ball is made
// finer until it is far below x's radius (an exact x, e.g. a length computed exactly on an
// exact fiber, is compared up to 2^14 bits: b's rounding must not hide a difference).
int compare_ball(const Arb& x, const mpq_class& b) {
  const bool exact = arb_is_exact(x.get());
  const slong accuracy = exact ? 0 : std::max<slong>(0, arb_rel_accuracy_bits(x.get()));
  for (slong prec = 64; prec <= 16384; prec *= 2) {
    Arb d;
    arb_sub(d.get(), x.get(), ball(b, prec).get(), prec);
    if (arb_is_positive(d.get())) return 1;
    if (arb_is_negative(d.get())) return -1;
    if (!exact && prec > accuracy + 128) break;
  }
  return 0;
}

// A coordinate against one bound: below (-1), above (+1), equal to it exactly (Equal), or not
// told (0 with the reason).
struct Side {
  int cmp = 0;
  bool equal = false;
  std::string why;
};

Side side_of(const CuspPointReport& c, int leg, const mpq_class& b, const std::string& b_text, int digits,
             const ScaledSlice* slice) {
  Side s;
  s.cmp = compare_ball(leg == 1 ? c.L2 : c.L3, b);
  if (s.cmp != 0) return s;
  const std::string name = JointLimits::kLegs[leg];
  s.why = name + " equals " + b_text + " to " + std::to_string(digits) + " digits";
  if (!slice || !c.exact) {
    s.why += " (no exact description of the cusp to test it against the bound)";
    return s;
  }
  const elimination::EqualityTest t =
      elimination::leg_squared_equals(*slice, *c.exact, c.theta1, c.alpha, leg + 1, b * b);
  if (t.verdict == elimination::Equality::Equal) {
    s.equal = true;
  } else if (t.verdict == elimination::Equality::Differs) {
    s.why += "; it differs from it exactly (" + t.why + "), on a side not told at these digits";
  } else {
    s.why += "; the exact test did not decide: " + t.why;
  }
  return s;
}

// One coordinate against its range: No with the bound passed, Undecided with the bound touched.
CuspWithin judge_leg(const CuspPointReport& c, int leg, const LegRange& range, int digits, const ScaledSlice* slice) {
  CuspWithin w;
  const char* name = JointLimits::kLegs[leg];
  // A length is never negative: a lower bound 0 holds.
  const Side lo = range.lo > 0 ? side_of(c, leg, range.lo, range.lo_text, digits, slice) : Side{1, false, ""};
  Side hi{-1, false, ""};
  if (range.hi && !(lo.cmp < 0)) hi = side_of(c, leg, *range.hi, range.hi_text, digits, slice);
  if (lo.cmp < 0 || hi.cmp > 0) {
    w.within = Within::No;
    w.reason = std::string(name) + (lo.cmp < 0 ? " < " + range.lo_text : " > " + range.hi_text);
  } else if ((lo.cmp > 0 || lo.equal) && (hi.cmp < 0 || hi.equal)) {
    w.within = Within::Yes;
  } else {
    w.within = Within::Undecided;
    w.reason = (lo.cmp == 0 && !lo.equal ? lo.why : hi.why) + ": inside or outside not decided";
  }
  return w;
}

}  // namespace

LimitsJudgement judge_limits(const CuspReport& r, const JointLimits& limits, const ScaledSlice* slice) {
  LimitsJudgement j;
  for (size_t k = 0; k < r.cusps.size(); ++k) {
    const CuspPointReport& c = r.cusps[k];
    CuspWithin w;
    w.within = Within::Yes;
    for (int leg = 1; leg <= 2 && w.within != Within::No; ++leg) {
      if (!limits.leg[leg]) continue;
      const CuspWithin v = judge_leg(c, leg, *limits.leg[leg], r.digits, slice);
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
  std::optional<ScaledSlice> slice;
  for (;;) {
    b.report = compute_cusps(g, L1, L1_text, opt);
    b.limits = judge_limits(b.report, limits);
    if (!b.limits.decided()) {  // the exact tests, where the enclosures hold a bound
      if (!slice) slice = ScaledSlice::make(g, L1);
      b.limits = judge_limits(b.report, limits, &*slice);
    }
    if (b.limits.decided() || !b.report.certified || opt.digits >= kMaxLimitDigits) break;
    opt.digits = std::min(kMaxLimitDigits, 2 * opt.digits);
  }
  b.report.digits = options.digits;
  return b;
}

}  // namespace cuspidal
