// Special designs (issue 10): each class is checked against routes that share no cusp condition
// with the engine's default one (Whitney's pose map, the interval box solver).
#include <catch2/catch.hpp>

#include "apps/analyses/engine/cusp_engine.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "roots/box_cusps.hpp"
#include "roots/direct_kinematics.hpp"
#include "special_catalogue.hpp"

#include <cmath>

using namespace cuspidal;
using namespace cuspidal_test;

namespace {

// The paper's route and Whitney's route at one slice: both certified, the same count.
int both_routes_count(const Geometry& g, int L1) {
  CuspOptions paper, whitney;
  paper.route = RouteChoice::Paper;
  whitney.route = RouteChoice::Whitney;
  const CuspReport a = compute_cusps(g, L1, std::to_string(L1), paper);
  const CuspReport b = compute_cusps(g, L1, std::to_string(L1), whitney);
  REQUIRE(a.certified);
  REQUIRE(b.certified);
  CHECK(a.count() == b.count());
  return a.count();
}

// The box solver's count at one slice, or -1 when it does not complete. Its box limit decides,
// not the clock (the time budget is only a safety net), so the outcome does not depend on load.
int box_count(const Geometry& g, int L1) {
  BoxCuspOptions bo;
  bo.max_boxes = 100000;
  bo.time_budget_ms = 600000;
  const BoxCuspResult box = box_cusps(g, mpq_class(L1), mpq_class(L1), bo);
  return box.complete ? int(box.cusps.size()) : -1;
}

}  // namespace

TEST_CASE("special designs: a collinear base is a 3-RPR design, certified by both routes and the box solver") {
  // A3 between, left of and right of A1 A2 on the x-axis; platforms of different shapes.
  const char* designs[] = {"12,5,0,6,4,5", "10,-3,0,5,4,4", "12,15,0,6,4,5", "15,7,0,9,8,6"};
  int box_checked = 0;
  for (const char* spec : designs) {
    const Geometry g = resolve_geometry(spec);
    for (int L1 : {4, 9, 15}) {
      CAPTURE(spec, L1);
      const int n = both_routes_count(g, L1);
      const int box = box_count(g, L1);
      if (box >= 0) {
        ++box_checked;
        CHECK(box == n);
      }
    }
  }
  CHECK(box_checked >= 6);
}

TEST_CASE("special designs: coincident base points are refused, naming the field") {
  for (const char* spec : {"12,0,0,6,4,5", "12,12,0,6,4,5"}) {
    CAPTURE(spec);
    CHECK_THROWS_AS(resolve_geometry(spec), InputError);
  }
}

namespace {
bool has_component(const CuspReport& r, const std::string& equation) {
  for (const auto& c : r.special_components)
    if (c.equation == equation) return true;
  return false;
}
}  // namespace

TEST_CASE("special designs: a base directly similar to the platform: the lines alpha = 0 and alpha = pi are named, "
          "and the cusps are those of designs 1e-6 away (less the ones that tend to L2 = 0 or L3 = 0)") {
  auto d = [](const Arb& x) { return arf_get_d(arb_midref(x.get()), ARF_RND_NEAR); };
  // 3-4-5 and 5-12-13 platforms on bases 4 and 2 times larger, same orientation; and a nudge.
  // And an isosceles platform 6-5-5 on a base twice as large.
  const std::pair<const char*, const char*> designs[] = {{"20,64/5,48/5,5,3,4", "20,12.800001,9.6,5,3,4"},
                                                         {"26,288/13,120/13,13,5,12", "26,22.153847,9.230769,13,5,12"},
                                                         {"12,6,8,6,5,5", "12,6,8.000001,6,5,5"}};
  for (const auto& [spec, nudged] : designs) {
    const Geometry g = resolve_geometry(spec), h = resolve_geometry(nudged);
    for (int L1 : {5, 9, 15}) {
      CAPTURE(spec, L1);
      const CuspReport r = compute_cusps(g, L1, std::to_string(L1), CuspOptions{});
      REQUIRE(has_component(r, "alpha = 0"));
      REQUIRE(has_component(r, "alpha = pi"));
      for (const auto& c : r.special_components) CHECK(c.decided);
      REQUIRE(r.certified);
      // Each distinct reason once (none here), and a nearby generic design as the independent route.
      const CuspReport n = compute_cusps(h, L1, std::to_string(L1), CuspOptions{});
      REQUIRE(n.certified);
      int kept = 0;
      for (const auto& c : n.cusps) kept += std::min(d(c.L2), d(c.L3)) > 0.05;
      CHECK(r.count() == kept);
      for (const auto& c : r.cusps) {
        bool close = false;
        for (const auto& e : n.cusps) close = close || (std::abs(d(c.L2) - d(e.L2)) < 1e-3 && std::abs(d(c.L3) - d(e.L3)) < 1e-3);
        CHECK(close);
      }
    }
  }
  // Why a crossing of the rest with a line is a cusp point: the direct kinematics at the crossing
  // of the 3-4-5 design at L1 = 9 (t1 = -1/2, alpha = 0: L2 = 12, L3 = 15, exact) has one pose
  // where four solutions meet (at least three).
  const DkResult dk = direct_kinematics(resolve_geometry("20,64/5,48/5,5,3,4"), 9, 12, 15);
  REQUIRE(dk.certified);
  REQUIRE(dk.poses.size() == 1);
  CHECK(dk.poses[0].multiplicity == 4);
}

