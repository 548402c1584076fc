#include "apps/analyses/curves/curves_product.hpp"
#include "algebra/stopwatch.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <functional>

#include "apps/analyses/curves/curves_limits.hpp"
#include "apps/analyses/engine/cusp_report.hpp"
#include "apps/edges/files/files.hpp"
#include "apps/edges/io/geometry_input.hpp"

namespace cuspidal {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kPi = 3.14159265358979323846;

std::string num(double v, int sig = 12) {
  if (!std::isfinite(v)) return "null";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", sig, v);
  return buf;
}

const plot::Rgb kCurve{0.05, 0.25, 0.6}, kCusp{0.85, 0.1, 0.1}, kAxisLine{0.45, 0.45, 0.45}, kLabel{0.1, 0.1, 0.1};

std::string geometry_line(const Geometry& g, const CurvesRequest& req) {
  const auto& t = g.input().text;
  return req.geometry_spec + ": A2 = (" + t[0] + ", 0), A3 = (" + t[1] + ", " + t[2] + "), d1 = " + t[3] +
         ", d2 = " + t[4] + ", d3 = " + t[5] + "; slice L1 = " + req.L1_text;
}

std::vector<std::pair<double, double>> cusp_points(const CuspReport& r, bool joint) {
  std::vector<std::pair<double, double>> p;
  auto at = [](const Arb& x) { return arf_get_d(arb_midref(x.get()), ARF_RND_NEAR); };  // drawing only
  for (const auto& c : r.cusps) {
    if (joint) p.push_back({at(c.L2), at(c.L3)});
    else p.push_back({at(c.theta1), at(c.alpha)});
  }
  return p;
}

// The legend's note when the tracing left parts undecided (curves.json names them).
std::string curves_undecided_legend(const SingularCurves& c) {
  for (const auto& u : c.undecided)
    if (u.part == "curves") return ": NOT decided, none drawn";
  return " (" + std::to_string(c.undecided.size()) + " part" + (c.undecided.size() == 1 ? "" : "s") +
         " NOT decided, open there)";
}

std::string cusp_legend(const CuspReport& r) {
  return std::to_string(r.count()) + " cusp" + (r.count() == 1 ? "" : "s") + (r.certified ? " (certified)" : " (uncertified)");
}

std::vector<plot::Text> region_texts(const std::vector<RegionLabel>& regions, int layer, double px_per_cell) {
  std::vector<plot::Text> out;
  for (const auto& r : regions) {
    plot::Text t;
    t.x = r.L2;
    t.y = r.L3;
    t.text = r.count >= 0 ? std::to_string(r.count) : "?";
    if (r.count >= 0 && !r.certified) t.text += "?";
    t.size = std::clamp(r.clearance * px_per_cell * 1.3, 8.0, 17.0);
    t.bold = true;
    t.color = kLabel;
    t.layer = layer;
    out.push_back(t);
  }
  return out;
}

// Writes `path` with `fill` and records it in *written.
bool write_file(const std::string& path, const std::function<void(std::ostream&)>& fill,
                std::vector<std::string>* written, std::string* error) {
  std::ostringstream text;
  fill(text);
  try {
    files::write_output_file(path, "--out", text.str());
  } catch (const std::exception& e) {
    *error = e.what();
    return false;
  }
  written->push_back(path);
  return true;
}

}  // namespace

// The figure's window and the labelled regions (the last step of make_curves).
static void fill_regions(const Geometry& g, const mpq_class& L1, const CurvesRequest& req, CurvesProduct* p);

std::vector<std::string> CurvesProduct::undecided(const CurvesRequest& req) const {
  std::vector<std::string> out;
  if (!traced) out.push_back("curves");
  else
    for (const auto& u : curves.undecided) out.push_back(u.part);
  if (!cusps_done) out.push_back("cusps");
  if (req.regions && req.joint && !regions_done) out.push_back("regions");
  return out;
}

