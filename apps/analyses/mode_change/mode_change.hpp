// The designer's question (docs/limits.md): can the robot change assembly mode without a
// singularity inside its joint limits? Yes, with a certified example: a cusp inside the limits
// at some L1 of the range and a certified non-singular path around it that keeps every leg
// inside them (apps/analyses/path). The search for the path's joint point is guided by doubles
// (points on small circles around the cusp); only the tracked path decides. When no cusp lies
// inside the limits for any L1 of the range (a certified classification), the answer is that
// fact, stated as exactly that: it rules out a change around a cusp, not every conceivable one.
#pragma once
#include <gmpxx.h>

#include <optional>
#include <string>
#include <vector>

#include "apps/analyses/path/path_planner.hpp"
#include "apps/edges/io/json.hpp"
#include "kinematics/geometry.hpp"
#include "kinematics/joint_limits.hpp"

namespace cuspidal {

enum class ModeChangeAnswer { Yes, NoCuspInside, Undecided };

struct ModeChangeExample {
  mpq_class L1;                  // the slice of the example
  int cusp = 0;                  // 1-based, in the slice's cusps (cusps --json order)
  std::string cusp_L2, cusp_L3;  // its certified coordinates (decimals at the slice's digits)
  mpq_class L2, L3;              // the joint point the path starts and ends at
  int from_mode = 0, to_mode = 0;
  ModePath path;                 // certified, within the limits, around the cusp
  std::string limits_spec;       // the --limits text of the run (for the command that redoes it)
  std::string geometry_spec;     // the six numbers as given, a2,a3x,a3y,d1,d2,d3 (for that command too)
};

struct ModeChangeVerdict {
  ModeChangeAnswer answer = ModeChangeAnswer::Undecided;
  std::string statement;         // the answer in words, with what it claims and what it does not
  std::optional<ModeChangeExample> example;
  std::vector<std::string> tried;  // Undecided: the slices and cusps tried, and why each failed
};

// A slice L1 = c of the range where the classification certified at least one cusp inside the
// limits (the gaps' samples of `cusps_within_limits`), tried in order until a path is found.
// no_cusp_anywhere: the certified fact that no cusp lies inside the limits for any L1 of the
// range (then slices is empty and the answer is NoCuspInside); `range` names that range.
ModeChangeVerdict mode_change_within_limits(const Geometry& g, const JointLimits& limits,
                                            const std::vector<mpq_class>& slices, bool no_cusp_anywhere,
                                            const std::string& range);

void write_mode_change_json(json::Writer& w, const ModeChangeVerdict& v);
std::string mode_change_text(const ModeChangeVerdict& v);

}  // namespace cuspidal
