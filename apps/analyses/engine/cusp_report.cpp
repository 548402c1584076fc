#include "apps/analyses/engine/cusp_report.hpp"

#include <algorithm>
#include <iomanip>

#include "algebra/exact_number.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "apps/edges/io/limits_input.hpp"

namespace cuspidal {

const char* within_name(Within w) { return w == Within::Yes ? "yes" : w == Within::No ? "no" : "undecided"; }

void write_cusp_points_json(json::Writer& w, const CuspReport& r, const LimitsView& within) {
  w.begin_array();
  for (size_t k = 0; k < r.cusps.size(); ++k) {
    const CuspPointReport& c = r.cusps[k];
    w.begin_object();
    w.key("theta1").value(format_value(c.theta1, r.digits));
    w.key("alpha").value(format_value(c.alpha, r.digits));
    w.key("L2").value(format_value(c.L2, r.digits));
    w.key("L3").value(format_value(c.L3, r.digits));
    const std::string lo = c.t1_infinite ? "infinity" : exact_string(c.t1_lo);
    const std::string hi = c.t1_infinite ? "infinity" : exact_string(c.t1_hi);
    w.key("t1_interval").begin_array().value(lo).value(hi).end_array();
    w.key("multiplicity").value(c.multiplicity);
    w.key("rank_zero").value(c.rank_zero);
    if (within.any()) {
      const CuspWithin& j = within.judgement->cusps.at(k);
      if (j.within == Within::Undecided) w.key("within_limits").raw("null");
      else w.key("within_limits").value(j.within == Within::Yes);
      if (j.within != Within::Yes) w.key("within_limits_reason").value(j.reason);
    }
    w.end_object();
  }
  w.end_array();
}

void write_cusp_report_json(json::Writer& w, const CuspReport& r, const Geometry& g, bool with_timings,
                            const LimitsView& within) {
  w.begin_object();
  w.key("geometry");
  write_geometry(w, g);
  w.key("L1").value(r.L1_text);
  if (within.any()) {
    w.key("limits");
    write_limits(w, *within.limits);
  }
  w.key("field").begin_object();
  w.key("D").value(r.D);
  w.key("rational").value(r.field.is_rational());
  w.key("generator").value("sqrt(" + r.field.D().get_str() + ")");
  w.end_object();
  w.key("flat_platform").value(r.flat_platform);
  w.key("route").value(route_name(r.route));
  w.key("route_reason").value(r.route_reason);
  w.key("resultant_degree").value(r.resultant_degree);
  w.key("resultant_degree_bound").value(r.resultant_degree_bound);
  w.key("q_degree").value(r.q_degree);
  w.key("removed_factors").begin_array();
  for (const auto& f : r.removed) {
    w.begin_object();
    w.key("degree").value(f.degree);
    w.key("multiplicity").value(f.multiplicity);
    w.key("real_roots").value(f.real_roots);
    w.key("reason").value(f.reason);
    w.key("locus").value(f.locus);
    w.key("check").value(f.check);
    w.key("reexamined").begin_array();
    for (const auto& s : f.reexamined) w.value(s);
    w.end_array();
    w.end_object();
  }
  w.end_array();
  // Lines alpha = alpha0 inside the singular curve (similar or congruent designs), when any.
  if (!r.special_components.empty()) {
    w.key("special_components").begin_array();
    for (const auto& c : r.special_components) {
      w.begin_object();
      w.key("kind").value(c.kind);
      w.key("equation").value(c.equation);
      w.key("cusps_on_it").value(c.cusps_on_it);
      w.key("decided").value(c.decided);
      w.key("reason").value(c.reason);
      if (!c.self_motion_L.empty())
        w.key("self_motion_point").begin_object().key("L2").value(c.self_motion_L).key("L3").value(c.self_motion_L).end_object();
      w.end_object();
    }
    w.end_array();
  }
  w.key("count").value(r.count());
  if (within.any()) w.key("count_within_limits").value(within.judgement->count_within);
  w.key("joint_points").value(r.joint_points);
  w.key("certified").value(r.certified && (!within.any() || within.judgement->decided()));
  w.key("uncertified_reasons").begin_array();
  for (const auto& s : r.uncertified_reasons) w.value(s);
  if (within.any())
    for (const auto& s : within.judgement->reasons) w.value("joint limits: " + s);
  w.end_array();
  w.key("cusps");
  write_cusp_points_json(w, r, within);
  if (with_timings) {
    w.key("timings_ms").begin_object();
    w.key("build").number(r.timings_ms.build);
    w.key("resultant").number(r.timings_ms.resultant);
    w.key("factor").number(r.timings_ms.factor);
    w.key("isolate").number(r.timings_ms.isolate);
    w.key("backsubstitute").number(r.timings_ms.backsubstitute);
    w.key("total").number(r.timings_ms.total);
    w.end_object();
  }
  w.end_object();
}

void print_cusp_table(std::ostream& out, const CuspReport& r, bool explain, const LimitsView& within) {
  out << "geometry  a2=" << r.geometry_text[0] << " a3=(" << r.geometry_text[1] << ", " << r.geometry_text[2]
      << ") d=(" << r.geometry_text[3] << ", " << r.geometry_text[4] << ", " << r.geometry_text[5] << ")"
      << "   slice L1 = " << r.L1_text << "\n";
  out << "field     " << (r.field.is_rational() ? "Q" : "Q(sqrt(D)), D = q^2 = " + r.D)
      << (r.flat_platform ? "   (flat platform)" : "") << "\n";
  out << "route     " << route_name(r.route) << " (" << r.route_reason << ")\n";
  out << "R(t1)     degree " << r.resultant_degree << " (bound " << r.resultant_degree_bound << "), Q degree "
      << r.q_degree << ", " << r.removed.size() << " removed factor(s)\n";
  if (explain) {
    for (const auto& f : r.removed) {
      out << "  removed: degree " << f.degree << ", multiplicity " << f.multiplicity << ", " << f.real_roots
          << " real root(s)\n    reason: " << f.reason << "\n    check:  " << f.check << "\n";
      for (const auto& s : f.reexamined) out << "    re-examined: " << s << "\n";
    }
    for (const auto& n : r.notes) out << "  note: " << n << "\n";
  }
  out << "cusps     " << r.count() << (r.certified ? "  (certified)" : "  (NOT certified)");
  if (r.joint_points < r.count()) out << ", over " << r.joint_points << " joint points (L2, L3) to the digits shown";
  out << "\n";
  for (const auto& s : r.uncertified_reasons) out << "  not certified: " << s << "\n";
  if (within.any()) {
    const LimitsJudgement& j = *within.judgement;
    out << "limits    " << j.count_within << " of " << r.count() << " cusps within the limits "
        << within.limits->describe();
    if (j.undecided > 0) out << " (" << j.undecided << " undecided: NOT certified)";
    out << "\n";
    for (const auto& s : j.reasons) out << "  not certified: " << s << "\n";
  }
  if (!r.cusps.empty()) {
    // Columns wide enough for the digits asked (a sign, a point, an exponent) plus a space.
    const int wid = std::max(24, r.digits + 10);
    out << "  " << std::left << std::setw(wid) << "theta1 (rad)" << std::setw(wid) << "alpha (rad)" << std::setw(wid)
        << "L2" << std::setw(wid) << "L3" << (within.any() ? "inside" : "") << "\n";
    for (size_t k = 0; k < r.cusps.size(); ++k) {
      const CuspPointReport& c = r.cusps[k];
      out << "  " << std::left << std::setw(wid) << format_value(c.theta1, r.digits) << std::setw(wid)
          << format_value(c.alpha, r.digits) << std::setw(wid) << format_value(c.L2, r.digits) << std::setw(wid)
          << format_value(c.L3, r.digits);
      if (within.any()) {
        const CuspWithin& j = within.judgement->cusps.at(k);
        if (j.within == Within::No) out << std::setw(10) << within_name(j.within) << j.reason;
        else out << within_name(j.within);
      }
      out << (c.rank_zero ? "  rank 0: all joints aligned, >= 4 solutions meet" : "") << "\n";
    }
  }
  out << std::fixed << std::setprecision(1) << "time      " << r.timings_ms.total << " ms (build "
      << r.timings_ms.build << ", resultant " << r.timings_ms.resultant << ", factor " << r.timings_ms.factor
      << ", isolate " << r.timings_ms.isolate << ", back-substitution " << r.timings_ms.backsubstitute << ")\n";
}

}  // namespace cuspidal