std::string CurvesProduct::uncertified_reason(const CurvesRequest& req) const {
  std::vector<std::string> reasons;
  // What a stop left undone (the curves, the cusps, the regions not reached).
  std::string parts;
  auto add = [&](const char* part) { parts += (parts.empty() ? "" : ", ") + std::string(part); };
  if (!traced) add("curves");
  if (!cusps_done) add("cusps");
  if (req.regions && req.joint && !regions_done && regions_skipped.empty()) add("regions");
  if (!parts.empty()) reasons.push_back(stop_reason(stopped) + " while " + stopped_while + ": " + parts + " not decided");
  if (traced)
    for (const auto& u : curves.undecided) reasons.push_back(u.part + ": " + u.reason);
  if (req.regions && req.joint && !regions_done && !regions_skipped.empty())
    reasons.push_back("regions: " + regions_skipped);
  std::string r;
  for (const auto& x : reasons) r += (r.empty() ? "" : "; ") + x;
  return r;
}

CurvesProduct make_curves(const Geometry& g, const mpq_class& L1, const CurvesRequest& req) {
  CurvesProduct p;
  const char* step = "tracing the curves";
  auto report = [&](const std::string& text, double fraction) {
    if (req.progress) req.progress(text, fraction);
  };
  try {
    auto t0 = Clock::now();
    CurveOptions opt;
    if (req.has_inset) opt.windows.push_back(req.inset);
    opt.max_prec = req.max_prec;
    opt.progress = [&](const std::string& text, double fraction) { report("curves: " + text, 0.6 * fraction); };
    report("curves: equations", 0);
    p.curves = trace_singular_curves(g, L1, opt);
    p.traced = true;
    p.timings_ms.trace = ms_since(t0);
    t0 = Clock::now();
    step = "computing the cusps";
    report("cusps", 0.6);
    CuspOptions copt;
    if (req.progress)
      copt.progress = [&](const std::string& name, int k) { report("cusps: " + name, 0.6 + 0.1 * k / CuspOptions::kSteps); };
    p.cusps = compute_cusps(g, L1, req.L1_text, copt);
    if (req.limits.any()) p.cusp_limits = judge_cusps_within(g, L1, req.L1_text, copt, req.limits, &p.cusps);
    p.cusps_done = true;
    p.timings_ms.cusps = ms_since(t0);
    step = "labelling the regions";
    report("regions", 0.7);
    fill_regions(g, L1, req, &p);
    p.regions_done = p.regions_skipped.empty();
  } catch (const Stopped& s) {
    p.stopped = s.why;
    p.stopped_while = step;
    if (!p.traced) p.curves = SingularCurves{};  // nothing of a tracing cut short is kept
    if (!p.cusps_done) p.cusps = CuspReport{};
    p.regions.clear();
    p.inset_regions.clear();
  }
  return p;
}

static void fill_regions(const Geometry& g, const mpq_class& L1, const CurvesRequest& req, CurvesProduct* pp) {
  CurvesProduct& p = *pp;
  const auto& c = p.curves;
  if (req.has_view) {
    p.joint_view = req.view;
  } else if (c.vertex_count() == 0) {
    // No curve point to fit (nothing of the curve decided): the box holding every pose's leg
    // lengths, |A_i B_i| <= |A_i A_1| + L1 + |B_1 B_i|.
    const double l1 = L1.get_d(), a3 = std::hypot(g.a3x().get_d(), g.a3y().get_d());
    p.joint_view = {0, g.a2().get_d() + l1 + g.d1().get_d(), 0, a3 + l1 + g.d3().get_d()};
  } else {
    // The curves' box; the axes L2 = 0 and L3 = 0 are included when the curves come near them.
    const double S = std::max({c.L2_max - c.L2_min, c.L3_max - c.L3_min, 1e-9});
    auto range = [&](double lo, double hi, double* a, double* b) {
      *a = lo < 0.3 * S ? std::min(0.0, lo) - 0.035 * S : lo - 0.06 * S;
      *b = hi + (lo < 0.3 * S ? 0.035 : 0.06) * S;
    };
    range(c.L2_min, c.L2_max, &p.joint_view.L2_lo, &p.joint_view.L2_hi);
    range(c.L3_min, c.L3_max, &p.joint_view.L3_lo, &p.joint_view.L3_hi);
  }
  const auto t0 = Clock::now();
  if (req.regions && req.joint && !c.complete()) {
    // Where the curves are not all known, neither are the components of their complement: no
    // region is labelled (a label would name a region whose boundary may be missing).
    p.regions_skipped = "not labelled, because the singular curves are not fully decided (the components of their "
                        "complement are not known)";
    p.timings_ms.regions = ms_since(t0);
    return;
  }
  if (req.regions && req.joint) {
    RegionOptions ro;
    ro.grid = req.grid;
    ro.walls = limits_walls(req.limits, p.joint_view);
    p.regions = label_regions(g, L1, c, p.joint_view, ro);
    if (req.has_inset) {
      ro.grid = std::max(100, req.grid / 2);
      ro.walls = limits_walls(req.limits, req.inset);
      p.inset_regions = label_regions(g, L1, c, req.inset, ro);
    }
  }
  p.timings_ms.regions = ms_since(t0);
}

