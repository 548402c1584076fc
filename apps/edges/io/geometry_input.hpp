// Geometry and leg lengths as the user writes them: a preset name (data/presets, embedded at
// build time), six exact numbers "a2,a3x,a3y,d1,d2,d3", or a JSON file with those six keys.
// Every number is read exactly; bad input throws InputError naming the field.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "apps/edges/io/json.hpp"
#include "kinematics/geometry.hpp"

namespace cuspidal {

// The preset names shipped in data/presets.
std::vector<std::string> preset_names();
std::optional<std::string> preset_json(const std::string& name);

// A geometry from a JSON object with the six keys (strings or numbers, read as written).
GeometryInput geometry_from_json(const json::Value& v, const std::string& where);
// spec: preset, "a2,a3x,a3y,d1,d2,d3", or a path to a JSON file; `field` names it in errors.
Geometry resolve_geometry(const std::string& spec, const std::string& field = "geometry");

// Writes the geometry inputs as a JSON object.
void write_geometry(json::Writer& w, const Geometry& g);

// L1 (or any leg length): exact, positive.
mpq_class parse_leg_length(const std::string& text, const std::string& field);

}  // namespace cuspidal
