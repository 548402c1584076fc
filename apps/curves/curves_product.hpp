// The `curves` product: traced singular curves, the certified cusps and the labelled regions of
// one slice, turned into figures (pose space, joint space, an optional zoom) and CSV/JSON files.
#pragma once
#include <ostream>
#include <string>
#include <vector>

#include "apps/engine/cusp_engine.hpp"
#include "apps/io/json.hpp"
#include "apps/curves/singular_curves.hpp"
#include "apps/plot/plot.hpp"

namespace cuspidal {

struct CurvesRequest {
  std::string geometry_spec, L1_text, out_dir, name;  // name: file-name prefix
  bool pose = true, joint = true;
  bool svg = false, png = false, csv = false, json = false;
  int width = 900, height = 900;
  bool has_inset = false;
  JointWindow inset;       // zoom window of the joint plane (inset + separate zoom figure)
  bool has_view = false;
  JointWindow view;        // the joint figure's window (default: fitted to the curves)
  int grid = 400;          // region raster
  bool regions = true;
};

struct CurvesProduct {
  SingularCurves curves;
  CuspReport cusps;
  std::vector<RegionLabel> regions, inset_regions;
  JointWindow joint_view;
  struct Timings { double trace = 0, cusps = 0, regions = 0, figures = 0; } timings_ms;
};

CurvesProduct make_curves(const Geometry& g, const mpq_class& L1, const CurvesRequest& req);

plot::Figure pose_figure(const Geometry& g, const CurvesRequest& req, const CurvesProduct& p);
// zoom = true: the inset window as a figure of its own.
plot::Figure joint_figure(const Geometry& g, const CurvesRequest& req, const CurvesProduct& p, bool zoom = false);

void write_curves_csv(std::ostream& out, const SingularCurves& c);
void write_curves_json(json::Writer& w, const Geometry& g, const CurvesRequest& req, const CurvesProduct& p);

// Writes every requested file into req.out_dir; the paths written are appended to *written.
bool write_curves_outputs(const Geometry& g, const CurvesRequest& req, CurvesProduct& p,
                          std::vector<std::string>* written, std::string* error);

}  // namespace cuspidal