namespace {
double mid(const Arb& x) { return arf_get_d(arb_midref(x.get()), ARF_RND_NEAR); }

// Every cusp of `exact` has a cusp of `near` within tol in (L2, L3); the cusps of `near` left
// over all lie within tol of `gather` (a joint point where the cusps of nearby designs gather).
void nearby_design_agrees(const CuspReport& exact, const CuspReport& near, double gather_L2, double gather_L3,
                          double tol) {
  std::vector<bool> used(near.cusps.size(), false);
  for (const auto& c : exact.cusps) {
    bool found = false;
    for (size_t k = 0; k < near.cusps.size() && !found; ++k)
      if (!used[k] && std::abs(mid(c.L2) - mid(near.cusps[k].L2)) < tol &&
          std::abs(mid(c.L3) - mid(near.cusps[k].L3)) < tol)
        used[k] = found = true;
    CHECK(found);
  }
  for (size_t k = 0; k < near.cusps.size(); ++k)
    if (!used[k]) {
      CHECK(std::abs(mid(near.cusps[k].L2) - gather_L2) < tol);
      CHECK(std::abs(mid(near.cusps[k].L3) - gather_L3) < tol);
    }
}
}  // namespace

TEST_CASE("special designs: a congruent base: the line alpha = 0 is a self-motion at the joint point (L1, L1, L1), "
          "named and not counted, and the other cusps are certified and are the limits of a nearby design's") {
  const std::pair<const char*, const char*> designs[] = {{"5,16/5,12/5,5,3,4", "5.000001,3.2,2.4,5,3,4"},
                                                         {"6,3,4,6,5,5", "6,3,4.000001,6,5,5"},
                                                         {"13,144/13,60/13,13,5,12", "13,11.076924,4.615385,13,5,12"}};
  for (const auto& [spec, nudged] : designs) {
    const Geometry g = resolve_geometry(spec), h = resolve_geometry(nudged);
    for (int L1 : {5, 9, 15}) {
      CAPTURE(spec, L1);
      const CuspReport r = compute_cusps(g, L1, std::to_string(L1), CuspOptions{});
      REQUIRE(r.certified);
      bool self_motion = false;
      for (const auto& c : r.special_components)
        if (c.equation == "alpha = 0") {
          self_motion = c.self_motion_L == std::to_string(L1) && c.decided && c.cusps_on_it == 0;
        }
      CHECK(self_motion);
      // The self-motion checked from outside the engine: the direct kinematics at (L1, L1, L1)
      // is not a finite set of poses.
      CHECK(direct_kinematics(g, L1, L1, L1).count == -1);
      // Whitney's route has no special-line step: the nearby generic design is the check.
      const CuspReport n = compute_cusps(h, L1, std::to_string(L1), CuspOptions{});
      REQUIRE(n.certified);
      nearby_design_agrees(r, n, L1, L1, 1e-3);
    }
  }
}

