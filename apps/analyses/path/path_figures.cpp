#include "apps/analyses/path/path_figures.hpp"

#include <algorithm>
#include <cmath>

#include "apps/analyses/curves/singular_curves.hpp"
#include "apps/analyses/engine/cusp_report.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "apps/edges/io/limits_input.hpp"
#include "apps/edges/plot/plot.hpp"
#include "kinematics/pose_map.hpp"
#include "roots/precision.hpp"

namespace cuspidal {
namespace {

const double kPi = 3.14159265358979323846;

double mid_of(const Arb& x) { return arf_get_d(arb_midref(x.get()), ARF_RND_NEAR); }  // drawing only

// The pose wrapped into (-pi, pi] (a shift by an exact multiple of 2 pi of the enclosure).
Arb wrapped(const Arb& a) {
  const long k = std::lround(std::floor((mid_of(a) + kPi) / (2 * kPi)));
  if (k == 0 && mid_of(a) > -kPi) return a;
  Arb pi, r;
  const slong prec = precision::kIsolationStart;
  arb_const_pi(pi.get(), prec);
  arb_mul_si(pi.get(), pi.get(), 2 * k, prec);
  arb_sub(r.get(), a.get(), pi.get(), prec);
  return r;
}

// Digits a ball guarantees (at most 15), for printing its midpoint.
std::string angle_text(const Arb& a) {
  const Arb w = wrapped(a);
  int digits = int(std::floor(accurate_digits(w)));
  digits = std::clamp(digits, 1, 15);
  return format_value(w, digits);
}

struct Pts {
  double B[3][2];
  double A[3][2];
};

Pts platform(const Geometry& g, double L1, double t1, double al) {
  const PoseShape<double> k = guide_shape(g);
  const Pose<double> x = pose_at(k, t1, al, L1);
  Pts P;
  P.A[0][0] = 0, P.A[0][1] = 0, P.A[1][0] = k.a2, P.A[1][1] = 0;
  P.A[2][0] = k.a3x, P.A[2][1] = k.a3y;
  P.B[0][0] = x.B1x, P.B[0][1] = x.B1y;
  P.B[1][0] = x.B2x, P.B[1][1] = x.B2y;
  P.B[2][0] = x.B3x, P.B[2][1] = x.B3y;
  return P;
}

const plot::Rgb kCurve{0.05, 0.25, 0.6}, kCusp{0.85, 0.1, 0.1}, kStart{0.1, 0.45, 0.85}, kEnd{0.85, 0.2, 0.1},
    kGhost{0.6, 0.6, 0.6};
const plot::Rgb kPathColors[] = {{0.0, 0.55, 0.2}, {0.8, 0.45, 0.0}, {0.55, 0.1, 0.65}, {0.0, 0.55, 0.6}, {0.5, 0.4, 0.1}};

std::string title_line(const Geometry& g, const PathRequest& req) {
  const auto& t = g.input().text;
  return "A2 = (" + t[0] + ", 0), A3 = (" + t[1] + ", " + t[2] + "), d = (" + t[3] + ", " + t[4] + ", " + t[5] +
         "); L = (" + exact_decimal_or_fraction(req.L1) + ", " + exact_decimal_or_fraction(req.L2) + ", " +
         exact_decimal_or_fraction(req.L3) + ")";
}

// The path whose motion is drawn: the one to --to-mode, else the first.
const ModePath* shown_path(const PathResult& r) { return r.paths.empty() ? nullptr : &r.paths.front(); }

// Poses along the path, evenly spaced in the tracker's samples, with the exact ends.
std::vector<std::array<double, 5>> frames(const PathRequest& req, const ModePath& p, int n) {
  std::vector<std::array<double, 5>> f;
  const auto& v0 = p.vertices.front();
  const auto& v1 = p.vertices.back();
  f.push_back({v0.L1.get_d(), v0.L2.get_d(), v0.L3.get_d(), mid_of(v0.theta1), mid_of(v0.alpha)});
  const size_t m = p.samples.size();
  for (int i = 1; i < n - 1 && m > 0; ++i) f.push_back(p.samples[std::min(m - 1, size_t(double(i) / (n - 1) * m))]);
  f.push_back({v1.L1.get_d(), v1.L2.get_d(), v1.L3.get_d(), mid_of(v1.theta1), mid_of(v1.alpha)});
  (void)req;
  return f;
}

plot::Figure joint_panel(const Geometry& g, const PathRequest& req, const PathResult& r) {
  plot::Figure f;
  f.width = 760, f.height = 760;
  f.title = "Non-singular loops in the joint space (L\u2082, L\u2083), L\u2081 = " + req.L1_text;
  f.subtitle = title_line(g, req);
  f.x = {"L\u2082", false};
  f.y = {"L\u2083", false};
  f.equal_aspect = true;
  double x0 = req.L2.get_d(), x1 = x0, y0 = req.L3.get_d(), y1 = y0;
  for (const auto& p : r.paths) {
    for (const auto& v : p.vertices) {
      x0 = std::min(x0, v.L2.get_d()), x1 = std::max(x1, v.L2.get_d());
      y0 = std::min(y0, v.L3.get_d()), y1 = std::max(y1, v.L3.get_d());
    }
    for (const auto& c : p.cusps_encircled)
      x0 = std::min(x0, c.L2), x1 = std::max(x1, c.L2), y0 = std::min(y0, c.L3), y1 = std::max(y1, c.L3);
  }
  // With limits, a finite bound near the paths is brought into the view, so that the box's side
  // the paths run along is seen (a bound far away stays out: the paths would shrink to a dot).
  const double near = 2 * std::max({x1 - x0, y1 - y0, 1.0});
  for (int i = 1; i <= 2; ++i) {
    if (!req.limits.restricts(i)) continue;
    const LegRange& lr = *req.limits.leg[size_t(i)];
    double& lo = i == 1 ? x0 : y0;
    double& hi = i == 1 ? x1 : y1;
    for (double b : {lr.lo.get_d(), lr.hi ? lr.hi->get_d() : -1.0})
      if (b > 0 && b >= lo - near && b <= hi + near) lo = std::min(lo, b), hi = std::max(hi, b);
  }
  const double span = std::max({x1 - x0, y1 - y0, 1.0});
  const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1), h = 0.5 * span * 1.3;
  f.view = {cx - h, cx + h, cy - h, cy + h};
  try {
    CurveOptions opt;
    opt.windows.push_back({f.view.x0, f.view.x1, f.view.y0, f.view.y1});
    const SingularCurves c = trace_singular_curves(g, req.L1, opt);
    plot::Series s;
    s.legend = "singular curves";
    s.color = kCurve;
    for (const auto& chain : curve_chains(c)) {
      plot::Polyline line;
      for (const auto* v : chain) line.push_back({v->L2, v->L3});
      if (line.size() > 1) s.lines.push_back(std::move(line));
    }
    f.series.push_back(std::move(s));
  } catch (const Stopped&) {
    throw;  // asked to stop (algebra/stop.hpp): not a curve that cannot be traced
  } catch (const std::exception&) {
    // a slice whose curve cannot be traced: the figure shows the paths alone
  }
  if (req.limits.restricts(1) || req.limits.restricts(2)) {
    // the joint limits' box in (L2, L3) (an unbounded side drawn past the frame)
    const double far = 10 * (f.view.x1 - f.view.x0);
    auto side = [&](int i, bool upper, double open) {
      if (!req.limits.leg[i]) return upper ? open + far : -far;
      const LegRange& lr = *req.limits.leg[i];
      return upper ? (lr.hi ? lr.hi->get_d() : open + far) : lr.lo.get_d();
    };
    const double a0 = side(1, false, 0), a1 = side(1, true, f.view.x1), b0 = side(2, false, 0),
                 b1 = side(2, true, f.view.y1);
    plot::Series box;
    box.legend = "joint limits: " + req.limits.describe();
    box.color = {0.2, 0.2, 0.2};
    box.width = 1.6;
    box.dashed = true;
    box.lines.push_back({{a0, b0}, {a1, b0}, {a1, b1}, {a0, b1}, {a0, b0}});
    f.series.push_back(std::move(box));
  }
  int k = 0;
  for (const auto& p : r.paths) {
    plot::Series s;
    s.legend = "mode " + std::to_string(req.from_mode) + " \u2192 " + std::to_string(p.to_mode) + " (certified)";
    s.color = kPathColors[k++ % 5];
    s.width = 2;
    plot::Polyline line;
    for (const auto& v : p.vertices) line.push_back({v.L2.get_d(), v.L3.get_d()});
    s.lines.push_back(std::move(line));
    f.series.push_back(std::move(s));
  }
  plot::Markers m;
  m.legend = std::to_string(r.cusps.count()) + " cusps" + (r.cusps.certified ? " (certified)" : " (uncertified)");
  m.color = kCusp;
  for (const auto& c : r.cusps.cusps) m.points.push_back({mid_of(c.L2), mid_of(c.L3)});
  f.markers.push_back(std::move(m));
  plot::Markers e;
  e.legend = "encircled cusp";
  e.color = kCusp;
  e.fill = kCusp;
  e.radius = 4;
  for (const auto& p : r.paths)
    for (const auto& c : p.cusps_encircled) e.points.push_back({c.L2, c.L3});
  if (!e.points.empty()) f.markers.push_back(std::move(e));
  plot::Markers j;
  j.legend = "joint point";
  j.color = {0, 0, 0};
  j.fill = plot::Rgb{0, 0, 0};
  j.radius = 4;
  j.points.push_back({req.L2.get_d(), req.L3.get_d()});
  f.markers.push_back(std::move(j));
  return f;
}

// With limits: the three legs along the path shown (the first), against the distance travelled in
// the joint space, with their bounds. Along a segment every leg is the affine interpolation of its
// ends (docs/limits.md), so the polyline through the vertices is the legs' exact profile.
plot::Figure legs_panel(const PathRequest& req, const PathResult& r) {
  plot::Figure f;
  f.width = 760, f.height = 760;
  f.x = {"distance travelled in the joint space (L\u2081, L\u2082, L\u2083)", false};
  f.y = {"leg length", false};
  f.grid = true;
  const ModePath* p = shown_path(r);
  f.title = p ? "Legs along the path, mode " + std::to_string(req.from_mode) + " \u2192 " + std::to_string(p->to_mode)
              : "Legs at the joint point (no path)";
  f.subtitle = "dashed: the joint limits " + req.limits.describe() +
               (p ? std::string(p->within_limits ? "; every leg within them" : "; a leg leaves them") : std::string());
  const plot::Rgb colors[3] = {{0.45, 0.45, 0.45}, {0.1, 0.45, 0.85}, {0.85, 0.35, 0.05}};
  const char* names[3] = {"L\u2081", "L\u2082", "L\u2083"};
  std::vector<double> s_at{0};
  if (p)
    for (size_t k = 1; k < p->vertices.size(); ++k) {
      const auto& a = p->vertices[k - 1];
      const auto& b = p->vertices[k];
      const double d1 = mpq_class(b.L1 - a.L1).get_d(), d2 = mpq_class(b.L2 - a.L2).get_d(),
                   d3 = mpq_class(b.L3 - a.L3).get_d();
      s_at.push_back(s_at.back() + std::sqrt(d1 * d1 + d2 * d2 + d3 * d3));
    }
  const double s_end = std::max(s_at.back(), 1.0);
  double y0 = 1e300, y1 = -1e300;
  for (int i = 0; i < 3; ++i) {
    plot::Series leg;
    leg.color = colors[i];
    leg.width = 2;
    plot::Polyline line;
    const mpq_class& at_point = i == 0 ? req.L1 : i == 1 ? req.L2 : req.L3;
    if (p) {
      for (size_t k = 0; k < p->vertices.size(); ++k) {
        const auto& v = p->vertices[k];
        line.push_back({s_at[k], (i == 0 ? v.L1 : i == 1 ? v.L2 : v.L3).get_d()});
      }
      leg.legend = std::string(names[i]) + " in [" + exact_decimal_or_fraction(p->leg_min[size_t(i)]) + ", " +
                   exact_decimal_or_fraction(p->leg_max[size_t(i)]) + "]";
    } else {
      line = {{0, at_point.get_d()}, {s_end, at_point.get_d()}};
      leg.legend = std::string(names[i]) + " = " + exact_decimal_or_fraction(at_point);
    }
    for (const auto& [x, y] : line) y0 = std::min(y0, y), y1 = std::max(y1, y);
    leg.lines.push_back(std::move(line));
    f.series.push_back(std::move(leg));
  }
  // The bounds, one dashed series per distinct range (legs with the same stroke share it, grey).
  std::vector<bool> drawn(3, false);
  for (int i = 0; i < 3; ++i) {
    if (!req.limits.restricts(i) || drawn[size_t(i)]) continue;
    const LegRange& lr = *req.limits.leg[size_t(i)];
    std::string legs = names[i];
    int sharing = 1;
    for (int j = i + 1; j < 3; ++j)
      if (req.limits.restricts(j) && req.limits.leg[size_t(j)]->describe() == lr.describe() &&
          req.limits.leg[size_t(j)]->lo == lr.lo && req.limits.leg[size_t(j)]->hi == lr.hi) {
        drawn[size_t(j)] = true;
        legs += std::string(", ") + names[j];
        ++sharing;
      }
    plot::Series bound;
    bound.legend = legs + " limits " + lr.describe();
    bound.color = sharing > 1 ? plot::Rgb{0.3, 0.3, 0.3} : colors[i];
    bound.width = 1.3;
    bound.dashed = true;
    for (double b : {lr.lo.get_d(), lr.hi ? lr.hi->get_d() : -1.0}) {
      if (b <= 0) continue;  // a lower bound 0 restricts nothing
      bound.lines.push_back({{0, b}, {s_end, b}});
      y0 = std::min(y0, b), y1 = std::max(y1, b);
    }
    if (!bound.lines.empty()) f.series.push_back(std::move(bound));
  }
  const double pad = 0.08 * std::max(y1 - y0, 1.0);
  f.view = {0, s_end, std::max(0.0, y0 - pad), y1 + pad};
  return f;
}

plot::Figure motion_panel(const Geometry& g, const PathRequest& req, const PathResult& r) {
  plot::Figure f;
  f.width = 760, f.height = 760;
  f.x = {"x", false};
  f.y = {"y", false};
  f.equal_aspect = true;
  const ModePath* p = shown_path(r);
  f.title = p ? "Platform motion, mode " + std::to_string(req.from_mode) + " \u2192 " + std::to_string(p->to_mode)
              : "Platform at the joint point (no path)";
  f.subtitle = "snapshots along the certified path; start blue, end red";
  std::vector<std::array<double, 5>> fr;
  if (p) fr = frames(req, *p, 12);
  else
    for (const auto& q : r.dk.poses)
      fr.push_back({req.L1.get_d(), req.L2.get_d(), req.L3.get_d(), mid_of(q.theta1), mid_of(q.alpha)});
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  auto grow = [&](double x, double y) { x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y); };
  plot::Series ghost, legs, start, end, base;
  ghost.color = kGhost, ghost.width = 1, ghost.legend = "platform along the path";
  legs.color = {0.75, 0.75, 0.75}, legs.width = 0.8, legs.dashed = true;
  start.color = kStart, start.width = 2.2, start.legend = "mode " + std::to_string(req.from_mode);
  end.color = kEnd, end.width = 2.2, end.legend = p ? "mode " + std::to_string(p->to_mode) : "";
  base.color = {0, 0, 0}, base.width = 1.5, base.legend = "base A1 A2 A3";
  for (size_t i = 0; i < fr.size(); ++i) {
    const Pts P = platform(g, fr[i][0], fr[i][3], fr[i][4]);
    plot::Polyline tri;
    for (int c = 0; c <= 3; ++c) tri.push_back({P.B[c % 3][0], P.B[c % 3][1]});
    for (int c = 0; c < 3; ++c) {
      grow(P.B[c][0], P.B[c][1]);
      grow(P.A[c][0], P.A[c][1]);
    }
    plot::Series* s = !p ? &ghost : i == 0 ? &start : i + 1 == fr.size() ? &end : &ghost;
    s->lines.push_back(tri);
    if (!p || i == 0 || i + 1 == fr.size())
      for (int c = 0; c < 3; ++c) s->lines.push_back({{P.A[c][0], P.A[c][1]}, {P.B[c][0], P.B[c][1]}});
  }
  const Pts P0 = platform(g, 1, 0, 0);
  base.lines.push_back({{P0.A[0][0], P0.A[0][1]}, {P0.A[1][0], P0.A[1][1]}, {P0.A[2][0], P0.A[2][1]}, {P0.A[0][0], P0.A[0][1]}});
  f.series = {base, ghost, start};
  if (p) f.series.push_back(end);
  const double span = std::max(x1 - x0, y1 - y0), cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1), h = 0.55 * span;
  f.view = {cx - h, cx + h, cy - h, cy + h};
  return f;
}