plot::Figure pose_figure(const Geometry& g, const CurvesRequest& req, const CurvesProduct& p) {
  plot::Figure f;
  f.width = req.width;
  f.height = req.height;
  f.title = "Singular curves in the pose space (\u03b8\u2081, \u03b1)";
  f.subtitle = geometry_line(g, req);
  f.view = {-kPi, kPi, -kPi, kPi};
  f.x = {"\u03b8\u2081 (rad)", true};
  f.y = {"\u03b1 (rad)", true};
  f.equal_aspect = true;
  plot::Series s;
  s.legend = p.curves.equation == "eq6" ? "singular curve (Eq. 6)" : "singular curve (det dF, flat platform)";
  if (!p.curves.complete()) s.legend += curves_undecided_legend(p.curves);
  s.color = kCurve;
  for (const auto& chain : curve_chains(p.curves)) {
    plot::Polyline line;
    for (size_t i = 0; i < chain.size(); ++i) {
      const auto* v = chain[i];
      if (!line.empty() && (std::fabs(v->theta1 - line.back().first) > kPi || std::fabs(v->alpha - line.back().second) > kPi)) {
        s.lines.push_back(std::move(line));
        line.clear();
      }
      line.push_back({v->theta1, v->alpha});
    }
    if (line.size() > 1) s.lines.push_back(std::move(line));
  }
  f.series.push_back(std::move(s));
  plot::Markers m;
  m.legend = cusp_legend(p.cusps);
  m.color = kCusp;
  m.points = cusp_points(p.cusps, false);
  f.markers.push_back(std::move(m));
  if (req.limits.any()) shade_pose_limits(f, g, parse_exact_number(req.L1_text, "L1"), req.limits);
  return f;
}

