// Which cusps of a slice lie inside the joint limits (docs/limits.md). A cusp's L2 and L3 are
// algebraic numbers known by certified enclosures: a cusp is inside when both enclosures lie in
// their closed ranges, outside when one lies beyond a bound. A coordinate whose enclosure holds
// a bound b is tested exactly (elimination/leg_at_cusp: L_i^2 = b^2 at the cusp, from the cusp's
// exact description): equal, it is on the bound, inside the closed range; different, the slice
// is recomputed with more digits until the enclosure leaves b. What neither decides stays
// undecided, with the reason, never guessed. L1 is the slice's own: a slice whose L1 is outside
// its range is refused by the front ends before any computation.
#pragma once
#include <string>
#include <vector>

#include "apps/analyses/engine/cusp_engine.hpp"
#include "kinematics/joint_limits.hpp"
#include "kinematics/scaled_slice.hpp"

namespace cuspidal {

enum class Within { Yes, No, Undecided };

struct CuspWithin {
  Within within = Within::Undecided;
  std::string reason;  // No: the bound it is beyond; Undecided: the coordinate not told from a bound
};

struct LimitsJudgement {
  std::vector<CuspWithin> cusps;  // one per cusp of the report, in its order
  int count_within = 0;           // cusps decided inside
  int undecided = 0;
  std::vector<std::string> reasons;  // one per undecided cusp
  bool decided() const { return undecided == 0; }
};

// The cusps of r against the limits (L2, L3 only; L1 is the slice's), by their enclosures; with
// `slice` (the ScaledSlice of r's geometry and L1), a coordinate whose enclosure holds a bound is
// tested exactly against it.
LimitsJudgement judge_limits(const CuspReport& r, const JointLimits& limits, const ScaledSlice* slice = nullptr);

// compute_cusps, then the judgement (exact tests included); while a cusp is undecided the slice
// is recomputed at twice the digits, up to kMaxLimitDigits. The report returned is the last one
// computed, with `digits` set back to the digits asked (its values are printed at those).
constexpr int kMaxLimitDigits = 240;
struct BoundedCuspReport {
  CuspReport report;
  LimitsJudgement limits;
};
BoundedCuspReport compute_cusps_within_limits(const Geometry& g, const mpq_class& L1, const std::string& L1_text,
                                              const CuspOptions& options, const JointLimits& limits);

}  // namespace cuspidal