TEST_CASE("special designs: a collinear base with a flat platform: the cusp points are the aligned configurations "
          "(rank 0), exactly where an independent formula puts them, with four solutions meeting in the direct "
          "kinematics, and the limits of a nearby design's cusps") {
  // A3 between, right of and left of A1 A2; B3 between B1 and B2 or beyond one of them.
  const std::pair<const char*, const char*> designs[] = {
      {"12,5,0,6,4,2", "12,5,0.000001,6,4,2"}, {"12,15,0,7,4,3", "12,15,0.000001,7,4,3"},
      {"10,-3,0,5,2,3", "10,-3,0.000001,5,2,3"}, {"9,4,0,9,4,5", "9,4,0.000001,9,4,5"},
      {"20,8,0,3,1,2", "20,8,0.000001,3,1,2"}};
  for (const auto& [spec, nudged] : designs) {
    const Geometry g = resolve_geometry(spec), h = resolve_geometry(nudged);
    // 9 puts L3 = 0 at one aligned configuration of the design 9,4,0,9,4,5: that one is not a cusp.
    for (int L1 : {4, 9, 13}) {
      CAPTURE(spec, L1);
      // B1 = (c1 L1, 0), B2 = B1 + ca (d1, 0), B3 = B1 + ca (p, 0) with c1, ca = +-1.
      std::vector<std::pair<mpq_class, mpq_class>> aligned, all_aligned;
      for (int c1 : {1, -1})
        for (int ca : {1, -1}) {
          const mpq_class L2 = abs(c1 * mpq_class(L1) + ca * g.d1() - g.a2());
          const mpq_class L3 = abs(c1 * mpq_class(L1) + ca * g.p() - g.a3x());
          all_aligned.push_back({L2, L3});
          if (L2 > 0 && L3 > 0) aligned.push_back({L2, L3});  // a zero leg is not a cusp (paper Sec. IV)
        }
      const CuspReport r = compute_cusps(g, L1, std::to_string(L1), CuspOptions{});
      REQUIRE(r.certified);
      REQUIRE(r.count() == int(aligned.size()));
      for (const auto& [L2, L3] : aligned) {
        bool listed = false;
        for (const auto& c : r.cusps)
          listed = listed || (c.rank_zero && arb_contains(c.L2.get(), ball(L2, 128).get()) &&
                              arb_contains(c.L3.get(), ball(L3, 128).get()));
        CHECK(listed);
        // The direct kinematics (its own exact elimination) has a pose where at least four
        // solutions meet there: at least three, a cusp point.
        const DkResult dk = direct_kinematics(g, L1, L2, L3);
        REQUIRE(dk.certified);
        int top = 0;
        for (const auto& pose : dk.poses) top = std::max(top, pose.multiplicity);
        CHECK(top >= 4);
      }
      if (L1 == 9) {
        // The nearby generic design's cusps all gather at the aligned joint points (also at one
        // with a zero leg, which the exact design does not count).
        const CuspReport n = compute_cusps(h, L1, std::to_string(L1), CuspOptions{});
        REQUIRE(n.certified);
        for (const auto& c : n.cusps) {
          bool close = false;
          for (const auto& [L2, L3] : all_aligned)
            close = close || (std::abs(mid(c.L2) - L2.get_d()) < 1e-3 && std::abs(mid(c.L3) - L3.get_d()) < 1e-3);
          CHECK(close);
        }
        for (const auto& [L2, L3] : aligned) {
          bool close = false;
          for (const auto& c : n.cusps)
            close = close || (std::abs(mid(c.L2) - L2.get_d()) < 1e-3 && std::abs(mid(c.L3) - L3.get_d()) < 1e-3);
          CHECK(close);
        }
      }
    }
  }
}

TEST_CASE("special designs: a base congruent to the mirrored platform (double fibers, paired cusps) is certified "
          "and agrees with Whitney's route") {
  const Geometry g = resolve_geometry("5,16/5,-12/5,5,3,4");
  for (int L1 : {1, 5, 9}) {
    CAPTURE(L1);
    const int n = both_routes_count(g, L1);
    const CuspReport r = compute_cusps(g, L1, std::to_string(L1), CuspOptions{});
    // The design is its own inverse up to a reflection: cusps come in pairs over one joint point.
    CHECK(r.joint_points < n);
  }
}

