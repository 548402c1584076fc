// The map of a family (`cuspidal family --plot`): x = L1 on a plain axis, y = the parameter,
// colour = the certified count. Each row is exact at its own value only: it is drawn as a band
// about that value, every interval of it at least a few pixels wide (a window 1e-8 wide stays
// visible); the strips between the bands are pale, marked as not computed (nothing is claimed
// there).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>

#include "algebra/exact_number.hpp"
#include "apps/analyses/family/family.hpp"
#include "apps/analyses/family/column.hpp"
#include "apps/edges/io/geometry_input.hpp"

namespace cuspidal {
namespace family {

namespace {

const plot::Rgb kBetween{0.93, 0.93, 0.93}, kUncertified{0.55, 0.55, 0.55}, kInvalid{0.95, 0.72, 0.72};

// A sequential scale (viridis' anchors), t in [0, 1]: counts in order, dark to light.
plot::Rgb scale_colour(double t) {
  static const double anchors[][3] = {{0.267, 0.005, 0.329}, {0.283, 0.141, 0.458}, {0.254, 0.265, 0.530},
                                      {0.207, 0.372, 0.553}, {0.164, 0.471, 0.558}, {0.128, 0.567, 0.551},
                                      {0.135, 0.659, 0.518}, {0.267, 0.749, 0.441}, {0.478, 0.821, 0.318},
                                      {0.741, 0.873, 0.150}, {0.993, 0.906, 0.144}};
  constexpr int n = 11;
  t = std::clamp(t, 0.0, 1.0) * (n - 1);
  const int k = std::min(n - 2, int(t));
  const double u = t - k;
  return {anchors[k][0] + u * (anchors[k + 1][0] - anchors[k][0]), anchors[k][1] + u * (anchors[k + 1][1] - anchors[k][1]),
          anchors[k][2] + u * (anchors[k + 1][2] - anchors[k][2])};
}

double as_double(const std::string& text) {
  try {
    return parse_exact_number(text, "L1").get_d();
  } catch (const InputError&) {
    return 0;
  }
}

std::string short_number(double x, int digits) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, x);
  return b;
}

}  // namespace

