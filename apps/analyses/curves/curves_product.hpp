// The `curves` product: traced singular curves, the certified cusps and the labelled regions of
// one slice, turned into figures (pose space, joint space, an optional zoom) and CSV/JSON files.
#pragma once
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "algebra/stop.hpp"
#include "apps/analyses/engine/cusp_engine.hpp"
#include "apps/analyses/engine/cusp_limits.hpp"
#include "apps/edges/io/json.hpp"
#include "apps/analyses/curves/singular_curves.hpp"
#include "apps/edges/plot/plot.hpp"
#include "kinematics/joint_limits.hpp"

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
  slong max_prec = precision::kIsolationCap;  // the tracing's precision cap (CurveOptions::max_prec)
  // The legs' ranges (none: every leg free): the cusps and regions inside them, the box drawn
  // (apps/analyses/curves/curves_limits.hpp). L1 must lie in its range (the front end checks).
  JointLimits limits;
  // Where the run is (a step, the fraction done), for a progress report; called on the calling
  // thread.
  std::function<void(const std::string& step, double fraction)> progress;
};

struct CurvesProduct {
  SingularCurves curves;
  CuspReport cusps;
  std::vector<RegionLabel> regions, inset_regions;
  LimitsJudgement cusp_limits;  // with limits: which cusps lie inside them
  JointWindow joint_view;
  struct Timings { double trace = 0, cusps = 0, regions = 0, figures = 0; } timings_ms;
  // A stop request (algebra/stop.hpp: a signal, --timeout) cut the run short while doing
  // `stopped_while`: the parts not done are undecided (listed by undecided()), and nothing of
  // them is written.
  StopToken::Why stopped = StopToken::Why::None;
  std::string stopped_while;
  bool traced = false, cusps_done = false, regions_done = false;
  // Why the regions were not labelled although asked for (the curves are not fully decided:
  // the components of their complement are not known); empty otherwise.
  std::string regions_skipped;
  // "curves" (not traced, or nothing of it decided), the curve's undecided parts (a fiber, an
  // interval: SingularCurves::undecided), "cusps", "regions".
  std::vector<std::string> undecided(const CurvesRequest& req) const;
  // Why the answer is not certified beyond the curve's notes: the stop, each undecided part of
  // the curve, the regions not labelled ("" when nothing is undecided).
  std::string uncertified_reason(const CurvesRequest& req) const;
};

// Stops at a stop request of the calling thread with the parts done so far (see stopped).
CurvesProduct make_curves(const Geometry& g, const mpq_class& L1, const CurvesRequest& req);

plot::Figure pose_figure(const Geometry& g, const CurvesRequest& req, const CurvesProduct& p);
// zoom = true: the inset window as a figure of its own.
plot::Figure joint_figure(const Geometry& g, const CurvesRequest& req, const CurvesProduct& p, bool zoom = false);

void write_curves_csv(std::ostream& out, const SingularCurves& c);
void write_curves_json(json::Writer& w, const Geometry& g, const CurvesRequest& req, const CurvesProduct& p);

// Writes every requested file into req.out_dir; the paths written are appended to *written. A
// stopped product writes its JSON only (saying what is undecided), and the CSV when the curves
// were traced; no figure. A stop while the figures are drawn leaves the ones not finished
// unwritten (p.stopped says so) and still writes the data files.
bool write_curves_outputs(const Geometry& g, const CurvesRequest& req, CurvesProduct& p,
                          std::vector<std::string>* written, std::string* error);

}  // namespace cuspidal