// An exact decimal of `sig` significant digits at or beyond v: at or below it (up = false) or at
// or above it (up = true).
std::string decimal_outward(const mpq_class& v, int sig, bool up) {
  if (v == 0) return "0";
  if (v < 0) {
    const std::string t = decimal_outward(-v, sig, !up);
    return "-" + t;
  }
  auto pow10 = [](long k) {
    mpz_class t;
    mpz_ui_pow_ui(t.get_mpz_t(), 10, (unsigned long)std::labs(k));
    return k >= 0 ? mpq_class(t) : mpq_class(mpz_class(1), t);
  };
  long e = long(std::floor(std::log10(v.get_d())));
  while (v < pow10(e)) --e;
  while (v >= pow10(e + 1)) ++e;
  const mpq_class unit = pow10(e - sig + 1), scaled = v / unit;
  mpz_class m;
  if (up) mpz_cdiv_q(m.get_mpz_t(), scaled.get_num_mpz_t(), scaled.get_den_mpz_t());
  else mpz_fdiv_q(m.get_mpz_t(), scaled.get_num_mpz_t(), scaled.get_den_mpz_t());
  return exact_decimal_or_fraction(mpq_class(m) * unit);
}

// The endpoints of a ball, rounded outward to 10 significant digits.
std::pair<std::string, std::string> ball_bounds(const Arb& x) {
  Arf lo, hi;
  arb_get_lbound_arf(lo.get(), x.get(), 128);
  arb_get_ubound_arf(hi.get(), x.get(), 128);
  auto exact = [](const Arf& a) {
    fmpz_t m, e;
    fmpz_init(m), fmpz_init(e);
    arf_get_fmpz_2exp(m, e, a.get());
    mpz_class mm, ee;
    fmpz_get_mpz(mm.get_mpz_t(), m);
    fmpz_get_mpz(ee.get_mpz_t(), e);
    fmpz_clear(m), fmpz_clear(e);
    mpq_class q(mm);
    const long k = ee.get_si();
    mpz_class p2;
    mpz_ui_pow_ui(p2.get_mpz_t(), 2, (unsigned long)std::labs(k));
    if (k >= 0) q *= p2;
    else q /= p2;
    return q;
  };
  return {decimal_outward(exact(lo), 10, false), decimal_outward(exact(hi), 10, true)};
}

