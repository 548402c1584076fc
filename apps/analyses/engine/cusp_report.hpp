// Output of a CuspReport: the JSON object of `cusps --json` (a contract: keys are checked from
// outside), the readable table, and the --explain log.
#pragma once
#include <ostream>

#include "apps/analyses/engine/cusp_engine.hpp"
#include "apps/analyses/engine/cusp_limits.hpp"
#include "apps/edges/io/json.hpp"

namespace cuspidal {

// A slice's report with its joint limits and the judgement of its cusps against them (both or
// neither): the JSON then has `limits`, `count_within_limits`, each cusp's `within_limits`
// (true, false, null when undecided) and `within_limits_reason` when not true; `certified` is
// false and `uncertified_reasons` says why when a cusp is undecided. Without them the output is
// the unbounded report's, byte for byte.
struct LimitsView {
  const JointLimits* limits = nullptr;
  const LimitsJudgement* judgement = nullptr;
  bool any() const { return limits && judgement; }
};

void write_cusp_points_json(json::Writer& w, const CuspReport& r, const LimitsView& within = {});
void write_cusp_report_json(json::Writer& w, const CuspReport& r, const Geometry& g, bool with_timings = true,
                            const LimitsView& within = {});
void print_cusp_table(std::ostream& out, const CuspReport& r, bool explain, const LimitsView& within = {});
// "yes", "no", "undecided".
const char* within_name(Within w);

}  // namespace cuspidal
