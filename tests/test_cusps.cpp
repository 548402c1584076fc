// The cusp engine end to end: the paper's slice, the flat platform, the paper's other slices,
// and cross-checks between the paper's route (Eqs. 6, 11) and Whitney's route on the pose map
// (a different cusp condition, different equations, different spurious factors).
#include <catch2/catch.hpp>

#include <random>

#include "apps/analyses/batch/batch.hpp"
#include "apps/analyses/engine/cusp_engine.hpp"
#include "apps/analyses/engine/cusp_report.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "apps/edges/io/json.hpp"
#include "roots/direct_kinematics.hpp"
#include "test_seed.hpp"

#include "test_geometries.hpp"

using namespace cuspidal;

namespace {

using cuspidal_test::geometry;
using cuspidal_test::kZein2006;
using cuspidal_test::kZein2006b;

CuspReport run(const Geometry& g, const std::string& L1, const std::string& route = "auto", int digits = 15) {
  CuspOptions o;
  o.route = parse_route_choice(route).value();
  o.digits = digits;
  return compute_cusps(g, parse_exact_number(L1, "L1"), L1, o);
}

double value(const Arb& x) { return arf_get_d(arb_midref(x.get()), ARF_RND_NEAR); }

// The same number to the precision compared (both enclose one number to 15 digits or more).
bool same_number(double x, double y, double rel = 1e-13) { return std::abs(x - y) <= rel * std::max(1.0, std::abs(x)); }
bool same_number(const Arb& a, const Arb& b, double rel = 1e-13) { return same_number(value(a), value(b), rel); }

// The independent check of a cusp: at its joint point (L1, L2, L3) three direct-kinematics
// solutions coalesce (certified count of DK solutions, with multiplicity, in a small disc
// around the cusp's pose; the DK polynomial is a separate formulation, roots/direct_kinematics).
// Returns the certified count at the first radius where it is decidable, -1 if none is.
int dk_solutions_at_cusp(const Geometry& g, const std::string& L1, const CuspPointReport& c) {
  const slong prec = 256;
  // The 15 printed digits, as a user would pass them on: within one unit of the 15th digit.
  auto printed = [&](const Arb& v) {
    const std::string text = format_value(v, 15);
    Arb x;
    arb_set_str(x.get(), text.c_str(), prec);
    Arb err;
    arb_set_d(err.get(), std::max(1.0, std::abs(std::stod(text))) * 1e-14);
    arb_add_error(x.get(), err.get());
    return x;
  };
  const Arb L2 = printed(c.L2), L3 = printed(c.L3), theta1 = printed(c.theta1);
  for (double radius : {1e-4, 3e-4, 1e-3, 3e-3, 1e-2}) {  // smallest decidable disc first
    Arb r;
    arb_set_d(r.get(), radius);
    const int n = dk_solutions_near(g, parse_exact_number(L1, "L1"), L2, L3, theta1, r, prec);
    if (n >= 0) return n;
  }
  return -1;
}

}  // namespace

TEST_CASE("zein2006 at L1 = 14.98: Q of degree 24, six certified cusps, both routes agree", "[cusps]") {
  const Geometry g = geometry(kZein2006);
  const CuspReport paper = run(g, "14.98", "paper");
  CHECK(paper.route == Route::Paper);
  CHECK(paper.resultant_degree == 96);
  CHECK(paper.q_degree == 24);
  CHECK(paper.certified);
  REQUIRE(paper.count() == 6);
  // Every removed factor carries a reason the engine checked.
  for (const auto& f : paper.removed) {
    CHECK_FALSE(f.reason.empty());
    CHECK_FALSE(f.check.empty());
  }
  const CuspReport whitney = run(g, "14.98", "whitney");
  CHECK(whitney.route == Route::Whitney);
  CHECK(whitney.certified);
  REQUIRE(whitney.count() == 6);
  for (int i = 0; i < 6; ++i) {
    INFO("cusp " << i);
    CHECK(same_number(paper.cusps[i].theta1, whitney.cusps[i].theta1));
    CHECK(same_number(paper.cusps[i].alpha, whitney.cusps[i].alpha));
    CHECK(same_number(paper.cusps[i].L2, whitney.cusps[i].L2));
    CHECK(same_number(paper.cusps[i].L3, whitney.cusps[i].L3));
  }
  // Each cusp is a triple direct-kinematics solution (independent formulation).
  for (const auto& c : paper.cusps) CHECK(dk_solutions_at_cusp(g, "14.98", c) == 3);
  // The sixth cusp, missed by the earlier work: small legs, near theta1 = -1.2065.
  CHECK(same_number(value(paper.cusps[0].L2), 0.845282018280357, 1e-9));
}

