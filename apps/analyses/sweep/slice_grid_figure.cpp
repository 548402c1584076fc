// `sweep --grid FILE --at L1,...`: a grid of slice figures in the manner of the paper's Fig. 4,
// one joint-space figure (L2, L3) per slice with its singular curves, certified cusps and the
// number of assembly modes of each region, made by the curves code (apps/analyses/curves/curves_product.hpp)
// and laid out as the panels of one image by plot::render_grid.
#include <algorithm>

#include "apps/analyses/curves/curves_product.hpp"
#include "apps/edges/plot/plot.hpp"
#include "apps/analyses/sweep/sweep.hpp"
#include "apps/analyses/sweep/sweep_figures.hpp"

namespace cuspidal {
namespace {

constexpr int kTile = 560;

// The joint figure of one slice, titled by its cusp count; false with *why when the slice fails.
bool slice_panel(const Geometry& g, const std::string& geometry_spec, const mpq_class& L1, plot::Figure* f,
                 std::string* why) {
  CurvesRequest req;
  req.geometry_spec = geometry_spec;
  req.L1_text = sweep_number(L1);
  req.pose = false;
  req.joint = true;
  req.width = req.height = kTile;
  req.grid = 300;
  CurvesProduct p;
  try {
    p = make_curves(g, L1, req);
  } catch (const std::exception& e) {
    *why = "slice L1 = " + req.L1_text + ": " + e.what();
    return false;
  }
  *f = joint_figure(g, req, p);
  f->title = "L1 = " + req.L1_text + ": " + std::to_string(p.cusps.count()) + " cusp" +
             (p.cusps.count() == 1 ? "" : "s") + (p.cusps.certified ? "" : " (uncertified)") +
             (p.curves.complete() ? "" : "; curves NOT fully decided");
  f->subtitle = "";
  return true;
}

}  // namespace

bool sweep_grid_figure(const Geometry& g, const std::string& geometry_spec, const std::vector<mpq_class>& L1,
                       const std::string& path, std::string* why) {
  const std::string format = plot::format_of(path);
  if (format.empty()) {
    *why = "expected a file name ending in .svg or .png: " + path;
    return false;
  }
  if (format == "png" && !plot::available()) {
    *why = "PNG slice figures need Cairo, which this build does not have (use .svg)";
    return false;
  }
  std::vector<plot::Figure> panels(L1.size());
  for (size_t i = 0; i < L1.size(); ++i)
    if (!slice_panel(g, geometry_spec, L1[i], &panels[i], why)) return false;
  const int n = int(panels.size());
  const int columns = n <= 4 ? std::max(1, n) : n <= 6 ? 3 : 4;
  const auto& t = g.input().text;
  const std::string title = "Singular curves and cusps in slices L1 = const of " + geometry_spec + " (A2 = (" + t[0] +
                            ", 0), A3 = (" + t[1] + ", " + t[2] + "), d = " + t[3] + ", " + t[4] + ", " + t[5] +
                            "); numbers: assembly modes";
  return plot::render_grid(panels, columns, title, path, format, why);
}

}  // namespace cuspidal
