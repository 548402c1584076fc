// Which cusps of a slice lie inside the joint limits (apps/analyses/engine/cusp_limits), tag
// [cusp_limits], checked by routes of the test's own:
//  * on zein2006 at several L1 and on 20 seeded random slices, the cusps of the unbounded engine
//    filtered by their L2 and L3 recomputed here in MPFR (256 bits) from the printed theta1 and
//    alpha and the design's six numbers (the platform written out, not the engine's slice) must
//    be the cusps compute_cusps_within_limits finds inside, for boxes that cut the cusps, that
//    exclude them all, that bound one leg only, and that bound both;
//  * on cusps whose L2 or L3 is a rational b (poses at a rational t1, theta1 = pi, alpha = 0 or
//    pi, where the test computes the lengths in exact rationals), closed ranges ending at b hold
//    the cusp and ranges 10^-30 beside b do not: the enclosures cannot tell L = b, the exact test
//    of elimination/leg_at_cusp must;
//  * that exact test on zein2006's cusps (K = Q(sqrt D), t1 a root of the degree-24 Q) tells a
//    100-digit rational 10^-99 from L2.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <random>

#include "apps/analyses/engine/cusp_limits.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "apps/edges/io/limits_input.hpp"
#include "mpfr_real.hpp"
#include "roots/arb_util.hpp"
#include "test_geometries.hpp"
#include "test_seed.hpp"

using namespace cuspidal;
using namespace cuspidal_test;