TEST_CASE("more digits refine, never contradict", "[cusps]") {
  const Geometry g = geometry(kZein2006);
  const CuspReport r15 = run(g, "14.98", "paper", 15), r40 = run(g, "14.98", "paper", 40);
  REQUIRE(r15.count() == r40.count());
  for (int i = 0; i < r15.count(); ++i) {
    // The 40-digit value rounded to 15 digits is within one unit of the 15-digit string.
    CHECK(same_number(std::stod(format_value(r15.cusps[i].theta1, r15.digits)),
                      std::stod(format_value(r40.cusps[i].theta1, r40.digits)), 2e-14));
    CHECK(format_value(r40.cusps[i].L3, r40.digits).size() >= 40);
  }
}

TEST_CASE("the flat platform zein2006b is certified by Whitney's route at L1 = 5 and 20", "[cusps]") {
  const Geometry g = geometry(kZein2006b);
  REQUIRE(g.flat_platform());
  for (const char* L1 : {"5", "20"}) {
    const CuspReport r = run(g, L1);
    INFO("L1 = " << L1);
    CHECK(r.route == Route::Whitney);
    CHECK(r.flat_platform);
    CHECK(r.field.is_rational());
    CHECK(r.certified);
    CHECK(r.count() == 4);
    // The degree drop (theta1 = pi) was examined, not skipped.
    CHECK(r.resultant_degree < r.resultant_degree_bound);
    for (const auto& c : r.cusps) CHECK(dk_solutions_at_cusp(g, L1, c) == 3);
  }
}

TEST_CASE("the paper's slices of zein2006 (Sec. V)", "[cusps][paper]") {
  const Geometry g = geometry(kZein2006);
  // Paper: 0 at 0.05, 2 at 2, 4 at 2.8, 6 from 6 to 26, 8 near 27, 6 at 29, 4 at 31.
  const std::vector<std::pair<const char*, int>> slices = {{"0.05", 0}, {"2", 2}, {"2.8", 4}, {"6", 6}, {"10", 6},
                                                           {"20", 6},   {"26", 6}, {"27", 8}, {"29", 6}, {"31", 4}};
  for (const auto& [L1, count] : slices) {
    const CuspReport r = run(g, L1);
    INFO("L1 = " << L1);
    CHECK(r.certified);
    CHECK(r.count() == count);
  }
}