// A bounded robot's path: its legs' exact ranges and the tracker's enclosures of them.
void write_leg_ranges(json::Writer& w, const ModePath& p) {
  w.key("within_limits").value(p.within_limits);
  w.key("leg_ranges").begin_object();
  for (int i = 0; i < 3; ++i)
    w.key(JointLimits::kLegs[i])
        .begin_array()
        .value(exact_decimal_or_fraction(p.leg_min[i]))
        .value(exact_decimal_or_fraction(p.leg_max[i]))
        .end_array();
  w.end_object();
  w.key("leg_enclosures").begin_object();
  if (p.has_leg_enclosures)
    for (int i = 0; i < 3; ++i) {
      const auto [lo, hi] = ball_bounds(p.leg_enclosures[i]);
      w.key(JointLimits::kLegs[i]).begin_array().value(lo).value(hi).end_array();
    }
  w.end_object();
}

}  // namespace

std::string format_lower_bound(double x) {
  if (!(x > 0) || !std::isfinite(x)) return "0";
  // Exactly: the double is a dyadic rational, 10^e <= x < 10^(e+1) and m = floor(x 10^(3-e)),
  // so that m 10^(e-3) <= x with 1000 <= m <= 9999.
  const mpq_class v(x);
  auto pow10 = [](int k) {
    mpz_class t;
    mpz_ui_pow_ui(t.get_mpz_t(), 10, (unsigned long)std::abs(k));
    return k >= 0 ? mpq_class(t) : mpq_class(mpz_class(1), t);
  };
  int e = int(std::floor(std::log10(x)));
  while (v < pow10(e)) --e;
  while (v >= pow10(e + 1)) ++e;
  const mpq_class scaled = v / pow10(e - 3);
  mpz_class m;
  mpz_fdiv_q(m.get_mpz_t(), scaled.get_num_mpz_t(), scaled.get_den_mpz_t());
  std::string digits = m.get_str();  // 4 digits
  if (e < -4) {
    // scientific below 1e-4: d.ddd e-k
    std::string r = digits.substr(0, 1) + "." + digits.substr(1);
    while (r.back() == '0') r.pop_back();
    if (r.back() == '.') r.pop_back();
    return r + "e" + std::to_string(e);
  }
  const int point = e - 3;  // the exponent of the last digit
  if (point >= 0) return digits + std::string(point, '0');
  const int frac = -point;
  if (int(digits.size()) <= frac) digits = std::string(frac - digits.size() + 1, '0') + digits;
  std::string r = digits.substr(0, digits.size() - frac) + "." + digits.substr(digits.size() - frac);
  while (r.back() == '0') r.pop_back();
  if (r.back() == '.') r.pop_back();
  return r;
}

