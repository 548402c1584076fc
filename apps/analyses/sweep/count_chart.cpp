// The count-versus-L1 chart of a sweep as a plot::Figure: the count of every interval as
// horizontal pieces (proved or only sampled), the requested slices, and the located transitions
// as vertical marks with their L1 above the plot.
#include <algorithm>
#include <cstdio>

#include "apps/edges/plot/plot.hpp"
#include "apps/analyses/sweep/sweep.hpp"
#include "apps/analyses/sweep/sweep_figures.hpp"

namespace cuspidal {
namespace {

const plot::Rgb kCertified{31 / 255.0, 90 / 255.0, 170 / 255.0}, kSampled{140 / 255.0, 160 / 255.0, 190 / 255.0},
    kTransition{200 / 255.0, 40 / 255.0, 40 / 255.0}, kWhite{1, 1, 1};

// The sampled L1 range, padded by 2 % (not below 0), and the counts from -0.5 to max + 1.5.
plot::View chart_view(const SweepResult& r) {
  double x0 = 0, x1 = 1;
  int ymax = 1;
  for (size_t i = 0; i < r.samples.size(); ++i) {
    const double v = r.samples[i].at.get_d();
    x0 = i == 0 ? v : std::min(x0, v);
    x1 = i == 0 ? v : std::max(x1, v);
    ymax = std::max(ymax, r.samples[i].count);
  }
  if (x1 <= x0) x1 = x0 + 1;
  const double pad = (x1 - x0) * 0.02;
  return {std::max(0.0, x0 - pad), x1 + pad, -0.5, ymax + 1.5};
}

plot::Series series(const std::string& legend, const plot::Rgb& color, double width, bool dashed) {
  plot::Series s;
  s.legend = legend;
  s.color = color;
  s.width = width;
  s.dashed = dashed;
  return s;
}

// Requested slices: dots on the count when there are few, a rug of ticks along the L1 axis when
// there are many (dots would hide whether a stretch is proved or only sampled).
void add_slices(const SweepResult& r, plot::Figure* f) {
  const plot::View& v = f->view;
  if (r.slices.size() > 60) {
    auto rug = series("a requested slice (ticks on the L1 axis)", kCertified, 0.6, false);
    auto uncertified = series("", kTransition, 0.6, false);
    const double h = 0.03 * (v.y1 - v.y0);
    for (const auto& s : r.slices)
      if (s.done) (s.point.certified ? rug : uncertified).lines.push_back({{s.point.at.get_d(), v.y0}, {s.point.at.get_d(), v.y0 + h}});
    f->series.push_back(std::move(rug));
    f->series.push_back(std::move(uncertified));
    return;
  }
  plot::Markers certified, uncertified;
  certified.legend = "requested slice (certified count)";
  certified.color = kCertified;
  certified.fill = kCertified;
  uncertified.color = kTransition;
  uncertified.fill = kWhite;
  for (auto* m : {&certified, &uncertified}) {
    m->radius = 3.2;
    m->width = 1.2;
  }
  for (const auto& s : r.slices)
    if (s.done) (s.point.certified ? certified : uncertified).points.push_back({s.point.at.get_d(), double(s.point.count)});
  f->markers.push_back(std::move(certified));
  f->markers.push_back(std::move(uncertified));
}

}  // namespace

plot::Figure count_chart(const SweepResult& r, const std::string& title) {
  plot::Figure f;
  f.title = title;
  f.width = 960;
  f.height = 580;
  f.font = 12;
  f.grid = true;
  f.view = chart_view(r);
  f.x.label = "L1 (leg length of leg 1, the slice parameter)";
  f.y.label = "number of cusp points";
  f.y.integer = true;
  auto proved = series("count proved for every L1 (box solver)", kCertified, 3.5, false);
  auto sampled = series("count certified at the samples only", kSampled, 2.5, true);
  for (const auto& iv : r.intervals)
    for (const auto& p : iv.pieces)
      (p.certified ? proved : sampled).lines.push_back({{p.lo.get_d(), double(iv.count)}, {p.hi.get_d(), double(iv.count)}});
  f.series.push_back(std::move(proved));
  f.series.push_back(std::move(sampled));
  add_slices(r, &f);
  // A transition: a dashed line at its bracket and a solid one joining the two counts.
  auto jump = series("transition (located bracket), its L1 on top", kTransition, 2, false);
  plot::VerticalMarks marks;
  marks.color = kTransition;
  for (const auto& t : r.transitions) {
    const double x = mpq_class((t.lo + t.hi) / 2).get_d();
    jump.lines.push_back({{x, double(t.count_below)}, {x, double(t.count_above)}});
    char b[48];
    std::snprintf(b, sizeof b, "%.6g", x);
    marks.at.push_back({x, b});
  }
  f.series.push_back(std::move(jump));
  f.vertical.push_back(std::move(marks));
  return f;
}

bool plot_sweep(const SweepResult& r, const std::string& title, const std::string& path, std::string* why) {
  const std::string format = plot::format_of(path);
  if (format.empty()) {
    *why = "unknown plot format (expected a file name ending in .svg or .png): " + path;
    return false;
  }
  return plot::render(count_chart(r, title), path, format, why);
}

}  // namespace cuspidal
