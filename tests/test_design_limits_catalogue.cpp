// Certified means never contradicted, with joint limits (issue 26): every count `design --limits`
// claims is checked against an independent route at points the classification did not use: the
// unbounded slice engine's cusps (compute_cusps, no limits, 60 digits) filtered by the test's own
// L2 and L3 of each cusp, evaluated from its (theta1, alpha) in 256-bit MPFR
// (tests/limits_filter.hpp). The points are those of tests/test_design_consistency.cpp
// (tests/classification_probes.hpp): the thirds of the first and last gaps of each interval, its
// included ends, every rational critical value it claims, and the ends of L1's joint range.
// Skipped, and counted: points where the engine is uncertified, or a cusp's leg is within 1e-40 (and
// what the angles' enclosures allow) of a bound, which this route cannot tell (the exact
// judgement's own tests are tests/test_cusp_limits.cpp and the last test case below).
//
// The designs: every class of the special catalogue (tests/special_catalogue.hpp) over L1 in [3, 20]:
// the first design of each class, and a second (another triangle) of the similar and the flat
// collinear classes, whose runs take 1-3 s; the mirror-similar, mirror-congruent and collinear ones
// take 10-25 s each (three boxes, about 100-250 claims), so one each keeps the test near 30 s of
// CPU; the unbounded classification's own test (test_design_consistency.cpp) runs the whole
// catalogue. The congruent design claims nothing (all its cusps lie on removed factors), and must
// not. Then three seeded designs 1e-9 to 1e-3 away from the catalogue over [4, 16], one box each in
// turn (one costs 3 to 25 s), under a time budget (what it stops is undecided, never claimed).
// The boxes come from each design's own unbounded cusps at one L1 (their bounds fall between the
// cusps' distinct L2 or L3 values, so they cut the set as L1 moves): L2 only; L2 and L3; L2, L3 and
// L1's range restricted to [L1 - 3, L1 + 4] too (its ends are then critical values).
#include <catch2/catch.hpp>

#include <map>
#include <random>

#include "algebra/exact_number.hpp"
#include "apps/analyses/engine/cusp_limits.hpp"
#include "apps/analyses/sweep/classification.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "apps/edges/io/limits_input.hpp"
#include "classification_probes.hpp"
#include "kinematics/scaled_slice.hpp"
#include "limits_filter.hpp"
#include "special_catalogue.hpp"

using namespace cuspidal;
using namespace cuspidal_test;

