// Columns of a family map (docs/families.md, "Columns"): the classification over a design
// parameter at a fixed L1.
//  - Q(t1, u) of elimination/parameter_family is the member's own cusp polynomial: at a rational
//    value that is no interpolation node, Q(t1, u) divides the exact resultant Res_t of the
//    member's own slice equations (the member built from its six numbers by Geometry, its slice by
//    ScaledSlice::make, not by the family's slice construction), over K, shares no root with that
//    slice's loci, and the rest of the resultant lies on those loci only.
//  - A column agrees with the rows it crosses: at each row's value, the column's count at X equals
//    the count at L1 = X of the member's own classification over L1 (classify_over_L1, a
//    different family: L1 as the variable).
//  - At both ends of each critical value's bracket (and at an exact critical value itself), the
//    slice engine on the member design at L1 = X gives the column's counts.
//  - A column through a special member (a3y through 0: a collinear base) has that member as an
//    exact critical value, certified by the engine there or undecided with a reason, never
//    contradicted by the engine beside it.
#include <flint/fmpz_poly.h>

#include <algorithm>
#include <optional>

#include <catch2/catch.hpp>

#include "apps/analyses/family/column.hpp"
#include "apps/analyses/sweep/classification.hpp"
#include "apps/analyses/sweep/sweep.hpp"
#include "elimination/cusp_routes.hpp"
#include "elimination/parameter_family.hpp"
#include "elimination/resultant.hpp"
#include "exact_poly.hpp"
#include "kinematics/constraints.hpp"
#include "kinematics/scaled_slice.hpp"
#include "kinematics/slice_equations.hpp"
#include "test_geometries.hpp"

using namespace cuspidal;
using namespace exact_test;

namespace {

const std::array<std::string, 6> kRationalField = {"11", "3", "9", "5", "3", "4"};




// The member at a value of the parameter, from its six numbers.
Geometry member(const std::array<std::string, 6>& base, DesignVariable v, const mpq_class& value) {
  std::array<std::string, 6> t = base;
  auto times = [](const std::string& x, const mpq_class& s) {
    mpq_class q(x.find('.') == std::string::npos ? x : "0");
    if (x.find('.') != std::string::npos) {  // a decimal: exact from its digits
      const size_t dot = x.find('.');
      const std::string digits = x.substr(0, dot) + x.substr(dot + 1);
      q = mpq_class(mpz_class(digits), zpow(10, long(x.size() - dot - 1)));
    }
    q *= s;
    q.canonicalize();
    return q.get_str();
  };
  switch (v) {
    case DesignVariable::A2: t[0] = value.get_str(); break;
    case DesignVariable::A3x: t[1] = value.get_str(); break;
    case DesignVariable::A3y: t[2] = value.get_str(); break;
    case DesignVariable::InverseScale:
      for (int i = 3; i < 6; ++i) t[size_t(i)] = times(base[size_t(i)], value);
      break;
  }
  return cuspidal_test::geometry(t);
}

struct Own {
  ZwPoly2 curve, condition;
  std::vector<std::pair<ZwPoly2, ZwPoly2>> pairs;
};

Own own_equations(const ScaledSlice& s) {
  Own o;
  const PaperEquations e = paper_equations(s, derive_constraints(s));
  o.curve = e.eq6;
  o.condition = e.eq11;
  for (const auto& p : elimination::paper_locus_pairs()) o.pairs.push_back({e.k[size_t(p.a)], e.k[size_t(p.b)]});
  return o;
}

}  // namespace

