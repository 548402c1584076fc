// Joint (stroke) limits: each leg length L_i in a closed range [lo, hi] (hi may be infinite), or
// free. Exact rationals, validated once (lo >= 0, lo <= hi); the text each bound was written in
// is kept for output. docs/limits.md.
#pragma once
#include <gmpxx.h>

#include <array>
#include <optional>
#include <string>

namespace cuspidal {

struct LegRange {
  mpq_class lo = 0;
  std::optional<mpq_class> hi;  // none: no upper bound
  std::string lo_text = "0", hi_text = "inf";
  bool contains(const mpq_class& x) const { return lo <= x && (!hi || x <= *hi); }
  bool bounded_below() const { return lo > 0; }
  // "[5, 30]", "[5, inf)"
  std::string describe() const;
};

struct JointLimits {
  static constexpr std::array<const char*, 3> kLegs = {"L1", "L2", "L3"};
  std::array<std::optional<LegRange>, 3> leg;  // leg[0] is L1; none: that leg is free

  bool any() const { return leg[0] || leg[1] || leg[2]; }
  // A leg that restricts something: a range other than [0, inf).
  bool restricts(int i) const { return leg[i] && (leg[i]->bounded_below() || leg[i]->hi); }
  bool contains(int i, const mpq_class& x) const { return !leg[i] || leg[i]->contains(x); }
  // "L1 in [5, 30], L2 in [0, 40]" (free legs left out; "none" when no leg is bounded).
  std::string describe() const;
  // The --limits text that gives these limits back: "L1=5..30,L3=0..inf" ("" when none).
  std::string spec() const;
};

// InputError(field) when x is outside leg i's range (a slice's L1 outside its range is refused).
void require_within(const JointLimits& limits, int i, const mpq_class& x, const std::string& x_text,
                    const std::string& field);

// Throws InputError(field) when lo > hi or lo < 0; `leg` names the leg in the message.
LegRange make_leg_range(const mpq_class& lo, const std::optional<mpq_class>& hi, const std::string& lo_text,
                        const std::string& hi_text, const std::string& field);

}  // namespace cuspidal
