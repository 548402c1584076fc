// The proof that Q(t1, L1) is the cusp polynomial of the family (elimination/cusp_polynomial_proof):
// it holds on every class of designs, and it fails on every kind of wrong input: a wrong Q, a Q
// with a factor too many, wrong equations, a missing locus, the mirror platform's loci.
#include <catch2/catch.hpp>

#include "elimination/cusp_polynomial_proof.hpp"
#include "elimination/l1_family.hpp"
#include "kinematics/geometry.hpp"
#include "test_geometries.hpp"

using namespace cuspidal;

namespace {

// "zein2006" or six comma-separated exact numbers.
Geometry design(const std::string& spec) {
  if (spec == "zein2006") return cuspidal_test::geometry(cuspidal_test::kZein2006);
  std::array<std::string, 6> v;
  size_t start = 0;
  for (int i = 0; i < 6; ++i) {
    const size_t comma = spec.find(',', start);
    v[size_t(i)] = spec.substr(start, comma - start);
    start = comma + 1;
  }
  return cuspidal_test::geometry(v);
}

ZwPoly2 times_t1_plus(const ZwPoly2& Q, long a, const QuadraticField& K) {
  ZwPoly2 f{IntPoly2(0, 1), IntPoly2(0, 0)};
  f.a.at(0, 0) = a;
  f.a.at(0, 1) = 1;
  return mul(Q, f, K);
}

ZwPoly2 conjugate(const ZwPoly2& f) { return {f.a, -f.b}; }

}  // namespace

TEST_CASE("cusp polynomial proof: proved on every class (a general design, similar, mirror similar, collinear, "
          "collinear with a flat platform), the same with 1 and 2 threads", "[family][proof]") {
  for (const char* spec : {"zein2006", "12,6,8,6,5,5", "28,18,-24,14,13,15", "12,5,0,6,4,5", "12,5,0,6,4,2"}) {
    CAPTURE(spec);
    const Geometry g = design(spec);
    const Route route = g.flat_platform() ? Route::Whitney : Route::Paper;
    const CuspFamily fam = cusp_family(g, route, 2);
    CAPTURE(fam.proof.reason);
    CHECK(fam.equations.proved);
    CHECK(fam.equations.degree_bound < fam.equations.slices);
    REQUIRE(fam.proof.proved);
    CHECK(fam.proof.slices == fam.proof.L1_degree_bound + 1);
    CHECK(fam.proof.locus_factors > 0);
    CHECK_FALSE(fam.proof.content.is_zero());
    const CuspPolynomialProof one = prove_cusp_polynomial(fam.equations, fam.Q_proved, 1);
    CHECK(one.proved);
    CHECK(one.content.a == fam.proof.content.a);
    CHECK(one.content.b == fam.proof.content.b);
  }
}

TEST_CASE("cusp polynomial proof: a wrong Q, a Q with a factor too many, or with a locus absorbed, is refused",
          "[family][proof]") {
  for (const char* spec : {"zein2006", "20,64/5,48/5,5,3,4"}) {
    CAPTURE(spec);
    const Geometry g = design(spec);
    const CuspFamily fam = cusp_family(g, Route::Paper, 2);
    REQUIRE(fam.proof.proved);
    const QuadraticField& K = fam.equations.field;

    ZwPoly2 off_by_one = fam.Q_proved;
    off_by_one.a.at(0, 0) += 1;
    const CuspPolynomialProof p1 = prove_cusp_polynomial(fam.equations, off_by_one, 2);
    CHECK_FALSE(p1.proved);
    CHECK_FALSE(p1.reason.empty());

    CHECK_FALSE(prove_cusp_polynomial(fam.equations, times_t1_plus(fam.Q_proved, 3, K), 2).proved);

    // Q times a locus still divides R (the proof's identity holds), but then Q meets the locus
    // for every L1: the critical polynomial vanishes identically and the classification refuses.
    CuspFamily absorbed = fam;
    const L1Locus* real_locus = nullptr;
    for (const auto& l : fam.equations.loci)
      if (l.has_real_points && l.poly.deg2() > 0) real_locus = &l;
    REQUIRE(real_locus);
    absorbed.Q = mul(fam.Q, real_locus->poly, K);
    bool vanishes = false;
    for (const auto& c : critical_polynomials(absorbed, 2)) vanishes = vanishes || c.poly.is_zero();
    CHECK(vanishes);
  }
}

TEST_CASE("cusp polynomial proof: wrong equations, missing loci, the mirror platform's loci, or unproved equations "
          "are refused", "[family][proof]") {
  const Geometry g = design("zein2006");
  const CuspFamily fam = cusp_family(g, Route::Paper, 2);
  REQUIRE(fam.proof.proved);
  REQUIRE_FALSE(fam.equations.field.is_rational());

  L1FamilyEquations wrong_condition = fam.equations;
  wrong_condition.condition.by_power[0].a.at(0, 0) += 1;
  CHECK_FALSE(prove_cusp_polynomial(wrong_condition, fam.Q_proved, 2).proved);

  L1FamilyEquations no_loci = fam.equations;
  no_loci.loci.resize(1);  // the half-angle locus only
  const CuspPolynomialProof p = prove_cusp_polynomial(no_loci, fam.Q_proved, 2);
  CHECK_FALSE(p.proved);
  CHECK(p.reason.find("neither in Q") != std::string::npos);

  // The mirror platform's loci have the same norms: only the test over K tells them apart.
  L1FamilyEquations mirror = fam.equations;
  for (auto& l : mirror.loci) l.poly = conjugate(l.poly);
  const CuspPolynomialProof m = prove_cusp_polynomial(mirror, fam.Q_proved, 2);
  CHECK_FALSE(m.proved);
  CHECK(m.reason.find("mirror") != std::string::npos);

  L1FamilyEquations unproved = fam.equations;
  unproved.proved = false;
  unproved.unproved_reason = "test";
  CHECK_FALSE(prove_cusp_polynomial(unproved, fam.Q_proved, 2).proved);
}