TEST_CASE("random geometries: the paper's route and Whitney's route give the same cusps", "[cusps][property]") {
  const unsigned long seed = cuspidal_test::seed(31);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> coord(100, 2500), side(800, 2500);
  int compared = 0, dk_checked = 0, dk_certified = 0;
  for (int trial = 0; trial < 12; ++trial) {
    int d1, d2, d3;
    do {
      d1 = side(rng); d2 = side(rng); d3 = side(rng);
    } while (!(d1 < d2 + d3 && d2 < d1 + d3 && d3 < d1 + d2));
    auto dec = [](int v) {
      const int a = std::abs(v);
      return std::string(v < 0 ? "-" : "") + std::to_string(a / 100) + "." + (a % 100 < 10 ? "0" : "") +
             std::to_string(a % 100);
    };
    const std::array<std::string, 6> v = {dec(coord(rng)), dec(coord(rng) - 1300), dec(coord(rng)), dec(d1), dec(d2), dec(d3)};
    const std::string L1 = dec(coord(rng));
    const Geometry g = geometry(v);
    const CuspReport a = run(g, L1, "paper"), b = run(g, L1, "whitney");
    INFO("seed " << seed << " geometry " << v[0] << "," << v[1] << "," << v[2] << "," << v[3] << "," << v[4] << ","
                 << v[5] << " L1 " << L1);
    if (!(a.certified && b.certified)) continue;
    ++compared;
    REQUIRE(a.count() == b.count());
    for (int i = 0; i < a.count(); ++i) {
      CHECK(same_number(a.cusps[i].theta1, b.cusps[i].theta1));
      CHECK(same_number(a.cusps[i].alpha, b.cusps[i].alpha));
      // And independently of both: a triple direct-kinematics solution at the joint point.
      const int n = dk_solutions_at_cusp(g, L1, a.cusps[i]);
      INFO("cusp theta1 " << value(a.cusps[i].theta1) << " L2 " << value(a.cusps[i].L2) << " L3 "
                          << value(a.cusps[i].L3));
      if (n >= 0) CHECK(n == 3);
      ++dk_checked;
      dk_certified += n == 3;
    }
  }
  CHECK(compared >= 10);
  // Nearly every cusp is confirmed as a triple DK solution (a disc count can be undecidable
  // when two cusps' poses are very close; those are reported, never counted as passes).
  CHECK(dk_certified >= dk_checked * 9 / 10);
}

// The guard of the speed work (issue 11): 200 seeded slices of the class batch screens
// (generate's designs: 2-decimal lengths, a random L1). The paper's route and Whitney's route
// (another condition, another resultant) must certify the same cusps: same count, overlapping
// enclosures of theta1 and alpha. Every tenth slice's cusps are also checked as triple
// direct-kinematics solutions (a third formulation).
TEST_CASE("200 seeded random slices: the paper's route and Whitney's route certify the same cusps",
          "[cusps][property][routes]") {
  const unsigned long seed = cuspidal_test::seed(1100);
  const auto designs = batch::generate_geometries(200, seed);
  int both_certified = 0, cusps_compared = 0, dk_checked = 0, dk_triple = 0;
  for (size_t k = 0; k < designs.size(); ++k) {
    GeometryInput in;
    in.text = designs[k].text;
    const Geometry g = Geometry::from_strings(in);
    const CuspReport a = run(g, designs[k].L1, "paper"), b = run(g, designs[k].L1, "whitney");
    const auto& t = designs[k].text;
    INFO("seed " << seed << " design " << k << ": " << t[0] << "," << t[1] << "," << t[2] << "," << t[3] << ","
                 << t[4] << "," << t[5] << " L1 " << designs[k].L1);
    if (!(a.certified && b.certified)) continue;
    ++both_certified;
    REQUIRE(a.count() == b.count());
    for (int i = 0; i < a.count(); ++i) {
      CHECK(arb_overlaps(a.cusps[i].theta1.get(), b.cusps[i].theta1.get()));
      CHECK(arb_overlaps(a.cusps[i].alpha.get(), b.cusps[i].alpha.get()));
      ++cusps_compared;
      if (k % 10 == 0) {
        const int n = dk_solutions_at_cusp(g, designs[k].L1, a.cusps[i]);
        if (n >= 0) CHECK(n == 3);
        ++dk_checked;
        dk_triple += n == 3;
      }
    }
  }
  INFO("both routes certified " << both_certified << " of 200, " << cusps_compared << " cusps compared");
  CHECK(both_certified >= 190);
  CHECK(cusps_compared >= 400);
  CHECK(dk_triple >= dk_checked * 9 / 10);
}

