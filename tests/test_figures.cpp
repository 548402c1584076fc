// The figure back end (apps/edges/plot) and the sweep's count chart built on it: the tick rule, the
// chart's content as a plot::Figure, and the files rendered from it (SVG always, PNG with Cairo).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

#include "apps/edges/plot/plot.hpp"
#include "apps/analyses/sweep/sweep_figures.hpp"

using namespace cuspidal;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("cuspidal_test_figures_" + std::to_string(getpid()) + "_" + name))
      .string();
}

// Counts 2 on [1, 1.5] (proved) and 4 on [1.6, 3] (sampled), a transition in [1.5, 1.6], three
// requested slices, the one at 3 uncertified.
SweepResult planted_result() {
  SweepResult r;
  for (const auto& [at, count, certified] : {std::tuple{1, 2, true}, {2, 4, true}, {3, 4, false}}) {
    SweepSlice s;
    s.L1 = at;
    s.done = true;
    s.point.at = s.point.requested = at;
    s.point.count = count;
    s.point.certified = certified;
    r.slices.push_back(s);
    r.samples.push_back(s.point);
  }
  SweepTransition t;
  t.lo = mpq_class(3, 2);
  t.hi = mpq_class(8, 5);
  t.count_below = 2;
  t.count_above = 4;
  r.transitions.push_back(t);
  SweepInterval below, above;
  below.lo = 1;
  below.hi = t.lo;
  below.count = 2;
  below.pieces.push_back({below.lo, below.hi, true, "box-krawczyk", "", -1});
  above.lo = t.hi;
  above.hi = 3;
  above.count = 4;
  above.pieces.push_back({above.lo, above.hi, false, "sampled", "", -1});
  r.intervals = {below, above};
  return r;
}

}  // namespace

TEST_CASE("plot: one tick rule, integer axes get integer steps", "[plot]") {
  CHECK(plot::nice_ticks(0, 10, 5) == std::vector<double>{0, 2, 4, 6, 8, 10});
  CHECK(plot::nice_ticks(0, 1, 4) == std::vector<double>{0, 0.25, 0.5, 0.75, 1});
  CHECK(plot::nice_ticks(-0.5, 5.5, 8, true) == std::vector<double>{0, 1, 2, 3, 4, 5});
  for (double t : plot::nice_ticks(-0.5, 19.5, 8, true)) CHECK(t == double(long(t)));
  CHECK(plot::nice_ticks(1, 1, 5).empty());
  CHECK(plot::format_of("a/b.SVG") == "svg");
  CHECK(plot::format_of("b.png") == "png");
  CHECK(plot::format_of("b.pdf").empty());
}