namespace {

mpq_class number(const std::string& s) { return parse_exact_number(s, "test"); }

// The design in MPFR from its six numbers: B1 = L1 (cos theta1, sin theta1), B2 = B1 + d1 (cos a,
// sin a), B3 = B1 + R(a) (p, q), A1 = 0, A2 = (a2, 0), A3 = (a3x, a3y).
struct Design {
  M a2, a3x, a3y, d1, p, q, L1;
  Design(const Geometry& g, const mpq_class& L1_value) {
    a2 = of(g.a2()), a3x = of(g.a3x()), a3y = of(g.a3y()), d1 = of(g.d1());
    const M d2 = of(g.d2()), d3 = of(g.d3());
    p = (d1 * d1 + d3 * d3 - d2 * d2) / (M("2") * d1);
    q = msqrt(mabs(d3 * d3 - p * p));
    L1 = of(L1_value);
  }
  void lengths(const std::string& theta1, const std::string& alpha, M* L2, M* L3) const {
    const M th(theta1), al(alpha);
    const M c1 = mcos(th), s1 = msin(th), ca = mcos(al), sa = msin(al);
    const M x1 = L1 * c1, y1 = L1 * s1;
    const M X2 = x1 + d1 * ca - a2, Y2 = y1 + d1 * sa;
    const M X3 = x1 + p * ca - q * sa - a3x, Y3 = y1 + p * sa + q * ca - a3y;
    *L2 = msqrt(X2 * X2 + Y2 * Y2);
    *L3 = msqrt(X3 * X3 + Y3 * Y3);
  }
};

struct Independent {
  std::vector<M> L2, L3;
};

Independent lengths_of(const CuspReport& r, const Geometry& g, const mpq_class& L1) {
  const Design d(g, L1);
  Independent out;
  for (const auto& c : r.cusps) {
    M a, b;
    d.lengths(format_value(c.theta1, r.digits), format_value(c.alpha, r.digits), &a, &b);
    out.L2.push_back(a);
    out.L3.push_back(b);
  }
  return out;
}

// A rational with 6 decimals between two lengths and at least 1e-7 from every one: a cut.
bool cut_between(const M& a, const M& b, const std::vector<M>& all, mpq_class* cut) {
  const double mid = (a.d() + b.d()) / 2;
  const mpq_class c = number(std::to_string(std::llround(mid * 1e6)) + "e-6");
  const M cm = of(c);
  for (const auto& v : all)
    if (mabs(v - cm) <= M("1e-7")) return false;
  *cut = c;
  return true;
}

// Cuts between consecutive distinct values (sorted), each safely away from all of them.
std::vector<mpq_class> cuts_of(const std::vector<M>& values) {
  std::vector<M> v = values;
  std::sort(v.begin(), v.end(), [](const M& x, const M& y) { return mpfr_less_p(x.v, y.v); });
  std::vector<mpq_class> cuts;
  for (size_t i = 0; i + 1 < v.size(); ++i) {
    mpq_class c;
    if (mpfr_less_p(v[i].v, v[i + 1].v) && cut_between(v[i], v[i + 1], values, &c)) cuts.push_back(c);
  }
  return cuts;
}

std::string text_of(const mpq_class& q) { return q.get_str(); }

LegRange range(const mpq_class& lo, const std::optional<mpq_class>& hi) {
  return make_leg_range(lo, hi, text_of(lo), hi ? text_of(*hi) : "inf", "test");
}

bool inside(const M& x, const LegRange& r) { return of(r.lo) <= x && (!r.hi || x <= of(*r.hi)); }

// Every box against the unbounded report's cusps filtered by the independent lengths.
void check_boxes(const Geometry& g, const std::string& L1_text) {
  const mpq_class L1 = number(L1_text);
  CuspOptions opt;
  opt.digits = 30;
  const CuspReport r = compute_cusps(g, L1, L1_text, opt);
  REQUIRE(r.certified);
  const Independent ind = lengths_of(r, g, L1);
  const std::vector<mpq_class> c2 = cuts_of(ind.L2), c3 = cuts_of(ind.L3);
  std::vector<std::pair<std::string, JointLimits>> boxes;
  auto box = [&](const std::string& name, std::optional<LegRange> l2, std::optional<LegRange> l3, bool with_L1) {
    JointLimits l;
    l.leg[1] = l2;
    l.leg[2] = l3;
    if (with_L1) l.leg[0] = range(L1 - mpq_class(1, 2), L1 + mpq_class(1, 2));
    boxes.push_back({name, l});
  };
  if (!c2.empty()) {
    box("L2 only, cut at the middle", range(0, c2[c2.size() / 2]), std::nullopt, false);
    box("L2 only, from the middle up", range(c2[c2.size() / 2], std::nullopt), std::nullopt, true);
  }
  if (!c3.empty()) box("L3 only, cut", std::nullopt, range(c3[c3.size() / 2], std::nullopt), false);
  if (c2.size() >= 2 && !c3.empty())
    box("both legs cut", range(c2.front(), c2.back()), range(0, c3[(c3.size() + 1) / 2 - 1]), true);
  double top = 0;
  for (const auto& v : ind.L2) top = std::max(top, v.d());
  const mpq_class above(long(top) + 1);
  box("excludes every cusp", range(above, above + 1), std::nullopt, true);
  box("holds every cusp", range(0, std::nullopt), range(0, std::nullopt), true);
  for (const auto& [name, limits] : boxes) {
    INFO("slice " << L1_text << ", box " << name << ": " << limits.describe());
    int expected = 0;
    std::vector<bool> in;
    for (size_t k = 0; k < r.cusps.size(); ++k) {
      const bool i = (!limits.leg[1] || inside(ind.L2[k], *limits.leg[1])) &&
                     (!limits.leg[2] || inside(ind.L3[k], *limits.leg[2]));
      in.push_back(i);
      expected += i;
    }
    const BoundedCuspReport b = compute_cusps_within_limits(g, L1, L1_text, opt, limits);
    CHECK(b.limits.decided());
    CHECK(b.report.digits == opt.digits);
    REQUIRE(b.report.count() == r.count());
    CHECK(b.limits.count_within == expected);
    for (size_t k = 0; k < r.cusps.size(); ++k) {
      CHECK(format_value(b.report.cusps[k].theta1, 30) == format_value(r.cusps[k].theta1, 30));
      CHECK((b.limits.cusps[k].within == Within::Yes) == in[k]);
      if (b.limits.cusps[k].within == Within::No) CHECK(!b.limits.cusps[k].reason.empty());
    }
    if (name == "excludes every cusp") CHECK(b.limits.count_within == 0);
    if (name == "holds every cusp") CHECK(b.limits.count_within == r.count());
  }
}

std::string dec(int v) {
  const int a = std::abs(v);
  return std::string(v < 0 ? "-" : "") + std::to_string(a / 100) + "." + (a % 100 < 10 ? "0" : "") +
         std::to_string(a % 100);
}

// ---------------------------------------------------------------- cusps at a rational length

// |B_i - A_i|^2 in rationals at (cos theta1, sin theta1) = (c1, s1) and alpha = 0 (ca = 1) or pi
// (ca = -1), for a design with a rational q.
mpq_class leg_squared(const Geometry& g, const mpq_class& L1, int leg, const mpq_class& c1, const mpq_class& s1,
                      int ca) {
  const mpq_class x1 = L1 * c1, y1 = L1 * s1;
  mpq_class X, Y;
  if (leg == 2) {
    X = x1 + ca * g.d1() - g.a2();
    Y = y1;
  } else {
    mpz_class n = sqrt(g.q_squared().get_num()), d = sqrt(g.q_squared().get_den());
    REQUIRE(n * n == g.q_squared().get_num());
    REQUIRE(d * d == g.q_squared().get_den());
    X = x1 + ca * g.p() - g.a3x();
    Y = y1 + ca * mpq_class(n, d) - g.a3y();
  }
  return X * X + Y * Y;
}

bool rational_sqrt(const mpq_class& x, mpq_class* r) {
  mpz_class n = sqrt(x.get_num()), d = sqrt(x.get_den());
  if (n * n != x.get_num() || d * d != x.get_den()) return false;
  *r = mpq_class(n, d);
  return true;
}

struct RationalCusp {
  const char* spec;
  const char* L1;
  const char* t1;  // a rational inside the cusp's isolating interval, or "infinity"
  int ca;          // alpha = 0 (1) or pi (-1)
};

// Poses found in the special catalogue (tests/special_catalogue.hpp) and an exact-fiber design.
const RationalCusp kRationalCusps[] = {
    {"15/2,0,10,3,5,4", "14", "1/7", -1},           // a removed factor's root, alpha = pi
    {"26,288/13,120/13,13,5,12", "5", "-2/3", 1},   // a root of Q, alpha = 0
    {"12,6,8,6,5,5", "5", "-2/11", 1},              // a similar design
    {"12,6,8,6,5,5", "15", "-2/11", -1},
    {"6,3,-4,6,5,5", "7", "0", 1},                  // a mirror-congruent design: t1 = 0
    {"6,3,-4,6,5,5", "7", "infinity", 1},           // and theta1 = pi
    {"12,5,0,6,4,2", "5", "0", -1},                 // a flat platform on a collinear base
    {"12,5,0,6,4,2", "5", "infinity", 1},
};

}  // namespace

