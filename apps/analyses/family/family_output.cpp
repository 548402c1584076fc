// The rows of a family (written and read back) and its summary, as JSON and as text.
#include <algorithm>
#include <stdexcept>

#include "algebra/exact_number.hpp"
#include "apps/analyses/family/family.hpp"
#include "apps/analyses/family/column.hpp"
#include "apps/analyses/sweep/sweep.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "apps/edges/io/json.hpp"
#include "apps/edges/io/limits_input.hpp"

namespace cuspidal {
namespace family {

namespace {

// A JSON text on one line: the white space outside strings removed (the writer's indentation),
// every other byte kept, so that exact numbers keep their text.
std::string compact(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      out += c;
      if (c == '\\' && i + 1 < text.size()) out += text[++i];
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
      out += c;
    } else if (c != ' ' && c != '\n' && c != '\t' && c != '\r') {
      out += c;
    }
  }
  return out;
}

std::string range_text(const mpq_class& lo, const std::optional<mpq_class>& hi) {
  return "(" + sweep_number(lo) + ", " + (hi ? sweep_number(*hi) : std::string("inf")) + ")";
}

// Why a classification is not certified, in one sentence (empty when it is).
std::string uncertified_reason(const Classification& c) {
  if (c.certified) return "";
  if (!c.failure.empty()) return c.failure;
  if (c.stopped_by_time || c.interrupted) {
    long gaps = 0, events = 0;
    for (const auto& g : c.gaps) gaps += !g.done;
    for (const auto& cv : c.critical) events += !cv.evaluated;
    return std::string(c.stopped_by_time ? "stopped by the time limit" : "interrupted") + ": " + std::to_string(gaps) +
           " gaps and " + std::to_string(events) + " critical values undecided";
  }
  long bad = 0;
  std::string first;
  for (const auto& g : c.gaps)
    if (g.done && !g.certified) {
      if (bad++ == 0)
        first = "the count on L1 in " + range_text(g.lo, g.hi) + " is not certified" +
                (g.reasons.empty() ? std::string() : ": " + g.reasons.front());
    }
  if (bad > 0) return first + (bad > 1 ? " (and " + std::to_string(bad - 1) + " more gaps)" : "");
  for (const auto& cv : c.critical)
    if (cv.exact() && cv.evaluated && !cv.certified)
      return "the count at the rational critical value L1 = " + sweep_number(cv.lo) + " is not certified" +
             (cv.reason.empty() ? std::string() : ": " + cv.reason);
  return "not certified";
}

void write_head(json::Writer& w, const Member& m, Parameter p) {
  w.key("vary").value(parameter_name(p));
  w.key("value").value(m.value_text);
  w.key("geometry").begin_object();
  const auto texts = written_geometry(m);
  for (size_t i = 0; i < 6; ++i) w.key(GeometryInput::kKeys[i]).value(texts[i]);
  w.end_object();
}

const json::Value* member_of(const json::Value& v, const char* key, json::Value::Type type) {
  const json::Value* x = v.find(key);
  return x && x->type == type ? x : nullptr;
}

bool read_int(const json::Value* x, int* out) {
  if (!x || x->type != json::Value::Number) return false;
  const std::string& t = x->text;
  const bool negative = !t.empty() && t[0] == '-';
  const std::string digits = negative ? t.substr(1) : t;
  if (!all_digits(digits) || digits.size() > 9) return false;
  *out = (negative ? -1 : 1) * std::stoi(digits);
  return true;
}

std::string counts_text(const std::vector<int>& counts) {
  std::string s;
  for (int k : counts) s += (s.empty() ? "" : " ") + (k < 0 ? std::string("?") : std::to_string(k));
  return s.empty() ? "-" : s;
}

}  // namespace

std::string limits_key(const JointLimits& limits) {
  std::string s;
  for (int i = 0; i < 3; ++i)
    if (limits.leg[i])
      s += (s.empty() ? "" : ",") + std::string(JointLimits::kLegs[i]) + "=" + limits.leg[i]->lo_text + ".." +
           limits.leg[i]->hi_text;
  return s;
}

std::string row_key(Parameter p, const mpq_class& value) { return std::string(parameter_name(p)) + "=" + exact_string(value); }

std::string Row::key() const { return vary + "=" + exact_string(value); }

