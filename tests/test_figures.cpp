// The figure back end (apps/edges/plot) and the sweep's count chart built on it: the tick rule, the
// chart's content as a plot::Figure, and the files rendered from it (SVG always, PNG with Cairo).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

#include "apps/edges/plot/plot.hpp"
#include "apps/analyses/sweep/classification.hpp"
#include "apps/analyses/sweep/sweep_figures.hpp"
#include "kinematics/joint_limits.hpp"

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

// A classification with joint limits L2 in [10, 30], planted: critical values at 1 (a birth of
// two cusps outside the box), 2 (a cusp enters the box through L2 = 30), 3 (through L2 = 10), a
// window (4, 4.0000002) with two more cusps outside the box, and 5 (a cusp reaches L2 = 10
// outside the box: the count unchanged); counts within the limits 0, 1, 2 and every leg free
// 0, 2, 2, 2, 4, 2, 2.
Classification planted_limits_classification() {
  Classification c;
  c.limits.leg[1] = make_leg_range(10, mpq_class(30), "10", "30", "limits L2");
  const auto q = [](const char* s) { return mpq_class(s); };
  const std::vector<std::tuple<const char*, const char*, const char*>> critical = {
      {"1", "10001/10000", "discriminant"},         {"2", "20001/10000", "limit:L2=30"},
      {"3", "30001/10000", "limit:L2=10"},          {"4", "40000001/10000000", "discriminant"},
      {"40000002/10000000", "40000003/10000000", "discriminant"}, {"5", "50001/10000", "limit:L2=10"}};
  for (const auto& [lo, hi, kind] : critical) {
    CriticalValue cv;
    cv.lo = q(lo), cv.hi = q(hi);
    cv.kinds = {kind};
    cv.degree = 5;
    cv.evaluated = true;
    cv.reason = "irrational";
    c.critical.push_back(cv);
  }
  const int within[] = {0, 0, 1, 2, 2, 2, 2}, unbounded[] = {0, 2, 2, 2, 4, 2, 2};
  for (size_t i = 0; i <= critical.size(); ++i) {
    Gap g;
    g.lo = i == 0 ? mpq_class(0) : c.critical[i - 1].hi;
    if (i < critical.size()) g.hi = c.critical[i].lo;
    g.count = within[i];
    g.certified = g.done = true;
    g.count_unbounded = unbounded[i];
    g.unbounded_certified = true;
    c.gaps.push_back(g);
  }
  const auto interval = [&](std::vector<size_t> gaps, int count) {
    ClassInterval iv;
    iv.lo = c.gaps[gaps.front()].lo;
    iv.hi = c.gaps[gaps.back()].hi;
    iv.count = count;
    iv.certified = true;
    for (size_t k = 1; k < gaps.size(); ++k) iv.inside.push_back(gaps[k] - 1), iv.undecided.push_back(gaps[k] - 1);
    iv.gaps = std::move(gaps);
    return iv;
  };
  c.intervals = {interval({0, 1}, 0), interval({2}, 1), interval({3, 4, 5, 6}, 2)};
  for (size_t k : {size_t(1), size_t(2)}) {
    ClassTransition t;
    t.critical = k;
    t.count_below = int(k) - 1, t.count_above = int(k);
    t.below_certified = t.above_certified = t.certified = true;
    c.transitions.push_back(t);
  }
  WithinInterval w;
  w.lo = c.intervals[1].lo;
  w.lo_included = true;
  w.certified = true;
  w.min_count = 1, w.max_count = 2;
  c.within.push_back(w);
  return c;
}

// The x of a tick of the warped axis (its label is a true L1).
double tick_x(const plot::Figure& f, const std::string& label) {
  for (const auto& [x, text] : f.x.fixed_ticks)
    if (text == label) return x;
  FAIL("no tick " << label);
  return 0;
}

const plot::Series& series_of(const plot::Figure& f, const std::string& prefix) {
  for (const auto& s : f.series)
    if (s.legend.rfind(prefix, 0) == 0) return s;
  FAIL("no series " << prefix);
  return f.series[0];
}

