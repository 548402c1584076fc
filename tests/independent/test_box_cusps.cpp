// The interval branch-and-bound cusp finder (roots/box_cusps) against the reference values and
// against the elimination engine: two routes that share no kinematics code, so agreement is
// evidence for both. See docs/box-solver.md.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "apps/analyses/engine/cusp_engine.hpp"
#include "roots/box_cusps.hpp"
#include "test_seed.hpp"

using namespace cuspidal;

namespace {

Geometry zein2006() { return Geometry::from_strings(GeometryInput{{"15.91", "0", "10", "17.04", "16.54", "20.84"}}); }
Geometry zein2006b() { return Geometry::from_strings(GeometryInput{{"3", "1.1", "2.7", "1.3", "0.9", "0.4"}}); }

mpq_class q(long num, long den) {
  mpq_class r(num, den);
  r.canonicalize();
  return r;
}

// "12.34" from 1234 (two decimals), so that the geometry prints in re-parseable form.
std::string dec2(long v) {
  char b[32];
  std::snprintf(b, sizeof b, "%s%ld.%02ld", v < 0 ? "-" : "", std::labs(v) / 100, std::labs(v) % 100);
  return b;
}

// Random rationals with two decimals (in hundredths): base of size 5..20, platform sides 3..25
// with the strict triangle inequality, a3y != 0, L1 in [0.3, 1.5] x the mean size of the design.
Geometry random_geometry(std::mt19937_64& rng, long* L1_hundredths) {
  auto uni = [&](long lo, long hi) { return std::uniform_int_distribution<long>(lo, hi)(rng); };
  const long a2 = uni(500, 2000), a3x = uni(-500, 2000);
  long a3y = uni(300, 2000);
  if (uni(0, 3) == 0) a3y = -a3y;
  long d1, d2, d3;
  do {
    d1 = uni(300, 2500);
    d2 = uni(300, 2500);
    d3 = uni(300, 2500);
  } while (!(d1 < d2 + d3 && d2 < d1 + d3 && d3 < d1 + d2));
  const double size = (a2 + std::hypot(double(a3x), double(a3y)) + d1 + d2 + d3) / 5.0;
  *L1_hundredths = uni(long(0.3 * size), long(1.5 * size));
  return Geometry::from_strings(GeometryInput{{dec2(a2), dec2(a3x), dec2(a3y), dec2(d1), dec2(d2), dec2(d3)}});
}

std::string rerun_line(const Geometry& g, const std::string& L1) {
  const auto& t = g.input().text;
  return "cuspidal cusps --geometry " + t[0] + "," + t[1] + "," + t[2] + "," + t[3] + "," + t[4] + "," + t[5] +
         " --L1 " + L1;
}

std::string describe(const BoxCuspResult& r) {
  std::ostringstream s;
  s.precision(17);
  s << "box solver: complete=" << r.complete << " cusps=" << r.cusps.size() << " boxes=" << r.boxes
    << " ms=" << r.elapsed_ms << (r.why.empty() ? "" : " why: " + r.why) << "\n";
  for (const BoxCusp& c : r.cusps)
    s << "  theta1 [" << c.theta1_lo << ", " << c.theta1_hi << "] alpha [" << c.alpha_lo << ", " << c.alpha_hi
      << "]\n";
  return s.str();
}

// The box, widened by `slack` (reference values are 15-digit roundings; the boxes are tight).
bool near_box(const BoxCusp& c, double theta1, double alpha, double slack) {
  return c.theta1_lo - slack <= theta1 && theta1 <= c.theta1_hi + slack && c.alpha_lo - slack <= alpha &&
         alpha <= c.alpha_hi + slack;
}

// Every point lies in exactly one box and every box holds exactly one point.
bool same_cusps(const std::vector<BoxCusp>& boxes, const std::vector<std::pair<double, double>>& pts, double slack) {
  if (boxes.size() != pts.size()) return false;
  std::vector<int> used(boxes.size(), 0);
  for (const auto& p : pts) {
    int hits = 0;
    for (size_t i = 0; i < boxes.size(); ++i)
      if (near_box(boxes[i], p.first, p.second, slack)) {
        ++hits;
        ++used[i];
      }
    if (hits != 1) return false;
  }
  for (int u : used)
    if (u != 1) return false;
  return true;
}

// The engine's cusps as (theta1, alpha) midpoints.
std::vector<std::pair<double, double>> points_of(const CuspReport& e) {
  auto mid = [](const Arb& x) { return arf_get_d(arb_midref(x.get()), ARF_RND_NEAR); };
  std::vector<std::pair<double, double>> pts;
  for (const CuspPointReport& c : e.cusps) pts.emplace_back(mid(c.theta1), mid(c.alpha));
  return pts;
}

std::vector<std::pair<double, double>> points_of(const std::vector<BoxCusp>& boxes) {
  std::vector<std::pair<double, double>> p;
  for (const BoxCusp& c : boxes) p.emplace_back(c.theta1_mid(), c.alpha_mid());
  return p;
}

const std::vector<std::pair<double, double>> kZein1498 = {
    {-1.20653522212232, 0.884507740835293},  {-0.185915270521920, 2.97363879628580},
    {0.269969075759116, -0.0104467733000883}, {1.99055393644476, -2.14495304596482},
    {2.33479058040257, 1.00323977752456},     {3.09496564741030, -0.0453759102464086}};

}  // namespace