plot::Figure joint_figure(const Geometry& g, const CurvesRequest& req, const CurvesProduct& p, bool zoom) {
  plot::Figure f;
  f.width = req.width;
  f.height = req.height;
  f.title = zoom ? "Singular curves in the joint space (L\u2082, L\u2083), zoom"
                 : "Singular curves in the joint space (L\u2082, L\u2083)";
  f.subtitle = geometry_line(g, req);
  const JointWindow& V = zoom ? req.inset : p.joint_view;
  f.view = {V.L2_lo, V.L2_hi, V.L3_lo, V.L3_hi};
  f.x = {"L\u2082", false};
  f.y = {"L\u2083", false};
  f.equal_aspect = true;
  plot::Series s;
  s.legend = "singular curves";
  if (!p.curves.complete()) s.legend += curves_undecided_legend(p.curves);
  s.color = kCurve;
  for (const auto& chain : curve_chains(p.curves)) {
    plot::Polyline line;
    for (const auto* v : chain) line.push_back({v->L2, v->L3});
    if (line.size() > 1) s.lines.push_back(std::move(line));
  }
  f.series.push_back(std::move(s));
  plot::Series axes;
  axes.legend = "L\u2082 = 0, L\u2083 = 0";
  axes.color = kAxisLine;
  axes.width = 1;
  axes.dashed = true;
  axes.lines.push_back({{0, V.L3_lo}, {0, V.L3_hi}});
  axes.lines.push_back({{V.L2_lo, 0}, {V.L2_hi, 0}});
  f.series.push_back(std::move(axes));
  plot::Markers m;
  m.legend = cusp_legend(p.cusps);
  m.color = kCusp;
  m.points = cusp_points(p.cusps, true);
  f.markers.push_back(std::move(m));
  const double plot_px = 0.85 * std::min(req.width, req.height);
  if (zoom) {
    f.labels = region_texts(p.inset_regions, -1, plot_px / std::max(100, req.grid / 2));
  } else {
    f.labels = region_texts(p.regions, -1, plot_px / req.grid);
    if (req.has_inset) {
      // The emptiest corner of the plot holds the inset.
      plot::Inset in;
      in.view = {req.inset.L2_lo, req.inset.L2_hi, req.inset.L3_lo, req.inset.L3_hi};
      in.caption = "zoom";
      // Occupancy of the plot (curves, labels, cusps) on a coarse grid; the inset goes where it
      // covers the least, never over its own window.
      const int M = 48;
      std::vector<int> occ(M * M, 0);
      auto put = [&](double x, double y, int weight) {
        const int i = int((x - V.L2_lo) / (V.L2_hi - V.L2_lo) * M), j = int((y - V.L3_lo) / (V.L3_hi - V.L3_lo) * M);
        if (i >= 0 && j >= 0 && i < M && j < M) occ[j * M + i] = std::max(occ[j * M + i], weight);
      };
      for (const auto& line : f.series[0].lines)
        for (size_t k = 0; k + 1 < line.size(); ++k)
          for (int t = 0; t < 4; ++t)
            put(line[k].first + t / 4.0 * (line[k + 1].first - line[k].first),
                line[k].second + t / 4.0 * (line[k + 1].second - line[k].second), 1);
      const double cw = (V.L2_hi - V.L2_lo) / M, ch = (V.L3_hi - V.L3_lo) / M;
      for (const auto& r : p.regions)
        for (int di = -1; di <= 1; ++di)
          for (int dj = -1; dj <= 1; ++dj) put(r.L2 + di * cw, r.L3 + dj * ch, 40);
      for (const auto& c : cusp_points(p.cusps, true)) put(c.first, c.second, 20);
      // The box keeps the window's aspect (the main plot has equal scales on both axes).
      double fw = 0.34, fh = fw * (req.inset.L3_hi - req.inset.L3_lo) / (req.inset.L2_hi - req.inset.L2_lo) *
                                 (V.L2_hi - V.L2_lo) / (V.L3_hi - V.L3_lo);
      if (fh > 0.4) { fw *= 0.4 / fh; fh = 0.4; }
      if (fh < 0.18) fh = 0.18;
      double best_x = 0.62, best_y = 0.62;
      long best_cost = -1;
      for (int a = 0; a <= 12; ++a)
        for (int b = 0; b <= 12; ++b) {
          const double fx0 = 0.08 + a * (0.9 - fw - 0.08) / 12, fy0 = 0.07 + b * (0.97 - fh - 0.07) / 12;
          const double wx0 = (req.inset.L2_lo - V.L2_lo) / (V.L2_hi - V.L2_lo), wx1 = (req.inset.L2_hi - V.L2_lo) / (V.L2_hi - V.L2_lo);
          const double wy0 = (req.inset.L3_lo - V.L3_lo) / (V.L3_hi - V.L3_lo), wy1 = (req.inset.L3_hi - V.L3_lo) / (V.L3_hi - V.L3_lo);
          if (wx1 > fx0 - 0.08 && wx0 < fx0 + fw + 0.02 && wy1 > fy0 - 0.07 && wy0 < fy0 + fh + 0.05) continue;
          long cost = 0;
          for (int j = 0; j < M; ++j)
            for (int i = 0; i < M; ++i) {
              const double cx = (i + 0.5) / M, cy = (j + 0.5) / M;
              if (cx >= fx0 - 0.08 && cx <= fx0 + fw + 0.02 && cy >= fy0 - 0.07 && cy <= fy0 + fh + 0.05) cost += occ[j * M + i];
            }
          if (best_cost < 0 || cost < best_cost) { best_cost = cost; best_x = fx0; best_y = fy0; }
        }
      in.fx0 = best_x;
      in.fy0 = best_y;
      in.fx1 = in.fx0 + fw;
      in.fy1 = in.fy0 + fh;
      f.insets.push_back(in);
      auto inset_labels = region_texts(p.inset_regions, 0, fw * plot_px / std::max(100, req.grid / 2));
      f.labels.insert(f.labels.end(), inset_labels.begin(), inset_labels.end());
    }
  }
  if (req.limits.any()) draw_joint_limits(f, req.limits);
  return f;
}

