// The certified "no cusp event" proof (roots/box_transitions) on zein2006: it proves intervals
// where the count is constant, refuses intervals that contain a birth/death of a cusp pair, and
// says proved = false when its budget runs out. See docs/box-solver.md.
#include <catch2/catch.hpp>

#include <string>

#include "roots/box_cusps.hpp"
#include "roots/box_transitions.hpp"

using namespace cuspidal;

namespace {

Geometry zein2006() { return Geometry::from_strings(GeometryInput{{"15.91", "0", "10", "17.04", "16.54", "20.84"}}); }

mpq_class q(long num, long den) {
  mpq_class r(num, den);
  r.canonicalize();
  return r;
}

int count_at(const Geometry& g, const mpq_class& L1) {
  BoxCuspResult r = box_cusps(g, L1, L1);
  REQUIRE(r.complete);
  return int(r.cusps.size());
}

}  // namespace

TEST_CASE("transitions: zein2006 has no cusp event on [10, 10.9] and on [10.91, 12]", "[transitions]") {
  const Geometry g = zein2006();
  for (auto iv : {std::make_pair(q(10, 1), q(109, 10)), std::make_pair(q(1091, 100), q(12, 1))}) {
    TransitionProof p = prove_no_cusp_events(g, iv.first, iv.second);
    INFO(p.why);
    CHECK(p.proved);
    CHECK(p.why.empty());
    CHECK(p.excluded_J > 0);  // the cusp curve itself is crossed: J does real work
    CHECK(count_at(g, iv.first) == 6);
    CHECK(count_at(g, iv.second) == 6);
  }
}

TEST_CASE("transitions: [10, 12] is NOT proved: a pair of cusps lives briefly near L1 = 10.905665", "[transitions]") {
  // The sampled sweep sees 6 cusps throughout [10, 12], but a pair is born and dies inside
  // (10.905663, 10.905667); the proof must stop there.
  const Geometry g = zein2006();
  CHECK(count_at(g, q(10905663, 1000000)) == 6);
  CHECK(count_at(g, q(10905665, 1000000)) == 8);
  CHECK(count_at(g, q(10905667, 1000000)) == 6);
  TransitionProof p = prove_no_cusp_events(g, q(10, 1), q(12, 1));
  CHECK_FALSE(p.proved);
  REQUIRE(p.has_event);
  CHECK(p.event_L1_lo < 10.905667);
  CHECK(p.event_L1_hi > 10.905663);
  CHECK(p.why.find("cusp event") != std::string::npos);
}

TEST_CASE("transitions: an interval containing the 6 -> 8 transition at 26.78638087 is not proved", "[transitions]") {
  const Geometry g = zein2006();
  TransitionProof p = prove_no_cusp_events(g, q(267, 10), q(269, 10));
  CHECK_FALSE(p.proved);
  REQUIRE(p.has_event);
  CHECK(p.event_L1_lo <= 26.78638087);
  CHECK(p.event_L1_hi >= 26.78638087);
  CHECK(p.event_L1_hi - p.event_L1_lo < 1e-5);
  CHECK(p.event_theta1_hi - p.event_theta1_lo < 1e-6);
}

TEST_CASE("transitions: budget-limited runs say proved = false", "[transitions]") {
  const Geometry g = zein2006();
  TransitionOptions o;
  o.max_boxes = 500;
  TransitionProof p = prove_no_cusp_events(g, q(10, 1), q(109, 10), o);
  CHECK_FALSE(p.proved);
  CHECK_FALSE(p.has_event);
  CHECK(p.why.find("box budget") != std::string::npos);
  TransitionOptions t;
  t.time_budget_ms = 1;
  p = prove_no_cusp_events(g, q(10, 1), q(109, 10), t);
  CHECK_FALSE(p.proved);
  CHECK(p.why.find("time budget") != std::string::npos);
  o.max_boxes = 4000000;
  o.min_width = 0.5;  // too coarse to decide anything near the cusp curve
  p = prove_no_cusp_events(g, q(10, 1), q(109, 10), o);
  CHECK_FALSE(p.proved);
  CHECK(p.why.find("minimum width") != std::string::npos);
}

TEST_CASE("transitions: bad intervals are refused", "[transitions]") {
  const Geometry g = zein2006();
  CHECK_FALSE(prove_no_cusp_events(g, q(12, 1), q(10, 1)).proved);
  CHECK_FALSE(prove_no_cusp_events(g, q(0, 1), q(1, 1)).proved);
}
