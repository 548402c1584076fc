// cuspidal curves: the singular curves of one slice L1 = const in the pose space (theta1, alpha)
// and in the joint space (L2, L3), with the certified cusps circled and every region of the
// joint plane labelled with its number of assembly modes; SVG/PNG figures and CSV/JSON data.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "apps/frontends/cli/args.hpp"
#include "apps/edges/files/files.hpp"
#include "apps/frontends/cli/commands.hpp"
#include "apps/frontends/cli/interrupt.hpp"
#include "apps/frontends/cli/progress.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "apps/analyses/engine/cusp_engine.hpp"
#include "apps/analyses/curves/singular_curves.hpp"
#include "apps/analyses/curves/curves_limits.hpp"
#include "apps/analyses/curves/curves_product.hpp"
#include "apps/edges/plot/plot.hpp"

namespace cuspidal {
namespace {

double parse_double(const std::string& text, const std::string& field) {
  const mpq_class v = parse_exact_number(text, field);
  return v.get_d();
}

}  // namespace

int run_curves(const std::vector<std::string>& argv) {
  FlagSet flags("curves");
  CurvesRequest req;
  std::string space, formats, size, inset, view, grid, timeout_text, progress_flag, limits_text;
  bool no_regions = false, quiet = false, no_progress = false;
  flags.text("--geometry", req.geometry_spec, "preset name, six numbers a2,a3x,a3y,d1,d2,d3 or a JSON file")->required();
  flags.text("--L1", req.L1_text, "the slice's leg length L1, an exact number")->required();
  flags.text("--out", req.out_dir, "output directory (created if missing)")->required();
  flags.text("--space", space, "joint (L2, L3), pose (theta1, alpha) or both", "both");
  flags.text("--format", formats, "comma-separated list of svg, png, csv, json", "svg,png,csv,json");
  flags.text("--size", size, "figure size WIDTHxHEIGHT in pixels, 200 to 4000 each", "900x900");
  flags.text("--inset", inset, "a magnified window L2lo,L2hi,L3lo,L3hi in the joint figure (default: none)");
  flags.text("--view", view, "the joint figure's window L2lo,L2hi,L3lo,L3hi (default: the whole curves)");
  flags.text("--grid", grid, "grid of the region labelling, 50 to 2000", "400");
  flags.text("--name", req.name, "file-name prefix of the outputs (default: none)");
  flags.boolean("--no-regions", no_regions, "no region labelling by direct kinematics");
  flags.text("--limits", limits_text, std::string(kLimitsHelp) + "; the box drawn, the cusps and regions inside it");
  flags.boolean("--quiet", quiet, "no summary on standard output");
  flags.text("--timeout", timeout_text, "seconds before the run stops and reports what is undecided, 0: no limit", "0");
  flags.boolean("--no-progress", no_progress, "no progress report (as --progress none)");
  flags.text("--progress", progress_flag, "auto (a bar on a terminal, else a line every 5 s), bar, lines or none", "auto");
  if (!flags.parse_args(argv)) return kExitOk;
  const Geometry g = resolve_geometry(req.geometry_spec, "--geometry");
  const mpq_class L1 = parse_leg_length(req.L1_text, "--L1");
  if (flags.given("--limits") && limits_text.empty())
    throw InputError("--limits", "empty (expected A..B or L1=A..B,L2=C..D,L3=E..F)");
  req.limits = limits_flag(limits_text, req.geometry_spec);
  require_within(req.limits, 0, L1, req.L1_text, "--L1");
  if (req.out_dir.empty()) throw InputError("--out", "empty directory name");
  if (space != "joint" && space != "pose" && space != "both")
    throw InputError("--space", "expected joint, pose or both, got '" + space + "'");
  req.pose = space != "joint";
  req.joint = space != "pose";
  const auto format_list = split_fields(formats, ',');
  if (formats.empty()) throw InputError("--format", "empty (expected a comma-separated list of svg, png, csv, json)");
  for (const auto& f : format_list) {
    if (f == "svg") req.svg = true;
    else if (f == "png") req.png = true;
    else if (f == "csv") req.csv = true;
    else if (f == "json") req.json = true;
    else throw InputError("--format", "unknown format '" + f + "' (expected a comma-separated list of svg, png, csv, json)");
  }
  if (flags.given("--size")) {
    const auto parts = split_fields(size, 'x');
    auto dim = [&](const std::string& t) {
      if (!all_digits(t) || t.size() > 5)
        throw InputError("--size", "expected WIDTHxHEIGHT in pixels, e.g. 900x900, got '" + size + "'");
      const int v = std::stoi(t);
      if (v < 200 || v > 4000) throw InputError("--size", "each dimension must be between 200 and 4000 pixels");
      return v;
    };
    if (parts.size() != 2) throw InputError("--size", "expected WIDTHxHEIGHT in pixels, e.g. 900x900");
    req.width = dim(parts[0]);
    req.height = dim(parts[1]);
  }
  auto window = [&](const std::string& field, const std::string& text) {
    const auto parts = split_fields(text, ',');
    if (parts.size() != 4) throw InputError(field, "expected L2lo,L2hi,L3lo,L3hi");
    JointWindow w{parse_double(parts[0], field), parse_double(parts[1], field), parse_double(parts[2], field),
                  parse_double(parts[3], field)};
    if (!(w.L2_hi > w.L2_lo) || !(w.L3_hi > w.L3_lo)) throw InputError(field, "expected L2lo < L2hi and L3lo < L3hi");
    return w;
  };
  if (flags.given("--inset")) {
    req.inset = window("--inset", inset);
    req.has_inset = true;
  }
  if (flags.given("--view")) {
    req.view = window("--view", view);
    req.has_view = true;
  }
  req.grid = int_flag(flags, "--grid", grid, 400, 50, 2000);
  const double timeout = timeout_flag(flags, "--timeout", timeout_text);
  req.regions = !no_regions;
  if (req.name.find('/') != std::string::npos) throw InputError("--name", "must be a file-name prefix without '/'");
  if (req.name.size() > 150) throw InputError("--name", "a prefix of " + std::to_string(req.name.size()) + " bytes is longer than the limit of 150");
  if (req.png && !plot::available())
    throw InputError("--format", "png needs Cairo, which this build does not have (use svg, csv, json)");

  std::error_code ec;
  std::filesystem::create_directories(req.out_dir, ec);
  if (ec || !std::filesystem::is_directory(req.out_dir))
    throw InputError("--out", "cannot create directory '" + shown(req.out_dir) + "': " + ec.message());
  // Every file this run will write, checked before the computation (a file in its place that
  // is a folder, an unwritable folder).
  for (const char* stem : {"pose", "joint", "joint-zoom"})
    for (const char* ext : {".svg", ".png"}) files::check_output(req.out_dir + "/" + req.name + stem + ext, "--out");
  for (const char* file : {"curves.csv", "curves.json"}) files::check_output(req.out_dir + "/" + req.name + file, "--out");

  ProgressBar bar(progress_mode(progress_flag, no_progress));
  bar.keep_alive();
  if (bar.enabled()) req.progress = [&](const std::string& step, double fraction) { bar.update(fraction, step); };
  // A SIGINT/SIGTERM or the time limit stops the run at its next stop point (algebra/stop.hpp):
  // the parts not done are undecided, curves.json says which, and no figure is written.
  InterruptGuard guard({SIGINT, SIGTERM});
  const StopToken token(guard.stop_flag(), timeout);
  StopScope stop_scope(&token);
  CurvesProduct product = make_curves(g, L1, req);
  std::string error;
  std::vector<std::string> written;
  const bool ok = write_curves_outputs(g, req, product, &written, &error);
  bar.clear();
  if (!ok) {
    std::cerr << "cuspidal curves: " << error << "\n";
    return kExitInternal;
  }
  if (product.stopped != StopToken::Why::None) {
    if (!quiet) {
      std::string parts;
      for (const auto& u : product.undecided(req)) parts += (parts.empty() ? "" : ", ") + u;
      std::cout << "slice L1 = " << req.L1_text << " of " << req.geometry_spec << ": "
                << (product.stopped == StopToken::Why::Time ? "STOPPED by the time limit" : "INTERRUPTED")
                << " while " << product.stopped_while << "; undecided: " << (parts.empty() ? "nothing" : parts)
                << "\n";
      for (const auto& f : written) std::cout << "wrote " << f << "\n";
    }
    return stopped_status("curves", product.stopped);
  }
  // A curve not fully decided is an answer (exit 0): what is undecided is said below and in
  // curves.json (certified false, undecided, uncertified_reason).
  if (!quiet) {
    const auto& c = product.curves;
    int folds = 0, nodes = 0, isolated = 0;
    for (const auto& j : c.joints) {
      folds += j.kind == "fold";
      nodes += j.kind == "node";
      isolated += j.kind == "isolated";
    }
    std::cout << "slice L1 = " << req.L1_text << " of " << req.geometry_spec << ": " << c.arcs.size() << " arcs over "
              << c.intervals.size() << " theta1 intervals, " << folds << " vertical tangents, " << nodes
              << " crossings, " << isolated << " isolated points; " << c.vertex_count() << " vertices on "
              << c.scan_lines << " scan lines; " << product.cusps.count() << " cusps"
              << (product.cusps.certified ? "" : " (uncertified)") << "; " << product.regions.size() << " regions";
    if (!product.regions.empty()) {
      std::cout << " (modes:";
      for (const auto& r : product.regions) std::cout << " " << (r.count >= 0 ? std::to_string(r.count) : "?");
      std::cout << ")";
    }
    if (req.limits.any()) {
      int inside = 0;
      for (const auto& r : product.regions) inside += region_within_limits(req.limits, r);
      std::cout << "; limits " << req.limits.describe() << ": " << product.cusp_limits.count_within << " cusp(s) inside"
                << (product.cusp_limits.decided() ? "" : " (" + std::to_string(product.cusp_limits.undecided) +
                                                             " undecided)")
                << ", " << inside << " region(s) inside";
    }
    std::cout << "\n";
    if (!c.certified)
      for (const auto& n : c.notes) std::cout << "  note: " << n << "\n";
    if (!c.complete() || !product.regions_skipped.empty()) {
      bool none = false;
      for (const auto& u : c.undecided) none = none || u.part == "curves";
      std::cout << (none ? "  NOT certified: the singular curves are not decided (none drawn)\n"
                         : "  NOT certified: parts of the singular curves are not decided (drawn open there)\n");
      for (const auto& u : c.undecided) std::cout << "  undecided: " << u.part << ": " << u.reason << "\n";
      if (!product.regions_skipped.empty()) std::cout << "  undecided: regions: " << product.regions_skipped << "\n";
    }
    for (const auto& f : written) std::cout << "wrote " << f << "\n";
  }
  return kExitOk;
}

}  // namespace cuspidal
