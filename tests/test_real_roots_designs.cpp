// roots/real_roots on the critical norms of whole designs (issue 28): the route by pieces (the
// norms' square-free decompositions and the basis's gcds kept apart, the default) against the
// route by whole basis elements (the route before it), on the polynomials `design` isolates:
// zein2006's and a seeded random design's (the first of `cuspidal generate --seed 28`). The two
// isolate different polynomials (a discriminant's norm is L1^192 s1 s2^2: pieces of degrees 200
// and 228 against one element of degree 428), so their agreement on every interval, label and
// basis element is a check of one route by the other.
#include <catch2/catch.hpp>

#include "elimination/l1_family.hpp"
#include "roots/real_roots.hpp"
#include "test_geometries.hpp"

using namespace cuspidal;

TEST_CASE("real roots: the route by pieces and the route by whole elements give the same critical values on the "
          "critical norms of two designs",
          "[real_roots][design]") {
  for (const auto& design : {cuspidal_test::kZein2006,
                             std::array<std::string, 6>{"13.47", "7.05", "10.24", "24.13", "21.82", "17.51"}}) {
    CAPTURE(design[0], design[1], design[2]);
    const Geometry g = cuspidal_test::geometry(design);
    const CuspFamily family = cusp_family(g, Route::Paper, 2);
    REQUIRE(family.proof.proved);
    std::vector<ZPoly> norms;
    for (const auto& p : critical_polynomials(family, 2)) norms.push_back(norm(p.poly, family.equations.field));
    const PositiveRoots whole = positive_real_roots(norms, 12, 2, {}, RootRoute::Whole);
    const PositiveRoots pieces = positive_real_roots(norms, 12, 2, {}, RootRoute::Pieces);
    REQUIRE(whole.ok());
    REQUIRE(pieces.ok());
    REQUIRE(pieces.basis.size() == whole.basis.size());
    for (size_t b = 0; b < whole.basis.size(); ++b) {
      CHECK(pieces.basis[b] == whole.basis[b]);
      CHECK(pieces.basis_of[b] == whole.basis_of[b]);
    }
    REQUIRE(pieces.roots.size() == whole.roots.size());
    CHECK(whole.roots.size() > 100);
    for (size_t k = 0; k < whole.roots.size(); ++k) {
      CAPTURE(k, whole.roots[k].lo.get_str(), whole.roots[k].hi.get_str());
      CHECK(pieces.roots[k].lo == whole.roots[k].lo);
      CHECK(pieces.roots[k].hi == whole.roots[k].hi);
      CHECK(pieces.roots[k].of == whole.roots[k].of);
      CHECK(pieces.roots[k].degree == whole.roots[k].degree);
      CHECK(pieces.roots[k].basis == whole.roots[k].basis);
    }
    // The pieces are finer: the largest polynomial isolated is well below the largest element.
    long largest_element = 0, largest_piece = 0;
    for (const auto& f : whole.basis) largest_element = std::max(largest_element, f.degree());
    for (const auto& f : pieces.isolated) largest_piece = std::max(largest_piece, f.degree());
    CHECK(largest_piece < largest_element);
  }
}