TEST_CASE("a congruent base: the self-motion at (L1, L1, L1) is named and not counted, never a guess", "[cusps]") {
  // Base (0,0), (4,0), (0,3) and platform sides (4, 5, 3): congruent, same orientation. The
  // family "platform parallel to the base" (alpha = 0) is singular, and maps to one joint point.
  const Geometry g = geometry({"4", "0", "3", "4", "5", "3"});
  for (const char* L1 : {"1", "5", "14.98"}) {
    const CuspReport r = run(g, L1);
    INFO("L1 = " << L1);
    bool named = false;
    for (const auto& c : r.special_components) named = named || (c.equation == "alpha = 0" && c.self_motion_L == L1);
    CHECK(named);
    CHECK(r.certified);
    // The direct kinematics, by its own elimination, has a continuum of poses there.
    const mpq_class L = parse_exact_number(L1, "L1");
    CHECK(direct_kinematics(g, L, L, L).count == -1);
  }
}

TEST_CASE("the half-angle blind spot: cusps crossing theta1 = pi and alpha = pi are kept", "[cusps]") {
  // Between L1 = 14 and 16 a cusp of zein2006 crosses theta1 = +-pi (t1 -> infinity), between
  // 22 and 24 one crosses alpha = +-pi (t -> infinity; the fiber is taken in t' = -1/t). The
  // brackets below were located with the engine; the count must stay 6 and certified on both
  // sides, with the cusp next to the seam a genuine triple DK solution.
  const Geometry g = geometry(kZein2006);
  struct Side { const char* L1; bool theta; };
  const Side sides[] = {{"14.127485007", true}, {"14.127485009", true}, {"23.59663493", false}, {"23.596634932", false}};
  for (const auto& side : sides) {
    const CuspReport r = run(g, side.L1);
    INFO("L1 = " << side.L1);
    CHECK(r.certified);
    REQUIRE(r.count() == 6);
    const CuspPointReport* near = nullptr;
    double best = 0;
    for (const auto& c : r.cusps) {
      const double v = std::abs(value(side.theta ? c.theta1 : c.alpha));
      if (v > best) { best = v; near = &c; }
    }
    REQUIRE(near);
    CHECK(best > 3.14159);  // within 1e-5 of the seam
    CHECK(dk_solutions_at_cusp(g, side.L1, *near) == 3);
  }
}

TEST_CASE("scale invariance: all lengths times 10^5 or 10^-5 give the same angles", "[cusps]") {
  // The engine rescales every slice to integers itself; a user's scaling must change nothing
  // but the lengths' units (a different integer problem, same mathematics).
  const CuspReport base = run(geometry(kZein2006), "14.98");
  REQUIRE(base.count() == 6);
  const std::array<std::string, 6> big = {"1591000", "0", "1000000", "1704000", "1654000", "2084000"};
  const std::array<std::string, 6> small = {"0.0001591", "0", "0.0001", "0.0001704", "0.0001654", "0.0002084"};
  const CuspReport b = run(geometry(big), "1498000"), s = run(geometry(small), "0.0001498");
  REQUIRE(b.count() == 6);
  REQUIRE(s.count() == 6);
  for (int i = 0; i < 6; ++i) {
    CHECK(same_number(base.cusps[i].theta1, b.cusps[i].theta1));
    CHECK(same_number(base.cusps[i].alpha, s.cusps[i].alpha));
    // Lengths scale: the ratios are 10^5 and 10^-5 to the printed precision.
    CHECK(std::abs(value(b.cusps[i].L2) / value(base.cusps[i].L2) / 1e5 - 1) < 1e-13);
    CHECK(std::abs(value(s.cusps[i].L3) / value(base.cusps[i].L3) / 1e-5 - 1) < 1e-13);
  }
}

