// The count chart of a classification over L1 (`cuspidal design --plot`): every interval of
// constant count drawn at least 1/60 of the width, so that a window 1e-8 wide is as visible as a
// wide one. The axis is warped (piecewise linear between the critical values that change the
// count): its ticks are true L1 values, the transitions' L1 are written on top, and the windows
// drawn wider than they are get a marker band.
#include <algorithm>
#include <cstdio>

#include "apps/edges/plot/plot.hpp"
#include "apps/analyses/sweep/classification.hpp"
#include "apps/analyses/sweep/sweep_figures.hpp"

namespace cuspidal {
namespace {

const plot::Rgb kCount{31 / 255.0, 90 / 255.0, 170 / 255.0}, kTransition{200 / 255.0, 40 / 255.0, 40 / 255.0},
    kStretched{230 / 255.0, 150 / 255.0, 30 / 255.0}, kUncertified{150 / 255.0, 150 / 255.0, 150 / 255.0};

struct Warp {
  std::vector<double> L, u;  // breakpoints in L1 and in the drawn coordinate, increasing
  double at(double x) const {
    if (x <= L.front()) return u.front();
    for (size_t k = 1; k < L.size(); ++k)
      if (x <= L[k]) return u[k - 1] + (u[k] - u[k - 1]) * (x - L[k - 1]) / (L[k] - L[k - 1]);
    return u.back();
  }
};

std::string short_number(double x, int digits) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, x);
  return b;
}

}  // namespace

plot::Figure classification_chart(const Classification& c, const std::string& title) {
  plot::Figure f;
  f.title = title;
  f.subtitle = "every L1 decided: critical values of L1 exactly, the count certified in every gap";
  f.width = 1000;
  f.height = 600;
  f.font = 12;
  f.grid = false;
  // Breakpoints: the intervals' ends; an unbounded last interval is drawn to 1.15 x its start.
  std::vector<double> ends;
  for (const auto& iv : c.intervals) ends.push_back(iv.lo.get_d());
  const double last = c.intervals.empty() ? 1 : c.intervals.back().lo.get_d();
  double top = c.intervals.empty() || !c.intervals.back().hi ? std::max(1.0, last * 1.15)
                                                              : c.intervals.back().hi->get_d();
  ends.push_back(top);
  const double span = std::max(1e-300, ends.back() - ends.front());
  const double min_frac = 1.0 / 60;
  Warp w;
  w.L.push_back(ends.front());
  w.u.push_back(0);
  for (size_t k = 1; k < ends.size(); ++k) {
    w.L.push_back(ends[k]);
    w.u.push_back(w.u.back() + std::max((ends[k] - ends[k - 1]) / span, min_frac));
  }
  int ymax = 1;
  for (const auto& iv : c.intervals) ymax = std::max(ymax, iv.count);
  f.view = {0, w.u.back(), -0.5, ymax + 1.5};
  f.x.label = "L1 (warped axis: each interval of constant count is drawn at least 1/60 of the width; orange: "
              "drawn wider than it is)";
  f.y.label = "number of cusp points";
  f.y.integer = true;
  for (double t : plot::nice_ticks(ends.front(), ends.back(), 10)) f.x.fixed_ticks.push_back({w.at(t), short_number(t, 4)});
  plot::Series counts, stretched, uncertified, jumps;
  counts.legend = "certified count";
  counts.color = kCount;
  counts.width = 3.5;
  stretched.legend = "a window narrower than drawn";
  stretched.color = kStretched;
  stretched.width = 7;
  uncertified.legend = "not certified";
  uncertified.color = kUncertified;
  uncertified.width = 3.5;
  uncertified.dashed = true;
  jumps.legend = "transition (its L1 on top)";
  jumps.color = kTransition;
  jumps.width = 1.5;
  for (size_t k = 0; k < c.intervals.size(); ++k) {
    const auto& iv = c.intervals[k];
    const double y = iv.count;
    const double u0 = w.u[k], u1 = w.u[k + 1];
    if ((ends[k + 1] - ends[k]) / span < min_frac) stretched.lines.push_back({{u0, y}, {u1, y}});
    (iv.certified ? counts : uncertified).lines.push_back({{u0, y}, {u1, y}});
  }
  plot::VerticalMarks marks;
  marks.color = kTransition;
  for (size_t k = 1; k < c.intervals.size(); ++k) {
    const double u = w.u[k];
    jumps.lines.push_back({{u, double(c.intervals[k - 1].count)}, {u, double(c.intervals[k].count)}});
    marks.at.push_back({u, short_number(c.intervals[k].lo.get_d(), 10)});
  }
  f.series.push_back(std::move(stretched));
  f.series.push_back(std::move(counts));
  f.series.push_back(std::move(uncertified));
  f.series.push_back(std::move(jumps));
  f.vertical.push_back(std::move(marks));
  if (c.intervals.empty() || !c.intervals.back().hi)
    f.labels.push_back({w.u.back() * 0.93, ymax + 1.0, "continues to L1 = inf", 12, kCount, false, -1});
  return f;
}

bool plot_classification(const Classification& c, const std::string& title, const std::string& path,
                         std::string* why) {
  const std::string format = plot::format_of(path);
  if (format.empty()) {
    *why = "unknown plot format (expected a file name ending in .svg or .png): " + path;
    return false;
  }
  return plot::render(classification_chart(c, title), path, format, why);
}

}  // namespace cuspidal
