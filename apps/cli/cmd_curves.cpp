// cuspidal curves: the singular curves of one slice L1 = const in the pose space (theta1, alpha)
// and in the joint space (L2, L3), with the certified cusps circled and every region of the
// joint plane labelled with its number of assembly modes; SVG/PNG figures and CSV/JSON data.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "apps/cli/args.hpp"
#include "apps/cli/commands.hpp"
#include "apps/engine/cusp_engine.hpp"
#include "apps/curves/singular_curves.hpp"
#include "apps/curves/curves_product.hpp"
#include "apps/plot/plot.hpp"

namespace cuspidal {
namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep)) out.push_back(item);
  if (!s.empty() && s.back() == sep) out.push_back("");
  return out;
}

double parse_double(const std::string& text, const std::string& field) {
  const mpq_class v = parse_exact_number(text, field);
  return v.get_d();
}

}  // namespace

int run_curves(const std::vector<std::string>& argv) {
  Args args(argv, {"geometry", "L1", "out", "space", "format", "size", "inset", "view", "grid", "name"}, {"no-regions", "quiet"});
  CurvesRequest req;
  req.geometry_spec = args.get("geometry");
  req.L1_text = args.get("L1");
  const Geometry g = resolve_geometry(req.geometry_spec);
  const mpq_class L1 = parse_leg_length(req.L1_text, "--L1");
  req.out_dir = args.get("out");
  if (req.out_dir.empty()) throw InputError("--out", "empty directory name");
  const std::string space = args.get_or("space", "both");
  if (space != "joint" && space != "pose" && space != "both")
    throw InputError("--space", "expected joint, pose or both, got '" + space + "'");
  req.pose = space != "joint";
  req.joint = space != "pose";
  const std::string formats = args.get_or("format", "svg,png,csv,json");
  const auto format_list = split(formats, ',');
  if (format_list.empty()) throw InputError("--format", "empty (expected a comma-separated list of svg, png, csv, json)");
  for (const auto& f : format_list) {
    if (f == "svg") req.svg = true;
    else if (f == "png") req.png = true;
    else if (f == "csv") req.csv = true;
    else if (f == "json") req.json = true;
    else throw InputError("--format", "unknown format '" + f + "' (expected a comma-separated list of svg, png, csv, json)");
  }
  if (args.has("size")) {
    const auto parts = split(args.get("size"), 'x');
    auto dim = [&](const std::string& t) {
      if (t.empty() || t.size() > 5 || t.find_first_not_of("0123456789") != std::string::npos)
        throw InputError("--size", "expected WIDTHxHEIGHT in pixels, e.g. 900x900, got '" + args.get("size") + "'");
      const int v = std::stoi(t);
      if (v < 200 || v > 4000) throw InputError("--size", "each dimension must be between 200 and 4000 pixels");
      return v;
    };
    if (parts.size() != 2) throw InputError("--size", "expected WIDTHxHEIGHT in pixels, e.g. 900x900");
    req.width = dim(parts[0]);
    req.height = dim(parts[1]);
  }
  auto window = [&](const std::string& key) {
    const std::string field = "--" + key;
    const auto parts = split(args.get(key), ',');
    if (parts.size() != 4) throw InputError(field, "expected L2lo,L2hi,L3lo,L3hi");
    JointWindow w{parse_double(parts[0], field), parse_double(parts[1], field), parse_double(parts[2], field),
                  parse_double(parts[3], field)};
    if (!(w.L2_hi > w.L2_lo) || !(w.L3_hi > w.L3_lo)) throw InputError(field, "expected L2lo < L2hi and L3lo < L3hi");
    return w;
  };
  if (args.has("inset")) {
    req.inset = window("inset");
    req.has_inset = true;
  }
  if (args.has("view")) {
    req.view = window("view");
    req.has_view = true;
  }
  req.grid = args.get_int("grid", 400, 50, 2000);
  req.regions = !args.flag("no-regions");
  req.name = args.get_or("name", "");
  if (req.name.find('/') != std::string::npos) throw InputError("--name", "must be a file-name prefix without '/'");
  if ((req.svg || req.png) && !plot::available())
    throw InputError("--format", "svg and png need Cairo, which this build does not have (use csv,json)");

  std::error_code ec;
  std::filesystem::create_directories(req.out_dir, ec);
  if (ec || !std::filesystem::is_directory(req.out_dir))
    throw InputError("--out", "cannot create directory '" + req.out_dir + "': " + ec.message());

  CurvesProduct product = make_curves(g, L1, req);
  std::string error;
  std::vector<std::string> written;
  if (!write_curves_outputs(g, req, product, &written, &error)) {
    std::cerr << "cuspidal curves: " << error << "\n";
    return kExitInternal;
  }
  if (!args.flag("quiet")) {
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
    std::cout << "\n";
    if (!c.certified)
      for (const auto& n : c.notes) std::cout << "  note: " << n << "\n";
    for (const auto& f : written) std::cout << "wrote " << f << "\n";
  }
  return kExitOk;
}

}  // namespace cuspidal