TEST_CASE("special designs perturbed by 1e-6 are certified, and agree with the box solver wherever it completes") {
  // Similar (3-4-5 x4, 5-12-13 x2), congruent, collinear base with a flat platform: each nudged.
  const char* designs[] = {"20,12.800001,9.6,5,3,4", "20.000001,12.8,9.6,5,3,4", "26,22.153847,9.230769,13,5,12",
                           "5,3.2,2.400001,5,3,4",   "5,3.200001,2.4,5,3,4",     "12,5,0.000001,6,4,2",
                           "12,5,0,5.999999,4,2"};
  int box_checked = 0;
  for (const char* spec : designs) {
    const Geometry g = resolve_geometry(spec);
    for (int L1 : {5, 9, 15}) {
      CAPTURE(spec, L1);
      const CuspReport r = compute_cusps(g, L1, std::to_string(L1), CuspOptions{});
      CHECK(r.certified);
      const int box = box_count(g, L1);
      if (box >= 0) {
        ++box_checked;
        CHECK(box == r.count());
      }
    }
  }
  CHECK(box_checked >= 8);
}

TEST_CASE("special designs: a base similar to the mirrored platform has no special line and is certified by both routes") {
  for (const char* spec : {"20,64/5,-48/5,5,3,4", "12,6,-8,6,5,5", "26,288/13,-120/13,13,5,12"}) {
    const Geometry g = resolve_geometry(spec);
    for (int L1 : {4, 9, 15}) {
      CAPTURE(spec, L1);
      both_routes_count(g, L1);
      CHECK(compute_cusps(g, L1, std::to_string(L1), CuspOptions{}).special_components.empty());
    }
  }
}