void write_curves_csv(std::ostream& out, const SingularCurves& c) {
  out << "branch,vertex,theta1,alpha,L2,L3\n";
  for (const auto& a : c.arcs)
    for (size_t i = 0; i < a.vertices.size(); ++i) {
      const auto& v = a.vertices[i];
      out << a.id << "," << i << "," << num(v.theta1) << "," << num(v.alpha) << "," << num(v.L2) << "," << num(v.L3) << "\n";
    }
}

void write_curves_json(json::Writer& w, const Geometry& g, const CurvesRequest& req, const CurvesProduct& p) {
  const auto& c = p.curves;
  w.begin_object();
  w.key("geometry");
  write_geometry(w, g);
  w.key("L1").value(req.L1_text);
  w.key("equation").value(c.equation);
  // What is not decided: a run stopped by a signal or --timeout (its keys below are empty), or a
  // part of the curve the tracing could not decide (the parts decided are still listed), with the
  // regions then not labelled.
  const std::vector<std::string> undecided = p.undecided(req);
  w.key("certified").value(c.certified && undecided.empty());
  w.key("interrupted").value(p.stopped == StopToken::Why::Signal);
  w.key("stopped_by_time").value(p.stopped == StopToken::Why::Time);
  w.key("undecided").begin_array();
  for (const auto& u : undecided) w.value(u);
  w.end_array();
  if (p.stopped != StopToken::Why::None) w.key("stopped_while").value(p.stopped_while);
  if (!undecided.empty()) w.key("uncertified_reason").value(p.uncertified_reason(req));
  w.key("notes").begin_array();
  for (const auto& n : c.notes) w.value(n);
  w.end_array();
  w.key("resultant_degree").value(c.resultant_degree);
  w.key("resultant_degree_bound").value(c.resultant_degree_bound);
  w.key("events").begin_array();
  for (const auto& e : c.events) {
    w.begin_object();
    w.key("theta1").raw(num(e.theta1, 15));
    w.key("seam").value(e.seam);
    w.key("critical").value(e.critical);
    w.key("leading_coefficient_vanishes").value(e.leading_vanishes);
    if (!e.undecided.empty()) w.key("undecided").value(e.undecided);  // its fiber not analysed
    w.end_object();
  }
  w.end_array();
  w.key("intervals").begin_array();
  for (const auto& I : c.intervals) {
    w.begin_object();
    w.key("theta1_lo").raw(num(I.theta_lo, 15));
    w.key("theta1_hi").raw(num(I.theta_hi, 15));
    w.key("branches").value(I.branches);
    w.key("scan_lines").value(I.scan_lines);
    if (!I.undecided.empty()) w.key("undecided").value(I.undecided);  // branches -1: not decided
    w.end_object();
  }
  w.end_array();
  w.key("joints").begin_array();
  for (size_t i = 0; i < c.joints.size(); ++i) {
    const auto& j = c.joints[i];
    w.begin_object();
    w.key("id").value(long(i));
    w.key("event").value(j.event);
    w.key("kind").value(j.kind);
    w.key("multiplicity").value(j.multiplicity);
    w.key("arcs_left").value(j.left);
    w.key("arcs_right").value(j.right);
    w.key("theta1").raw(num(j.point.theta1, 15));
    w.key("alpha").raw(num(j.point.alpha, 15));
    w.key("L2").raw(num(j.point.L2, 15));
    w.key("L3").raw(num(j.point.L3, 15));
    w.end_object();
  }
  w.end_array();
  w.key("branches").begin_array();
  for (const auto& a : c.arcs) {
    w.begin_object();
    w.key("id").value(a.id);
    w.key("interval").value(a.interval);
    w.key("rank").value(a.rank);
    w.key("start_joint").value(a.start_joint);
    w.key("end_joint").value(a.end_joint);
    w.key("vertices").begin_array();
    for (const auto& v : a.vertices)
      w.raw("[" + num(v.theta1) + ", " + num(v.alpha) + ", " + num(v.L2) + ", " + num(v.L3) + "]");
    w.end_array();
    w.end_object();
  }
  w.end_array();
  w.key("cusps_certified").value(p.cusps.certified && p.cusps_done);
  w.key("cusps");
  write_cusp_points_json(w, p.cusps);  // the objects of `cusps --json`
  auto regions = [&](const char* key, const std::vector<RegionLabel>& rs) {
    w.key(key).begin_array();
    for (const auto& r : rs) {
      w.begin_object();
      w.key("L2").value(r.L2_text);
      w.key("L3").value(r.L3_text);
      w.key("assembly_modes").value(r.count);
      w.key("certified").value(r.certified);
      w.key("cells").value(r.cells);
      if (req.limits.any()) w.key("within_limits").value(region_within_limits(req.limits, r));
      if (!r.note.empty()) w.key("note").value(r.note);
      w.end_object();
    }
    w.end_array();
  };
  regions("regions", p.regions);
  if (req.has_inset) regions("inset_regions", p.inset_regions);
  if (req.limits.any()) write_cusps_limits_json(w, req.limits, p.cusp_limits, p.regions);
  w.key("timings_ms").begin_object();
  w.key("trace").raw(num(p.timings_ms.trace, 4));
  w.key("cusps").raw(num(p.timings_ms.cusps, 4));
  w.key("regions").raw(num(p.timings_ms.regions, 4));
  w.key("figures").raw(num(p.timings_ms.figures, 4));
  w.end_object();
  w.end_object();
}

