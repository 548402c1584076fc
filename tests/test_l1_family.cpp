// elimination/l1_family on its own: the cusp problem with L1 as a parameter.
//  - The family's equations (and its loci) at an integer L1 = c are the slice's own equations at
//    c (kinematics/slice_equations on ScaledSlice::make(g, c)), up to a constant, also at integers
//    beyond the slices the family was interpolated from.
//  - At a rational L1 = c that is no integer, Q(t1, c) (evaluated here from Q's coefficients)
//    divides the exact resultant Res_t of the slice's own equations at c (resultant_in_t), over
//    K, and what is left of that resultant lies on the slice's own loci only (Res_t of the k_i
//    pairs, 1 + t1^2): Q is exactly the part of the resultant prime to every locus.
// The division is checked by the test's own arithmetic over K (tests/exact_poly.hpp).
#include <flint/fmpz_poly.h>

#include <catch2/catch.hpp>

#include "elimination/cusp_routes.hpp"
#include "elimination/l1_family.hpp"
#include "elimination/resultant.hpp"
#include "exact_poly.hpp"
#include "kinematics/constraints.hpp"
#include "kinematics/scaled_slice.hpp"
#include "kinematics/slice_equations.hpp"
#include "test_geometries.hpp"

using namespace cuspidal;
using namespace exact_test;

namespace {

Geometry design(const std::array<std::string, 6>& v) { return cuspidal_test::geometry(v); }

// Designs without special lines (no base similar to the platform): a general one with an
// irrational field (zein2006), one with a rational field (a 3-4-5 platform), and a flat platform.
const std::array<std::string, 6> kRationalField = {"11", "3", "9", "5", "3", "4"};
const std::array<std::string, 6> kFlat = {"15", "4", "11", "6", "4", "2"};


// sum_k c^k by_power[k]: the family at L1 = c, by the test's own sum.
ZwPoly2 family_at(const L1Polynomial& f, const mpz_class& c) {
  ZwPoly2 out;
  for (int k = 0; k <= f.degree(); ++k) {
    const mpz_class ck = zpow(c, k);
    out = add(out, scale(f.by_power[size_t(k)], ck));
  }
  out.trim();
  return out;
}

// A locus poly in (L1, t1) at L1 = c: a polynomial in t1.
ZwPoly locus_at(const ZwPoly2& l, const mpz_class& c) {
  ZwPoly out;
  for (int j = 0; j <= l.deg2(); ++j) {
    mpz_class a = 0, b = 0;
    for (int i = 0; i <= l.deg1(); ++i) {
      a += l.a.get(i, j) * zpow(c, i);
      b += l.b.get(i, j) * zpow(c, i);
    }
    out.a.set_coeff(j, a);
    out.b.set_coeff(j, b);
  }
  return out;
}


ZwPoly2 constant(const mpz_class& a, const mpz_class& b) { return {IntPoly2::constant(a), IntPoly2::constant(b)}; }

// F = lambda S for a nonzero constant lambda of K: F s0 = S f0 at a monomial where S is nonzero.
bool same_up_to_constant(ZwPoly2 F, ZwPoly2 S, const QuadraticField& K) {
  F.trim();
  S.trim();
  if (F.is_zero() || S.is_zero()) return false;
  for (int i = 0; i <= S.deg1(); ++i)
    for (int j = 0; j <= S.deg2(); ++j) {
      const mpz_class sa = S.a.get(i, j), sb = S.b.get(i, j);
      if (sa == 0 && sb == 0) continue;
      const ZwPoly2 lhs = mul(F, constant(sa, sb), K), rhs = mul(S, constant(F.a.get(i, j), F.b.get(i, j)), K);
      return lhs.a == rhs.a && lhs.b == rhs.b;
    }
  return false;
}

bool same_up_to_constant(const ZwPoly& F, const ZwPoly& S, const QuadraticField& K) {
  return k_associate(from_zw(F), from_zw(S), K.D());
}

struct SliceOwn {
  ZwPoly2 curve, condition;
  std::vector<std::pair<ZwPoly2, ZwPoly2>> pairs;  // the loci's pairs, in the family's order
};

SliceOwn slice_own(const ScaledSlice& s, Route route) {
  SliceOwn o;
  if (route == Route::Paper) {
    const PaperEquations e = paper_equations(s, derive_constraints(s));
    o.curve = e.eq6;
    o.condition = e.eq11;
    for (const auto& p : elimination::paper_locus_pairs()) o.pairs.push_back({e.k[size_t(p.a)], e.k[size_t(p.b)]});
  } else {
    const WhitneyEquations w = whitney_equations(s);
    o.curve = w.g;
    o.condition = w.h2;
    o.pairs.push_back({w.dL2_dtheta1, w.dL2_dalpha});
    o.pairs.push_back({w.dL3_dtheta1, w.dL3_dalpha});
  }
  return o;
}

ZPoly primitive_part(const ZPoly& f) {
  ZPoly p = f;
  fmpz_poly_primitive_part(p.get(), p.get());
  return p;
}

}  // namespace

