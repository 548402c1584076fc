// Special designs (issue 10): each class is checked against routes that share no cusp condition
// with the engine's default one (Whitney's pose map, the interval box solver).
#include <catch2/catch.hpp>

#include "apps/engine/cusp_engine.hpp"
#include "apps/io/geometry_input.hpp"
#include "roots/box_cusps.hpp"

using namespace cuspidal;

TEST_CASE("special designs: a collinear base is a 3-RPR design, certified by both routes and the box solver") {
  // A3 between, left of and right of A1 A2 on the x-axis; platforms of different shapes.
  const char* designs[] = {"12,5,0,6,4,5", "10,-3,0,5,4,4", "12,15,0,6,4,5", "15,7,0,9,8,6"};
  int box_checked = 0;
  for (const char* spec : designs) {
    const Geometry g = resolve_geometry(spec);
    for (int L1 : {4, 9, 15}) {
      CAPTURE(spec, L1);
      CuspOptions paper, whitney;
      paper.route = RouteChoice::Paper;
      whitney.route = RouteChoice::Whitney;
      const CuspReport a = compute_cusps(g, L1, std::to_string(L1), paper);
      const CuspReport b = compute_cusps(g, L1, std::to_string(L1), whitney);
      REQUIRE(a.certified);
      REQUIRE(b.certified);
      CHECK(a.count() == b.count());
      BoxCuspOptions bo;
      bo.time_budget_ms = 20000;
      const BoxCuspResult box = box_cusps(g, mpq_class(L1), mpq_class(L1), bo);
      if (box.complete) {
        ++box_checked;
        CHECK(int(box.cusps.size()) == a.count());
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
