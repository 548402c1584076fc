// Shared pieces of the command line: flag parsing, geometry resolution (preset name, six
// numbers or a JSON file), and the exit-status convention (2 = bad input, named field).
#pragma once
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "apps/json.hpp"
#include "kinematics/geometry.hpp"

namespace cuspidal {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;

// --key value, --key=value and boolean --key. Unknown keys are errors.
class Args {
 public:
  Args(const std::vector<std::string>& argv, const std::set<std::string>& valued,
       const std::set<std::string>& boolean);
  bool has(const std::string& k) const { return values_.count(k) > 0; }
  std::string get(const std::string& k) const;  // InputError when missing
  std::string get_or(const std::string& k, const std::string& fallback) const;
  bool flag(const std::string& k) const { return flags_.count(k) > 0; }
  int get_int(const std::string& k, int fallback, int lo, int hi) const;

 private:
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
};

// The preset names shipped in data/presets.
std::vector<std::string> preset_names();
std::optional<std::string> preset_json(const std::string& name);

// A geometry from a JSON object with the six keys (strings or numbers, read as written).
GeometryInput geometry_from_json(const json::Value& v, const std::string& where);
// G: preset, "a2,a3x,a3y,d1,d2,d3", or a path to a JSON file.
Geometry resolve_geometry(const std::string& spec);

// Writes the geometry inputs as a JSON object.
void write_geometry(json::Writer& w, const Geometry& g);

// L1 (or any leg length): exact, positive.
mpq_class parse_leg_length(const std::string& text, const std::string& field);

}  // namespace cuspidal