TEST_CASE("sweep: the count chart draws the counts, slices and transitions", "[plot][sweep]") {
  const plot::Figure f = count_chart(planted_result(), "Cusp points against L1: planted");
  CHECK(f.title == "Cusp points against L1: planted");
  CHECK(f.x.label.find("L1") != std::string::npos);
  CHECK(f.y.label == "number of cusp points");
  CHECK(f.y.integer);
  CHECK(f.view.y0 == -0.5);
  CHECK(f.view.y1 == 5.5);
  auto series = [&](const std::string& prefix) -> const plot::Series& {
    for (const auto& s : f.series)
      if (s.legend.rfind(prefix, 0) == 0) return s;
    FAIL("no series " << prefix);
    return f.series[0];
  };
  REQUIRE(series("count proved").lines.size() == 1);
  CHECK(series("count proved").lines[0] == plot::Polyline{{1, 2}, {1.5, 2}});
  REQUIRE(series("count certified at the samples").lines.size() == 1);
  // L1 as doubles the way the chart converts them (get_d truncates).
  const double lo = mpq_class(8, 5).get_d(), mid = mpq_class(31, 20).get_d();
  CHECK(series("count certified at the samples").lines[0] == plot::Polyline{{lo, 4}, {3, 4}});
  CHECK(series("transition").lines == std::vector<plot::Polyline>{{{mid, 2}, {mid, 4}}});
  REQUIRE(f.vertical.size() == 1);
  REQUIRE(f.vertical[0].at.size() == 1);
  CHECK(f.vertical[0].at[0].second == "1.55");
  size_t dots = 0;
  for (const auto& m : f.markers) dots += m.points.size();
  CHECK(dots == 3);

  const std::string svg = temp_path("chart.svg");
  std::string err;
  REQUIRE(plot_sweep(planted_result(), "Cusp points against L1: planted", svg, &err));
  const std::string s = slurp(svg);
  CHECK(s.find("<svg") != std::string::npos);
  CHECK(s.rfind("</svg>") != std::string::npos);
  for (const char* text : {">Cusp points against L1: planted<", ">number of cusp points<", ">1.55<"})
    CHECK(s.find(text) != std::string::npos);
  std::remove(svg.c_str());
  CHECK_FALSE(plot_sweep(planted_result(), "x", temp_path("chart.pdf"), &err));
  if (plot::available()) {
    const std::string png = temp_path("chart.png");
    REQUIRE(plot_sweep(planted_result(), "x", png, &err));
    CHECK(slurp(png).compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
    std::remove(png.c_str());
  }
}

TEST_CASE("plot: a grid of panels in one file", "[plot]") {
  std::vector<plot::Figure> panels(3);
  for (size_t i = 0; i < panels.size(); ++i) {
    panels[i].width = 200;
    panels[i].height = 150;
    panels[i].title = "panel " + std::to_string(i);
  }
  const std::string svg = temp_path("grid.svg");
  std::string err;
  REQUIRE(plot::render_grid(panels, 2, "the grid", svg, "svg", &err));
  const std::string s = slurp(svg);
  CHECK(s.find("width=\"400\" height=\"356\"") != std::string::npos);  // 2 columns, 2 rows, the title's header
  for (const char* text : {">the grid<", ">panel 0<", ">panel 2<"}) CHECK(s.find(text) != std::string::npos);
  std::remove(svg.c_str());
  CHECK_FALSE(plot::render_grid(panels, 2, "t", svg, "gif", &err));
}

TEST_CASE("plot: a moving polyline is animated in SVG and drawn at its first frame in PNG", "[plot]") {
  plot::Figure f;
  f.width = 300, f.height = 300;
  f.title = "motion";
  f.view = {0, 10, 0, 10};
  f.motion_seconds = 6;
  plot::Motion m;
  m.legend = "triangle";
  m.fill = plot::Rgb{0, 0.5, 0};
  m.fill_opacity = 0.35;
  for (int k = 0; k < 3; ++k) m.frames.push_back({{1.0 + k, 1}, {5.0 + k, 1}, {3.0 + k, 4}});
  f.motions.push_back(m);
  const std::string svg = temp_path("motion.svg");
  std::string err;
  REQUIRE(plot::render(f, svg, "svg", &err));
  const std::string s = slurp(svg);
  std::remove(svg.c_str());
  CHECK(s.find("<animate attributeName=\"d\" dur=\"6s\" repeatCount=\"indefinite\" values=\"") != std::string::npos);
  CHECK(s.find("fill-opacity=\"0.35\"") != std::string::npos);
  CHECK(s.find(">triangle<") != std::string::npos);  // in the legend
  // three frames, each closed: "M... L... ...Z", separated by ';'
  const size_t values = s.find("values=\"");
  const std::string v = s.substr(values, s.find('"', values + 8) - values);
  CHECK(std::count(v.begin(), v.end(), ';') == 2);
  CHECK(std::count(v.begin(), v.end(), 'Z') == 3);
  if (plot::available()) {
    const std::string png = temp_path("motion.png");
    REQUIRE(plot::render(f, png, "png", &err));
    CHECK(slurp(png).substr(1, 3) == "PNG");
    std::remove(png.c_str());
  }
}

TEST_CASE("plot: Douglas-Peucker keeps the ends and the points farther than the tolerance", "[plot]") {
  // a zigzag whose teeth are 1 high on a line, one tooth 3 high
  plot::Polyline p;
  for (int i = 0; i <= 10; ++i) p.push_back({double(i), i == 5 ? 3.0 : (i % 2 ? 1.0 : 0.0)});
  CHECK(plot::douglas_peucker(p, 5) == std::vector<size_t>{0, 10});
  const std::vector<size_t> coarse = plot::douglas_peucker(p, 2.5);  // the teeth beside it are 2.06 from its chords
  CHECK(coarse == std::vector<size_t>{0, 5, 10});
  const std::vector<size_t> fine = plot::douglas_peucker(p, 0.5);
  CHECK(fine.size() == p.size());  // every tooth is 1 from its neighbours' chord
  CHECK(plot::douglas_peucker({{0, 0}, {1, 1}}, 0) == std::vector<size_t>{0, 1});
  // collinear points go at any positive tolerance, and a closed stretch measures from its end
  CHECK(plot::douglas_peucker({{0, 0}, {1, 1}, {2, 2}, {3, 3}}, 1e-9) == std::vector<size_t>{0, 3});
  CHECK(plot::douglas_peucker({{0, 0}, {2, 0}, {0, 0}}, 1) == std::vector<size_t>{0, 1, 2});
}