std::vector<int> Row::counts() const {
  std::vector<int> out;
  for (const auto& iv : intervals) out.push_back(iv.certified ? iv.count : -1);
  return out;
}

std::array<std::string, 6> written_geometry(const Member& m) {
  std::array<std::string, 6> out;
  for (size_t i = 0; i < 6; ++i) {
    try {
      out[i] = exact_decimal_or_fraction(parse_exact_number(m.input.text[i], GeometryInput::kKeys[i]));
    } catch (const InputError&) {
      out[i] = m.input.text[i];
    }
  }
  return out;
}

std::string row_line(const Member& m, Parameter p, const Classification* c, const ClassificationOptions& opt, double ms) {
  json::Writer w(false);
  w.begin_object();
  write_head(w, m, p);
  if (!c || !m.geometry) {
    w.key("error").value(m.error.empty() ? "no classification" : m.error);
    w.end_object();
    return w.str();
  }
  w.key("special").begin_array();
  for (const auto& s : special_classes(*m.geometry)) w.value(s);
  w.end_array();
  w.key("certified").value(c->certified);
  w.key("max_count").value(c->max_count());
  w.key("counts").begin_array();
  for (const auto& iv : c->intervals) {
    if (iv.certified) w.value(iv.count);
    else w.raw("null");
  }
  w.end_array();
  if (!c->certified) w.key("uncertified_reason").value(uncertified_reason(*c));
  // The payload: exactly what `design` (or `sweep --method critical-values` on a range) writes.
  std::string design;
  const bool half_line = opt.from == 0 && !opt.to;
  write_classification_json(&design, *c, *m.geometry, half_line ? "design" : "sweep", opt);
  w.key("design").raw(compact(design));
  w.key("time_ms").number(ms, 3);
  w.end_object();
  return w.str();
}

std::string failed_row_line(const Member& m, Parameter p, const std::string& why) {
  json::Writer w(false);
  w.begin_object();
  write_head(w, m, p);
  w.key("error").value(why);
  w.end_object();
  return w.str();
}

std::optional<Row> parse_row(const std::string& line) {
  if (line.empty() || line.front() != '{') return std::nullopt;
  try {
    const json::Value v = json::parse(line);
    if (v.type != json::Value::Object) return std::nullopt;
    Row r;
    r.line = line;
    const json::Value* vary = member_of(v, "vary", json::Value::String);
    const json::Value* value = member_of(v, "value", json::Value::String);
    const json::Value* geometry = member_of(v, "geometry", json::Value::Object);
    if (!vary || !value || !geometry) return std::nullopt;
    bool known = false;
    for (Parameter p : {Parameter::A2, Parameter::A3x, Parameter::A3y, Parameter::D1, Parameter::D2, Parameter::D3,
                        Parameter::Scale})
      known = known || vary->text == parameter_name(p);
    if (!known) return std::nullopt;
    r.vary = vary->text;
    r.value_text = value->text;
    r.value = parse_exact_number(value->text, "value");
    for (size_t i = 0; i < 6; ++i) {
      const json::Value* x = member_of(*geometry, GeometryInput::kKeys[i], json::Value::String);
      if (!x) return std::nullopt;
      r.geometry[i] = x->text;
    }
    if (const json::Value* error = v.find("error")) {
      if (error->type != json::Value::String || v.find("design")) return std::nullopt;
      r.error = error->text;
      return r;
    }
    const json::Value* special = member_of(v, "special", json::Value::Array);
    const json::Value* certified = member_of(v, "certified", json::Value::Bool);
    const json::Value* design = member_of(v, "design", json::Value::Object);
    if (!special || !certified || !design || !read_int(v.find("max_count"), &r.max_count)) return std::nullopt;
    for (const auto& s : special->array) {
      if (s.type != json::Value::String) return std::nullopt;
      r.special.push_back(s.text);
    }
    r.certified = certified->boolean;
    if (const json::Value* why = member_of(v, "uncertified_reason", json::Value::String)) r.uncertified_reason = why->text;
    if (!r.certified && r.uncertified_reason.empty()) return std::nullopt;
    const json::Value* from = member_of(*design, "from", json::Value::String);
    const json::Value* to = member_of(*design, "to", json::Value::String);
    const json::Value* stopped = member_of(*design, "stopped_by_time", json::Value::Bool);
    const json::Value* intervals = member_of(*design, "intervals", json::Value::Array);
    const json::Value* max_ivs = member_of(*design, "max_count_intervals", json::Value::Array);
    if (!from || !to || !stopped || !intervals || !max_ivs) return std::nullopt;
    r.L1_from = from->text;
    r.L1_to = to->text;
    r.stopped_by_time = stopped->boolean;
    if (const json::Value* limits = member_of(*design, "limits", json::Value::Object))
      for (const char* leg : JointLimits::kLegs)
        if (const json::Value* range = member_of(*limits, leg, json::Value::Array)) {
          if (range->array.size() != 2 || range->array[0].type != json::Value::String ||
              range->array[1].type != json::Value::String)
            return std::nullopt;
          r.limits += (r.limits.empty() ? "" : ",") + std::string(leg) + "=" + range->array[0].text + ".." +
                      range->array[1].text;
        }
    for (const auto& iv : intervals->array) {
      RowInterval ri;
      const json::Value* lo = member_of(iv, "L1_low", json::Value::String);
      const json::Value* hi = member_of(iv, "L1_high", json::Value::String);
      const json::Value* lo_in = member_of(iv, "L1_low_included", json::Value::Bool);
      const json::Value* hi_in = member_of(iv, "L1_high_included", json::Value::Bool);
      const json::Value* ok = member_of(iv, "certified", json::Value::Bool);
      if (!lo || !hi || !lo_in || !hi_in || !ok || !read_int(iv.find("count"), &ri.count)) return std::nullopt;
      ri.L1_low = lo->text;
      ri.L1_high = hi->text;
      ri.low_included = lo_in->boolean;
      ri.high_included = hi_in->boolean;
      ri.certified = ok->boolean;
      r.intervals.push_back(ri);
    }
    for (const auto& iv : max_ivs->array) {
      const json::Value* lo = member_of(iv, "L1_low", json::Value::String);
      const json::Value* hi = member_of(iv, "L1_high", json::Value::String);
      if (!lo || !hi) return std::nullopt;
      r.max_count_intervals.emplace_back(lo->text, hi->text);
    }
    return r;
  } catch (const json::ParseError&) {
    return std::nullopt;
  } catch (const InputError&) {
    return std::nullopt;
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  } catch (const std::out_of_range&) {
    return std::nullopt;
  }
}