TEST_CASE("cusps within limits: zein2006 at several L1, boxes against lengths recomputed in MPFR",
          "[cusp_limits]") {
  const Geometry g = geometry(kZein2006);
  for (const char* L1 : {"14.98", "10", "17", "20.5"}) check_boxes(g, L1);
}

TEST_CASE("cusps within limits: 20 seeded random slices, boxes against lengths recomputed in MPFR",
          "[cusp_limits]") {
  const unsigned long s = seed(20261226);
  INFO("seed " << s << " (CUSPIDAL_SEED)");
  std::mt19937_64 rng(s);
  std::uniform_int_distribution<int> coord(1000, 2000), shift(-500, 1500), side(1000, 2500), leg(1000, 2500);
  for (int n = 0; n < 20; ++n) {
    int d1, d2, d3;
    do {
      d1 = side(rng), d2 = side(rng), d3 = side(rng);
    } while (!(d1 < d2 + d3 && d2 < d1 + d3 && d3 < d1 + d2));
    const std::array<std::string, 6> spec = {dec(coord(rng)), dec(shift(rng)), dec(coord(rng) - 500), dec(d1), dec(d2), dec(d3)};
    const std::string L1 = dec(leg(rng));
    INFO("design " << spec[0] << "," << spec[1] << "," << spec[2] << "," << spec[3] << "," << spec[4] << "," << spec[5]
                   << " at L1 = " << L1);
    check_boxes(geometry(spec), L1);
  }
}