TEST_CASE("family column: Q(t1, u) at a rational value of the parameter divides the member's own slice resultant "
          "over K and the rest lies on the member's loci", "[family_column]") {
  struct Case {
    std::array<std::string, 6> design;
    DesignVariable v;
    mpq_class L1;
    long offset;
    std::vector<mpq_class> values;  // of the parameter
  };
  const std::vector<Case> cases = {
      {kRationalField, DesignVariable::A3y, mpq_class(7), 0, {mpq_class(17, 2), mpq_class(31, 3)}},
      {kRationalField, DesignVariable::A3x, mpq_class(7), -3, {mpq_class(-3, 2), mpq_class(9, 4)}},
      {kRationalField, DesignVariable::A2, mpq_class(15, 2), 0, {mpq_class(23, 2)}},
      {kRationalField, DesignVariable::InverseScale, mpq_class(7), 0, {mpq_class(4, 5), mpq_class(5, 3)}},
      {cuspidal_test::kZein2006, DesignVariable::A3y, mpq_class(749, 50), 0, {mpq_class(19, 2)}},
  };
  for (const auto& c : cases) {
    const Geometry g = cuspidal_test::geometry(c.design);
    const ParameterFamily pf = parameter_family(g, c.v, c.L1, c.offset);
    CAPTURE(pf.name, c.design[0]);
    const CuspFamily fam = cusp_family(pf.slices, Route::Paper, 2);
    REQUIRE(fam.proof.proved);
    REQUIRE(fam.Q.deg2() > 0);
    REQUIRE(fam.Q.deg1() > 0);  // the cusps move with the parameter
    const QuadraticField& K = fam.equations.field;
    const mpz_class D = K.D();
    for (const mpq_class& value : c.values) {
      CAPTURE(value.get_str());
      const mpq_class u = pf.u_at(value);
      const ScaledSlice s = ScaledSlice::make(member(c.design, c.v, value), c.L1);
      REQUIRE(s.field == K);
      const Own own = own_equations(s);
      const ZwPoly R = resultant_in_t(own.curve, own.condition, K);
      const ZwPoly Qc = Q_at(fam.Q, u);
      CHECK(Qc.degree() == fam.Q.deg2());
      const KPoly r = from_zw(R), q = from_zw(Qc);
      KPoly cofactor, rest;
      kdivrem(r, q, D, &cofactor, &rest);
      CHECK(rest.empty());
      KPoly q1 = q;  // a wrong Q does not divide (the check can fail)
      q1[0].a += 1;
      CHECK_FALSE(kdivides(q1, r, D));
      ZPoly loci_norms = zpoly({1, 0, 1});
      for (const auto& p : own.pairs) loci_norms = loci_norms * norm(resultant_in_t(p.first, p.second, K), K);
      CHECK(strip_common(integral_norm(cofactor, D), loci_norms).degree() <= 0);
      const ZPoly nq = integral_norm(q, D);
      CHECK(strip_common(nq, loci_norms).degree() == nq.degree());
    }
  }
}

namespace {

// The engine's count on the member at L1 (certified or nullopt).
std::optional<int> engine_count(const Geometry& base, family::Parameter p, const mpq_class& value, const mpq_class& L1) {
  const family::Member m = family::make_member(base, p, value);
  if (!m.geometry) return std::nullopt;
  const SliceCount c = engine_counter(*m.geometry, CuspOptions{})(L1);
  if (!c.certified) return std::nullopt;
  return c.count;
}

// The column's interval holding a value (the first one whose closure has it in its own part).
const family::ColumnInterval* interval_at(const family::Column& col, const mpq_class& x) {
  for (const auto& iv : col.intervals) {
    const bool above = iv.lo < x || (iv.lo == x && iv.lo_included);
    const bool below = x < iv.hi || (x == iv.hi && iv.hi_included);
    if (above && below) return &iv;
  }
  return nullptr;
}

// Every critical bracket's ends (and an exact value itself) counted by the engine: the column's
// counts there; and every interval's samples. Returns how many engine counts were compared.
int check_brackets(const family::Column& col, const Geometry& base, family::Parameter p) {
  int compared = 0;
  for (const auto& iv : col.intervals) {
    CHECK(iv.lo <= iv.hi);
    for (const auto& x : iv.samples) {
      CAPTURE(x.get_str());
      CHECK(((iv.lo < x || (iv.lo == x && iv.lo_included)) && (x < iv.hi || (x == iv.hi && iv.hi_included))));
      if (!iv.certified) continue;
      const auto e = engine_count(base, p, x, col.L1);
      REQUIRE(e);
      CHECK(*e == iv.count);
      ++compared;
    }
  }
  for (size_t k = 0; k + 1 < col.intervals.size(); ++k) CHECK(col.intervals[k].hi <= col.intervals[k + 1].lo);
  for (const auto& cv : col.critical) {
    CAPTURE(cv.lo.get_str(), cv.hi.get_str(), cv.kinds.front());
    if (cv.lo == cv.hi) {
      const auto e = engine_count(base, p, cv.lo, col.L1);
      if (cv.certified) {
        REQUIRE(e);
        CHECK(*e == cv.count);
        ++compared;
      } else {
        CHECK_FALSE(cv.reason.empty());  // undecided says why
      }
      continue;
    }
    for (const auto& [end, expected] : {std::make_pair(cv.lo, cv.count_below), std::make_pair(cv.hi, cv.count_above)}) {
      if (expected < 0) continue;
      const auto e = engine_count(base, p, end, col.L1);
      REQUIRE(e);
      CHECK(*e == expected);
      ++compared;
    }
  }
  return compared;
}

}  // namespace

