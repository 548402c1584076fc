// The classification over L1 with joint limits (docs/limits.md, "Over L1"), checked against an
// independent route: the unbounded slice engine's cusps (compute_cusps, no limits), their L2 and
// L3 evaluated here from (theta1, alpha) with MPFR at 256 bits (not through judge_limits), counted
// inside the box, at rational points just inside both ends of every critical value's isolating
// bracket (the neighbouring gaps) and at the ends of L1's range; on zein2006 and two seeded random
// designs, with boxes that cut the 10-cusp window, bound one leg only, or exclude every cusp; and
// --limits 0..inf against no limits.
#include <catch2/catch.hpp>

#include <algorithm>
#include <string>
#include <vector>

#include "algebra/exact_number.hpp"
#include "apps/analyses/batch/batch.hpp"
#include "apps/analyses/sweep/classification.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "apps/edges/io/json.hpp"
#include "apps/edges/io/limits_input.hpp"
#include "limits_filter.hpp"
#include "roots/real_roots.hpp"
#include "test_seed.hpp"

using namespace cuspidal;

namespace {

struct Legs {
  std::vector<double> L2, L3;  // to choose boxes (a double guides, never decides)
  int within = 0;
};

// The unbounded engine at L1 (30 digits), its cusps filtered by the test's own L2 and L3
// (tests/limits_filter.hpp); every cusp's legs at least 1e-30 from every bound.
Legs legs_at(const Geometry& g, const mpq_class& L1, const JointLimits& limits) {
  const cuspidal_test::FilteredCusps f = cuspidal_test::filtered_cusps(g, L1, limits, 30, -30);
  INFO("L1 = " << sweep_number(L1));
  REQUIRE(f.certified);
  INFO("a cusp's leg is within 1e-30 of a bound");
  REQUIRE(f.near_bound == 0);
  return Legs{f.L2, f.L3, f.within};
}

// Every gap is certified, and its count is the independent one just inside both ends of every
// critical value's bracket (and at the ends of L1's range, where the classification counts).
void check_against_engine(const Geometry& g, const Classification& c, const JointLimits& limits) {
  REQUIRE(c.failure.empty());
  for (const auto& gap : c.gaps) {
    REQUIRE(gap.done);
    REQUIRE(gap.certified);
  }
  const mpq_class tiny(1, 1000000000);
  for (size_t k = 0; k < c.critical.size(); ++k) {
    const CriticalValue& cv = c.critical[k];
    CAPTURE(sweep_number(cv.lo), sweep_number(cv.hi));
    const mpq_class width = cv.exact() ? tiny : mpq_class(cv.hi - cv.lo);
    const Gap &below = c.gaps[k], &above = c.gaps[k + 1];
    const mpq_class x = cv.lo - std::min<mpq_class>(width, (cv.lo - below.lo) / 2);
    const mpq_class y = cv.hi + (above.hi ? std::min<mpq_class>(width, (*above.hi - cv.hi) / 2) : width);
    CHECK(legs_at(g, x, limits).within == below.count);
    CHECK(legs_at(g, y, limits).within == above.count);
  }
  for (const auto* end : {&c.low_end, &c.high_end})
    if (*end && (*end)->certified) CHECK(legs_at(g, (*end)->lo, limits).within == (*end)->count);
}

bool has_limit_kind(const Classification& c) {
  for (const auto& cv : c.critical)
    for (const auto& k : cv.kinds)
      if (k.rfind("limit:L2=", 0) == 0 || k.rfind("limit:L3=", 0) == 0) return true;
  return false;
}

Classification classify(const Geometry& g, const mpq_class& from, const std::optional<mpq_class>& to,
                        const JointLimits& limits) {
  ClassificationOptions opt;
  opt.from = from;
  opt.to = to;
  opt.threads = 2;
  opt.limits = limits;
  return classify_over_L1(g, opt, limits_counter(g, CuspOptions{}, limits));
}

// A bound just above the k-th smallest of the values (tests/limits_filter.hpp).
std::string near(const std::vector<double>& v, size_t k) {
  const std::string b = cuspidal_test::bound_above(v, k);
  REQUIRE(!b.empty());
  return b;
}

bool same(const json::Value& x, const json::Value& y) {
  if (x.type != y.type || x.boolean != y.boolean || x.text != y.text || x.array.size() != y.array.size() ||
      x.object.size() != y.object.size())
    return false;
  for (size_t k = 0; k < x.array.size(); ++k)
    if (!same(x.array[k], y.array[k])) return false;
  for (size_t k = 0; k < x.object.size(); ++k)
    if (x.object[k].first != y.object[k].first || !same(x.object[k].second, y.object[k].second)) return false;
  return true;
}

Geometry seeded_design(int index) {
  const auto gen = batch::generate_geometries(2, cuspidal_test::seed(26));
  std::string spec;
  for (const auto& t : gen[size_t(index)].text) spec += (spec.empty() ? "" : ",") + t;
  UNSCOPED_INFO("design " << spec << " (seed " << cuspidal_test::seed(26) << ")");
  return resolve_geometry(spec);
}

}  // namespace

