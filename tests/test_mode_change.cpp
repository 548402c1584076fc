// apps/analyses/mode_change: "can the robot change assembly mode within its limits?" On zein2006
// at L1 = 14.98 (6 cusps): a box holding some cusps gives a certified example whose path keeps
// every vertex inside the box (checked exactly here, and the legs along a segment are the affine
// interpolation of its ends) and encircles a cusp whose coordinates, recomputed by the slice
// engine with no limits, lie inside the box; a box that excludes every cusp finds nothing to
// try; the certified "no cusp anywhere" fact is stated as exactly that.
#include <catch2/catch.hpp>

#include "apps/analyses/engine/cusp_engine.hpp"
#include "apps/analyses/mode_change/mode_change.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "apps/edges/io/limits_input.hpp"

using namespace cuspidal;

TEST_CASE("mode change within limits: a certified example around a cusp inside the box", "[mode_change]") {
  const Geometry g = resolve_geometry("zein2006");
  const JointLimits limits = parse_limits("L1=10..20,L2=5..35,L3=2..30");
  const mpq_class L1(1498, 100);
  const ModeChangeVerdict v = mode_change_within_limits(g, limits, {L1}, false, "[10, 20]");
  REQUIRE(v.answer == ModeChangeAnswer::Yes);
  REQUIRE(v.example);
  const ModeChangeExample& e = *v.example;
  CHECK(e.path.certified);
  CHECK(e.from_mode != e.to_mode);
  REQUIRE(e.path.vertices.size() >= 3);
  for (const auto& x : e.path.vertices) {
    CHECK(limits.contains(0, x.L1));
    CHECK(limits.contains(1, x.L2));
    CHECK(limits.contains(2, x.L3));
  }
  CHECK(e.path.vertices.front().L2 == e.L2);
  CHECK(e.path.vertices.back().L3 == e.L3);
  // The encircled cusp, from the engine without limits: inside the box.
  const CuspReport r = compute_cusps(g, L1, "14.98", CuspOptions{});
  REQUIRE(e.cusp >= 1);
  REQUIRE(e.cusp <= r.count());
  const auto& c = r.cusps[size_t(e.cusp - 1)];
  const double L2c = arf_get_d(arb_midref(c.L2.get()), ARF_RND_NEAR), L3c = arf_get_d(arb_midref(c.L3.get()), ARF_RND_NEAR);
  CHECK(L2c > 5);
  CHECK(L2c < 35);
  CHECK(L3c > 2);
  CHECK(L3c < 30);
  bool encircled = false;
  for (const auto& ec : e.path.cusps_encircled) encircled = encircled || (ec.cusp == e.cusp && ec.winding != 0);
  CHECK(encircled);
  // The command that redoes it names the design (a path without --geometry is refused).
  json::Writer w;
  write_mode_change_json(w, v);
  CHECK(w.str().find("\"cuspidal path --geometry 15.91,0,10,17.04,16.54,20.84 --L ") != std::string::npos);
}

TEST_CASE("mode change within limits: nothing inside, and the certified fact without cusps", "[mode_change]") {
  const Geometry g = resolve_geometry("zein2006");
  // Every cusp of the slice has L2 < 32 (docs/limits.md): a box above them holds none.
  const JointLimits high = parse_limits("L2=33..40");
  const ModeChangeVerdict v = mode_change_within_limits(g, high, {mpq_class(1498, 100)}, false, "(0, inf)");
  CHECK(v.answer == ModeChangeAnswer::Undecided);
  CHECK_FALSE(v.example);
  REQUIRE_FALSE(v.tried.empty());
  const ModeChangeVerdict none = mode_change_within_limits(g, high, {}, true, "[1, 2]");
  CHECK(none.answer == ModeChangeAnswer::NoCuspInside);
  CHECK(none.statement.find("does not rule out every conceivable") != std::string::npos);
}

TEST_CASE("mode change within limits: a cusp seen through a thin wedge is found by the probe", "[mode_change]") {
  // The stroke 14..28 on every leg at L1 = 14.98 holds one cusp, #2 (17.989, 26.446), whose
  // three-mode wedge none of the 8 directions at radii 1 %, 3 % and 10 % of its mean leg falls
  // in (docs/limits.md, "zein2006 with limits from the paper's figures"): the 36-direction probe
  // finds the start, and the path around #2 stays inside the box.
  const Geometry g = resolve_geometry("zein2006");
  const JointLimits limits = parse_limits("14..28");
  const mpq_class L1(1498, 100);
  const ModeChangeVerdict v = mode_change_within_limits(g, limits, {L1}, false, "[14, 28]");
  REQUIRE(v.answer == ModeChangeAnswer::Yes);
  REQUIRE(v.example);
  const ModeChangeExample& e = *v.example;
  CHECK(e.cusp == 2);
  CHECK(e.path.certified);
  for (const auto& x : e.path.vertices)
    for (const mpq_class* L : {&x.L1, &x.L2, &x.L3}) {
      CHECK(*L >= 14);
      CHECK(*L <= 28);
    }
  // The encircled cusp is the slice's #2, recomputed without limits, and inside the box.
  const CuspReport r = compute_cusps(g, L1, "14.98", CuspOptions{});
  REQUIRE(r.count() == 6);
  const double L2c = arf_get_d(arb_midref(r.cusps[1].L2.get()), ARF_RND_NEAR),
               L3c = arf_get_d(arb_midref(r.cusps[1].L3.get()), ARF_RND_NEAR);
  CHECK(L2c > 14);
  CHECK(L3c < 28);
  bool encircled = false;
  for (const auto& ec : e.path.cusps_encircled) encircled = encircled || (ec.cusp == 2 && ec.winding != 0);
  CHECK(encircled);
}