namespace {

constexpr int kEngineDigits = 60;
constexpr long kCloseness = -40;

struct Tally {
  long compared = 0, engine_uncertified = 0, near_bound = 0, unclaimed = 0, boxes = 0;
  void add(const Tally& t) {
    compared += t.compared, engine_uncertified += t.engine_uncertified, near_bound += t.near_bound;
    unclaimed += t.unclaimed, boxes += t.boxes;
  }
};

Classification classify(const Geometry& g, const mpq_class& from, const std::optional<mpq_class>& to,
                        const JointLimits& limits, double timeout_s = 0) {
  ClassificationOptions opt;
  opt.from = from;
  opt.to = to;
  opt.threads = 2;
  opt.limits = limits;
  opt.timeout_s = timeout_s;
  return classify_over_L1(g, opt, limits_counter(g, CuspOptions{}, limits));
}

// Every claim of c at the probe points against the filtered engine.
Tally check_claims(const Geometry& g, const Classification& c, const JointLimits& limits) {
  Tally t;
  ++t.boxes;
  if (!c.failure.empty()) {
    // Nothing claimed, and said why.
    CHECK_FALSE(c.certified);
    CHECK(c.intervals.empty());
    return t;
  }
  // Every uncertified interval says why; every undecided critical value too.
  for (const auto& iv : c.intervals) {
    if (iv.certified) continue;
    bool has_reason = false;
    for (size_t k : iv.gaps) has_reason = has_reason || !c.gaps[k].reasons.empty();
    CHECK(has_reason);
  }
  for (const auto& cv : c.critical)
    if (!cv.certified) CHECK_FALSE(cv.reason.empty());
  const AdmissibleL1 window = admissible_L1(g);
  for (const auto& x : all_probe_points(c)) {
    const int claimed = claimed_count(c, x);
    if (claimed < 0) {
      ++t.unclaimed;
      continue;
    }
    if (x <= 0 || x < window.lo || x > window.hi) continue;
    const FilteredCusps f = filtered_cusps(g, x, limits, kEngineDigits, kCloseness);
    if (!f.certified) {
      ++t.engine_uncertified;
      continue;
    }
    if (f.near_bound > 0) {
      ++t.near_bound;
      continue;
    }
    CAPTURE(sweep_number(x), limits.describe());
    CHECK(f.within == claimed);
    ++t.compared;
  }
  return t;
}

// The design's own cusps at the first of a few L1 where the engine certifies at least two (or one):
// the L1 and their legs. None: no such slice.
struct Source {
  mpq_class L1;
  FilteredCusps cusps;
};
std::optional<Source> source_slice(const Geometry& g) {
  std::optional<Source> one;
  for (const char* L1 : {"11", "7", "15", "4", "21"}) {
    const mpq_class x(L1);
    FilteredCusps f = filtered_cusps(g, x, JointLimits{}, 20, -15);
    if (!f.certified || f.L2.empty()) continue;
    if (f.L2.size() >= 2) return Source{x, f};
    if (!one) one = Source{x, f};
  }
  return one;
}

// The three boxes from the source slice's legs: the bounds just above the smallest and the
// next-to-largest distinct value (only above the smallest when there are fewer than three).
std::vector<JointLimits> boxes_from(const Source& s) {
  const auto range = [&](const std::vector<double>& v) {
    const size_t n = distinct_values(v).size();
    const std::string lo = bound_above(v, 0);
    const std::string hi = n >= 3 ? bound_above(v, n - 2) : "inf";
    if (lo.empty() || hi.empty()) return std::string();
    return lo + ".." + hi;
  };
  const std::string L2 = range(s.cusps.L2), L3 = range(s.cusps.L3);
  std::vector<JointLimits> out;
  if (!L2.empty()) out.push_back(parse_limits("L2=" + L2));
  if (!L2.empty() && !L3.empty()) {
    out.push_back(parse_limits("L2=" + L2 + ",L3=" + L3));
    const mpq_class lo = s.L1 - 3, hi = s.L1 + 4;
    out.push_back(parse_limits("L1=" + exact_string(lo) + ".." + exact_string(hi) + ",L2=" + L2 + ",L3=" + L3));
  }
  return out;
}

// The boxes of the design in turn (all three, or only the one of index `only`); under a time
// budget (timeout_s > 0 per box), the boxes after one that was stopped are not run.
Tally check_design(const Geometry& g, const mpq_class& from, const mpq_class& to, double timeout_s = 0,
                   std::optional<size_t> only = std::nullopt) {
  Tally all;
  const std::optional<Source> s = source_slice(g);
  if (!s) return all;
  const std::vector<JointLimits> boxes = boxes_from(*s);
  for (size_t k = 0; k < boxes.size(); ++k) {
    if (only && k != *only) continue;
    const JointLimits& limits = boxes[k];
    CAPTURE(limits.describe());
    const Classification c = classify(g, from, to, limits, timeout_s);
    if (c.stopped_by_time) CHECK_FALSE(c.certified);
    all.add(check_claims(g, c, limits));
    if (c.stopped_by_time) break;
  }
  return all;
}

// The first design of each class; a second (another triangle) of the classes whose runs are short:
// the similar ones and the collinear bases with a flat platform.
std::vector<const CatalogueDesign*> catalogue_subset() {
  std::vector<const CatalogueDesign*> out;
  std::map<SpecialClass, int> taken;
  for (const auto& d : kCatalogue) {
    const bool cheap = d.kind == SpecialClass::Similar || d.kind == SpecialClass::CollinearFlat;
    const int want = cheap ? 2 : 1;
    if (taken[d.kind] >= want) continue;
    if (taken[d.kind] == 1 && (&d - kCatalogue) % 3 != 0) continue;
    ++taken[d.kind];
    out.push_back(&d);
  }
  return out;
}

}  // namespace

