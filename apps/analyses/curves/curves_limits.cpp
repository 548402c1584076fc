#include "apps/analyses/curves/curves_limits.hpp"

#include <algorithm>
#include <cmath>

#include "algebra/exact_number.hpp"
#include "apps/edges/io/limits_input.hpp"
#include "kinematics/pose_map.hpp"

namespace cuspidal {
namespace {

const plot::Rgb kBox{0.15, 0.15, 0.15}, kShade{0.55, 0.55, 0.55}, kGreyLabel{0.6, 0.6, 0.6};
constexpr double kPi = 3.14159265358979323846;

// The sides of the box in doubles (a picture): lo, hi of leg i; an unbounded side at `open`.
void sides(const JointLimits& l, int i, double open_lo, double open_hi, double* lo, double* hi) {
  *lo = open_lo, *hi = open_hi;
  if (!l.leg[i]) return;
  *lo = l.leg[i]->lo.get_d();
  if (l.leg[i]->hi) *hi = l.leg[i]->hi->get_d();
}

}  // namespace

bool limits_cut_joint_plane(const JointLimits& limits) { return limits.restricts(1) || limits.restricts(2); }

std::vector<std::array<double, 4>> limits_walls(const JointLimits& limits, const JointWindow& W) {
  std::vector<std::array<double, 4>> walls;
  if (!limits_cut_joint_plane(limits)) return walls;
  double a0, a1, b0, b1;
  sides(limits, 1, W.L2_lo, W.L2_hi, &a0, &a1);
  sides(limits, 2, W.L3_lo, W.L3_hi, &b0, &b1);
  // each side of the box, clipped to the window; a side at an unbounded end is no wall
  const double y0 = std::max(b0, W.L3_lo), y1 = std::min(b1, W.L3_hi), x0 = std::max(a0, W.L2_lo),
               x1 = std::min(a1, W.L2_hi);
  if (y0 < y1) {
    for (int i = 0; i < 2; ++i) {
      const bool bounded = limits.leg[1] && (i == 0 ? limits.leg[1]->bounded_below() : bool(limits.leg[1]->hi));
      const double x = i == 0 ? a0 : a1;
      if (bounded && x >= W.L2_lo && x <= W.L2_hi) walls.push_back({x, y0, x, y1});
    }
  }
  if (x0 < x1) {
    for (int i = 0; i < 2; ++i) {
      const bool bounded = limits.leg[2] && (i == 0 ? limits.leg[2]->bounded_below() : bool(limits.leg[2]->hi));
      const double y = i == 0 ? b0 : b1;
      if (bounded && y >= W.L3_lo && y <= W.L3_hi) walls.push_back({x0, y, x1, y});
    }
  }
  return walls;
}

bool region_within_limits(const JointLimits& limits, const RegionLabel& r) {
  if (r.L2_text.empty() || r.L3_text.empty()) return false;
  return limits.contains(1, parse_exact_number(r.L2_text, "L2")) && limits.contains(2, parse_exact_number(r.L3_text, "L3"));
}

LimitsJudgement judge_cusps_within(const Geometry& g, const mpq_class& L1, const std::string& L1_text,
                                   const CuspOptions& options, const JointLimits& limits, CuspReport* cusps) {
  LimitsJudgement j = judge_limits(*cusps, limits);
  if (j.decided() || !cusps->certified || cusps->digits >= kMaxLimitDigits) return j;
  CuspOptions more = options;
  more.digits = std::min(kMaxLimitDigits, 2 * cusps->digits);
  BoundedCuspReport b = compute_cusps_within_limits(g, L1, L1_text, more, limits);
  *cusps = std::move(b.report);
  return b.limits;
}

void draw_joint_limits(plot::Figure& f, const JointLimits& limits) {
  if (!limits_cut_joint_plane(limits)) return;
  const double w = f.view.x1 - f.view.x0, h = f.view.y1 - f.view.y0;
  double a0, a1, b0, b1;
  sides(limits, 1, f.view.x0 - w, f.view.x1 + w, &a0, &a1);
  sides(limits, 2, f.view.y0 - h, f.view.y1 + h, &b0, &b1);
  plot::Series box;
  box.legend = "joint limits: " + limits.describe();
  box.color = kBox;
  box.width = 1.8;
  box.dashed = true;
  box.lines.push_back({{a0, b0}, {a1, b0}, {a1, b1}, {a0, b1}, {a0, b0}});
  f.series.push_back(std::move(box));
  // the labels of the regions outside the box in grey (a label is at its region's sample point)
  for (auto& t : f.labels)
    if (!(t.x >= a0 && t.x <= a1 && t.y >= b0 && t.y <= b1)) t.color = kGreyLabel;
}

void shade_pose_limits(plot::Figure& f, const Geometry& g, const mpq_class& L1, const JointLimits& limits, int n) {
  if (!limits_cut_joint_plane(limits)) return;
  const PoseShape<double> k = guide_shape(g);
  const double l1 = L1.get_d(), cell = 2 * kPi / n;
  double lo[3], hi[3];
  for (int i = 1; i < 3; ++i) sides(limits, i, -1, 1e300, &lo[i], &hi[i]);
  auto outside = [&](int i, int j) {
    const Pose<double> x = pose_at(k, -kPi + (i + 0.5) * cell, -kPi + (j + 0.5) * cell, l1);
    const double L2 = std::hypot(x.l2x, x.l2y), L3 = std::hypot(x.l3x, x.l3y);
    return L2 < lo[1] || L2 > hi[1] || L3 < lo[2] || L3 > hi[2];
  };
  // runs of outside cells along theta1 on each row of alpha; a run repeated on the next rows is
  // one rectangle of rows j0 .. j1 - 1
  struct Rect {
    int i0, i1, j0, j1;
  };
  std::vector<Rect> open, rects;
  for (int j = 0; j <= n; ++j) {
    std::vector<std::pair<int, int>> runs;
    for (int i = 0; j < n && i < n;) {
      if (!outside(i, j)) {
        ++i;
        continue;
      }
      int e = i;
      while (e < n && outside(e, j)) ++e;
      runs.push_back({i, e});
      i = e;
    }
    std::vector<Rect> still;
    for (Rect r : open) {
      const auto same = std::find(runs.begin(), runs.end(), std::make_pair(r.i0, r.i1));
      if (same != runs.end()) {
        still.push_back(r);
        runs.erase(same);
      } else {
        r.j1 = j;
        rects.push_back(r);
      }
    }
    for (const auto& [a, b] : runs) still.push_back({a, b, j, j});
    open = std::move(still);
  }
  for (const Rect& r : rects) {
    const double x0 = -kPi + r.i0 * cell, x1 = -kPi + r.i1 * cell, y0 = -kPi + r.j0 * cell, y1 = -kPi + r.j1 * cell;
    plot::Motion m;  // a still filled polygon (one frame)
    m.color = kShade;
    m.width = 0;
    m.fill = kShade;
    m.fill_opacity = 0.35;
    m.frames.push_back({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}});
    f.motions.push_back(std::move(m));
  }
  plot::Series legend;  // the legend's swatch of the shading
  legend.legend = "legs outside the joint limits (" + limits.describe() + ")";
  legend.color = {0.78, 0.78, 0.78};
  legend.width = 7;
  f.series.push_back(std::move(legend));
}

void write_cusps_limits_json(json::Writer& w, const JointLimits& limits, const LimitsJudgement& judgement,
                             const std::vector<RegionLabel>& regions) {
  w.key("limits");
  write_limits(w, limits);
  w.key("cusps_within_limits").begin_array();
  for (size_t k = 0; k < judgement.cusps.size(); ++k) {
    const CuspWithin& c = judgement.cusps[k];
    w.begin_object();
    w.key("cusp").value(long(k + 1));
    w.key("within").value(c.within == Within::Yes ? "inside" : c.within == Within::No ? "outside" : "undecided");
    if (!c.reason.empty()) w.key("reason").value(c.reason);
    w.end_object();
  }
  w.end_array();
  w.key("cusps_inside_limits").value(judgement.count_within);
  w.key("cusps_within_limits_decided").value(judgement.decided());
  long inside = 0;
  for (const auto& r : regions) inside += region_within_limits(limits, r);
  w.key("regions_inside_limits").value(inside);
}

}  // namespace cuspidal
