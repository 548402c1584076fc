#include "apps/cli.hpp"

#include <fstream>
#include <sstream>

#include "presets.hpp"  // generated from data/presets/*.json

namespace cuspidal {

Args::Args(const std::vector<std::string>& argv, const std::set<std::string>& valued,
           const std::set<std::string>& boolean) {
  for (size_t i = 0; i < argv.size(); ++i) {
    std::string a = argv[i];
    if (a.rfind("--", 0) != 0) throw InputError(a, "unexpected argument (flags start with --)");
    std::string key = a.substr(2), value;
    bool has_value = false;
    const size_t eq = key.find('=');
    if (eq != std::string::npos) {
      value = key.substr(eq + 1);
      key = key.substr(0, eq);
      has_value = true;
    }
    if (valued.count(key)) {
      if (!has_value) {
        if (i + 1 >= argv.size()) throw InputError("--" + key, "missing value");
        value = argv[++i];
      }
      values_[key] = value;
    } else if (boolean.count(key)) {
      if (has_value) throw InputError("--" + key, "takes no value");
      flags_.insert(key);
    } else {
      throw InputError("--" + key, "unknown flag");
    }
  }
}

std::string Args::get(const std::string& k) const {
  auto it = values_.find(k);
  if (it == values_.end()) throw InputError("--" + k, "is required");
  return it->second;
}

std::string Args::get_or(const std::string& k, const std::string& fallback) const {
  auto it = values_.find(k);
  return it == values_.end() ? fallback : it->second;
}

int Args::get_int(const std::string& k, int fallback, int lo, int hi) const {
  if (!has(k)) return fallback;
  const std::string v = get(k);
  if (v.empty() || v.size() > 9 || v.find_first_not_of("0123456789") != std::string::npos)
    throw InputError("--" + k, "'" + v + "' is not a positive integer");
  const int n = std::stoi(v);
  if (n < lo || n > hi)
    throw InputError("--" + k, "must be between " + std::to_string(lo) + " and " + std::to_string(hi) + ", got " + v);
  return n;
}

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

Geometry resolve_geometry(const std::string& spec) {
  if (spec.empty()) throw InputError("--geometry", "empty (expected a preset, six numbers or a JSON file)");
  if (auto preset = preset_json(spec)) return Geometry::from_strings(geometry_from_json(json::parse(*preset), spec));
  if (spec.find(',') != std::string::npos) {
    GeometryInput in;
    std::stringstream ss(spec);
    std::string item;
    int n = 0;
    while (std::getline(ss, item, ',')) {
      if (n >= 6) throw InputError("--geometry", "expected six numbers a2,a3x,a3y,d1,d2,d3, got more");
      in.text[n++] = item;
    }
    if (n != 6 || spec.back() == ',')
      throw InputError("--geometry", "expected six numbers a2,a3x,a3y,d1,d2,d3, got " + std::to_string(n));
    return Geometry::from_strings(in);
  }
  std::ifstream f(spec);
  if (!f) {
    std::string names;
    for (const auto& p : preset_names()) names += (names.empty() ? "" : ", ") + p;
    throw InputError("--geometry", "'" + spec + "' is neither a preset (" + names + "), six numbers, nor a readable file");
  }
  std::stringstream buf;
  buf << f.rdbuf();
  json::Value v;
  try {
    v = json::parse(buf.str());
  } catch (const json::ParseError& e) {
    throw InputError("--geometry", spec + ": " + e.what());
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
