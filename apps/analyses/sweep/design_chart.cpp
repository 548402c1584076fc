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

namespace {

const plot::Rgb kLimit{20 / 255.0, 140 / 255.0, 70 / 255.0}, kUnbounded{170 / 255.0, 190 / 255.0, 215 / 255.0},
    kWithin{200 / 255.0, 235 / 255.0, 205 / 255.0}, kWithinUndecided{225 / 255.0, 225 / 255.0, 225 / 255.0};

bool is_limit_kind(const std::string& k) { return k.rfind("limit:", 0) == 0; }

// "L2=30" and the like: the bounds a critical value is a root of ("" when none).
std::string limit_kinds(const CriticalValue& cv) {
  std::string s;
  for (const auto& k : cv.kinds)
    if (is_limit_kind(k)) s += (s.empty() ? "" : ", ") + k.substr(6);
  return s;
}

// A stretch of the drawn axis: a part of one interval on which the unbounded count (when the run
// knows it: a run with joint limits) is constant. Without limits: one piece per interval.
struct Piece {
  double start;       // its L1 (the next piece's start, or the axis' top, ends it)
  size_t interval;
  int unbounded = -1;
  bool unbounded_certified = false;
};

std::vector<Piece> pieces_of(const Classification& c, bool limited) {
  std::vector<Piece> out;
  for (size_t k = 0; k < c.intervals.size(); ++k) {
    const auto& iv = c.intervals[k];
    if (iv.gaps.empty()) {
      out.push_back({iv.lo.get_d(), k});
      continue;
    }
    for (size_t n = 0; n < iv.gaps.size(); ++n) {
      const Gap& gap = c.gaps[iv.gaps[n]];
      const int unb = limited && gap.done && gap.unbounded_certified ? gap.count_unbounded : -1;
      if (n > 0 && out.back().unbounded == unb) continue;
      out.push_back({n == 0 ? iv.lo.get_d() : gap.lo.get_d(), k, unb, unb >= 0});
    }
  }
  return out;
}

}  // namespace

