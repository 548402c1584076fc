#include "apps/edges/io/geometry_input.hpp"

#include <unistd.h>

#include <sstream>

#include "apps/edges/files/files.hpp"

#include "presets.hpp"  // generated from data/presets/*.json

namespace cuspidal {

std::vector<std::string> preset_names() {
  std::vector<std::string> names;
  for (const auto& p : kPresets) names.push_back(p.name);
  return names;
}

std::optional<std::string> preset_json(const std::string& name) {
  for (const auto& p : kPresets)
    if (name == p.name) return std::string(p.json);
  return std::nullopt;
}

GeometryInput geometry_from_json(const json::Value& v, const std::string& where) {
  if (v.type != json::Value::Object) throw InputError(where, "expected a JSON object with keys a2, a3x, a3y, d1, d2, d3");
  GeometryInput in;
  for (int i = 0; i < 6; ++i) {
    const char* key = GeometryInput::kKeys[i];
    const json::Value* x = v.find(key);
    if (!x) throw InputError(key, "missing key in " + where);
    if (x->type != json::Value::String && x->type != json::Value::Number)
      throw InputError(key, "must be a number or a string holding an exact number");
    in.text[i] = x->text;
  }
  return in;
}

Geometry resolve_geometry(const std::string& spec, const std::string& field) {
  if (spec.empty()) throw InputError(field, "empty (expected a preset, six numbers or a JSON file)");
  if (auto preset = preset_json(spec)) return Geometry::from_strings(geometry_from_json(json::parse(*preset), spec));
  if (spec.find(',') != std::string::npos) {
    GeometryInput in;
    std::stringstream ss(spec);
    std::string item;
    int n = 0;
    while (std::getline(ss, item, ',')) {
      if (n >= 6) throw InputError(field, "expected six numbers a2,a3x,a3y,d1,d2,d3, got more");
      in.text[n++] = item;
    }
    if (n != 6 || spec.back() == ',')
      throw InputError(field, "expected six numbers a2,a3x,a3y,d1,d2,d3, got " + std::to_string(n));
    return Geometry::from_strings(in);
  }
  if (::access(spec.c_str(), F_OK) != 0) {
    std::string names;
    for (const auto& p : preset_names()) names += (names.empty() ? "" : ", ") + p;
    throw InputError(field, "'" + shown(spec) + "' is neither a preset (" + names + "), six numbers, nor a readable file");
  }
  const std::string text = files::read_input_file(spec, field, files::kMaxGeometryFileBytes);
  json::Value v;
  try {
    v = json::parse(text);
  } catch (const json::ParseError& e) {
    throw InputError(field, shown(spec) + ": " + e.what());
  }
  return Geometry::from_strings(geometry_from_json(v, spec));
}

mpq_class parse_leg_length(const std::string& text, const std::string& field) {
  const mpq_class L1 = parse_exact_number(text, field);
  if (L1 <= 0) throw InputError(field, "leg length must be positive, got " + text);
  return L1;
}

void write_geometry(json::Writer& w, const Geometry& g) {
  w.begin_object();
  for (int i = 0; i < 6; ++i) w.key(GeometryInput::kKeys[i]).value(exact_decimal_or_fraction(
      parse_exact_number(g.input().text[i], GeometryInput::kKeys[i])));
  w.end_object();
}

}  // namespace cuspidal