// ---------------------------------------------------------------- the summary

namespace {

struct Summary {
  int max_count = -1;
  std::vector<const Row*> at_max;
  struct Change {
    const Row *before, *after;
  };
  std::vector<Change> changes;
  std::vector<const Row*> not_certified, errors, special;
  std::vector<const Row*> without_cusp;  // certified rows with no cusp (inside the limits) for any L1
  long certified = 0;
};

Summary summarise(const Result& r) {
  Summary s;
  const Row* previous = nullptr;
  for (const Row& row : r.rows) {
    if (!row.error.empty()) {
      s.errors.push_back(&row);
      continue;
    }
    if (!row.special.empty()) s.special.push_back(&row);
    if (row.certified) ++s.certified;
    else s.not_certified.push_back(&row);
    if (row.certified && row.max_count == 0) s.without_cusp.push_back(&row);
    s.max_count = std::max(s.max_count, row.max_count);
    if (previous && previous->counts() != row.counts()) s.changes.push_back({previous, &row});
    previous = &row;
  }
  for (const Row& row : r.rows)
    if (row.error.empty() && row.max_count == s.max_count && s.max_count >= 0) s.at_max.push_back(&row);
  return s;
}

void write_counts(json::Writer& w, const std::vector<int>& counts) {
  w.begin_array();
  for (int k : counts) {
    if (k < 0) w.raw("null");
    else w.value(k);
  }
  w.end_array();
}

std::string range_of(const Request& req) {
  return "(" + sweep_number(req.classification.from) + ", " +
         (req.classification.to ? sweep_number(*req.classification.to) : std::string("inf")) + ")";
}

}  // namespace