plot::Figure family_map(const Request& req, const Result& res) {
  const std::string name = parameter_name(req.vary.parameter);
  plot::Figure f;
  const std::string who = preset_json(req.base_spec) ? req.base_spec : "custom geometry " + req.base_spec;
  f.title = "Cusp count over L1 and " + name + ": " + who;
  f.subtitle = "each row exact in L1 at its own value of " + name + " (a band about it); nothing is claimed between rows";
  f.width = 1000;
  f.height = 700;
  f.font = 12;

  // The L1 window: the range asked, or up to past the last finite end of an interval.
  const double x0 = req.classification.from.get_d();
  double last = 0;
  bool unbounded = false;
  for (const Row& r : res.rows)
    for (const auto& iv : r.intervals) {
      last = std::max(last, as_double(iv.L1_low));
      if (iv.L1_high == "inf") unbounded = true;
      else last = std::max(last, as_double(iv.L1_high));
    }
  const double x1 = req.classification.to ? req.classification.to->get_d() : std::max(x0 + 1, x0 + 1.12 * (last - x0));
  const double width = x1 - x0;

  // The members' values and the half-height of each band.
  std::vector<mpq_class> values = req.vary.values();
  std::vector<double> v, half(values.size());
  for (const auto& q : values) v.push_back(q.get_d());
  for (size_t k = 0; k < v.size(); ++k) {
    double gap = std::numeric_limits<double>::infinity();
    if (k > 0) gap = std::min(gap, v[k] - v[k - 1]);
    if (k + 1 < v.size()) gap = std::min(gap, v[k + 1] - v[k]);
    if (!std::isfinite(gap) || gap <= 0) gap = std::max(std::abs(v[k]), 1.0) * 0.5;
    half[k] = 0.3 * gap;
  }
  f.view = {x0, x1, v.front() - 2 * half.front(), v.back() + 2 * half.back()};
  f.x.label = "L1 (plain axis; an interval narrower than 3 pixels is drawn 3 pixels wide)";
  f.y.label = name + " (each row at its value)";
  if (values.size() <= 15)
    for (size_t k = 0; k < values.size(); ++k) {
      const std::string text = exact_decimal_or_fraction(values[k]);
      f.y.fixed_ticks.push_back({v[k], text.size() <= 10 ? text : short_number(v[k], 6)});
    }

  // Colours: the counts present, in order along the scale.
  std::set<int> present;
  for (const Row& r : res.rows)
    for (const auto& iv : r.intervals)
      if (iv.certified) present.insert(iv.count);
  if (res.column)
    for (const auto& iv : res.column->intervals)
      if (iv.certified) present.insert(iv.count);
  std::map<int, size_t> wide_of;
  const size_t n_counts = present.size();
  size_t rank = 0;
  for (int c : present) {
    plot::Boxes wide;
    wide.legend = std::to_string(c) + (c == 1 ? " cusp" : " cusps");
    wide.fill = scale_colour(n_counts > 1 ? double(rank) / double(n_counts - 1) : 0.5);
    wide_of[c] = f.boxes.size();
    f.boxes.push_back(wide);
    ++rank;
  }
  plot::Boxes uncertified, between, invalid;
  uncertified.legend = "not certified (in a row)";
  uncertified.fill = kUncertified;
  between.legend = "between rows: not computed, nothing claimed";
  between.fill = kBetween;
  invalid.legend = "not a design (an invalid member)";
  invalid.fill = kInvalid;
  // The narrow windows of every count, drawn after all the wide ones so that none is hidden.
  std::vector<plot::Boxes> narrow(present.size());
  std::map<int, size_t> narrow_index;
  {
    size_t k = 0;
    for (int c : present) {
      narrow[k].fill = f.boxes[wide_of[c]].fill;
      narrow[k].min_px = 3;
      narrow_index[c] = k++;
    }
  }
  plot::Boxes narrow_uncertified;
  narrow_uncertified.fill = kUncertified;
  narrow_uncertified.min_px = 3;

  std::map<std::string, const Row*> row_of;
  for (const Row& r : res.rows) row_of[r.key()] = &r;
  for (size_t k = 0; k < values.size(); ++k) {
    if (k + 1 < values.size()) between.at.push_back({x0, x1, v[k] + half[k], v[k + 1] - half[k + 1]});
    const double y0 = v[k] - half[k], y1 = v[k] + half[k];
    const auto at = row_of.find(row_key(req.vary.parameter, values[k]));
    if (at == row_of.end()) {  // not computed (a stopped run)
      between.at.push_back({x0, x1, y0, y1});
      continue;
    }
    const Row& r = *at->second;
    if (!r.error.empty() || r.intervals.empty()) {
      (r.error.empty() ? uncertified : invalid).at.push_back({x0, x1, y0, y1});
      continue;
    }
    for (const auto& iv : r.intervals) {
      const double lo = as_double(iv.L1_low);
      const double hi = iv.L1_high == "inf" ? x1 + width : as_double(iv.L1_high);
      const bool thin = (hi - lo) < width / 300;
      const plot::View box{lo, hi, y0, y1};
      if (!iv.certified) (thin ? narrow_uncertified : uncertified).at.push_back(box);
      else if (thin) narrow[narrow_index[iv.count]].at.push_back(box);
      else f.boxes[wide_of[iv.count]].at.push_back(box);
    }
  }
  // Legends only for what is drawn (the uncertified also when only a narrow one is).
  if (uncertified.at.empty() && narrow_uncertified.at.empty()) uncertified.legend.clear();
  if (invalid.at.empty()) invalid.legend.clear();
  if (between.at.empty()) between.legend.clear();
  f.boxes.push_back(std::move(uncertified));
  f.boxes.push_back(std::move(invalid));
  f.boxes.push_back(std::move(between));
  for (auto& b : narrow) f.boxes.push_back(std::move(b));
  f.boxes.push_back(std::move(narrow_uncertified));
  // The exact column (--at-L1): a strip at L1 = X over the whole range of the parameter, every
  // piece in its count's colour, drawn over the rows and the unclaimed area between them.
  if (res.column && !res.column->intervals.empty()) {
    const double X = res.column->L1.get_d(), w = width / 150;
    plot::Boxes strip_uncertified;
    strip_uncertified.fill = kUncertified;
    strip_uncertified.min_px = 3;
    std::map<int, plot::Boxes> strip;
    for (const auto& iv : res.column->intervals) {
      const plot::View box{X - w, X + w, iv.lo.get_d(), iv.hi.get_d()};
      if (!iv.certified) {
        strip_uncertified.at.push_back(box);
        continue;
      }
      plot::Boxes& b = strip[iv.count];
      b.fill = f.boxes[wide_of[iv.count]].fill;
      b.min_px = 3;
      b.at.push_back(box);
    }
    for (auto& [count, b] : strip) f.boxes.push_back(std::move(b));
    f.boxes.push_back(std::move(strip_uncertified));
    // A black frame about the strip, so that it stands out from the rows it crosses.
    plot::Series frame;
    frame.legend = "exact column at L1 = " + exact_decimal_or_fraction(res.column->L1) + " (every value decided)";
    frame.color = {0, 0, 0};
    frame.width = 1.2;
    const double y0 = res.column->from.get_d(), y1 = res.column->to.get_d();
    frame.lines.push_back({{X - w, y0}, {X - w, y1}, {X + w, y1}, {X + w, y0}, {X - w, y0}});
    f.series.push_back(std::move(frame));
    plot::VerticalMarks mark;
    mark.color = {0, 0, 0};
    mark.at.push_back({X, "exact column, L1 = " + exact_decimal_or_fraction(res.column->L1)});
    f.vertical.push_back(std::move(mark));
  }
  if (unbounded && !req.classification.to)
    f.labels.push_back({x0 + 0.86 * width, v.back() + 1.5 * half.back(), "rows continue to L1 = inf", 12, {0, 0, 0}, false, -1});
  return f;
}

bool plot_family(const Request& req, const Result& res, const std::string& path, std::string* why) {
  const std::string format = plot::format_of(path);
  if (format.empty()) {
    *why = "unknown plot format (expected a file name ending in .svg or .png): " + path;
    return false;
  }
  return plot::render(family_map(req, res), path, format, why);
}

}  // namespace family
}  // namespace cuspidal