TEST_CASE("cusps within limits: a length equal to a bound, decided exactly (closed ranges)", "[cusp_limits]") {
  for (const auto& rc : kRationalCusps) {
    const Geometry g = resolve_geometry(rc.spec, "geometry");
    const mpq_class L1 = number(rc.L1);
    INFO(rc.spec << " at L1 = " << rc.L1 << ", t1 = " << rc.t1 << ", alpha = " << (rc.ca > 0 ? "0" : "pi"));
    const bool at_pi = std::string(rc.t1) == "infinity";
    const mpq_class t1 = at_pi ? mpq_class(0) : number(rc.t1);
    const mpq_class c1 = at_pi ? mpq_class(-1) : (1 - t1 * t1) / (1 + t1 * t1);
    const mpq_class s1 = at_pi ? mpq_class(0) : 2 * t1 / (1 + t1 * t1);
    CuspOptions opt;
    const CuspReport r = compute_cusps(g, L1, rc.L1, opt);
    REQUIRE(r.certified);
    // The cusp at that pose: t1 in its isolating interval (exactly), alpha within 1e-12.
    int at = -1;
    for (size_t k = 0; k < r.cusps.size(); ++k) {
      const auto& c = r.cusps[k];
      const bool t1_ok = at_pi ? c.t1_infinite : !c.t1_infinite && c.t1_lo <= t1 && t1 <= c.t1_hi;
      Arb target;
      if (rc.ca < 0) arb_const_pi(target.get(), 128);
      Arb a;
      arb_abs(a.get(), c.alpha.get());
      arb_sub(a.get(), a.get(), target.get(), 128);
      if (t1_ok && arf_cmpabs_2exp_si(arb_midref(a.get()), -40) < 0) at = int(k);
    }
    REQUIRE(at >= 0);
    int rational_legs = 0;
    for (int leg : {2, 3}) {
      mpq_class b;
      if (!rational_sqrt(leg_squared(g, L1, leg, c1, s1, rc.ca), &b)) continue;  // an irrational length
      ++rational_legs;
      const M check = of(b);
      M L2, L3;
      Design(g, L1).lengths(format_value(r.cusps[at].theta1, 15), format_value(r.cusps[at].alpha, 15), &L2, &L3);
      CHECK(mabs((leg == 2 ? L2 : L3) - check) <= M("1e-12"));
      const mpq_class eps(1, mpz_class("1000000000000000000000000000000"));  // 10^-30
      const mpq_class below = b > 1 ? b - 1 : mpq_class(0);
      struct Case {
        LegRange range;
        bool inside;
      };
      const Case cases[] = {{range(b, b + 1), true},   {range(below, b), true},  {range(b, b), true},
                            {range(b, std::nullopt), true}, {range(b + eps, b + 1), false}, {range(below, b - eps), false}};
      for (const auto& cs : cases) {
        JointLimits limits;
        limits.leg[leg - 1] = cs.range;
        INFO("L" << leg << " = " << b.get_str() << " exactly; limits " << limits.describe());
        const BoundedCuspReport bounded = compute_cusps_within_limits(g, L1, rc.L1, opt, limits);
        REQUIRE(bounded.report.count() == r.count());
        const CuspWithin& w = bounded.limits.cusps[at];
        INFO("reason: " << w.reason);
        CHECK(w.within == (cs.inside ? Within::Yes : Within::No));
        CHECK(bounded.report.digits == opt.digits);
      }
    }
    CHECK(rational_legs > 0);
  }
}

TEST_CASE("cusps within limits: the exact test tells zein2006's irrational L2 from a 100-digit rational",
          "[cusp_limits]") {
  const Geometry g = geometry(kZein2006);
  const mpq_class L1 = number("14.98");
  CuspOptions opt;
  opt.digits = 120;
  const CuspReport r = compute_cusps(g, L1, "14.98", opt);
  REQUIRE(r.count() == 6);
  const ScaledSlice s = ScaledSlice::make(g, L1);
  for (size_t k = 0; k < r.cusps.size(); k += 5) {
    const auto& c = r.cusps[k];
    REQUIRE(c.exact);
    CHECK(c.exact->t1_poly.degree() == 24);
    for (int leg : {2, 3}) {
      const std::string v = format_value(leg == 2 ? c.L2 : c.L3, 100);  // 100 digits, off by ~1e-99
      const mpq_class b = number(v);
      const auto t0 = std::chrono::steady_clock::now();
      const elimination::EqualityTest t = elimination::leg_squared_equals(s, *c.exact, c.theta1, c.alpha, leg, b * b);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      INFO("cusp " << k + 1 << ", L" << leg << " against " << v << ": " << t.why << " (" << seconds << " s)");
      CHECK(t.verdict == elimination::Equality::Differs);
      CHECK(seconds < 30);
    }
  }
}