namespace {


// A fiber point of a removed factor over an irrational t1 whose condition's ball holds 0 is not
// yet a common root: it was "confirmed" at 128 bits beside a second candidate 1e-12 away, and the
// paper's route listed 7 cusps here. Whitney's route (its own curve and condition) and the paper's
// route must now agree point for point: 6 cusps.
TEST_CASE("special designs: a removed factor's fiber point is a cusp only where it is a common root for sure") {
  const Geometry g = resolve_geometry("12,6.001,8,6,5,5");
  const std::string L1_text = "5.000600031998080952754955893736";
  const mpq_class L1 = parse_exact_number(L1_text, "L1");
  CuspOptions paper, whitney;
  paper.route = RouteChoice::Paper;
  whitney.route = RouteChoice::Whitney;
  const CuspReport a = compute_cusps(g, L1, L1_text, paper);
  const CuspReport b = compute_cusps(g, L1, L1_text, whitney);
  REQUIRE(a.certified);
  REQUIRE(b.certified);
  CHECK(a.count() == 6);
  REQUIRE(a.count() == b.count());
  for (const auto& c : a.cusps) {
    bool found = false;
    for (const auto& e : b.cusps)
      found = found || (arb_overlaps(c.theta1.get(), e.theta1.get()) && arb_overlaps(c.alpha.get(), e.alpha.get()));
    CAPTURE(mid(c.theta1), mid(c.alpha));
    CHECK(found);
  }
}

// The design moved 1e-6 off its class: a3y for a collinear base, a3x otherwise.
Geometry nudged(const Geometry& g) {
  GeometryInput in = g.input();
  const bool collinear = g.a3y() == 0;
  mpq_class v = (collinear ? g.a3y() : g.a3x()) + mpq_class(1, 1000000);
  in.text[collinear ? 2 : 1] = v.get_str();
  return Geometry::from_strings(in);
}

// The catalogue's checks for one design: every slice certified, then the class's independent route.
void check_catalogue_design(const CatalogueDesign& d) {
  const Geometry g = resolve_geometry(d.spec);
  const Geometry h = nudged(g);
  for (int L1 : {4, 9, 15}) {
    CAPTURE(d.spec, L1);
    const CuspReport r = compute_cusps(g, L1, std::to_string(L1), CuspOptions{});
    REQUIRE(r.certified);
    switch (d.kind) {
      case SpecialClass::MirrorSimilar:
      case SpecialClass::MirrorCongruent:
      case SpecialClass::Collinear:
        // No special line: Whitney's route (its own curve and condition) gives the same count.
        CHECK(r.special_components.empty());
        CHECK(both_routes_count(g, L1) == r.count());
        break;
      case SpecialClass::Similar:
        CHECK(has_component(r, "alpha = 0"));
        CHECK(has_component(r, "alpha = pi"));
        for (const auto& c : r.special_components) CHECK(c.decided);
        break;
      case SpecialClass::Congruent:
        CHECK(has_component(r, "alpha = 0"));
        break;
      case SpecialClass::CollinearFlat: {
        int aligned = 0;
        for (int c1 : {1, -1})
          for (int ca : {1, -1})
            aligned += abs(c1 * mpq_class(L1) + ca * g.d1() - g.a2()) > 0 && abs(c1 * mpq_class(L1) + ca * g.p() - g.a3x()) > 0;
        CHECK(r.count() == aligned);
        for (const auto& c : r.cusps) CHECK(c.rank_zero);
        break;
      }
    }
    if (L1 != 9) continue;
    // The design 1e-6 away is generic and certified; each of the exact design's cusps has one of
    // its cusps within 1e-3. Its other cusps tend to where the exact design has a degenerate
    // point: a zero leg, the self-motion point (L1, L1) of a congruent base, or a rank-0 point.
    const CuspReport n = compute_cusps(h, L1, std::to_string(L1), CuspOptions{});
    REQUIRE(n.certified);
    std::vector<bool> used(n.cusps.size(), false);
    for (const auto& c : r.cusps) {
      bool found = false;
      for (size_t k = 0; k < n.cusps.size() && !found; ++k)
        if (!used[k] && std::abs(mid(c.L2) - mid(n.cusps[k].L2)) < 1e-3 && std::abs(mid(c.L3) - mid(n.cusps[k].L3)) < 1e-3)
          used[k] = found = true;
      // A rank-0 point gathers several nearby cusps: one match is enough, the rest below.
      if (!found && c.rank_zero)
        for (const auto& e : n.cusps) found = found || (std::abs(mid(c.L2) - mid(e.L2)) < 1e-3 && std::abs(mid(c.L3) - mid(e.L3)) < 1e-3);
      CHECK(found);
    }
    for (size_t k = 0; k < n.cusps.size(); ++k) {
      if (used[k]) continue;
      const double L2 = mid(n.cusps[k].L2), L3 = mid(n.cusps[k].L3);
      bool degenerate = std::min(L2, L3) < 0.05;
      if (d.kind == SpecialClass::Congruent) degenerate = degenerate || (std::abs(L2 - L1) < 1e-3 && std::abs(L3 - L1) < 1e-3);
      for (const auto& c : r.cusps)
        degenerate = degenerate || (c.rank_zero && std::abs(mid(c.L2) - L2) < 1e-3 && std::abs(mid(c.L3) - L3) < 1e-3);
      CAPTURE(L2, L3);
      CHECK(degenerate);
    }
  }
}

}  // namespace

TEST_CASE("special designs catalogue: similar bases, certified at three slices and the limits of a design 1e-6 away") {
  for (const auto& d : kCatalogue)
    if (d.kind == SpecialClass::Similar || d.kind == SpecialClass::MirrorSimilar) check_catalogue_design(d);
}

TEST_CASE("special designs catalogue: congruent and mirror-congruent bases, certified at three slices and the limits "
          "of a design 1e-6 away") {
  for (const auto& d : kCatalogue)
    if (d.kind == SpecialClass::Congruent || d.kind == SpecialClass::MirrorCongruent) check_catalogue_design(d);
}

TEST_CASE("special designs catalogue: collinear bases, with proper and flat platforms, certified at three slices and "
          "the limits of a design 1e-6 away") {
  for (const auto& d : kCatalogue)
    if (d.kind == SpecialClass::Collinear || d.kind == SpecialClass::CollinearFlat) check_catalogue_design(d);
}