void write_summary_json(std::string* out, const Request& req, const Result& res) {
  const Summary s = summarise(res);
  const char* name = parameter_name(req.vary.parameter);
  json::Writer w;
  w.begin_object();
  w.key("command").value("family");
  w.key("geometry");
  write_geometry(w, req.base);
  w.key("vary").begin_object();
  w.key("name").value(name);
  w.key("from").value(exact_decimal_or_fraction(req.vary.from));
  w.key("to").value(exact_decimal_or_fraction(req.vary.members > 1 ? req.vary.to : req.vary.from));
  w.key("members").value(req.vary.members);
  w.end_object();
  w.key("L1_from").value(sweep_number(req.classification.from));
  w.key("L1_to").value(req.classification.to ? sweep_number(*req.classification.to) : "inf");
  if (req.output.empty()) w.key("output").raw("null");
  else w.key("output").value(req.output);
  w.key("members").value(res.members);
  w.key("rows").value(long(res.rows.size()));
  w.key("rows_computed").value(res.computed);
  w.key("rows_already_done").value(res.already_done);
  w.key("rows_missing").value(res.missing);
  w.key("stale_rows").value(res.stale_rows);
  w.key("interrupted").value(res.interrupted);
  w.key("certified").value(res.missing == 0 && s.errors.empty() && s.not_certified.empty());
  w.key("rows_certified").value(s.certified);
  w.key("max_count").value(s.max_count);
  w.key("max_count_rows").begin_array();
  for (const Row* r : s.at_max) {
    w.begin_object();
    w.key("value").value(r->value_text);
    w.key("intervals").begin_array();
    for (const auto& [lo, hi] : r->max_count_intervals) {
      w.begin_object();
      w.key("L1_low").value(lo);
      w.key("L1_high").value(hi);
      w.end_object();
    }
    w.end_array();
    w.end_object();
  }
  w.end_array();
  if (req.classification.limits.any()) {
    w.key("limits");
    write_limits(w, req.classification.limits);
    // The designer's screening question: the members whose robot has no cusp inside its limits
    // for any L1 of the range (certified rows only).
    w.key("rows_without_cusp_inside_limits").begin_array();
    for (const Row* r : s.without_cusp) w.value(r->value_text);
    w.end_array();
  }
  w.key("count_changes").begin_array();
  for (const auto& c : s.changes) {
    w.begin_object();
    w.key("value").value(c.after->value_text);
    w.key("previous_value").value(c.before->value_text);
    w.key("counts");
    write_counts(w, c.after->counts());
    w.key("previous_counts");
    write_counts(w, c.before->counts());
    w.end_object();
  }
  w.end_array();
  w.key("not_certified").begin_array();
  for (const Row* r : s.not_certified) {
    w.begin_object();
    w.key("value").value(r->value_text);
    w.key("reason").value(r->uncertified_reason);
    w.end_object();
  }
  w.end_array();
  w.key("errors").begin_array();
  for (const Row* r : s.errors) {
    w.begin_object();
    w.key("value").value(r->value_text);
    w.key("error").value(r->error);
    w.end_object();
  }
  w.end_array();
  w.key("special").begin_array();
  for (const Row* r : s.special) {
    w.begin_object();
    w.key("value").value(r->value_text);
    w.key("classes").begin_array();
    for (const auto& c : r->special) w.value(c);
    w.end_array();
    w.end_object();
  }
  w.end_array();
  // Every row in short (the whole rows are the output's lines).
  w.key("row_summaries").begin_array();
  for (const Row& r : res.rows) {
    w.begin_object();
    w.key("value").value(r.value_text);
    w.key("geometry").begin_object();
    for (size_t i = 0; i < 6; ++i) w.key(GeometryInput::kKeys[i]).value(r.geometry[i]);
    w.end_object();
    if (!r.error.empty()) {
      w.key("error").value(r.error);
    } else {
      w.key("special").begin_array();
      for (const auto& c : r.special) w.value(c);
      w.end_array();
      w.key("certified").value(r.certified);
      w.key("max_count").value(r.max_count);
      w.key("counts");
      write_counts(w, r.counts());
    }
    w.end_object();
  }
  w.end_array();
  w.key("resume").begin_object();
  w.key("dropped_torn_bytes").value(res.dropped_torn_bytes);
  w.key("dropped_invalid_lines").value(res.dropped_invalid_lines);
  w.key("dropped_duplicate_lines").value(res.dropped_duplicate_lines);
  w.key("retried_timeouts").value(res.retried_timeouts);
  w.end_object();
  w.key("threads").value(req.threads);
  if (res.column) {
    w.key("column");
    write_column_json(w, *res.column);
  }
  w.key("timings_ms").begin_object();
  w.key("total").number(res.seconds * 1000, 0);
  w.end_object();
  w.end_object();
  *out += w.str();
  *out += "\n";
}

