// Design records: the range keys, the classification's options, the output line.
#include "apps/analyses/batch/design_records.hpp"

#include "algebra/exact_number.hpp"
#include "algebra/stopwatch.hpp"
#include "apps/analyses/sweep/sweep.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "apps/edges/io/limits_input.hpp"

namespace cuspidal {
namespace batch {

namespace {

// A range key's text: a string or a JSON number; empty (absent, or an empty CSV cell): none.
std::string range_key_text(const json::Value& record, const char* key) {
  const json::Value* v = record.find(key);
  if (!v) return "";
  if (v->type != json::Value::String && v->type != json::Value::Number)
    throw InputError(key, "expected an exact number (a string or a JSON number)");
  return v->text;
}

}  // namespace

DesignRange parse_design_range(const json::Value& record, const std::optional<JointLimits>& limits) {
  DesignRange d;
  d.from_text = range_key_text(record, "from");
  d.to_text = range_key_text(record, "to");
  if (!d.from_text.empty()) {
    d.from = parse_exact_number(d.from_text, "from");
    if (d.from < 0) throw InputError("from", "L1 must be >= 0, got " + shown(d.from_text));
  }
  if (!d.to_text.empty() && d.to_text != "inf") {
    d.to = parse_exact_number(d.to_text, "to");
    if (*d.to <= d.from)
      throw InputError("to", "must be greater than from (" + shown(d.from_text.empty() ? "0" : d.from_text) +
                                 " >= " + shown(d.to_text) + ")");
  }
  if (limits) {  // L1's joint range must leave an interval of the range (as design --limits)
    ClassificationOptions o;
    o.from = d.from;
    o.to = d.to;
    o.limits = *limits;
    classification_range(o, "limits");
  }
  return d;
}

ClassificationOptions design_options(const Record& r, const CuspOptions& engine, double timeout_s) {
  ClassificationOptions o;
  if (r.design) {
    o.from = r.design->from;
    o.to = r.design->to;
  }
  if (r.limits) o.limits = *r.limits;
  o.route = engine.route;
  o.timeout_s = timeout_s;
  return o;
}

std::string design_line(const Record& r, const Classification& c, const ClassificationOptions& o, double ms) {
  // The payload: what `design --json` writes (`sweep --method critical-values` on a range).
  const bool half_line = o.from == 0 && !o.to;
  std::string payload;
  write_classification_json(&payload, c, *r.geometry, half_line ? "design" : "sweep", o, {}, false);
  json::Writer w(false);
  w.begin_object();
  w.key("id").raw(r.id_json);
  w.key("line").value(r.line);
  w.key("geometry");
  write_geometry(w, *r.geometry);
  w.key("L1").value(kDesignL1);
  if (r.design && !r.design->from_text.empty()) w.key("from").value(r.design->from_text);
  if (r.design && !r.design->to_text.empty()) w.key("to").value(r.design->to_text);
  if (r.limits) {
    w.key("limits");
    write_limits(w, *r.limits);
  }
  w.key("max_count").value(c.max_count());
  w.key("interval_count").value(long(c.intervals.size()));
  w.key("certified").value(c.certified);
  w.key("stopped_by_time").value(c.stopped_by_time);
  if (!c.certified) {
    // Why, in one phrase (the payload says exactly what is undecided).
    std::string why = c.failure;
    if (why.empty() && c.stopped_by_time) why = "stopped by the time limit (--timeout): the undecided parts are listed";
    if (why.empty()) {
      long gaps = 0, events = 0;
      for (const auto& g : c.gaps) gaps += g.done && !g.certified;
      for (const auto& cv : c.critical) events += cv.exact() && cv.evaluated && !cv.certified;
      why = std::to_string(gaps) + " gaps and " + std::to_string(events) +
            " rational critical values not certified (see design.intervals)";
    }
    w.key("uncertified_reason").value(why);
  }
  w.key("design").raw(payload);
  w.key("time_ms").number(ms, 3);
  w.end_object();
  return w.str();
}

std::string compute_design_line(const Record& r, const CuspOptions& engine, double timeout_s) {
  const auto start = SteadyClock::now();
  const ClassificationOptions o = design_options(r, engine, timeout_s);
  const Geometry& g = *r.geometry;
  // The counter `design` uses: with limits, the cusps inside them.
  CuspOptions e;
  e.route = engine.route;
  const Classification c =
      classify_over_L1(g, o, counter_for(g, e, o.limits));
  return design_line(r, c, o, ms_since(start));
}

double design_kill_after_s(double timeout_s) { return timeout_s / 10 + 5; }

std::string without_timings(const std::string& line) {
  std::string s = line;
  // The line's own time_ms is its last key (result, timeout and design lines alike).
  const size_t t = s.rfind(",\"time_ms\":");
  if (t != std::string::npos) s.erase(t, s.find('}', t) - t);
  // A design's timings_ms: an object of numbers only, so its first '}' closes it.
  const std::string key = ",\"timings_ms\":{";
  for (size_t p = s.find(key); p != std::string::npos; p = s.find(key, p)) {
    const size_t close = s.find('}', p + key.size());
    if (close == std::string::npos) break;
    s.erase(p, close + 1 - p);
  }
  return s;
}

}  // namespace batch
}  // namespace cuspidal