void write_path_json(json::Writer& w, const Geometry& g, const PathRequest& req, const PathResult& r) {
  w.begin_object();
  w.key("geometry");
  write_geometry(w, g);
  w.key("L").begin_array();
  w.value(exact_decimal_or_fraction(req.L1)).value(exact_decimal_or_fraction(req.L2)).value(exact_decimal_or_fraction(req.L3));
  w.end_array();
  w.key("from_mode").value(req.from_mode);
  if (req.to_mode) w.key("to_mode").value(*req.to_mode);
  w.key("free_L1").value(req.free_L1);
  if (req.limits.any()) {
    w.key("limits");
    write_limits(w, req.limits);
  }
  w.key("modes").value(int(r.dk.poses.size()));
  w.key("det_signs").begin_array();
  for (int s : r.det_sign) w.value(s);
  w.end_array();
  w.key("cusps");
  write_cusp_points_json(w, r.cusps);
  w.key("cusps_certified").value(r.cusps.certified);
  w.key("paths").begin_array();
  for (const auto& p : r.paths) {
    w.begin_object();
    w.key("to_mode").value(p.to_mode);
    w.key("certified").value(p.certified);
    w.key("cusps_encircled").begin_array();
    for (const auto& c : p.cusps_encircled) {
      w.begin_object();
      w.key("cusp").value(c.cusp);
      w.key("winding").value(c.winding);
      w.key("L2").number(c.L2, 6);
      w.key("L3").number(c.L3, 6);
      w.end_object();
    }
    w.end_array();
    w.key("winding_certified").value(p.winding_certified);
    w.key("min_abs_det_normalized").raw(format_lower_bound(p.min_abs_det_normalized));
    w.key("steps").value(p.steps);
    w.key("changes_L1").value(p.changes_L1);
    if (!p.via_L1.empty()) {
      // --free-L1: the slice where the modes are joined; cusps_encircled refer to its cusps
      w.key("via_L1").value(p.via_L1);
      w.key("via_modes").begin_array();
      w.value(p.via_from_mode);
      w.value(p.via_to_mode);
      w.end_array();
    }
    if (req.limits.any()) write_leg_ranges(w, p);
    w.key("vertices").begin_array();
    for (const auto& v : p.vertices) {
      w.begin_object();
      w.key("L1").value(exact_decimal_or_fraction(v.L1));
      w.key("L2").value(exact_decimal_or_fraction(v.L2));
      w.key("L3").value(exact_decimal_or_fraction(v.L3));
      w.key("theta1").value(angle_text(v.theta1));
      w.key("alpha").value(angle_text(v.alpha));
      w.end_object();
    }
    w.end_array();
    w.end_object();
  }
  w.end_array();
  w.key("unreachable").begin_array();
  for (const auto& u : r.unreachable) {
    w.begin_object();
    w.key("mode").value(u.mode);
    w.key("certified").value(u.certified);
    w.key("reason").value(u.reason);
    if (req.limits.any()) w.key("joined_without_limits").value(u.joined_without_limits);
    w.end_object();
  }
  w.end_array();
  // What a stop request (a signal, --timeout) left undecided; certified: every mode decided.
  w.key("undecided").begin_array();
  for (const auto& u : r.undecided) {
    w.begin_object();
    w.key("mode").value(u.mode);
    w.key("reason").value(u.reason);
    w.end_object();
  }
  w.end_array();
  w.key("certified").value(r.certified());
  w.key("interrupted").value(r.stopped == StopToken::Why::Signal);
  w.key("stopped_by_time").value(r.stopped == StopToken::Why::Time);
  if (r.stopped != StopToken::Why::None) w.key("stopped_while").value(r.stopped_while);
  if (r.stopped != StopToken::Why::None && !r.certified()) {
    w.key("uncertified_reason").value(stop_reason(r.stopped) + " while " + r.stopped_while + ": " +
                                      (r.det_sign.empty() ? std::string("no mode decided")
                                                          : std::to_string(r.undecided.size()) + " mode(s) undecided"));
  } else if (!r.certified()) {
    std::string modes;
    for (const auto& u : r.unreachable)
      if (!u.certified) modes += (modes.empty() ? "" : ", ") + std::to_string(u.mode);
    w.key("uncertified_reason").value("neither joined nor proved unreachable: mode(s) " + modes);
  }
  w.key("aspects_on_planning_grid").value(r.aspects_on_grid);
  w.key("timings_ms").begin_object().key("total").number(r.elapsed_ms).end_object();
  w.end_object();
}