plot::Figure classification_chart(const Classification& c, const std::string& title) {
  const bool limited = c.limits.any();
  plot::Figure f;
  f.title = limited ? title + ", within the joint limits " + c.limits.describe() : title;
  f.subtitle = limited ? "the count is of the cusps with L2 and L3 inside their limits; every L1 decided: critical "
                         "values of L1 exactly (those of the limits in green), the count certified in every gap"
                       : "every L1 decided: critical values of L1 exactly, the count certified in every gap";
  f.width = 1000;
  f.height = limited ? 640 : 600;
  f.font = 12;
  f.grid = false;
  // Breakpoints: the pieces' starts; an unbounded last interval is drawn to 1.15 x its last
  // piece's start.
  const std::vector<Piece> pieces = pieces_of(c, limited);
  std::vector<double> ends;
  for (const auto& p : pieces) ends.push_back(p.start);
  const double last = pieces.empty() ? 1 : pieces.back().start;
  double top = c.intervals.empty() || !c.intervals.back().hi ? std::max(1.0, last * 1.15)
                                                              : c.intervals.back().hi->get_d();
  // With limits, every critical value of the limits in view (the rings of those that change nothing).
  if (limited && !c.intervals.empty() && !c.intervals.back().hi)
    for (const auto& cv : c.critical)
      if (!limit_kinds(cv).empty()) top = std::max(top, cv.hi.get_d() * 1.03);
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
  // Where each interval starts on the drawn axis (its first piece), and the axis' end.
  std::vector<double> iv_u(c.intervals.size() + 1, w.u.back());
  for (size_t j = pieces.size(); j-- > 0;) iv_u[pieces[j].interval] = w.u[j];
  int ymax = 1;
  for (const auto& iv : c.intervals) ymax = std::max(ymax, iv.count);
  for (const auto& p : pieces) ymax = std::max(ymax, p.unbounded);
  f.view = {0, w.u.back(), limited ? -1.0 : -0.5, ymax + 1.5};
  f.x.label = "L1 (warped axis: each interval of constant count is drawn at least 1/60 of the width; orange: "
              "drawn wider than it is)";
  f.y.label = limited ? "cusp points within the joint limits" : "number of cusp points";
  f.y.integer = true;
  for (double t : plot::nice_ticks(ends.front(), ends.back(), 10)) f.x.fixed_ticks.push_back({w.at(t), short_number(t, 4)});
  plot::Series counts, stretched, uncertified, jumps, limit_jumps, unbounded;
  counts.legend = limited ? "certified count within the limits" : "certified count";
  counts.color = kCount;
  counts.width = 3.5;
  stretched.legend = "a window narrower than drawn";
  stretched.color = kStretched;
  stretched.width = 7;
  uncertified.legend = "not certified";
  uncertified.color = kUncertified;
  uncertified.width = 3.5;
  uncertified.dashed = true;
  jumps.legend = limited ? "other transition (its L1 on top)" : "transition (its L1 on top)";
  jumps.color = kTransition;
  jumps.width = 1.5;
  limit_jumps.legend = "a cusp enters or leaves the joint range (its L1 and bound on top)";
  limit_jumps.color = kLimit;
  limit_jumps.width = 1.5;
  unbounded.legend = "all cusps, every leg free (the count without limits)";
  unbounded.color = kUnbounded;
  unbounded.width = 2;
  for (size_t j = 0; j < pieces.size(); ++j) {
    const double u0 = w.u[j], u1 = w.u[j + 1];
    if ((ends[j + 1] - ends[j]) / span < min_frac) {
      const double y = c.intervals[pieces[j].interval].count;
      stretched.lines.push_back({{u0, y}, {u1, y}});
    }
    if (pieces[j].unbounded < 0) continue;
    const double y = pieces[j].unbounded;
    if (j > 0 && pieces[j - 1].unbounded >= 0 && pieces[j - 1].unbounded != pieces[j].unbounded)
      unbounded.lines.push_back({{u0, double(pieces[j - 1].unbounded)}, {u0, y}});
    unbounded.lines.push_back({{u0, y}, {u1, y}});
  }
  for (size_t k = 0; k < c.intervals.size(); ++k) {
    const auto& iv = c.intervals[k];
    const double y = iv.count;
    (iv.certified ? counts : uncertified).lines.push_back({{iv_u[k], y}, {iv_u[k + 1], y}});
  }
  // The critical value at the boundary below interval k: the one whose isolating interval ends
  // where the interval starts (a gap starts at its critical value's upper end; a single L1 is one).
  std::vector<const CriticalValue*> critical;
  for (const auto& cv : c.critical) critical.push_back(&cv);
  if (c.low_end) critical.push_back(&*c.low_end);
  if (c.high_end) critical.push_back(&*c.high_end);
  std::vector<bool> at_boundary(critical.size(), false);
  const auto boundary_value = [&](size_t k) -> const CriticalValue* {
    for (size_t i = 0; i < critical.size(); ++i)
      if (critical[i]->hi == c.intervals[k].lo) {
        at_boundary[i] = true;
        return critical[i];
      }
    return nullptr;
  };
  plot::VerticalMarks marks, limit_marks;
  marks.color = kTransition;
  limit_marks.color = kLimit;
  for (size_t k = 1; k < c.intervals.size(); ++k) {
    const double u = iv_u[k];
    const CriticalValue* cv = limited ? boundary_value(k) : nullptr;
    const std::string bound = cv ? limit_kinds(*cv) : std::string();
    const std::string label = short_number(c.intervals[k].lo.get_d(), 10);
    const plot::Polyline jump{{u, double(c.intervals[k - 1].count)}, {u, double(c.intervals[k].count)}};
    if (bound.empty()) {
      jumps.lines.push_back(jump);
      marks.at.push_back({u, label});
    } else {
      limit_jumps.lines.push_back(jump);
      limit_marks.at.push_back({u, label + " " + bound});
    }
  }
  // The critical values of the limits where the count does not change (the cusp at the bound has
  // its other leg outside, or it touches the bound and turns back): a small ring on the axis.
  plot::Markers quiet;
  quiet.legend = "a cusp reaches a bound, the count unchanged";
  quiet.color = kLimit;
  quiet.radius = 3;
  quiet.width = 1.2;
  for (size_t i = 0; i < critical.size(); ++i)
    if (!at_boundary[i] && !limit_kinds(*critical[i]).empty())
      quiet.points.push_back({w.at((critical[i]->lo.get_d() + critical[i]->hi.get_d()) / 2), -0.3});
  // The runs of cusps_within_limits: consecutive intervals with a certified count >= 1 (green), or
  // not certified (grey: there may be one), as bands under the axis' zero.
  plot::Boxes within, within_undecided;
  within.legend = "at least one cusp within the limits (cusps_within_limits)";
  within.fill = kWithin;
  within.min_px = 2;
  within_undecided.legend = "not decided whether a cusp is within the limits";
  within_undecided.fill = kWithinUndecided;
  within_undecided.min_px = 2;
  for (size_t k = 0; k < c.intervals.size(); ++k) {
    const auto& iv = c.intervals[k];
    plot::Boxes* band = iv.certified ? (iv.count >= 1 ? &within : nullptr) : &within_undecided;
    if (!band) continue;
    const bool joined = k > 0 && !band->at.empty() && band->at.back().x1 == iv_u[k];
    if (joined) band->at.back().x1 = iv_u[k + 1];
    else band->at.push_back({iv_u[k], iv_u[k + 1], -0.85, -0.6});
  }
  f.series.push_back(std::move(stretched));
  if (limited) f.series.push_back(std::move(unbounded));
  f.series.push_back(std::move(counts));
  f.series.push_back(std::move(uncertified));
  f.series.push_back(std::move(jumps));
  if (limited) {
    f.series.push_back(std::move(limit_jumps));
    if (!quiet.points.empty()) f.markers.push_back(std::move(quiet));
    f.boxes.push_back(std::move(within));
    if (!within_undecided.at.empty()) f.boxes.push_back(std::move(within_undecided));
  }
  f.vertical.push_back(std::move(marks));
  if (limited) f.vertical.push_back(std::move(limit_marks));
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