TEST_CASE("design limits: zein2006, L1 in [27.9, 28.3], L2 in [5, 20], L3 in [3.85, 17], a box that cuts the "
          "10-cusp window, agrees with the engine's cusps filtered independently beside every critical value",
          "[design_limits]") {
  const Geometry g = resolve_geometry("zein2006");
  // At L1 = 28.1 the window's three cusps with L3 about 3.8-3.9 lie on both sides of 3.85.
  const JointLimits limits = parse_limits("L1=27.9..28.3,L2=5..20,L3=3.85..17");
  // The window (28.0949, 28.1074) has 10 cusps, not all inside the box.
  const Legs at = legs_at(g, mpq_class(281, 10), limits);
  REQUIRE(at.L2.size() == 10);
  CHECK(at.within > 0);
  CHECK(at.within < 10);
  const Classification c = classify(g, 0, std::nullopt, limits);
  CHECK(c.range_from == mpq_class(279, 10));
  CHECK(c.range_to == mpq_class(283, 10));
  REQUIRE(c.low_end);
  REQUIRE(c.high_end);
  CHECK(std::count(c.low_end->kinds.begin(), c.low_end->kinds.end(), "limit:L1=27.9") == 1);
  CHECK(std::count(c.high_end->kinds.begin(), c.high_end->kinds.end(), "limit:L1=28.3") == 1);
  CHECK(has_limit_kind(c));
  check_against_engine(g, c, limits);
  CHECK(c.certified);
}

TEST_CASE("design limits: two seeded random designs, boxes from their cusps' own legs (L3 only, then L2 and L3) agree "
          "with the engine's cusps filtered independently",
          "[design_limits]") {
  const mpq_class from = 9, to = 13;
  {
    const Geometry g = seeded_design(0);
    const Legs mid = legs_at(g, 11, JointLimits{});
    REQUIRE(mid.L3.size() >= 4);
    // L3 only: about the middle half of the cusps' L3 at L1 = 11.
    const size_t n = mid.L3.size();
    const JointLimits limits = parse_limits("L3=" + near(mid.L3, 0) + ".." + near(mid.L3, n - 2));
    CAPTURE(limits.describe());
    const Classification c = classify(g, from, to, limits);
    CHECK_FALSE(c.low_end);
    CHECK(has_limit_kind(c));
    check_against_engine(g, c, limits);
  }
  {
    const Geometry g = seeded_design(1);
    const Legs mid = legs_at(g, 11, JointLimits{});
    REQUIRE(mid.L2.size() >= 4);
    const size_t n = mid.L2.size();
    const JointLimits limits =
        parse_limits("L2=" + near(mid.L2, 0) + ".." + near(mid.L2, n - 2) + ",L3=" + near(mid.L3, 1) + "..inf");
    CAPTURE(limits.describe());
    const Classification c = classify(g, from, to, limits);
    CHECK(has_limit_kind(c));
    check_against_engine(g, c, limits);
  }
}

TEST_CASE("design limits: a box that excludes every cusp counts 0 everywhere and claims no interval with a cusp",
          "[design_limits]") {
  // zein2006b's cusps have legs below 60 for L1 in [2, 6]; L1's range [3, 5] closes the run.
  const Geometry g = resolve_geometry("zein2006b");
  const JointLimits none = parse_limits("L1=3..5,L2=1000..2000");
  const Classification z = classify(g, 2, mpq_class(6), none);
  CHECK(z.range_from == 3);
  CHECK(z.range_to == 5);
  check_against_engine(g, z, none);
  for (const auto& gap : z.gaps) CHECK(gap.count == 0);
  REQUIRE(z.low_end);
  REQUIRE(z.high_end);
  CHECK(z.low_end->count == 0);
  CHECK(z.high_end->count == 0);
  CHECK(z.within.empty());
  REQUIRE(z.intervals.size() == 1);
  CHECK(z.intervals[0].lo_included);
  CHECK(z.intervals[0].hi_included);
}

TEST_CASE("design limits: --limits 0..inf gives the counts and critical values of a run without limits",
          "[design_limits]") {
  const Geometry g = resolve_geometry("zein2006b");
  ClassificationOptions opt;
  opt.from = 2;
  opt.to = mpq_class(3);
  opt.threads = 2;
  const Classification free = classify_over_L1(g, opt, engine_counter(g, CuspOptions{}));
  opt.limits = parse_limits("0..inf");
  const Classification open = classify_over_L1(g, opt, limits_counter(g, CuspOptions{}, opt.limits));
  REQUIRE(free.failure.empty());
  REQUIRE(free.critical.size() == open.critical.size());
  for (size_t k = 0; k < free.critical.size(); ++k) {
    CHECK(free.critical[k].lo == open.critical[k].lo);
    CHECK(free.critical[k].hi == open.critical[k].hi);
    CHECK(free.critical[k].kinds == open.critical[k].kinds);
  }
  REQUIRE(free.gaps.size() == open.gaps.size());
  for (size_t k = 0; k < free.gaps.size(); ++k) CHECK(free.gaps[k].count == open.gaps[k].count);
  CHECK_FALSE(open.low_end);
  CHECK_FALSE(open.high_end);
  // The JSON: the same but for the limits' own keys.
  std::string a, b;
  write_classification_json(&a, free, g, "sweep", opt);
  write_classification_json(&b, open, g, "sweep", opt);
  const json::Value x = json::parse(a), y = json::parse(b);
  CHECK(x.find("limits") == nullptr);
  CHECK(y.find("limits") != nullptr);
  CHECK(y.find("cusps_within_limits") != nullptr);
  for (const char* key : {"intervals", "critical_values", "gaps", "certified", "critical_polynomials", "from", "to"}) {
    CAPTURE(key);
    CHECK(same(*x.find(key), *y.find(key)));
  }
}
