#include "apps/edges/io/limits_input.hpp"

#include <unistd.h>

#include <sstream>

#include "algebra/exact_number.hpp"
#include "apps/edges/files/files.hpp"
#include "apps/edges/io/geometry_input.hpp"

namespace cuspidal {
namespace {

int leg_index(const std::string& name, const std::string& field) {
  for (int i = 0; i < 3; ++i)
    if (name == JointLimits::kLegs[i]) return i;
  throw InputError(field, "unknown leg '" + shown(name) + "' (expected L1, L2 or L3)");
}

std::string trimmed(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

LegRange range_of(const std::string& lo_text, const std::string& hi_text, const std::string& field) {
  const std::string lo_t = trimmed(lo_text), hi_t = trimmed(hi_text);
  if (lo_t.empty()) throw InputError(field, "missing lower bound (expected A..B)");
  if (hi_t.empty()) throw InputError(field, "missing upper bound (expected A..B, B may be inf)");
  if (lo_t == "inf") throw InputError(field, "the lower bound cannot be inf");
  const mpq_class lo = parse_exact_number(lo_t, field);
  std::optional<mpq_class> hi;
  if (hi_t != "inf") hi = parse_exact_number(hi_t, field);
  return make_leg_range(lo, hi, lo_t, hi_t, field);
}

// "A..B"
LegRange range_from_text(const std::string& text, const std::string& field) {
  const size_t dots = text.find("..");
  if (dots == std::string::npos) throw InputError(field, "expected a range A..B, got '" + shown(text) + "'");
  return range_of(text.substr(0, dots), text.substr(dots + 2), field);
}

std::string bound_text(const json::Value& v, const std::string& field) {
  if (v.type != json::Value::String && v.type != json::Value::Number)
    throw InputError(field, "a bound must be a number or a string holding an exact number (or \"inf\")");
  return v.text;
}

LegRange range_from_json(const json::Value& v, const std::string& field) {
  if (v.type != json::Value::Array || v.array.size() != 2)
    throw InputError(field, "expected [lower, upper], e.g. [\"5\", \"30\"] or [\"5\", \"inf\"]");
  return range_of(bound_text(v.array[0], field), bound_text(v.array[1], field), field);
}

}  // namespace

JointLimits parse_limits(const std::string& text, const std::string& field) {
  JointLimits l;
  const std::string t = trimmed(text);
  if (t.empty()) throw InputError(field, "empty (expected A..B or L1=A..B,L2=C..D,L3=E..F)");
  if (t.find('=') == std::string::npos) {
    const LegRange r = range_from_text(t, field);
    for (auto& leg : l.leg) leg = r;
    return l;
  }
  std::stringstream ss(t);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos) throw InputError(field, "expected LEG=A..B, got '" + shown(item) + "'");
    const std::string name = trimmed(item.substr(0, eq));
    const int i = leg_index(name, field);
    if (l.leg[i]) throw InputError(field + " " + name, "leg named twice");
    l.leg[i] = range_from_text(item.substr(eq + 1), field + " " + name);
  }
  if (t.back() == ',') throw InputError(field, "a trailing comma (expected LEG=A..B after it)");
  return l;
}

JointLimits limits_from_json(const json::Value& v, const std::string& field) {
  JointLimits l;
  if (v.type == json::Value::Array) {
    const LegRange r = range_from_json(v, field);
    for (auto& leg : l.leg) leg = r;
    return l;
  }
  if (v.type != json::Value::Object)
    throw InputError(field, "expected an object {\"L1\": [lower, upper], ...} or one range [lower, upper]");
  for (const auto& [name, range] : v.object) {
    const int i = leg_index(name, field);
    l.leg[i] = range_from_json(range, field + " " + name);  // a key twice is refused by the parser
  }
  return l;
}

std::optional<JointLimits> geometry_file_limits(const std::string& spec) {
  if (spec.empty() || preset_json(spec) || spec.find(',') != std::string::npos || ::access(spec.c_str(), F_OK) != 0)
    return std::nullopt;
  json::Value v;
  try {
    v = json::parse(files::read_input_file(spec, "geometry", files::kMaxGeometryFileBytes));
  } catch (const json::ParseError& e) {
    throw InputError("geometry", shown(spec) + ": " + e.what());
  }
  const json::Value* l = v.type == json::Value::Object ? v.find("limits") : nullptr;
  if (!l) return std::nullopt;
  return limits_from_json(*l, "limits");
}

JointLimits resolve_limits(const std::string& flag_text, const std::string& geometry_spec, const std::string& field) {
  if (!flag_text.empty()) return parse_limits(flag_text, field);
  if (auto l = geometry_file_limits(geometry_spec)) return *l;
  return JointLimits{};
}

void write_limits(json::Writer& w, const JointLimits& l) {
  w.begin_object();
  for (int i = 0; i < 3; ++i)
    if (l.leg[i]) w.key(JointLimits::kLegs[i]).begin_array().value(l.leg[i]->lo_text).value(l.leg[i]->hi_text).end_array();
  w.end_object();
}

}  // namespace cuspidal