TEST_CASE("design limits catalogue: every class of the special catalogue, boxes from its own cusps, every claim "
          "against the unbounded engine filtered independently",
          "[design_limits][catalogue]") {
  Tally all;
  std::map<SpecialClass, long> compared_per_class;
  for (const CatalogueDesign* d : catalogue_subset()) {
    CAPTURE(d->spec);
    const Geometry g = resolve_geometry(d->spec);
    const Tally t = check_design(g, 3, 20);
    compared_per_class[d->kind] += t.compared;
    all.add(t);
    // All its cusps lie on removed factors and on the line alpha = pi: the classification claims
    // nothing (check_claims: a failure, no interval), with or without limits.
    if (d->kind == SpecialClass::Congruent) CHECK(t.compared == 0);
  }
  CAPTURE(all.compared, all.engine_uncertified, all.near_bound, all.unclaimed, all.boxes);
  // Every class with cusps is compared (the congruent one claims nothing).
  for (SpecialClass k : {SpecialClass::Similar, SpecialClass::MirrorSimilar, SpecialClass::MirrorCongruent,
                         SpecialClass::Collinear, SpecialClass::CollinearFlat}) {
    CAPTURE(int(k));
    CHECK(compared_per_class[k] >= 10);
  }
  CHECK(all.compared >= 200);
}

TEST_CASE("design limits catalogue: seeded designs 1e-9 to 1e-3 away from the catalogue", "[design_limits][catalogue]") {
  // A nearly special design's classification costs 3 to 25 s (its norms' coefficients grow with
  // the distance's digits): each design gets one of the three boxes in turn, under a time budget.
  std::mt19937 rng(2026);
  Tally all;
  int designs = 0;
  while (designs < 3) {
    const auto& d = kCatalogue[rng() % std::size(kCatalogue)];
    const int e = 3 + int(rng() % 7);       // 10^-3 ... 10^-9
    const int coordinate = int(rng() % 6);  // which of a2, a3x, a3y, d1, d2, d3
    if (d.kind == SpecialClass::Congruent) continue;  // claims nothing (the catalogue test has one)
    GeometryInput in = resolve_geometry(d.spec).input();
    mpz_class ten;
    mpz_ui_pow_ui(ten.get_mpz_t(), 10, e);
    in.text[coordinate] = mpq_class(parse_exact_number(in.text[coordinate], "test") + mpq_class(1) / ten).get_str();
    std::optional<Geometry> moved;
    try {
      moved = Geometry::from_strings(in);
    } catch (const InputError&) {
      continue;  // e.g. a platform pushed past flat
    }
    CAPTURE(d.spec, coordinate, e);
    const Tally t = check_design(*moved, 4, 16, 20, size_t(designs % 3));
    all.add(t);
    ++designs;
  }
  CAPTURE(all.compared, all.engine_uncertified, all.near_bound, all.unclaimed, all.boxes);
  // At least one design's run ends within its budget even on a loaded machine (about 50 claims
  // otherwise).
  CHECK(all.compared >= 10);
}

namespace {

// The box with every finite bound > 0 moved by `by` outward (by > 0) or inward (by < 0).
JointLimits moved_box(JointLimits box, const mpq_class& by) {
  for (int i = 1; i <= 2; ++i) {
    auto& r = box.leg[size_t(i)];
    if (!r) continue;
    if (r->lo > 0) r->lo -= by;
    if (r->hi) *r->hi += by;
  }
  return box;
}

}  // namespace