TEST_CASE("box solver: zein2006 at L1 = 14.98 has 6 certified cusps at the reference values", "[box]") {
  BoxCuspResult r = box_cusps(zein2006(), q(1498, 100), BoxCuspOptions{});
  INFO(describe(r));
  REQUIRE(r.complete);
  REQUIRE(r.cusps.size() == 6);
  CHECK(same_cusps(r.cusps, kZein1498, 1e-12));
  for (const BoxCusp& c : r.cusps) {  // tight boxes, in the principal range
    CHECK(c.theta1_hi - c.theta1_lo < 1e-12);
    CHECK(c.alpha_hi - c.alpha_lo < 1e-12);
    CHECK(std::fabs(c.theta1_mid()) <= M_PI);
    CHECK(std::fabs(c.alpha_mid()) <= M_PI);
  }
}

TEST_CASE("box solver agrees with the elimination engine on random geometries", "[box]") {
  const unsigned long seed = cuspidal_test::seed(20060611);
  INFO("seed " << seed << " (rerun with CUSPIDAL_SEED=" << seed << ")");
  std::mt19937_64 rng(seed);
  const int kCases = 20;
  int comparable = 0, agree = 0;
  for (int i = 0; i < kCases; ++i) {
    long L1 = 0;
    const Geometry g = random_geometry(rng, &L1);
    const std::string rerun = rerun_line(g, dec2(L1));
    INFO("case " << i << ": " << rerun);

    BoxCuspResult b = box_cusps(g, q(L1, 100), BoxCuspOptions{});
    CuspReport e = compute_cusps(g, q(L1, 100), dec2(L1), CuspOptions{});
    if (!b.complete || !e.certified) {
      WARN("not comparable: " << rerun << " (box complete=" << b.complete << " " << b.why
                              << "; engine certified=" << e.certified << ")");
      continue;
    }
    ++comparable;
    const auto pts = points_of(e);
    std::ostringstream eng;
    eng.precision(17);
    for (const auto& p : pts) eng << "  engine theta1 " << p.first << " alpha " << p.second << "\n";
    INFO(describe(b) << "engine: " << e.cusps.size() << " cusps\n" << eng.str());
    const bool ok = same_cusps(b.cusps, pts, 1e-12);
    CHECK(ok);
    if (ok) ++agree;
  }
  INFO("comparable " << comparable << " of " << kCases << ", agreeing " << agree);
  CHECK(comparable * 5 >= kCases * 4);  // at least 80 %
  CHECK(agree == comparable);
}

TEST_CASE("box solver: the 6 cusps of zein2006 persist for every L1 in [14.975, 14.985]", "[box]") {
  const Geometry g = zein2006();
  BoxCuspResult r = box_cusps(g, q(14975, 1000), q(14985, 1000), BoxCuspOptions{});
  INFO(describe(r));
  REQUIRE(r.complete);
  REQUIRE(r.cusps.size() == 6);
  // The boxes hold for every L1 of the interval: the reference slice and both end slices must
  // each put exactly one cusp in every box.
  CHECK(same_cusps(r.cusps, kZein1498, 1e-12));
  for (const mpq_class& L : {q(14975, 1000), q(14985, 1000)}) {
    BoxCuspResult s = box_cusps(g, L, BoxCuspOptions{});
    INFO("end slice L1 = " << L.get_str() << "\n" << describe(s));
    REQUIRE(s.complete);
    CHECK(same_cusps(r.cusps, points_of(s.cusps), 1e-12));
  }
}

TEST_CASE("box solver: an L1 interval across which the count changes is never reported complete", "[box]") {
  const Geometry g = zein2006();
  // 6 cusps at L1 = 26 and 8 at L1 = 28 (both certified by the engine as well).
  BoxCuspResult a = box_cusps(g, q(26, 1), BoxCuspOptions{});
  BoxCuspResult b = box_cusps(g, q(28, 1), BoxCuspOptions{});
  INFO(describe(a) << describe(b));
  REQUIRE(a.complete);
  REQUIRE(b.complete);
  CHECK(a.cusps.size() == 6);
  CHECK(b.cusps.size() == 8);
  BoxCuspResult r = box_cusps(g, q(26, 1), q(28, 1), BoxCuspOptions{});
  INFO(describe(r));
  CHECK_FALSE(r.complete);
  CHECK_FALSE(r.why.empty());
}

