// `cuspidal curves`: the traced singular curves against the exact curve (every vertex is a
// certified root: a sign change of G across a tiny alpha interval on its scan line), the branch
// structure against the critical points, the regions' assembly-mode labels and the cusps of the
// paper's Fig. 2/3 slice, the flat platform of Fig. 5, the images, and the bad-input contract.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <unistd.h>

#include "apps/frontends/cli/commands.hpp"
#include "apps/analyses/curves/singular_curves.hpp"
#include "apps/analyses/curves/curves_product.hpp"
#include "apps/edges/plot/plot.hpp"

#include "roots/univariate_kernel.hpp"
#include "test_geometries.hpp"

using namespace cuspidal;

namespace {

constexpr double kPi = 3.14159265358979323846;

using cuspidal_test::geometry;
using cuspidal_test::kZein2006;
using cuspidal_test::kZein2006b;

const SingularCurves& zein_curves() {
  static const SingularCurves c = trace_singular_curves(geometry(kZein2006), mpq_class(1498, 100));
  return c;
}

Arb point(double v) {
  Arb r;
  arb_set_d(r.get(), v);
  return r;
}

// The vertex is a root of G(theta1, .): G changes sign across [alpha - eps, alpha + eps] (one
// chart for both ends), or - when two roots are closer than that (next to a fold) - the
// ball G(theta1 ball, alpha ball) contains 0.
enum class Check { kSignChange, kContainsZero, kFailed };

Check check_vertex(const SingularCurves& c, const CurveVertex& v) {
  const slong prec = 256;
  Arb lo, hi;
  arb_set(lo.get(), v.alpha_ball.get());
  arb_get_lbound_arf(arb_midref(lo.get()), v.alpha_ball.get(), prec);
  mag_zero(arb_radref(lo.get()));
  arb_get_ubound_arf(arb_midref(hi.get()), v.alpha_ball.get(), prec);
  mag_zero(arb_radref(hi.get()));
  const double eps = 1e-11;
  Arb e = point(eps);
  arb_sub(lo.get(), lo.get(), e.get(), prec);
  arb_add(hi.get(), hi.get(), e.get(), prec);
  const int chart = std::fabs(v.alpha) <= kPi / 2 ? 0 : 1;
  const Arb a = curve_value(c, v.theta1_ball, lo, prec, false, chart);
  const Arb b = curve_value(c, v.theta1_ball, hi, prec, false, chart);
  if (opposite_signs(sign_of(a), sign_of(b))) return Check::kSignChange;
  const Arb z = curve_value(c, v.theta1_ball, v.alpha_ball, prec, false, chart);
  return arb_contains_zero(z.get()) ? Check::kContainsZero : Check::kFailed;
}

double circle_gap(double a, double b) {
  double d = std::fabs(std::fmod(a - b, 2 * kPi));
  return std::min(d, 2 * kPi - d);
}

// Sign changes of G(theta1, .) on a fine alpha grid: a count independent of the root finder.
int sign_changes(const SingularCurves& c, double theta1, int n) {
  int changes = 0, prev = 0, first = 0;
  for (int i = 0; i <= n; ++i) {
    const double alpha = -kPi + (2 * kPi) * (i + 0.5) / (n + 1);
    // One chart for the whole circle: t' = -cot(alpha/2) has its pole at alpha = 0, t at pi;
    // use t on (-pi, pi), where the sign of G is continuous.
    const Sign sg = sign_of(curve_value(c, point(theta1), point(alpha), 128, false, 0));
    if (sg != Sign::Negative && sg != Sign::Positive) continue;
    const int s = sg == Sign::Positive ? 1 : -1;
    if (prev != 0 && s != prev) ++changes;
    if (first == 0) first = s;
    prev = s;
  }
  return changes;
}

// Tag balance of an XML document (enough to say the SVG parses as XML).
bool xml_well_formed(const std::string& s, std::string* root) {
  std::vector<std::string> stack;
  size_t i = 0;
  bool saw_root = false;
  while ((i = s.find('<', i)) != std::string::npos) {
    if (s.compare(i, 4, "<!--") == 0) { i = s.find("-->", i); if (i == std::string::npos) return false; i += 3; continue; }
    if (s.compare(i, 2, "<?") == 0 || s.compare(i, 2, "<!") == 0) { i = s.find('>', i); if (i == std::string::npos) return false; ++i; continue; }
    const size_t j = s.find('>', i);
    if (j == std::string::npos) return false;
    std::string tag = s.substr(i + 1, j - i - 1);
    i = j + 1;
    if (tag.empty()) return false;
    if (tag[0] == '/') {
      const std::string name = tag.substr(1, tag.find_first_of(" \t\n") - 1);
      if (stack.empty() || stack.back() != name) return false;
      stack.pop_back();
      continue;
    }
    const bool self = tag.back() == '/';
    const std::string name = tag.substr(0, tag.find_first_of(" \t\n/"));
    if (!saw_root) { *root = tag; saw_root = true; }
    if (!self) stack.push_back(name);
  }
  return saw_root && stack.empty();
}

unsigned be32(const unsigned char* p) { return (unsigned(p[0]) << 24) | (unsigned(p[1]) << 16) | (unsigned(p[2]) << 8) | p[3]; }

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("curves: every vertex of the zein2006 slice L1 = 14.98 is a certified root of Eq. 6", "[curves]") {
  const SingularCurves& c = zein_curves();
  REQUIRE(c.equation == "eq6");
  REQUIRE(c.certified);
  REQUIRE(c.vertex_count() > 1000);
  size_t sign = 0, zero = 0, failed = 0;
  for (const auto& arc : c.arcs)
    for (size_t i = 0; i < arc.vertices.size(); ++i) {
      const auto& v = arc.vertices[i];
      const bool joint = i == 0 || i + 1 == arc.vertices.size();
      if (!joint) REQUIRE(arb_is_exact(v.theta1_ball.get()));  // an exact scan line
      switch (check_vertex(c, v)) {
        case Check::kSignChange: ++sign; break;
        case Check::kContainsZero: ++zero; break;
        case Check::kFailed:
          ++failed;
          INFO("arc " << arc.id << " vertex " << i << " theta1 " << v.theta1 << " alpha " << v.alpha);
          CHECK(false);
          break;
      }
      // The ball is tight: the doubles written out are the certified values.
      CHECK(mag_cmp_2exp_si(arb_radref(v.alpha_ball.get()), -40) < 0);
    }
  INFO("sign changes " << sign << ", balls containing 0 " << zero);
  CHECK(failed == 0);
  // Only vertices next to a fold (two roots within 2e-11) or at a double root are not sign changes.
  CHECK(zero <= 2 * c.joints.size() + 8);
}

TEST_CASE("curves: the branches and their end points match the critical points", "[curves]") {
  const SingularCurves& c = zein_curves();
  // Critical values: the real roots of Res_t(G, dG/dt) (three here) and the seam theta1 = pi.
  REQUIRE(c.events.size() == 4);
  CHECK(c.events.back().seam);
  int folds = 0, nodes = 0;
  for (const auto& j : c.joints) {
    folds += j.kind == "fold";
    nodes += j.kind == "node";
    CHECK(j.kind != "inconsistent");
    if (j.multiplicity == 1) {
      CHECK(j.left == 1);
      CHECK(j.right == 1);
    }
    // Over a double root: G = dG/dt = 0 (a vertical tangent of the curve in (theta1, alpha)).
    const Arb g = curve_value(c, j.point.theta1_ball, j.point.alpha_ball, 256);
    CHECK(arb_contains_zero(g.get()));
    if (j.multiplicity == 2) {
      const int chart = std::fabs(j.point.alpha) <= kPi / 2 ? 0 : 1;
      const Arb d = curve_value(c, j.point.theta1_ball, j.point.alpha_ball, 256, true, chart);
      CHECK(arb_contains_zero(d.get()));
      // ... and a certified nonzero dG/dt on the scan lines next to it.
    }
  }
  CHECK(folds == 2);
  CHECK(nodes == 0);
  // Branch counts: constant per interval, equal to an independent sign-change count, and
  // changing by 2 across each fold.
  for (const auto& I : c.intervals) {
    const double mid = 0.5 * (I.theta_lo + I.theta_hi);
    INFO("interval (" << I.theta_lo << ", " << I.theta_hi << ")");
    CHECK(sign_changes(c, mid, 4000) == I.branches);
  }
  for (size_t k = 0; k < c.intervals.size(); ++k) {
    const auto& next = c.intervals[(k + 1) % c.intervals.size()];
    int folds_here = 0;
    for (const auto& j : c.joints) folds_here += j.kind == "fold" && j.event == c.intervals[k].end_event;
    CHECK(std::abs(next.branches - c.intervals[k].branches) == 2 * folds_here);
  }
  // Every arc runs from a joint of its start event to one of its end event; its end vertices are
  // those joints; theta1 increases along it; each joint receives exactly its arcs.
  std::vector<int> left(c.joints.size(), 0), right(c.joints.size(), 0);
  for (const auto& arc : c.arcs) {
    REQUIRE(arc.start_joint >= 0);
    REQUIRE(arc.end_joint >= 0);
    const auto& I = c.intervals[arc.interval];
    CHECK(c.joints[arc.start_joint].event == I.start_event);
    CHECK(c.joints[arc.end_joint].event == I.end_event);
    ++right[arc.start_joint];
    ++left[arc.end_joint];
    const auto& a = arc.vertices.front();
    const auto& b = arc.vertices.back();
    CHECK(a.L2 == Approx(c.joints[arc.start_joint].point.L2).margin(1e-9));
    CHECK(a.L3 == Approx(c.joints[arc.start_joint].point.L3).margin(1e-9));
    CHECK(circle_gap(a.alpha, c.joints[arc.start_joint].point.alpha) < 1e-9);
    CHECK(b.L2 == Approx(c.joints[arc.end_joint].point.L2).margin(1e-9));
    CHECK(circle_gap(b.alpha, c.joints[arc.end_joint].point.alpha) < 1e-9);
    CHECK(a.theta1 == Approx(I.theta_lo).margin(1e-12));
    CHECK(b.theta1 == Approx(I.theta_hi).margin(1e-12));
    for (size_t i = 1; i < arc.vertices.size(); ++i) CHECK(arc.vertices[i].theta1 > arc.vertices[i - 1].theta1);
    // Continuity: no jump between consecutive vertices (the tolerances of the refinement).
    double worst = 0;
    for (size_t i = 1; i < arc.vertices.size(); ++i)
      worst = std::max(worst, std::hypot(arc.vertices[i].L2 - arc.vertices[i - 1].L2, arc.vertices[i].L3 - arc.vertices[i - 1].L3));
    CHECK(worst < 0.2);
  }
  for (size_t j = 0; j < c.joints.size(); ++j) {
    CHECK(left[j] == c.joints[j].left);
    CHECK(right[j] == c.joints[j].right);
  }
  // The whole curve is one closed loop on the torus (two folds, no crossing).
  const auto chains = curve_chains(c);
  CHECK(chains.size() == 1);
  CHECK(chains[0].front()->L2 == Approx(chains[0].back()->L2).margin(1e-9));
}

TEST_CASE("curves: zein2006 L1 = 14.98 has regions with 2, 4 and 6 assembly modes and its 6 cusps drawn", "[curves]") {
  const Geometry g = geometry(kZein2006);
  CurvesRequest req;
  req.geometry_spec = "zein2006";
  req.L1_text = "14.98";
  req.has_inset = true;
  req.inset = {0.55, 1.25, 3.55, 4.05};
  const CurvesProduct p = make_curves(g, mpq_class(1498, 100), req);
  std::set<int> counts;
  for (const auto& r : p.regions) {
    INFO("region sample (" << r.L2_text << ", " << r.L3_text << "): " << r.count << " " << r.note);
    CHECK(r.certified);
    CHECK(r.count % 2 == 0);
    CHECK(r.count >= 0);
    CHECK(r.count <= 6);
    counts.insert(r.count);
  }
  CHECK(counts.count(2));
  CHECK(counts.count(4));
  CHECK(counts.count(6));
  CHECK(counts.count(0));
  // The six cusps, the one missed before the paper among them, are on the traced curve and drawn.
  REQUIRE(p.cusps.certified);
  REQUIRE(p.cusps.count() == 6);
  bool sixth = false;
  for (const auto& cu : p.cusps.cusps) {
    auto value = [](const Arb& x) { return arf_get_d(arb_midref(x.get()), ARF_RND_NEAR); };
    const double L2 = value(cu.L2), L3 = value(cu.L3), th = value(cu.theta1), al = value(cu.alpha);
    if (std::fabs(th + 1.2065) < 1e-3 && std::fabs(L2 - 0.845) < 1e-3 && std::fabs(L3 - 3.778) < 1e-3) sixth = true;
    double dj = 1e9, dp = 1e9;
    for (const auto& arc : p.curves.arcs)
      for (const auto& v : arc.vertices) {
        dj = std::min(dj, std::hypot(v.L2 - L2, v.L3 - L3));
        dp = std::min(dp, std::hypot(v.theta1 - th, circle_gap(v.alpha, al)));
      }
    INFO("cusp " << L2 << ", " << L3);
    CHECK(dj < 2e-3);  // the refinement follows the image into the cusp
    CHECK(dp < 5e-3);
  }
  CHECK(sixth);
  const plot::Figure joint = joint_figure(g, req, p);
  const plot::Figure pose = pose_figure(g, req, p);
  REQUIRE(joint.markers.size() == 1);
  CHECK(joint.markers[0].points.size() == 6);
  CHECK(pose.markers[0].points.size() == 6);
  CHECK(joint.insets.size() == 1);
  // The sixth cusp lies in the inset's window.
  const auto& W = joint.insets[0].view;
  int in_window = 0;
  for (const auto& m : joint.markers[0].points) in_window += W.contains(m.first, m.second);
  CHECK(in_window == 1);
  // Region labels are drawn, at least one in the inset.
  int inset_labels = 0;
  for (const auto& t : joint.labels) inset_labels += t.layer == 0;
  CHECK(inset_labels >= 2);
  CHECK(joint.labels.size() >= p.regions.size());
}

TEST_CASE("curves: the flat platform zein2006b (Fig. 5) is traced from det dF", "[curves]") {
  for (const char* L1 : {"5", "20"}) {
    const SingularCurves c = trace_singular_curves(geometry(kZein2006b), mpq_class(L1));
    INFO("L1 = " << L1);
    CHECK(c.equation == "pose-map-det");
    CHECK(c.certified);
    CHECK(c.arcs.size() >= 4);
    size_t failed = 0, checked = 0;
    for (const auto& arc : c.arcs)
      for (size_t i = 0; i < arc.vertices.size(); i += 7, ++checked)
        failed += check_vertex(c, arc.vertices[i]) == Check::kFailed;
    CHECK(checked > 300);
    CHECK(failed == 0);
    for (const auto& I : c.intervals) CHECK(sign_changes(c, 0.5 * (I.theta_lo + I.theta_hi), 4000) == I.branches);
  }
}

TEST_CASE("curves: images have the requested size, PNG < 300 KB, SVG parses", "[curves]") {
  const Geometry g = geometry(kZein2006);
  CurvesRequest req;
  req.geometry_spec = "zein2006";
  req.L1_text = "14.98";
  req.width = 640;
  req.height = 480;
  req.regions = false;
  const CurvesProduct p = make_curves(g, mpq_class(1498, 100), req);
  const std::string dir = (std::filesystem::temp_directory_path() / ("cuspidal_test_curves_" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(dir);
  std::string err;
  for (const auto& [name, fig] : {std::make_pair(std::string("joint"), joint_figure(g, req, p)),
                                  std::make_pair(std::string("pose"), pose_figure(g, req, p))}) {
    // SVG is the project's own writer: checked in every build.
    const std::string svg = dir + "/" + name + ".svg";
    REQUIRE(plot::render(fig, svg, "svg", &err));
    const std::string sd = slurp(svg);
    std::string root;
    CHECK(xml_well_formed(sd, &root));
    CHECK(root.rfind("svg", 0) == 0);
    CHECK(root.find("width=\"640") != std::string::npos);
    CHECK(root.find("height=\"480") != std::string::npos);
    CHECK(sd.size() < 300 * 1024);
    CHECK(sd.find("<path") != std::string::npos);
    // PNG needs Cairo; without it the request is refused with a reason, never a broken file.
    const std::string png = dir + "/" + name + ".png";
    if (!plot::available()) {
      std::string why;
      CHECK_FALSE(plot::render(fig, png, "png", &why));
      CHECK_FALSE(why.empty());
      CHECK_FALSE(std::filesystem::exists(png));
      continue;
    }
    REQUIRE(plot::render(fig, png, "png", &err));
    const std::string pd = slurp(png);
    REQUIRE(pd.size() > 24);
    CHECK(pd.size() < 300 * 1024);
    CHECK(pd.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
    CHECK(pd.compare(12, 4, "IHDR") == 0);
    const auto* u = reinterpret_cast<const unsigned char*>(pd.data());
    CHECK(be32(u + 16) == 640);
    CHECK(be32(u + 20) == 480);
    // Not blank: many distinct bytes in the compressed stream is weak; check the size instead.
    CHECK(pd.size() > 5000);
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("curves: bad input exits with status 2", "[curves]") {
  const Command* curves = nullptr;
  for (const auto& c : commands())
    if (std::string(c.name) == "curves") curves = &c;
  REQUIRE(curves);
  const std::string out = (std::filesystem::temp_directory_path() / ("cuspidal_test_curves_bad_" + std::to_string(getpid()))).string();
  const std::vector<std::vector<std::string>> bad = {
      {"--geometry", "nope", "--L1", "14.98", "--out", out},
      {"--geometry", "1,2,3,1,1,5", "--L1", "14.98", "--out", out},
      {"--geometry", "zein2006", "--L1", "0", "--out", out},
      {"--geometry", "zein2006", "--L1", "-3", "--out", out},
      {"--geometry", "zein2006", "--L1", "14.98"},
      {"--geometry", "zein2006", "--L1", "14.98", "--out", out, "--space", "config"},
      {"--geometry", "zein2006", "--L1", "14.98", "--out", out, "--format", "svg,gif"},
      {"--geometry", "zein2006", "--L1", "14.98", "--out", out, "--size", "10x10"},
      {"--geometry", "zein2006", "--L1", "14.98", "--out", out, "--inset", "1,0,2,3"},
      {"--geometry", "zein2006", "--L1", "14.98", "--out", out, "--bogus", "1"},
  };
  for (const auto& a : bad) {
    INFO((a.size() > 5 ? a[a.size() - 2] + " " + a.back() : a[1] + " " + a[3]));
    CHECK(run_guarded(*curves, a) == 2);
  }
  std::filesystem::remove_all(out);
}

// ---- What the tracing cannot decide is an answer (docs/architecture.md, error policy) ----

namespace {

// det dF of the pose map F(theta1, alpha) = (L2^2, L3^2) in doubles, from the closed-form
// platform (B1 = L1 (cos theta1, sin theta1), B2 = B1 + d1 u, B3 = B1 + p u + q u_perp,
// u = (cos alpha, sin alpha)) by central differences: nothing of the engine's equations.
double pose_map_det(const std::array<double, 6>& g, double L1, double th, double al) {
  const double a2 = g[0], a3x = g[1], a3y = g[2], d1 = g[3], d2 = g[4], d3 = g[5];
  const double p = (d1 * d1 + d3 * d3 - d2 * d2) / (2 * d1), q = std::sqrt(std::max(0.0, d3 * d3 - p * p));
  auto F = [&](double t, double a, double* f2, double* f3) {
    const double bx = L1 * std::cos(t), by = L1 * std::sin(t), ux = std::cos(a), uy = std::sin(a);
    const double b2x = bx + d1 * ux, b2y = by + d1 * uy, b3x = bx + p * ux - q * uy, b3y = by + p * uy + q * ux;
    *f2 = (b2x - a2) * (b2x - a2) + b2y * b2y;
    *f3 = (b3x - a3x) * (b3x - a3x) + (b3y - a3y) * (b3y - a3y);
  };
  const double h = 1e-5;
  double p2, p3, m2, m3, q2, q3, n2, n3;
  F(th + h, al, &p2, &p3);
  F(th - h, al, &m2, &m3);
  F(th, al + h, &q2, &q3);
  F(th, al - h, &n2, &n3);
  return ((p2 - m2) * (q3 - n3) - (p3 - m3) * (q2 - n2)) / (4 * h * h);
}

const Command& curves_command() {
  for (const auto& c : commands())
    if (std::string(c.name) == "curves") return c;
  FAIL("no curves command");
  throw 0;
}

// The events of zein2006 at L1 = 14.98 as the paper's figure and docs/curves.md give them: the
// folds at -2.97367 and -1.22668, the crossing of alpha = pi at 0, and the seam pi.
const double kZeinEvents[] = {-2.97367, -1.22668, 0.0, kPi};

bool names_a_zein_event(double theta1) {
  for (double e : kZeinEvents)
    if (std::fabs(theta1 - e) < 1e-4) return true;
  return false;
}

}  // namespace

TEST_CASE("curves: a multiple component (a collinear base congruent to a flat platform) is certified false, nothing traced", "[curves]") {
  // A1 A2 A3 = (0, 0), (2, 0), (1, 0) and B1 B2 B3 with |B1B2| = 2, |B1B3| = |B2B3| = 1: the
  // platform is the base itself. At alpha = 0 every leg is a translate of leg 1, and det dF
  // vanishes there to the second order without changing sign: alpha = 0 is a double line of
  // the singular curve, so Res_t(G, dG/dt) vanishes identically.
  const std::array<double, 6> gd = {2, 1, 0, 2, 1, 1};
  for (double th : {0.3, 1.1, 2.0, -2.5}) {
    INFO("theta1 = " << th);
    const double near = pose_map_det(gd, 5, th, 0.003), far = pose_map_det(gd, 5, th, 0.03);
    CHECK(std::fabs(pose_map_det(gd, 5, th, 0)) < 1e-6);
    CHECK(std::fabs(near) > 1e-5);
    CHECK(near * pose_map_det(gd, 5, th, -0.003) > 0);  // no sign change across alpha = 0
    CHECK(near / far == Approx(0.01).epsilon(0.05));     // quadratic in alpha
  }
  const Geometry g = geometry({"2", "1", "0", "2", "1", "1"});
  const SingularCurves c = trace_singular_curves(g, mpq_class(5));
  CHECK(c.equation == "pose-map-det");
  CHECK_FALSE(c.certified);
  CHECK_FALSE(c.complete());
  REQUIRE(c.undecided.size() == 1);
  CHECK(c.undecided[0].part == "curves");
  CHECK(c.undecided[0].reason.find("multiple component") != std::string::npos);
  CHECK(c.uncertified_reason().find("Res_t(G, dG/dt) vanishes identically") != std::string::npos);
  CHECK(c.events.empty());
  CHECK(c.intervals.empty());
  CHECK(c.arcs.empty());
  CHECK(curve_chains(c).empty());

  // The product: the cusps are still computed, the regions are not labelled (their boundary is
  // not known), and the JSON keeps every key and says what is undecided.
  CurvesRequest req;
  req.geometry_spec = "2,1,0,2,1,1";
  req.L1_text = "5";
  const CurvesProduct p = make_curves(g, mpq_class(5), req);
  CHECK(p.traced);
  CHECK(p.cusps_done);
  CHECK_FALSE(p.regions_done);
  CHECK(p.regions.empty());
  CHECK(p.undecided(req) == std::vector<std::string>{"curves", "regions"});
  json::Writer w;
  write_curves_json(w, g, req, p);
  const json::Value d = json::parse(w.str());
  for (const char* key : {"geometry", "L1", "equation", "certified", "interrupted", "stopped_by_time", "undecided",
                          "uncertified_reason", "notes", "resultant_degree", "resultant_degree_bound", "events",
                          "intervals", "joints", "branches", "cusps_certified", "cusps", "regions", "timings_ms"}) {
    INFO(key);
    CHECK(d.find(key));
  }
  REQUIRE(d.find("certified"));
  CHECK(d.find("certified")->type == json::Value::Bool);
  CHECK_FALSE(d.find("certified")->boolean);
  CHECK(d.find("uncertified_reason")->text.find("multiple component") != std::string::npos);
  CHECK(d.find("uncertified_reason")->text.find("regions: not labelled") != std::string::npos);
  CHECK(d.find("branches")->array.empty());
  // The figures say it too, and show no curve.
  const plot::Figure jf = joint_figure(g, req, p);
  CHECK(jf.series[0].lines.empty());
  CHECK(jf.series[0].legend.find("NOT decided") != std::string::npos);

  // The command answers with exit status 0 (an uncertified answer, as `cusps` does), not 1.
  const std::string out = (std::filesystem::temp_directory_path() / ("cuspidal_test_curves_multiple_" + std::to_string(getpid()))).string();
  CHECK(run_guarded(curves_command(), {"--geometry", "2,1,0,2,1,1", "--L1", "5", "--out", out, "--format", "json,csv",
                                      "--quiet", "--no-progress"}) == 0);
  const json::Value f = json::parse(slurp(out + "/curves.json"));
  CHECK_FALSE(f.find("certified")->boolean);
  std::filesystem::remove_all(out);
}

TEST_CASE("curves: a fiber not analysed at the precision cap leaves that event undecided, the rest traced", "[curves]") {
  // zein2006 at L1 = 14.98 with the tracing's precision capped at 48 bits: the scan lines still
  // solve, the fiber over the fold at theta1 = -1.22668 (its double root) does not.
  CurveOptions opt;
  opt.max_prec = 48;
  const SingularCurves c = trace_singular_curves(geometry(kZein2006), mpq_class(1498, 100), opt);
  CHECK_FALSE(c.certified);
  REQUIRE_FALSE(c.undecided.empty());
  // Every interval is traced, with the branch counts of an independent sign count.
  REQUIRE(c.intervals.size() == 4);
  for (const auto& I : c.intervals) {
    CHECK(I.undecided.empty());
    CHECK(I.branches == sign_changes(c, 0.5 * (I.theta_lo + I.theta_hi), 4000));
  }
  std::set<int> open_events;
  for (const auto& u : c.undecided) {
    INFO(u.part << ": " << u.reason);
    // Only fibers are undecided, each named by its theta1, one of the slice's events.
    REQUIRE(u.part.rfind("fiber over theta1 = ", 0) == 0);
    const size_t at = u.part.find("(event ");
    REQUIRE(at != std::string::npos);
    const int e = std::stoi(u.part.substr(at + 7));
    REQUIRE(e >= 0);
    REQUIRE(e < int(c.events.size()));
    CHECK(names_a_zein_event(c.events[e].theta1));
    CHECK(names_a_zein_event(std::stod(u.part.substr(20))));
    CHECK_FALSE(c.events[e].undecided.empty());
    CHECK(u.reason.find("48 bits") != std::string::npos);
    open_events.insert(e);
  }
  // The fold at -1.22668 is one of them (a double root needs more bits than a simple one).
  bool fold = false;
  for (int e : open_events) fold = fold || std::fabs(c.events[e].theta1 + 1.22668) < 1e-4;
  CHECK(fold);
  // No joint over an undecided fiber; the arcs beside it are open there, ending at a scan line
  // strictly inside their interval; every drawn vertex is still a root of G.
  for (const auto& j : c.joints) CHECK(open_events.count(j.event) == 0);
  size_t open_ends = 0, failed = 0, checked = 0;
  for (const auto& a : c.arcs) {
    const CurveInterval& I = c.intervals[a.interval];
    if (open_events.count(I.end_event)) {
      CHECK(a.end_joint == -1);
      CHECK(a.vertices.back().theta1 < I.theta_hi);
      ++open_ends;
    }
    if (open_events.count(I.start_event)) {
      CHECK(a.start_joint == -1);
      ++open_ends;
    }
    for (size_t i = 0; i < a.vertices.size(); i += 5, ++checked) failed += check_vertex(c, a.vertices[i]) == Check::kFailed;
  }
  CHECK(open_ends > 0);
  CHECK(checked > 200);
  CHECK(failed == 0);

  // The product names the same parts, labels no region, and its JSON marks the event.
  const Geometry g = geometry(kZein2006);
  CurvesRequest req;
  req.geometry_spec = "zein2006";
  req.L1_text = "14.98";
  req.max_prec = 48;
  const CurvesProduct p = make_curves(g, mpq_class(1498, 100), req);
  const auto undecided = p.undecided(req);
  REQUIRE(undecided.size() == c.undecided.size() + 1);
  CHECK(undecided.back() == "regions");
  CHECK(p.regions.empty());
  json::Writer w;
  write_curves_json(w, g, req, p);
  const json::Value d = json::parse(w.str());
  CHECK_FALSE(d.find("certified")->boolean);
  const std::string reason = d.find("uncertified_reason")->text;
  for (const auto& u : c.undecided) CHECK(reason.find(u.part) != std::string::npos);
  const auto& events = d.find("events")->array;
  for (int e : open_events) CHECK(events.at(size_t(e)).find("undecided"));
  CHECK(!d.find("branches")->array.empty());
}

TEST_CASE("curves: no scan line solved at the precision cap leaves the intervals undecided, named", "[curves]") {
  // At 40 bits no root of zein2006's slice is tight enough (2^-40): neither the event fibers nor
  // any scan line; every part is named, nothing is drawn, and nothing throws.
  CurveOptions opt;
  opt.max_prec = 40;
  const SingularCurves c = trace_singular_curves(geometry(kZein2006), mpq_class(1498, 100), opt);
  CHECK_FALSE(c.certified);
  CHECK(c.arcs.empty());
  CHECK(c.joints.empty());
  REQUIRE(c.intervals.size() == 4);
  int intervals = 0;
  for (const auto& u : c.undecided) {
    INFO(u.part << ": " << u.reason);
    if (u.part.rfind("interval theta1 in (", 0) != 0) continue;
    ++intervals;
    // Its ends are consecutive events of the slice (or -pi).
    const double lo = std::stod(u.part.substr(20)), hi = std::stod(u.part.substr(u.part.find(", ") + 2));
    CHECK((lo == Approx(-kPi) || names_a_zein_event(lo)));
    CHECK(names_a_zein_event(hi));
    CHECK(u.reason.find("no scan line could be solved") != std::string::npos);
  }
  CHECK(intervals == 4);
  for (const auto& I : c.intervals) {
    CHECK(I.branches == -1);
    CHECK_FALSE(I.undecided.empty());
  }
}