TEST_CASE("family column: the column agrees with the rows it crosses and with the slice engine at both ends of "
          "every critical bracket", "[family_column]") {
  const Geometry base = cuspidal_test::geometry(kRationalField);
  family::ColumnRequest req(base);
  req.parameter = family::Parameter::A3y;
  req.from = 8;
  req.to = 10;
  req.L1 = 7;
  req.threads = 2;
  const family::Column col = family::classify_column(req);
  INFO(col.failure);
  REQUIRE(col.c.proof.proved);
  REQUIRE(col.certified);
  REQUIRE_FALSE(col.intervals.empty());
  CHECK(col.intervals.front().lo == 8);
  CHECK(col.intervals.back().hi == 10);
  // The rows: the member's classification over L1, its count at L1 = 7.
  for (const mpq_class& value : {mpq_class(8), mpq_class(9), mpq_class(10)}) {
    CAPTURE(value.get_str());
    const family::Member m = family::make_member(base, req.parameter, value);
    REQUIRE(m.geometry);
    ClassificationOptions opt;
    opt.threads = 2;
    const Classification row = classify_over_L1(*m.geometry, opt, engine_counter(*m.geometry, CuspOptions{}));
    REQUIRE(row.certified);
    int row_count = -1;
    for (const auto& iv : row.intervals) {
      const bool above = iv.lo < req.L1 || (iv.lo == req.L1 && iv.lo_included);
      const bool below = !iv.hi || req.L1 < *iv.hi || (req.L1 == *iv.hi && iv.hi_included);
      if (above && below) row_count = iv.count;
    }
    const family::ColumnInterval* iv = interval_at(col, value);
    REQUIRE(iv);
    REQUIRE(iv->certified);
    CHECK(iv->count == row_count);
  }
  check_brackets(col, base, req.parameter);
}

TEST_CASE("family column: a column through a collinear base (a3y through 0) has it as an exact critical value, "
          "decided or undecided with a reason, never contradicted", "[family_column]") {
  const Geometry base = cuspidal_test::geometry(kRationalField);
  family::ColumnRequest req(base);
  req.parameter = family::Parameter::A3y;
  req.from = -1;
  req.to = 1;
  req.L1 = 7;
  req.threads = 2;
  const family::Column col = family::classify_column(req);
  INFO(col.failure);
  REQUIRE(col.c.proof.proved);
  const family::ColumnCritical* zero = nullptr;
  for (const auto& cv : col.critical)
    if (cv.lo == 0 && cv.hi == 0) zero = &cv;
  REQUIRE(zero);
  CHECK(std::find(zero->kinds.begin(), zero->kinds.end(), "special:collinear-base") != zero->kinds.end());
  CHECK((zero->certified || !zero->reason.empty()));
  check_brackets(col, base, req.parameter);
}

TEST_CASE("family column: d1, d2, d3 are refused with the reason, a2, a3x, a3y and scale are columns", "[family_column]") {
  std::string why;
  for (auto p : {family::Parameter::D1, family::Parameter::D2, family::Parameter::D3}) {
    why.clear();
    CHECK_FALSE(family::column_variable(p, &why));
    CHECK(why.find("field") != std::string::npos);
  }
  for (auto p : {family::Parameter::A2, family::Parameter::A3x, family::Parameter::A3y, family::Parameter::Scale})
    CHECK(family::column_variable(p, &why));
}

TEST_CASE("family column: a column over the platform's scale (u = 1/s, reported in s, increasing) agrees with the "
          "slice engine on its members", "[family_column]") {
  const Geometry base = cuspidal_test::geometry(kRationalField);
  family::ColumnRequest req(base);
  req.parameter = family::Parameter::Scale;
  req.from = mpq_class(9, 10);
  req.to = mpq_class(11, 10);
  req.L1 = 7;
  req.threads = 2;
  const family::Column col = family::classify_column(req);
  INFO(col.failure);
  REQUIRE(col.c.proof.proved);
  REQUIRE_FALSE(col.intervals.empty());
  CHECK(col.intervals.front().lo == req.from);
  CHECK(col.intervals.back().hi == req.to);
  for (size_t k = 0; k + 1 < col.critical.size(); ++k) CHECK(col.critical[k].hi <= col.critical[k + 1].lo);
  CHECK(check_brackets(col, base, req.parameter) > 0);
  // Both ends: the engine on the members s = 9/10 and 11/10.
  for (const mpq_class& s : {req.from, req.to}) {
    const family::ColumnInterval* iv = interval_at(col, s);
    REQUIRE(iv);
    if (!iv->certified) continue;
    const auto e = engine_count(base, req.parameter, s, req.L1);
    REQUIRE(e);
    CHECK(*e == iv->count);
  }
}