TEST_CASE("design limits catalogue: a cusp exactly on a bound at a rational critical value is counted as cusps "
          "--limits counts it, inside the closed range",
          "[design_limits][catalogue]") {
  struct OnBound {
    const char* spec;
    int L1;
    const char* box;
  };
  // docs/limits.md, "Decided equalities": the aligned cusp of a flat platform on a collinear base
  // (L2 = 2 at L1 = 8); a similar design's cusp at t1 = -2/3, alpha = 0 (L2 = 12 and L3 = 13, both
  // bounds on it); an isosceles similar design's cusp at t1 = -2/11 (L2 = 2.2, L3 = 6 at L1 = 5 and
  // 6.6, 18 at L1 = 15, upper and lower bounds); the mirror-congruent design's two cusps with L2 = 7.
  const OnBound cases[] = {
      {"12,5,0,6,4,2", 8, "L2=2..30"},
      {"26,288/13,120/13,13,5,12", 5, "L2=12..30,L3=13..40"},
      {"12,6,8,6,5,5", 5, "L2=2.2..20,L3=0..6"},
      {"12,6,8,6,5,5", 15, "L2=0..6.6,L3=18..40"},
      {"6,3,-4,6,5,5", 7, "L2=7..30"},
  };
  const mpq_class apart("1/1000000000000000000000000000000");  // 1e-30
  for (const auto& k : cases) {
    CAPTURE(k.spec, k.L1, k.box);
    const Geometry g = resolve_geometry(k.spec);
    const JointLimits box = parse_limits(k.box);
    const mpq_class c = k.L1;
    // The test's own count: the engine's unbounded cusps, legs in MPFR, against the box moved 1e-30
    // outward (the cusp on the bound inside) and inward (outside): the two differ, so a cusp is
    // on a bound to 1e-30, and the closed range holds it.
    const FilteredCusps wide = filtered_cusps(g, c, moved_box(box, apart), kEngineDigits, kCloseness);
    const FilteredCusps narrow = filtered_cusps(g, c, moved_box(box, -apart), kEngineDigits, kCloseness);
    REQUIRE(wide.certified);
    REQUIRE(wide.near_bound == 0);
    REQUIRE(narrow.near_bound == 0);
    CHECK(narrow.within < wide.within);
    // What `cusps --limits` computes at that L1.
    const BoundedCuspReport slice = compute_cusps_within_limits(g, c, exact_string(c), CuspOptions{}, box);
    REQUIRE(slice.report.certified);
    REQUIRE(slice.limits.decided());
    CHECK(slice.limits.count_within == wide.within);
    // The classification: c is an exact critical value of a limit kind, counted there.
    const Classification cl = classify(g, c - 1, mpq_class(c + 1), box);
    REQUIRE(cl.failure.empty());
    const CriticalValue* at = nullptr;
    for (const auto& cv : cl.critical)
      if (cv.exact() && cv.lo == c) at = &cv;
    REQUIRE(at != nullptr);
    CAPTURE(at->kinds);
    CHECK(std::any_of(at->kinds.begin(), at->kinds.end(),
                      [](const std::string& kind) { return kind.rfind("limit:L", 0) == 0; }));
    REQUIRE(at->evaluated);
    CHECK(at->certified);
    CHECK(at->count == slice.limits.count_within);
    CHECK(claimed_count(cl, c) == slice.limits.count_within);
    // With L1's range ending there, the end is counted the same way.
    JointLimits ending = box;
    ending.leg[0] = LegRange{c, mpq_class(c + 1), exact_string(c), exact_string(c + 1)};
    const Classification from_c = classify(g, 0, std::nullopt, ending);
    REQUIRE(from_c.low_end);
    CHECK(from_c.low_end->certified);
    CHECK(from_c.low_end->count == slice.limits.count_within);
    CHECK(claimed_count(from_c, c) == slice.limits.count_within);
  }
}