bool write_path_figure(const Geometry& g, const PathRequest& req, const PathResult& r, const std::string& path,
                       std::string* error) {
  std::vector<plot::Figure> panels = {joint_panel(g, req, r), motion_panel(g, req, r)};
  // With limits a third panel: the legs along the path with their bounds (L1's too, which the
  // joint panel of one slice cannot show).
  if (req.limits.any()) panels.insert(panels.begin() + 1, legs_panel(req, r));
  return plot::render_grid(panels, int(panels.size()), "cuspidal path: non-singular assembly-mode changing motion",
                           path, plot::format_of(path), error);
}

// The motion of the first path as an animated figure of the plot back end (apps/edges/plot: SVG with
// SMIL <animate>): the base, the start and end poses, and the legs and the platform moving through
// 120 poses along the certified path.
bool write_path_animation(const Geometry& g, const PathRequest& req, const PathResult& r, const std::string& path,
                          std::string* error) {
  const ModePath* p = shown_path(r);
  std::vector<std::array<double, 5>> fr;
  if (p) fr = frames(req, *p, 120);
  else fr.push_back({req.L1.get_d(), req.L2.get_d(), req.L3.get_d(), mid_of(r.dk.poses.at(req.from_mode - 1).theta1),
                     mid_of(r.dk.poses.at(req.from_mode - 1).alpha)});
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  std::vector<Pts> P;
  for (const auto& f : fr) {
    P.push_back(platform(g, f[0], f[3], f[4]));
    for (int c = 0; c < 3; ++c) {
      x0 = std::min({x0, P.back().B[c][0], P.back().A[c][0]}), x1 = std::max({x1, P.back().B[c][0], P.back().A[c][0]});
      y0 = std::min({y0, P.back().B[c][1], P.back().A[c][1]}), y1 = std::max({y1, P.back().B[c][1], P.back().A[c][1]});
    }
  }
  auto triangle = [](const Pts& q) {
    return plot::Polyline{{q.B[0][0], q.B[0][1]}, {q.B[1][0], q.B[1][1]}, {q.B[2][0], q.B[2][1]}};
  };
  plot::Figure f;
  f.width = 760, f.height = 760;
  f.title = p ? "Platform motion, mode " + std::to_string(req.from_mode) + " \u2192 " + std::to_string(p->to_mode) +
                    " without a singularity (certified)"
              : "Platform at mode " + std::to_string(req.from_mode) + " (no path)";
  f.subtitle = title_line(g, req);
  f.x = {"x", false};
  f.y = {"y", false};
  f.equal_aspect = true;
  const double span = std::max(x1 - x0, y1 - y0), cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1), h = 0.58 * span;
  f.view = {cx - h, cx + h, cy - h, cy + h};
  plot::Series base, start, end;
  base.color = {0, 0, 0}, base.width = 1.5, base.legend = "base A1 A2 A3";
  base.lines.push_back({{P[0].A[0][0], P[0].A[0][1]}, {P[0].A[1][0], P[0].A[1][1]}, {P[0].A[2][0], P[0].A[2][1]},
                        {P[0].A[0][0], P[0].A[0][1]}});
  start.color = kStart, start.width = 1.2, start.dashed = true, start.legend = "mode " + std::to_string(req.from_mode);
  end.color = kEnd, end.width = 1.2, end.dashed = true, end.legend = p ? "mode " + std::to_string(p->to_mode) : "";
  for (plot::Series* s : {&start, &end}) {
    plot::Polyline t = triangle(s == &start ? P.front() : P.back());
    t.push_back(t.front());
    s->lines.push_back(std::move(t));
  }
  f.series = {base, start};
  if (p) f.series.push_back(end);
  f.motion_seconds = std::max(4.0, fr.size() / 15.0);
  for (int c = 0; c < 3; ++c) {
    plot::Motion leg;
    leg.color = {0.6, 0.6, 0.6}, leg.width = 1.2, leg.legend = c == 0 ? "legs" : "";
    for (const Pts& q : P) leg.frames.push_back({{q.A[c][0], q.A[c][1]}, {q.B[c][0], q.B[c][1]}});
    f.motions.push_back(std::move(leg));
  }
  plot::Motion platform_motion;
  platform_motion.legend = "platform B1 B2 B3";
  platform_motion.color = {0.106, 0.431, 0.2}, platform_motion.width = 2;
  platform_motion.fill = plot::Rgb{0.165, 0.616, 0.29}, platform_motion.fill_opacity = 0.35;
  for (const Pts& q : P) platform_motion.frames.push_back(triangle(q));
  f.motions.push_back(std::move(platform_motion));
  return plot::render(f, path, plot::format_of(path), error);  // a PNG: the first frame
}

}  // namespace cuspidal