bool write_curves_outputs(const Geometry& g, const CurvesRequest& req, CurvesProduct& p,
                          std::vector<std::string>* written, std::string* error) {
  const std::string base = req.out_dir + "/" + req.name;
  auto t0 = Clock::now();
  std::vector<std::string> formats;
  if (req.svg) formats.push_back("svg");
  if (req.png) formats.push_back("png");
  const int figures = int(formats.size()) * ((req.pose ? 1 : 0) + (req.joint ? 1 : 0) + (req.joint && req.has_inset ? 1 : 0));
  int drawn = 0;
  auto emit = [&](const plot::Figure& f, const std::string& stem) {
    for (const auto& fmt : formats) {
      if (req.progress) req.progress("figures " + std::to_string(drawn) + "/" + std::to_string(figures),
                                     0.9 + 0.1 * drawn / std::max(1, figures));
      const std::string path = base + stem + "." + fmt;
      if (!plot::render(f, path, fmt, error)) return false;
      written->push_back(path);
      ++drawn;
    }
    return true;
  };
  // A stopped product has no figure; a stop while they are drawn ends the drawing (plot::render
  // throws Stopped, the file it was drawing is not written) and the data files still follow.
  if (!formats.empty() && p.stopped == StopToken::Why::None) {
    try {
      if (req.pose && !emit(pose_figure(g, req, p), "pose")) return false;
      if (req.joint && !emit(joint_figure(g, req, p, false), "joint")) return false;
      if (req.joint && req.has_inset && !emit(joint_figure(g, req, p, true), "joint-zoom")) return false;
    } catch (const Stopped& s) {
      p.stopped = s.why;
      p.stopped_while = "drawing the figures (" + std::to_string(drawn) + " of " + std::to_string(figures) + " written)";
    }
  }
  p.timings_ms.figures = ms_since(t0);
  if (req.csv && p.traced &&
      !write_file(base + "curves.csv", [&](std::ostream& f) { write_curves_csv(f, p.curves); }, written, error))
    return false;
  if (req.json && !write_file(base + "curves.json",
                              [&](std::ostream& f) {
                                json::Writer w;
                                write_curves_json(w, g, req, p);
                                f << w.str() << "\n";
                              },
                              written, error))
    return false;
  return true;
}

}  // namespace cuspidal
