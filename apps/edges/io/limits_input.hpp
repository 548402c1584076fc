// Joint limits as the user writes them (docs/limits.md):
//   --limits A..B                     the same range for the three legs
//   --limits L1=A..B,L2=C..D,L3=E..F  per leg; a leg left out is free; "inf" as an upper bound
// and in a geometry file or a batch record as "limits": {"L1": ["5", "30"], "L2": ["0", "inf"]}.
// Exact numbers as everywhere; bad limits (A > B, a negative bound, a malformed number, a leg
// named twice or unknown) throw InputError naming the field.
#pragma once
#include <optional>
#include <string>

#include "apps/edges/io/json.hpp"
#include "kinematics/joint_limits.hpp"

namespace cuspidal {

JointLimits parse_limits(const std::string& text, const std::string& field = "limits");
JointLimits limits_from_json(const json::Value& v, const std::string& field = "limits");
// The "limits" key of a geometry file (none for a preset, six numbers, or a file without it).
std::optional<JointLimits> geometry_file_limits(const std::string& geometry_spec);
// The limits of a run: the flag's when given (it overrides the file's), else the geometry
// file's, else none (every leg free).
JointLimits resolve_limits(const std::string& flag_text, const std::string& geometry_spec,
                           const std::string& field = "limits");

// {"L1": ["5", "30"], "L3": ["0", "inf"]}: the bounded legs, bounds as written.
void write_limits(json::Writer& w, const JointLimits& l);

}  // namespace cuspidal
