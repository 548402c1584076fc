#include "kinematics/joint_limits.hpp"

#include "algebra/exact_number.hpp"

namespace cuspidal {

std::string LegRange::describe() const {
  return "[" + lo_text + ", " + (hi ? hi_text + "]" : std::string("inf)"));
}

std::string JointLimits::describe() const {
  std::string s;
  for (int i = 0; i < 3; ++i)
    if (leg[i]) s += (s.empty() ? "" : ", ") + std::string(kLegs[i]) + " in " + leg[i]->describe();
  return s.empty() ? "none" : s;
}

std::string JointLimits::spec() const {
  std::string s;
  for (int i = 0; i < 3; ++i)
    if (leg[i]) s += (s.empty() ? "" : ",") + std::string(kLegs[i]) + "=" + leg[i]->lo_text + ".." + leg[i]->hi_text;
  return s;
}

void require_within(const JointLimits& limits, int i, const mpq_class& x, const std::string& x_text,
                    const std::string& field) {
  if (limits.contains(i, x)) return;
  throw InputError(field, shown(x_text) + " is outside the joint limits " + std::string(JointLimits::kLegs[i]) + " in " +
                              limits.leg[i]->describe());
}

LegRange make_leg_range(const mpq_class& lo, const std::optional<mpq_class>& hi, const std::string& lo_text,
                        const std::string& hi_text, const std::string& field) {
  if (lo < 0) throw InputError(field, "a leg length cannot be negative: lower bound " + shown(lo_text));
  if (hi && *hi < lo)
    throw InputError(field, "empty range: lower bound " + shown(lo_text) + " is above upper bound " + shown(hi_text));
  if (hi && *hi == 0) throw InputError(field, "upper bound 0: a leg of length 0 is not a manipulator");
  LegRange r;
  r.lo = lo;
  r.hi = hi;
  r.lo_text = lo_text;
  r.hi_text = hi ? hi_text : "inf";
  return r;
}

}  // namespace cuspidal
