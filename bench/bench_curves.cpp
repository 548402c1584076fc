// Issue 3's target for `cuspidal curves`: the Fig. 2 figure (zein2006, L1 = 14.98: traced curves,
// certified cusps, labelled regions, the joint-space figure with the zoomed inset around the
// sixth cusp, as SVG and PNG) in under 10 s. Prints the median and the time of each step.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <unistd.h>

#include "apps/edges/io/geometry_input.hpp"
#include "apps/analyses/curves/curves_product.hpp"
#include "harness.hpp"

int main(int argc, char** argv) {
  using namespace cuspidal;
  const int runs = argc > 1 ? std::atoi(argv[1]) : 7;
  const std::string spec = argc > 2 ? argv[2] : "zein2006";
  const std::string L1_text = argc > 3 ? argv[3] : "14.98";
  const Geometry g = resolve_geometry(spec);
  const mpq_class L1 = parse_exact_number(L1_text, "L1");
  const std::string dir = (std::filesystem::temp_directory_path() / ("cuspidal_bench_curves_" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(dir);
  CurvesRequest req;
  req.geometry_spec = spec;
  req.L1_text = L1_text;
  req.out_dir = dir;
  req.pose = false;
  req.joint = true;
  req.svg = req.png = true;
  if (spec == "zein2006" && L1_text == "14.98") {
    req.has_inset = true;
    req.inset = {0.55, 1.25, 3.55, 4.05};
  }
  std::vector<double> trace, cusps, regions, figures;
  size_t vertices = 0;
  int labels = 0;
  cuspidal_bench::measure("curves " + spec + " L1=" + L1_text + " (Fig. 2: joint figure + inset, svg+png)", runs, [&] {
    CurvesProduct p = make_curves(g, L1, req);
    std::vector<std::string> written;
    std::string error;
    if (!write_curves_outputs(g, req, p, &written, &error)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      std::exit(1);
    }
    trace.push_back(p.timings_ms.trace);
    cusps.push_back(p.timings_ms.cusps);
    regions.push_back(p.timings_ms.regions);
    figures.push_back(p.timings_ms.figures);
    vertices = p.curves.vertex_count();
    labels = int(p.regions.size() + p.inset_regions.size());
  });
  using cuspidal_bench::median;
  std::printf("steps (median ms): trace %.1f  cusps %.1f  regions (direct kinematics) %.1f  figures %.1f\n",
              median(trace), median(cusps), median(regions), median(figures));
  std::printf("vertices %zu  region labels %d\n", vertices, labels);
  std::filesystem::remove_all(dir);
  return 0;
}