void write_summary_text(std::string* out, const Request& req, const Result& res) {
  const Summary s = summarise(res);
  const std::string name = parameter_name(req.vary.parameter);
  std::string& t = *out;
  t += "Family of " + req.base_spec + ": " + name + " from " + exact_decimal_or_fraction(req.vary.from);
  if (req.vary.members > 1) t += " to " + exact_decimal_or_fraction(req.vary.to);
  t += ", " + std::to_string(req.vary.members) + (req.vary.members == 1 ? " member" : " members") + "; L1 in " +
       range_of(req) + "\n";
  t += "rows: " + std::to_string(res.rows.size()) + " of " + std::to_string(res.members) + " (" +
       std::to_string(res.computed) + " computed now, " + std::to_string(res.already_done) + " already in the output)";
  t += "; " + std::to_string(s.certified) + " certified, " + std::to_string(s.not_certified.size()) +
       " not certified, " + std::to_string(s.errors.size()) + " invalid\n";
  if (res.missing > 0)
    t += "INTERRUPTED: " + std::to_string(res.missing) + " rows missing" +
         (req.output.empty() ? std::string() : " (rerun with --resume to finish)") + "\n";
  t += "\n";
  size_t width = name.size();
  for (const Row& r : res.rows) width = std::max(width, r.value_text.size());
  const auto pad = [](std::string x, size_t n) {
    while (x.size() < n) x += ' ';
    return x;
  };
  t += "  " + pad(name, width) + "  max  counts over L1, interval by interval (? = not certified)\n";
  for (const Row& r : res.rows) {
    t += "  " + pad(r.value_text, width) + "  ";
    if (!r.error.empty()) {
      t += "invalid design: " + r.error + "\n";
      continue;
    }
    std::string m = r.max_count < 0 ? "?" : std::to_string(r.max_count);
    t += std::string(m.size() < 3 ? 3 - m.size() : 0, ' ') + m + "  " + counts_text(r.counts());
    if (!r.special.empty()) {
      t += "  [";
      for (size_t k = 0; k < r.special.size(); ++k) t += (k ? ", " : "") + r.special[k];
      t += "]";
    }
    if (!r.certified) t += "  NOT certified";
    t += "\n";
  }
  t += "\n";
  if (s.max_count >= 0) {
    t += "maximum count " + std::to_string(s.max_count) + ":";
    for (const Row* r : s.at_max) {
      t += "\n  " + name + " = " + r->value_text + ": L1 in";
      size_t k = 0;
      for (const auto& [lo, hi] : r->max_count_intervals) {
        if (k++ == 4) {
          t += " ... (" + std::to_string(r->max_count_intervals.size()) + " intervals)";
          break;
        }
        t += (k > 1 ? "," : "") + std::string(" [") + lo + ", " + hi + "]";
      }
    }
    t += "\n";
  } else {
    t += "maximum count: none certified\n";
  }
  if (req.classification.limits.any()) {
    t += "joint limits " + req.classification.limits.describe() + ": no cusp inside them for any L1 at";
    if (s.without_cusp.empty()) t += " no row";
    for (const Row* r : s.without_cusp) t += (r == s.without_cusp.front() ? " " : ", ") + name + " = " + r->value_text;
    t += "\n";
  }
  t += "the sequence of counts changes at:";
  if (s.changes.empty()) t += " none";
  for (const auto& c : s.changes) t += "\n  " + name + " = " + c.after->value_text + " (from " + c.before->value_text + ")";
  t += "\n";
  if (!s.not_certified.empty()) {
    t += "not certified:";
    for (const Row* r : s.not_certified) t += "\n  " + name + " = " + r->value_text + ": " + r->uncertified_reason;
    t += "\n";
  }
  if (!s.errors.empty()) {
    t += "invalid designs:";
    for (const Row* r : s.errors) t += "\n  " + name + " = " + r->value_text + ": " + r->error;
    t += "\n";
  }
  t += res.column ? "between two rows nothing is claimed but on the column below (docs/families.md)\n"
                  : "between two rows nothing is claimed (docs/families.md)\n";
  if (res.column) write_column_text(&t, *res.column);
}

}  // namespace family
}  // namespace cuspidal