TEST_CASE("l1 family: the equations at an integer L1 are the slice's own, inside and beyond the interpolated slices",
          "[family][l1_family]") {
  struct Case {
    std::array<std::string, 6> design;
    Route route;
  };
  for (const auto& c : {Case{cuspidal_test::kZein2006, Route::Paper}, Case{cuspidal_test::kZein2006, Route::Whitney},
                        Case{kRationalField, Route::Paper}, Case{kFlat, Route::Whitney}}) {
    CAPTURE(c.design[0], c.design[3], int(c.route));
    const Geometry g = design(c.design);
    const L1FamilyEquations fam = l1_family_equations(g, c.route);
    CHECK(fam.proved);
    CHECK(fam.degree_bound < fam.slices);
    CHECK(fam.lines.empty());
    REQUIRE(fam.loci.size() >= 2);
    for (const long L1 : {1L, 5L, long(fam.slices) + 3, 40L, 97L}) {
      CAPTURE(L1);
      const ScaledSlice s = ScaledSlice::make(g, mpq_class(L1));
      REQUIRE(s.field == fam.field);
      const SliceOwn own = slice_own(s, c.route);
      CHECK(same_up_to_constant(family_at(fam.curve, L1), own.curve, s.field));
      CHECK(same_up_to_constant(family_at(fam.condition, L1), own.condition, s.field));
      // The loci: the half-angle artefact 1 + t1^2, then Res_t of each pair of the slice.
      const ZwPoly half = locus_at(fam.loci[0].poly, L1);
      CHECK(half.a == zpoly({1, 0, 1}));
      CHECK(half.b.is_zero());
      CHECK_FALSE(fam.loci[0].has_real_points);
      REQUIRE(fam.loci.size() == own.pairs.size() + 1);
      for (size_t j = 0; j < own.pairs.size(); ++j) {
        CAPTURE(j, fam.loci[j + 1].name);
        const ZwPoly res = resultant_in_t(own.pairs[j].first, own.pairs[j].second, s.field);
        CHECK(same_up_to_constant(locus_at(fam.loci[j + 1].poly, L1), res, s.field));
      }
    }
    // And a wrong L1 is told apart (the check can fail): the family at 6 is not the slice at 5.
    const SliceOwn at5 = slice_own(ScaledSlice::make(g, mpq_class(5)), c.route);
    CHECK_FALSE(same_up_to_constant(family_at(fam.curve, 6), at5.curve, fam.field));
  }
}

TEST_CASE("l1 family: at a rational L1 that is no integer, Q(t1, L1) divides the slice's own resultant over K and "
          "the rest of it lies on the slice's loci", "[family][l1_family]") {
  struct Case {
    std::array<std::string, 6> design;
    Route route;
    std::vector<mpq_class> L1;
  };
  const std::vector<Case> cases = {
      {cuspidal_test::kZein2006, Route::Paper, {mpq_class(749, 50), mpq_class(53, 3)}},
      {cuspidal_test::kZein2006, Route::Whitney, {mpq_class(749, 50)}},
      {kRationalField, Route::Paper, {mpq_class(31, 4), mpq_class(107, 10)}},
      {kFlat, Route::Whitney, {mpq_class(37, 3)}},
  };
  for (const auto& c : cases) {
    CAPTURE(c.design[0], c.design[3], int(c.route));
    const Geometry g = design(c.design);
    const CuspFamily fam = cusp_family(g, c.route, 1);
    const QuadraticField& K = fam.equations.field;
    const mpz_class D = K.D();
    REQUIRE(fam.Q.deg2() > 0);
    CHECK_FALSE(fam.stats.squarefree_reduced);
    for (const mpq_class& L1 : c.L1) {
      CAPTURE(L1.get_str());
      const ScaledSlice s = ScaledSlice::make(g, L1);
      REQUIRE(s.field == K);
      const SliceOwn own = slice_own(s, c.route);
      const ZwPoly R = resultant_in_t(own.curve, own.condition, K);
      const ZwPoly Qc = Q_at(fam.Q, L1);
      CHECK(Qc.degree() == fam.Q.deg2());  // no degree drop at this L1
      const KPoly r = from_zw(R), q = from_zw(Qc);
      KPoly cofactor, rest;
      kdivrem(r, q, D, &cofactor, &rest);
      CHECK(rest.empty());  // Q(t1, c) | Res_t over K
      // A wrong Q does not divide: Q(t1, c) + 1 (the check can fail).
      KPoly q1 = q;
      q1[0].a += 1;
      CHECK_FALSE(kdivides(q1, r, D));
      // The cofactor lies on the loci: its norm loses everything to the loci's norms.
      ZPoly loci_norms = zpoly({1, 0, 1});
      for (const auto& p : own.pairs) loci_norms = loci_norms * norm(resultant_in_t(p.first, p.second, K), K);
      const ZPoly left = strip_common(integral_norm(cofactor, D), loci_norms);
      CHECK(left.degree() <= 0);
      // And Q(t1, c) shares nothing with the loci: its norm loses nothing.
      const ZPoly nq = integral_norm(q, D);
      CHECK(strip_common(nq, loci_norms).degree() == nq.degree());
    }
  }
}

TEST_CASE("l1 family: the paper's route and Whitney's give the same cusp polynomial Q(t1, L1), up to a constant",
          "[family][l1_family]") {
  for (const auto& v : {cuspidal_test::kZein2006, kRationalField}) {
    CAPTURE(v[0]);
    const Geometry g = design(v);
    const CuspFamily paper = cusp_family(g, Route::Paper, 1), whitney = cusp_family(g, Route::Whitney, 1);
    REQUIRE(paper.equations.field == whitney.equations.field);
    CHECK(paper.Q.deg1() == whitney.Q.deg1());
    CHECK(paper.Q.deg2() == whitney.Q.deg2());
    CHECK(same_up_to_constant(paper.Q, whitney.Q, paper.equations.field));
  }
}