TEST_CASE("zein2006: short 8-cusp windows inside the paper's 'always six' range", "[cusps][paper]") {
  // Found by the transition-free interval proofs (docs/sweep.md); both routes agree, and the
  // neighbouring slices have 6 as the paper says.
  const Geometry g = geometry(kZein2006);
  const std::vector<std::pair<const char*, int>> slices = {
      {"9.18685", 8}, {"9.18689", 6}, {"9.25774", 8}, {"9.257755", 6},
      {"10.905663", 6}, {"10.905665", 8}, {"10.905667", 6}, {"14.57922062", 6}, {"14.579220631", 8},
      {"14.57922064", 6}, {"20.559", 8}};
  for (const auto& [L1, count] : slices) {
    INFO("L1 = " << L1);
    const CuspReport a = run(g, L1, "paper"), b = run(g, L1, "whitney");
    CHECK(a.certified);
    CHECK(b.certified);
    CHECK(a.count() == count);
    CHECK(b.count() == count);
  }
}

TEST_CASE("zein2006 at L1 = 28.1: ten cusps (the paper saw at most eight)", "[cusps][paper]") {
  // A window (28.0948945, 28.1074306) found by the sweep's interval proofs (docs/sweep.md).
  // Both routes, and each cusp a triple direct-kinematics solution.
  const Geometry g = geometry(kZein2006);
  const CuspReport a = run(g, "28.1", "paper"), b = run(g, "28.1", "whitney");
  CHECK(a.certified);
  CHECK(b.certified);
  REQUIRE(a.count() == 10);
  REQUIRE(b.count() == 10);
  for (int i = 0; i < 10; ++i) {
    CHECK(same_number(a.cusps[i].theta1, b.cusps[i].theta1));
    CHECK(dk_solutions_at_cusp(g, "28.1", a.cusps[i]) == 3);
  }
  for (const char* L1 : {"28.09", "28.11"}) CHECK(run(g, L1).count() == 8);
}

TEST_CASE("zein2006: a 4-cusp window near L1 = 1.658 between the paper's first events", "[cusps][paper]") {
  const Geometry g = geometry(kZein2006);
  for (const auto& [L1, count] : std::vector<std::pair<const char*, int>>{{"1.65", 2}, {"1.658", 4}, {"1.665", 2}}) {
    INFO("L1 = " << L1);
    const CuspReport a = run(g, L1, "paper"), b = run(g, L1, "whitney");
    CHECK(a.certified);
    CHECK(a.count() == count);
    CHECK(b.count() == count);
  }
}

// The engine's threads share out independent exact work (the resultant's primes, Eq. 11's
// products, the removed factors' fibers beside Q's roots) and apply the outcomes in one fixed
// order: the whole report, every digit and reason, must be the same for 1, 2 and 3 threads.
TEST_CASE("a slice's report does not depend on the engine's thread count", "[cusps]") {
  auto report_text = [](const Geometry& g, const std::string& L1, int threads) {
    CuspOptions o;
    o.threads = threads;
    const CuspReport r = compute_cusps(g, parse_exact_number(L1, "L1"), L1, o);
    json::Writer w;
    write_cusp_report_json(w, r, g, false);
    return w.str();
  };
  // The paper's slices, a design with removed-factor cusps and symmetric poses (12,5,0,6,4,2),
  // then seeded random designs.
  std::vector<std::pair<Geometry, std::string>> cases = {
      {geometry(kZein2006), "14.98"}, {geometry(kZein2006), "28.1"}, {geometry(kZein2006), "1.658"},
      {geometry(kZein2006b), "5"},    {geometry(kZein2006b), "20"},  {geometry({"12", "5", "0", "6", "4", "2"}), "7"},
      {geometry({"12", "5", "0", "6", "4", "2"}), "3"}};
  for (const auto& d : batch::generate_geometries(12, cuspidal_test::seed(31))) {
    GeometryInput in;
    in.text = d.text;
    cases.push_back({Geometry::from_strings(in), d.L1});
  }
  for (const auto& [g, L1] : cases) {
    INFO("L1 = " << L1 << ", seed " << cuspidal_test::seed(31));
    const std::string one = report_text(g, L1, 1);
    CHECK(one.find("\"count\"") != std::string::npos);
    CHECK(report_text(g, L1, 2) == one);
    CHECK(report_text(g, L1, 3) == one);
  }
}