TEST_CASE("box solver: an exhausted budget gives complete = false, not a guess", "[box]") {
  BoxCuspOptions opt;
  opt.max_boxes = 100;
  BoxCuspResult r = box_cusps(zein2006(), q(1498, 100), opt);
  CHECK_FALSE(r.complete);
  CHECK(r.why.find("budget") != std::string::npos);
}

TEST_CASE("box solver: the flat platform zein2006b has 4 cusps at L1 = 5 and L1 = 20", "[box]") {
  // q = 0: the paper's Eq. 11 is void, the pose map is not. The elimination engine finds the same
  // 4 points (compared whether or not it certifies the slice; earlier versions did not).
  const Geometry g = zein2006b();
  for (long L : {5L, 20L}) {
    BoxCuspResult r = box_cusps(g, q(L, 1), BoxCuspOptions{});
    CuspReport e = compute_cusps(g, q(L, 1), std::to_string(L), CuspOptions{});
    const auto pts = points_of(e);
    INFO("L1 = " << L << "\n" << describe(r) << "engine: " << e.cusps.size() << " (certified " << e.certified << ")");
    REQUIRE(r.complete);
    CHECK(r.cusps.size() == 4);
    CHECK(same_cusps(r.cusps, pts, 1e-12));
  }
}

TEST_CASE("box solver: L1-interval proofs agree with the slices at both ends and the middle", "[box]") {
  // Parametric Krawczyk over [L1 - 1/1000, L1 + 1/1000] against three single-slice runs: same count,
  // and each slice's cusp in exactly one interval box.
  const unsigned long seed = cuspidal_test::seed(20060611) + 1;
  INFO("seed " << seed << " (rerun with CUSPIDAL_SEED=" << seed - 1 << ")");
  std::mt19937_64 rng(seed);
  const int kCases = 5;
  int proved = 0;
  for (int i = 0; i < kCases; ++i) {
    long L1 = 0;
    const Geometry g = random_geometry(rng, &L1);
    const mpq_class mid = q(L1, 100), lo = mid - q(1, 1000), hi = mid + q(1, 1000);
    INFO("case " << i << ": " << rerun_line(g, dec2(L1)) << " (interval +- 0.001)");
    BoxCuspResult r = box_cusps(g, lo, hi, BoxCuspOptions{});
    INFO(describe(r));
    if (!r.complete) {
      WARN("interval not proved: " << r.why);
      continue;
    }
    ++proved;
    for (const mpq_class& L : {lo, mid, hi}) {
      BoxCuspResult s = box_cusps(g, L, BoxCuspOptions{});
      INFO("slice L1 = " << L.get_str() << "\n" << describe(s));
      REQUIRE(s.complete);
      CHECK(same_cusps(r.cusps, points_of(s.cusps), 1e-12));
    }
  }
  CHECK(proved * 5 >= kCases * 4);
}

TEST_CASE("box solver: a cusp 1e-3 from the theta1 = +-pi seam of the torus is counted once", "[box]") {
  // Found by the random comparison (seed 7, case 111): a cusp at theta1 = -3.1406..., so the
  // boxes at both ends of the domain see it; the copies must merge modulo 2 pi.
  const Geometry g = Geometry::from_strings(GeometryInput{{"14.52", "-0.91", "8.17", "10.37", "4.54", "10.65"}});
  BoxCuspResult r = box_cusps(g, q(1009, 100), BoxCuspOptions{});
  CuspReport e = compute_cusps(g, q(1009, 100), "10.09", CuspOptions{});
  INFO(describe(r) << "engine: " << e.cusps.size() << " (certified " << e.certified << ")");
  REQUIRE(r.complete);
  REQUIRE(r.cusps.size() == 6);
  CHECK(same_cusps(r.cusps, {{-3.14064669897500, 0.000933465056752628}, {-1.39929922520346, 1.30500925045775},
                             {-0.0450129219018368, 0.00820288989235443}, {-0.0214658398676357, 3.12048227222332},
                             {1.76476530158236, -1.81476290978906}, {2.35524060106050, 1.49027121442507}},
                   1e-12));
  if (e.certified) {
    const auto pts = points_of(e);
    CHECK(same_cusps(r.cusps, pts, 1e-12));
  }
}

TEST_CASE("box solver: zein2006 at L1 = 28.1 has 10 cusps (the engine's count there)", "[box]") {
  // Independent of the elimination engine: the ten cusps of the window (28.0948945, 28.1074306).
  BoxCuspResult r = box_cusps(zein2006(), q(281, 10), BoxCuspOptions{});
  INFO(describe(r));
  REQUIRE(r.complete);
  CHECK(r.cusps.size() == 10);
}
