// Output of a sweep: the JSON object of `sweep --json` (a contract, checked from outside: keys
// geometry, slices, transitions, intervals), the CSV rows, and the readable text.
#include <cstdio>
#include <sstream>

#include "apps/edges/io/geometry_input.hpp"
#include "apps/analyses/sweep/sweep.hpp"
#include "apps/analyses/sweep/sweep_output.hpp"

namespace cuspidal {
namespace {

std::string short_double(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

const char* kSliceMethod =
    "the exact engine (compute_cusps: resultant, checked factor split, certified roots and back-substitution) "
    "at each exact L1; a slice it cannot certify goes to the box solver as the one-slice interval [L1, L1] "
    "(certified_by: box-krawczyk), and failing that is stepped around by L1 +- k L1/10^12 (perturbed, "
    "evaluated_L1)";
const char* kIntervalMethod =
    "box-krawczyk: the interval branch-and-bound solver (roots/box_cusps) proves that EVERY L1 of the piece has "
    "exactly `count` cusps; runs are subdivided where it is incomplete; sampled: only the samples are certified";

// `key: [items]`.
void write_strings(json::Writer& w, const char* key, const std::vector<std::string>& items) {
  w.key(key).begin_array();
  for (const auto& x : items) w.value(x);
  w.end_array();
}

}  // namespace

void write_sweep_json(std::string* out, const SweepResult& r, const SweepOutputInfo& info, bool with_timings) {
  json::Writer w;
  w.begin_object();
  w.key("command").value("sweep");
  w.key("geometry");
  write_geometry(w, *info.geometry);
  if (!info.from.empty()) w.key("from").value(info.from);
  if (!info.to.empty()) w.key("to").value(info.to);
  w.key("route").value(route_choice_name(info.route));
  w.key("method").begin_object();
  w.key("slices").value(kSliceMethod);
  w.key("transitions").value("bisection on certified counts at exact rational points (the shortest decimal within "
                             "1/16 of the bracket of its midpoint) until L1_high - L1_low <= tolerance * L1_low");
  w.key("tolerance").value(info.rel_tol);
  w.key("intervals").value(kIntervalMethod);
  w.end_object();
  w.key("interrupted").value(r.interrupted && !r.stopped_by_time);
  w.key("stopped_by_time").value(r.stopped_by_time);

  w.key("slices").begin_array();
  for (const auto& s : r.slices) {
    if (!s.done) continue;
    w.begin_object();
    w.key("L1").value(sweep_number(s.L1));
    w.key("count").value(s.point.count);
    w.key("certified").value(s.point.certified);
    w.key("source").value(s.source);
    if (!s.point.certified_by.empty()) w.key("certified_by").value(s.point.certified_by);
    if (s.point.engine_count >= 0) {
      w.key("engine_count").value(s.point.engine_count);
      write_strings(w, "engine_uncertified_reasons", s.point.reasons);
    }
    if (s.point.perturbed) {
      w.key("perturbed").value(true);
      w.key("evaluated_L1").value(sweep_number(s.point.at));
      write_strings(w, "reasons_at_L1", s.point.requested_reasons);
    }
    if (!s.point.certified) {
      write_strings(w, "uncertified_reasons", s.point.reasons);
    }
    w.end_object();
  }
  w.end_array();

  w.key("transitions").begin_array();
  for (const auto& t : r.transitions) {
    w.begin_object();
    w.key("L1_low").value(sweep_number(t.lo));
    w.key("L1_high").value(sweep_number(t.hi));
    w.key("count_below").value(t.count_below);
    w.key("count_above").value(t.count_above);
    w.key("certified").value(t.certified);
    w.key("located").value(t.located);
    w.key("relative_width").value(short_double(mpq_class((t.hi - t.lo) / t.lo).get_d()));
    w.key("method").value(t.method);
    w.end_object();
  }
  w.end_array();

  w.key("intervals").begin_array();
  for (const auto& iv : r.intervals) {
    w.begin_object();
    w.key("L1_low").value(sweep_number(iv.lo));
    w.key("L1_high").value(sweep_number(iv.hi));
    w.key("count").value(iv.count);
    w.key("certified").value(iv.certified);
    w.key("sampled").value(!iv.certified);
    w.key("method").value(iv.method);
    w.key("samples").value(iv.samples);
    w.key("samples_certified").value(iv.samples_certified);
    w.key("pieces").begin_array();
    for (const auto& p : iv.pieces) {
      w.begin_object();
      w.key("L1_low").value(sweep_number(p.lo));
      w.key("L1_high").value(sweep_number(p.hi));
      w.key("certified").value(p.certified);
      w.key("method").value(p.method);
      if (!p.detail.empty()) w.key("detail").value(p.detail);
      if (p.box_count >= 0) w.key("box_count").value(p.box_count);
      w.end_object();
    }
    w.end_array();
    w.end_object();
  }
  w.end_array();

  w.key("samples").value(long(r.samples.size()));
  w.key("certify_budget_exhausted").value(r.certify_budget_exhausted);
  write_strings(w, "notes", r.notes);
  if (with_timings) {
    w.key("threads").value(info.threads);
    w.key("engine_calls").value(r.engine_calls);
    w.key("prover_calls").value(r.prover_calls);
    w.key("timings_ms").begin_object();
    w.key("slices").number(r.timings_ms.slices, 1);
    w.key("transitions").number(r.timings_ms.transitions, 1);
    w.key("intervals").number(r.timings_ms.intervals, 1);
    w.key("total").number(r.timings_ms.total, 1);
    w.end_object();
  }
  w.end_object();
  *out = w.str() + "\n";
}

void write_sweep_csv(std::string* out, const SweepResult& r) {
  std::ostringstream o;
  o << "L1,count,certified,L1_exact\n";
  for (const auto& s : r.slices)
    if (s.done)
      o << csv_decimal(s.L1) << "," << s.point.count << "," << (s.point.certified ? "true" : "false") << ","
        << sweep_number(s.L1) << "\n";
  if (r.interrupted) o << "# interrupted: true\n";
  *out = o.str();
}

void write_sweep_transitions_csv(std::string* out, const SweepResult& r) {
  std::ostringstream o;
  o << "L1_low,L1_high,count_below,count_above,certified,located,method,L1_low_exact,L1_high_exact\n";
  for (const auto& t : r.transitions)
    o << csv_decimal(t.lo) << "," << csv_decimal(t.hi) << "," << t.count_below << "," << t.count_above << ","
      << (t.certified ? "true" : "false") << "," << (t.located ? "true" : "false") << "," << t.method << ","
      << sweep_number(t.lo) << "," << sweep_number(t.hi) << "\n";
  *out = o.str();
}

void write_sweep_intervals_csv(std::string* out, const SweepResult& r) {
  std::ostringstream o;
  o << "L1_low,L1_high,count,certified,samples,method,L1_low_exact,L1_high_exact\n";
  for (const auto& iv : r.intervals)
    o << csv_decimal(iv.lo) << "," << csv_decimal(iv.hi) << "," << iv.count << "," << (iv.certified ? "true" : "false")
      << "," << iv.samples << "," << iv.method << "," << sweep_number(iv.lo) << "," << sweep_number(iv.hi) << "\n";
  *out = o.str();
}

void write_sweep_text(std::string* out, const SweepResult& r, const SweepOutputInfo& info) {
  std::ostringstream o;
  const auto& t = info.geometry->input().text;
  o << "geometry  a2=" << t[0] << " a3=(" << t[1] << ", " << t[2] << ") d=(" << t[3] << ", " << t[4] << ", " << t[5]
    << ")";
  if (!info.from.empty()) o << "   L1 in [" << info.from << ", " << info.to << "]";
  o << "\n";
  if (r.interrupted) o << (r.stopped_by_time ? "STOPPED by the time limit: partial results\n" : "INTERRUPTED: partial results\n");
  o << "slices    (count certified by the exact engine at each exact L1)\n";
  for (const auto& s : r.slices) {
    if (!s.done) continue;
    o << "  L1 = " << sweep_number(s.L1) << "  " << s.point.count << " cusps"
      << (s.point.certified ? "" : "  (NOT certified)");
    if (s.point.perturbed) o << "  [not generic: evaluated at " << sweep_number(s.point.at) << "]";
    if (s.point.certified_by == "box-krawczyk")
      o << "  [box solver; the engine could not certify it (engine count " << s.point.engine_count << ")]";
    o << "\n";
  }
  o << "transitions (bisection on certified counts, bracket <= " << info.rel_tol << " relative)\n";
  if (r.transitions.empty()) o << "  none\n";
  for (const auto& x : r.transitions)
    o << "  " << x.count_below << " -> " << x.count_above << "  in [" << sweep_number(x.lo) << ", " << sweep_number(x.hi)
      << "]" << (x.certified ? "" : "  (NOT certified)") << (x.located ? "" : "  (not located)") << "\n";
  o << "intervals of constant count (box-krawczyk: proved for every L1; sampled: only at the samples)\n";
  for (const auto& iv : r.intervals) {
    int proved = 0;
    for (const auto& p : iv.pieces) proved += p.certified;
    o << "  [" << sweep_number(iv.lo) << ", " << sweep_number(iv.hi) << "]  " << iv.count << " cusps  " << iv.method;
    if (!iv.certified && proved) o << " (" << proved << "/" << iv.pieces.size() << " pieces proved)";
    o << "\n";
  }
  for (const auto& n : r.notes) o << "note      " << n << "\n";
  char buf[160];
  std::snprintf(buf, sizeof buf, "time      %.1f s (slices %.1f, transitions %.1f, intervals %.1f), %ld engine calls, %d thread(s)\n",
                r.timings_ms.total / 1000, r.timings_ms.slices / 1000, r.timings_ms.transitions / 1000,
                r.timings_ms.intervals / 1000, r.engine_calls, info.threads);
  o << buf;
  *out = o.str();
}

}  // namespace cuspidal