// The x of every vertical segment <path d="Mx yLx y" ...> of the SVG with this stroke and width.
std::vector<std::pair<double, double>> svg_segments_x(const std::string& svg, const std::string& stroke_attrs) {
  std::vector<std::pair<double, double>> out;
  for (size_t at = svg.find("<path d=\"M"); at != std::string::npos; at = svg.find("<path d=\"M", at + 1)) {
    const size_t end = svg.find("/>", at);
    const std::string el = svg.substr(at, end - at);
    if (el.find(stroke_attrs) == std::string::npos) continue;
    double x0, y0, x1, y1;
    if (std::sscanf(el.c_str(), "<path d=\"M%lf %lfL%lf %lf", &x0, &y0, &x1, &y1) == 4 && x0 == x1)
      out.push_back({x0, x1});  // vertical ones only (not the legend's swatches)
  }
  return out;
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

TEST_CASE("design: the chart with joint limits marks the limits' critical values and the runs within them",
          "[plot][sweep][limits]") {
  const Classification c = planted_limits_classification();
  const plot::Figure f = classification_chart(c, "Cusp points against L1: planted");
  CHECK(f.title == "Cusp points against L1: planted, within the joint limits L2 in [10, 30]");
  CHECK(f.y.label == "cusp points within the joint limits");
  // Two sets of marks: the other transitions (none here) and the limits' (both transitions).
  REQUIRE(f.vertical.size() == 2);
  CHECK(f.vertical[0].at.empty());
  REQUIRE(f.vertical[1].at.size() == 2);
  CHECK(f.vertical[1].at[0].second == "2.0001 L2=30");
  CHECK(f.vertical[1].at[1].second == "3.0001 L2=10");
  // At the right L1 of the warped axis: between the ticks of the true L1 values around it, just
  // after the lower one (the axis is linear there, 2.0001 is 1/10000 of the way to 3).
  const double x2 = f.vertical[1].at[0].first, x3 = f.vertical[1].at[1].first;
  const double t2 = tick_x(f, "2"), t3 = tick_x(f, "3"), t4 = tick_x(f, "4");
  CHECK(x2 > t2);
  CHECK(x2 - t2 == Approx((t3 - t2) * 0.0001).margin(1e-12));
  CHECK(x3 > t3);
  CHECK(x3 < t4);
  // The jumps there are the limits' series, from the count below to the count above.
  CHECK(series_of(f, "a cusp enters or leaves").lines ==
        std::vector<plot::Polyline>{{{x2, 0}, {x2, 1}}, {{x3, 1}, {x3, 2}}});
  CHECK(series_of(f, "other transition").lines.empty());
  // The count within the limits: three steps meeting at the marks.
  const auto& counts = series_of(f, "certified count within the limits").lines;
  REQUIRE(counts.size() == 3);
  CHECK(counts[0].back().first == x2);
  CHECK(counts[1] == plot::Polyline{{x2, 1}, {x3, 1}});
  CHECK(counts[2].front().first == x3);
  // The limit critical value at 5 changes nothing: a ring on the axis, past the tick of 5.
  REQUIRE(f.markers.size() == 1);
  REQUIRE(f.markers[0].points.size() == 1);
  CHECK(f.markers[0].points[0].first > tick_x(f, "5"));
  CHECK(f.markers[0].points[0].first < f.view.x1);
  // The unbounded count drawn behind, its window of 4 cusps (2e-7 wide) drawn at least 1/60 of the
  // width, and marked as drawn wider than it is.
  const auto& all = series_of(f, "all cusps, every leg free").lines;
  double window = 0;
  for (const auto& l : all)
    if (l.size() == 2 && l[0].second == 4 && l[1].second == 4) window = l[1].first - l[0].first;
  CHECK(window == Approx(1.0 / 60));
  CHECK(window > (f.view.x1 - f.view.x0) / 70);
  bool stretched = false;
  for (const auto& l : series_of(f, "a window narrower than drawn").lines)
    stretched = stretched || std::abs(l[1].first - l[0].first - window) < 1e-12;
  CHECK(stretched);
  // cusps_within_limits: one band from the first mark to the end of the axis.
  REQUIRE(!f.boxes.empty());
  CHECK(f.boxes[0].legend.find("cusps_within_limits") != std::string::npos);
  REQUIRE(f.boxes[0].at.size() == 1);
  CHECK(f.boxes[0].at[0].x0 == x2);
  CHECK(f.boxes[0].at[0].x1 == f.view.x1);

  // The SVG: the labels in the limits' colour, each vertical mark at the x where the count steps.
  const std::string svg = temp_path("design_limits.svg");
  std::string err;
  REQUIRE(plot_classification(c, "Cusp points against L1: planted", svg, &err));
  const std::string s = slurp(svg);
  std::remove(svg.c_str());
  for (const char* text : {"fill=\"#148c46\">2.0001 L2=30<", "fill=\"#148c46\">3.0001 L2=10<",
                           ">at least one cusp within the limits (cusps_within_limits)<",
                           ">all cusps, every leg free (the count without limits)<"})
    CHECK(s.find(text) != std::string::npos);
  const auto marks = svg_segments_x(s, "stroke=\"#148c46\" stroke-width=\"0.8\" stroke-dasharray");
  REQUIRE(marks.size() == 2);
  const auto steps = svg_segments_x(s, "stroke=\"#148c46\" stroke-width=\"1.5\"");
  REQUIRE(steps.size() == 2);
  for (size_t k = 0; k < 2; ++k) {
    CHECK(marks[k].first == marks[k].second);  // vertical
    CHECK(steps[k].first == marks[k].first);
  }
  CHECK(marks[0].first < marks[1].first);
}

TEST_CASE("design: the chart without limits has none of the limits' elements", "[plot][sweep][limits]") {
  Classification c = planted_limits_classification();
  c.limits = JointLimits{};
  c.within.clear();
  const plot::Figure f = classification_chart(c, "Cusp points against L1: planted");
  CHECK(f.title == "Cusp points against L1: planted");
  CHECK(f.y.label == "number of cusp points");
  CHECK(f.boxes.empty());
  CHECK(f.markers.empty());
  REQUIRE(f.vertical.size() == 1);
  CHECK(f.vertical[0].at.size() == 2);
  std::vector<std::string> legends;
  for (const auto& s : f.series) legends.push_back(s.legend);
  CHECK(legends == std::vector<std::string>{"a window narrower than drawn", "certified count", "not certified",
                                             "transition (its L1 on top)"});
}
