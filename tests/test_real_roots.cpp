// roots/real_roots on its own: the certified positive real roots of a set of integer
// polynomials. Every answer is checked exactly against an independent route: planted rational
// roots must come back as themselves, and every interval is checked with Sturm sequences over
// GMP rationals (tests/exact_poly.hpp) to hold exactly one root of each input it names and none
// of the others, with no positive root left out.
#include <catch2/catch.hpp>
#include <algorithm>
#include <random>

#include "exact_poly.hpp"
#include "roots/arb_util.hpp"
#include "roots/precision.hpp"
#include "roots/real_roots.hpp"
#include "test_seed.hpp"

using namespace cuspidal;
using namespace exact_test;

namespace {

// Checks everything positive_real_roots promises about `r` for `inputs`, exactly. Returns the
// number of roots.
size_t check_exactly(const std::vector<ZPoly>& inputs, const PositiveRoots& r) {
  std::vector<QPoly> sq;
  std::vector<Sturm> sturm;
  for (const auto& f : inputs) {
    QPoly p = from_z(f);
    // Without the root 0 (the module looks at positive roots only).
    while (p.size() > 1 && p[0] == 0) p.erase(p.begin());
    sq.push_back(p.size() > 1 ? squarefree(p) : QPoly{1});
    sturm.emplace_back(sq.back());
  }
  for (size_t k = 0; k < r.roots.size(); ++k) {
    const LabelledRoot& x = r.roots[k];
    CAPTURE(k, x.lo.get_str(), x.hi.get_str());
    REQUIRE(x.lo <= x.hi);
    CHECK(x.lo > 0);
    if (k > 0) CHECK(r.roots[k - 1].hi < x.lo);  // increasing, disjoint
    std::vector<int> of;
    for (size_t i = 0; i < inputs.size(); ++i) {
      const int n = x.lo == x.hi ? (eval(sq[i], x.lo) == 0 ? 1 : 0) : sturm[i].count_closed(x.lo, x.hi);
      CAPTURE(i, n);
      CHECK(n <= 1);
      if (n == 1) of.push_back(int(i));
    }
    CHECK(of == x.of);
    CHECK_FALSE(of.empty());
    mpq_class blo, bhi;
    ball_endpoints(x.ball, &blo, &bhi);
    if (x.lo < x.hi) {
      // The ball lies in the interval and holds the root.
      CHECK(blo >= x.lo);
      CHECK(bhi <= x.hi);
      if (!of.empty()) CHECK(sturm[size_t(of[0])].count_closed(blo, bhi) == 1);
    } else {
      // A rational root's ball holds the root itself.
      CHECK(blo <= x.lo);
      CHECK(x.hi <= bhi);
    }
    // Whatever the root, its ball holds no other root of its basis element (what a caller that
    // refines it needs, e.g. a RealRootOf).
    REQUIRE(x.basis >= 0);
    REQUIRE(size_t(x.basis) < r.basis.size());
    CHECK(Sturm(squarefree(from_z(r.basis[size_t(x.basis)]))).count_closed(blo, bhi) == 1);
  }
  // No positive root left out: the square-free part of the product has as many roots in
  // (0, bound] as there are intervals.
  QPoly prod{1};
  for (const auto& p : sq) prod = mul(prod, p);
  const QPoly s = prod.size() > 1 ? squarefree(prod) : QPoly{1};
  if (s.size() > 1) {
    const Sturm all(s);
    CHECK(size_t(all.variations(0) - all.variations(cauchy_bound(s))) == r.roots.size());
  } else {
    CHECK(r.roots.empty());
  }
  return r.roots.size();
}

// lo * 10^k is an integer for some k <= max_k: a decimal with at most max_k digits after the point.
bool short_decimal(const mpq_class& x, long max_k) {
  mpz_class ten = 1;
  for (long k = 0; k <= max_k; ++k, ten *= 10) {
    mpq_class y = x * mpq_class(ten);
    y.canonicalize();
    if (y.get_den() == 1) return true;
  }
  return false;
}

long floor_log10(const mpq_class& x) {
  long e = 0;
  mpq_class y = x;
  while (y >= 10) y /= 10, ++e;
  while (y < 1) y *= 10, --e;
  return e;
}

}  // namespace

TEST_CASE("real roots: planted rational roots come back exactly, whatever the degree of the factor they sit in",
          "[real_roots]") {
  // (7x - 3)(x^12 + 3x^5 - 11x + 2): one square-free input of degree 13 with the root 3/7.
  const ZPoly hard = zpoly({2, -11, 0, 0, 0, 3, 0, 0, 0, 0, 0, 0, 1});
  // (x - 4)^2 (13x - 4)(x^20 - x - 1) x^3 (x + 2): a double root, the root 0 and a negative one.
  const ZPoly big = power(root_at(4, 1), 2) * root_at(4, 13) * zpoly({-1, -1, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                                                                      0, 0, 0, 0, 0, 0, 0, 0, 0, 1}) *
                    zpoly({0, 0, 0, 1}) * root_at(-2, 1);
  // A root with large numerator and denominator: 987654321/123456788.
  const ZPoly wide = root_at(987654321, 123456788) * zpoly({5, 0, 1});  // x^2 + 5: no real root
  const std::vector<ZPoly> inputs = {root_at(3, 7) * hard, big, wide};
  const PositiveRoots r = positive_real_roots(inputs, 12);
  check_exactly(inputs, r);
  // The planted rational roots, each exact.
  for (mpq_class planted : {mpq_class(3, 7), mpq_class(4), mpq_class(4, 13), mpq_class(987654321, 123456788)}) {
    planted.canonicalize();  // 58097313/7262164
    CAPTURE(planted.get_str());
    int found = 0;
    for (const auto& x : r.roots)
      if (x.lo == planted && x.hi == planted) {
        ++found;
        CHECK(x.degree == 1);
      }
    CHECK(found == 1);
  }
  // The others are irrational: the positive roots of x^12 + 3x^5 - 11x + 2 and x^20 - x - 1.
  int irrational = 0;
  for (const auto& x : r.roots) irrational += x.lo < x.hi;
  const Sturm s12(from_z(hard)), s20(from_z(zpoly({-1, -1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1})));
  CHECK(irrational == s12.variations(0) - s12.variations(100) + s20.variations(0) - s20.variations(100));
  CHECK(irrational >= 2);
}

TEST_CASE("real roots: irrational roots in disjoint intervals with exactly one root each, shared roots labelled "
          "with every input, complex, negative and zero roots ignored", "[real_roots]") {
  // A = (x - 3)(x^2 - 5), B = (x^2 - 5)(x - 7)(x^2 + 1), C = x^3 - 2, D = (x + 1)(x^2 + x + 1), E = 5.
  const ZPoly x2m5 = zpoly({-5, 0, 1});
  const std::vector<ZPoly> inputs = {root_at(3, 1) * x2m5, x2m5 * root_at(7, 1) * zpoly({1, 0, 1}), zpoly({-2, 0, 0, 1}),
                                     root_at(-1, 1) * zpoly({1, 1, 1}), zpoly({5})};
  const PositiveRoots r = positive_real_roots(inputs, 15);
  REQUIRE(check_exactly(inputs, r) == 4);  // 2^(1/3), sqrt 5, 3, 7
  CHECK(r.roots[0].of == std::vector<int>{2});
  CHECK(r.roots[1].of == std::vector<int>{0, 1});
  CHECK(r.roots[1].degree == 2);
  CHECK(r.roots[2].lo == 3);
  CHECK(r.roots[3].lo == 7);
  // No input without positive roots gives anything.
  CHECK(positive_real_roots({zpoly({1, 1, 1}), zpoly({3, 1}), zpoly({0, 0, 1}), zpoly({-4})}, 10).roots.empty());
}

TEST_CASE("real roots: roots very close together are separated, within one input and across inputs", "[real_roots]") {
  // Mignotte's x^7 - 2 (10^4 x - 1)^2: two positive roots within about 1e-18 of each other near 1e-4.
  ZPoly m = zpoly({0, 0, 0, 0, 0, 0, 0, 1});
  {
    const ZPoly a = zpoly({-1, 10000});
    m = m - (a * a) * mpz_class(2);
  }
  // sqrt 2 and sqrt(2 + 10^-40): two inputs whose roots differ by about 3.5e-41.
  mpz_class big;
  mpz_ui_pow_ui(big.get_mpz_t(), 10, 40);
  const ZPoly near2 = zpoly_mpz({-(2 * big + 1), 0, big});
  // (10^30 x - 1)(10^60 x - 10^30 - 1): the rational roots 10^-30 and 10^-30 + 10^-60.
  mpz_class e30;
  mpz_ui_pow_ui(e30.get_mpz_t(), 10, 30);
  const ZPoly tiny = root_at(1, e30) * root_at(e30 + 1, e30 * e30);
  const std::vector<ZPoly> inputs = {m, zpoly({-2, 0, 1}), near2, tiny};
  for (int digits : {5, 30}) {
    CAPTURE(digits);
    const PositiveRoots r = positive_real_roots(inputs, digits);
    check_exactly(inputs, r);
    // Mignotte's pair is two roots (the independent count), sqrt 2 and its neighbour two more.
    const Sturm sm(squarefree(from_z(m)));
    const mpq_class lo(1, 100000), hi(2, 10000);
    CHECK(sm.count_closed(lo, hi) == 2);
    int near_1e4 = 0, near_sqrt2 = 0, tiny_roots = 0;
    for (const auto& x : r.roots) {
      near_1e4 += x.lo >= lo && x.hi <= hi;
      near_sqrt2 += x.lo >= mpq_class(14, 10) && x.hi <= mpq_class(15, 10);
      tiny_roots += x.hi < mpq_class(1, 1000000);
    }
    CHECK(near_1e4 == 2);
    CHECK(near_sqrt2 == 2);
    CHECK(tiny_roots == 2);  // exact or not: see the next test
  }
}

// Reported with issue 25, item 7: two rational roots close together in one input came back as
// intervals. Their exactness hung on numerics: each real ball was refined (interval Newton, its
// working precision then fixed at prec + 32 bits) until it was narrower than 1/lc^2, which the
// cancellation among large coefficients prevented. Rational roots are now found by algebra alone
// (Hensel's lifting modulo a prime and rational reconstruction, roots/real_roots.cpp), and how
// close they are plays no part.
TEST_CASE("real roots: two rational roots close together in one input both come back exact", "[real_roots]") {
  for (const unsigned k : {8u, 10u, 20u, 30u}) {
    CAPTURE(k);
    mpz_class e;
    mpz_ui_pow_ui(e.get_mpz_t(), 10, k);
    // At unit scale, (x - 1)(10^k x - 10^k - 1), and near 0, (10^k x - 1)(10^2k x - 10^k - 1).
    const std::vector<std::pair<ZPoly, std::vector<mpq_class>>> cases = {
        {root_at(1, 1) * root_at(e + 1, e), {mpq_class(1), mpq_class(e + 1, e)}},
        {root_at(1, e) * root_at(e + 1, e * e), {mpq_class(1, e), mpq_class(e + 1, e * e)}}};
    for (const auto& [f, planted] : cases) {
      const PositiveRoots r = positive_real_roots({f}, 10);
      REQUIRE(check_exactly({f}, r) == 2);
      for (size_t i = 0; i < 2; ++i) {
        mpq_class p = planted[i];
        p.canonicalize();
        CAPTURE(p.get_str(), r.roots[i].lo.get_str(), r.roots[i].hi.get_str());
        CHECK(r.roots[i].lo == p);
        CHECK(r.roots[i].hi == p);
      }
    }
  }
}

// The same class by another route: the roots are planted (a fixed seed chooses them), spread
// over several clusters and inputs, beside irrational roots; the answers are checked against
// the planted values and by exact Sturm counts (check_exactly).
TEST_CASE("real roots: clusters of rational roots within 1e-12 and rational roots beside irrational ones come back "
          "exact", "[real_roots]") {
  mpz_class e12, e30;
  mpz_ui_pow_ui(e12.get_mpz_t(), 10, 12);
  mpz_ui_pow_ui(e30.get_mpz_t(), 10, 30);
  std::mt19937_64 rng(cuspidal_test::seed(4417));
  for (int round = 0; round < 6; ++round) {
    CAPTURE(round);
    std::vector<ZPoly> inputs(1 + rng() % 2, zpoly({1}));
    std::vector<mpq_class> planted;
    auto plant = [&](const mpq_class& v, size_t input) {
      mpq_class p = v;
      p.canonicalize();
      inputs[input] = inputs[input] * root_at(p.get_num(), p.get_den());
      if (std::find(planted.begin(), planted.end(), p) == planted.end()) planted.push_back(p);
    };
    // Two clusters of three rational roots: within 1e-12 of each other at the scale of the
    // centre, with denominators other than powers of ten, and one at a spacing of 1e-30.
    for (int c = 0; c < 2; ++c) {
      const mpq_class centre(long(1 + rng() % 40), long(1 + rng() % 9));
      const mpz_class& scale = c == 0 ? e12 : e30;
      for (long j : {0L, 1L, 3L}) plant(centre + mpq_class(j, 7 * scale), rng() % inputs.size());
    }
    // A rational root beside an irrational one: sqrt(n) and its decimal truncations at 12 and at
    // 30 digits (the roots of x^2 - n and of 10^k x - floor(10^k sqrt n)), in one input.
    const long n = 2 + long(rng() % 5) * 3;  // 2, 5, 8, 11, 14: not squares
    const size_t with_sqrt = rng() % inputs.size();
    inputs[with_sqrt] = inputs[with_sqrt] * zpoly({-n, 0, 1});
    for (const mpz_class* scale : {&e12, &e30}) {
      mpz_class t;
      mpz_sqrt(t.get_mpz_t(), mpz_class(n * *scale * *scale).get_mpz_t());
      plant(mpq_class(t, *scale), with_sqrt);
    }
    const PositiveRoots r = positive_real_roots(inputs, 10);
    check_exactly(inputs, r);
    for (const mpq_class& p : planted) {
      CAPTURE(p.get_str());
      int found = 0;
      for (const auto& x : r.roots) found += x.lo == p && x.hi == p;
      CHECK(found == 1);
    }
    // sqrt(n) itself is the one root that is not exact.
    int intervals = 0;
    for (const auto& x : r.roots) intervals += x.lo < x.hi;
    CHECK(intervals == 1);
    // Two threads: the same answer.
    const PositiveRoots two = positive_real_roots(inputs, 10, 2);
    REQUIRE(two.roots.size() == r.roots.size());
    for (size_t k = 0; k < r.roots.size(); ++k) {
      CHECK(two.roots[k].lo == r.roots[k].lo);
      CHECK(two.roots[k].hi == r.roots[k].hi);
      CHECK(two.roots[k].of == r.roots[k].of);
    }
  }
}

TEST_CASE("real roots: an interval next to a root far closer than the digits asked still has short decimal ends",
          "[real_roots]") {
  // sqrt 2 beside its decimal truncation at k digits: the interval of sqrt 2 must exclude a root
  // 10^-k away. Its ends were once left at the ball's own dyadic ends (hundreds of digits) when
  // the neighbour was more than 60 decimals finer than the digits asked.
  for (const unsigned k : {40u, 80u, 150u}) {
    CAPTURE(k);
    mpz_class e, t;
    mpz_ui_pow_ui(e.get_mpz_t(), 10, k);
    mpz_sqrt(t.get_mpz_t(), mpz_class(2 * e * e).get_mpz_t());
    const std::vector<ZPoly> inputs = {zpoly({-2, 0, 1}) * root_at(t, e)};
    const PositiveRoots r = positive_real_roots(inputs, 10);
    REQUIRE(check_exactly(inputs, r) == 2);
    CHECK(r.roots[0].lo == r.roots[0].hi);
    mpq_class truncation(t, e);
    truncation.canonicalize();
    CHECK(r.roots[0].lo == truncation);
    const LabelledRoot& x = r.roots[1];
    CAPTURE(x.lo.get_str(), x.hi.get_str());
    REQUIRE(x.lo < x.hi);
    CHECK(short_decimal(x.lo, long(k) + 4));
    CHECK(short_decimal(x.hi, long(k) + 4));
  }
}

TEST_CASE("real roots: two roots closer than the precision cap can tell apart are an undecided answer with its "
          "reason, not an exception", "[real_roots]") {
  // sqrt 2 and its decimal truncation at 12100 digits: about 10^-12100 < 2^-40000 apart, while
  // the isolation stops at 2^15 bits (precision::kMax).
  mpz_class e, t;
  mpz_ui_pow_ui(e.get_mpz_t(), 10, 12100);
  mpz_sqrt(t.get_mpz_t(), mpz_class(2 * e * e).get_mpz_t());
  const std::vector<ZPoly> inputs = {zpoly({-2, 0, 1}), root_at(t, e)};
  for (int threads : {1, 2}) {
    CAPTURE(threads);
    const PositiveRoots r = positive_real_roots(inputs, 10, threads);
    CHECK_FALSE(r.ok());
    CHECK(r.roots.empty());
    CHECK(r.why.find("could not be separated") != std::string::npos);
    CHECK(r.why.find("precision cap") != std::string::npos);
    CHECK(r.max_prec <= precision::kMax);
    // The reason survives the text form (the isolation may run in a child process).
    const PositiveRoots back = deserialize_positive_roots(serialize(r));
    CHECK(back.why == r.why);
    CHECK(back.roots.empty());
  }
  // Decided answers keep an empty reason through the text form.
  const PositiveRoots fine = positive_real_roots({zpoly({-2, 0, 1})}, 10);
  CHECK(fine.ok());
  CHECK(deserialize_positive_roots(serialize(fine)).ok());
}

TEST_CASE("real roots: the digits asked are honoured: relative width about 10^-digits, short decimal endpoints",
          "[real_roots]") {
  const std::vector<ZPoly> inputs = {zpoly({-2, 0, 1}), zpoly({-3, 0, 0, 1}), zpoly({-1, -1, 0, 0, 0, 1}),
                                     zpoly({-1000003, 0, 1}), zpoly({-1, 0, 1000003})};
  for (int digits : {3, 8, 20, 60}) {
    CAPTURE(digits);
    const PositiveRoots r = positive_real_roots(inputs, digits);
    REQUIRE(check_exactly(inputs, r) == 5);
    for (const auto& x : r.roots) {
      CAPTURE(x.lo.get_str(), x.hi.get_str());
      REQUIRE(x.lo < x.hi);
      // Narrow enough: width <= 3 * 10^-digits * the root (a decimal step of 10^-digits relative on
      // each side of the ball).
      mpz_class ten;
      mpz_ui_pow_ui(ten.get_mpz_t(), 10, unsigned(digits));
      CHECK((x.hi - x.lo) * mpq_class(ten) <= 3 * x.lo);
      // Not narrower than needed by more than a couple of digits, and short decimals.
      const long k = digits + 2 - floor_log10(x.lo);
      CHECK(short_decimal(x.lo, k));
      CHECK(short_decimal(x.hi, k));
      if (digits >= 8) CHECK((x.hi - x.lo) * mpq_class(ten) * 1000 >= x.lo);
    }
  }
}

TEST_CASE("real roots: random products of planted rational roots and small polynomials (seeded), 1 and 2 threads",
          "[real_roots][random]") {
  const unsigned long seed = cuspidal_test::seed(2507);
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  for (int round = 0; round < 30; ++round) {
    CAPTURE(round);
    std::vector<ZPoly> inputs;
    std::vector<mpq_class> planted;
    const int n = 1 + int(rng() % 3);
    for (int i = 0; i < n; ++i) {
      ZPoly f = zpoly({1});
      for (int k = int(rng() % 4); k > 0; --k) {
        const long p = long(rng() % 41) - 10, q = 1 + long(rng() % 12);
        f = f * power(root_at(p, q), 1 + int(rng() % 2));
        if (p > 0) planted.push_back(mpq_class(p, q));
      }
      std::vector<long> c(2 + rng() % 6);
      for (auto& v : c) v = long(rng() % 21) - 10;
      if (c.back() == 0) c.back() = 1;
      f = f * zpoly(c);
      inputs.push_back(f);
    }
    const PositiveRoots one = positive_real_roots(inputs, 10, 1);
    check_exactly(inputs, one);
    for (auto& p : planted) {
      p.canonicalize();
      bool found = false;
      for (const auto& x : one.roots) found = found || (x.lo == p && x.hi == p);
      CAPTURE(p.get_str());
      CHECK(found);
    }
    const PositiveRoots two = positive_real_roots(inputs, 10, 2);
    REQUIRE(two.roots.size() == one.roots.size());
    for (size_t k = 0; k < one.roots.size(); ++k) {
      CHECK(two.roots[k].lo == one.roots[k].lo);
      CHECK(two.roots[k].hi == one.roots[k].hi);
      CHECK(two.roots[k].of == one.roots[k].of);
    }
  }
}

TEST_CASE("real roots: shortest decimals lie strictly inside their interval and have the fewest digits",
          "[real_roots]") {
  const std::vector<std::pair<mpq_class, mpq_class>> cases = {
      {mpq_class(1, 3), mpq_class(1, 2)}, {mpq_class(141, 100), mpq_class(142, 100)},
      {mpq_class(0), mpq_class(1, 1000)}, {mpq_class(99, 10), mpq_class(101, 10)},
      {mpq_class(7), mpq_class(8)},       {mpq_class(123456789, 1000000000), mpq_class(123456790, 1000000000)}};
  for (const auto& [lo, hi] : cases) {
    CAPTURE(lo.get_str(), hi.get_str());
    const mpq_class m = shortest_decimal_between(lo, hi);
    CHECK(lo < m);
    CHECK(m < hi);
    // The fewest digits after the point: no decimal with one digit fewer lies inside.
    long k = 0;
    while (!short_decimal(m, k)) ++k;
    if (k > 0) {
      mpz_class ten;
      mpz_ui_pow_ui(ten.get_mpz_t(), 10, unsigned(k - 1));
      // The multiples of 10^-(k-1) inside (lo, hi): none.
      mpq_class step(1, ten);
      mpz_class first;
      mpq_class s = lo / step;
      mpz_fdiv_q(first.get_mpz_t(), s.get_num_mpz_t(), s.get_den_mpz_t());
      CHECK(mpq_class(first + 1) * step >= hi);
    }
  }
  CHECK(shortest_decimal_above(mpq_class(3, 7)) > mpq_class(3, 7));
}

// Issue 28: the route by pieces (the inputs' square-free decompositions and the gcds between
// them kept apart) against the route by whole basis elements, on seeded inputs that share
// factors and carry repeated ones, so that the pieces are finer than the basis elements: the
// same basis, in the same order, and the same intervals with the same labels; the pieces' answer
// also passes every exact check of check_exactly (Sturm sequences over Q).
TEST_CASE("real roots: the route by pieces and the route by whole basis elements agree (seeded products with "
          "shared and repeated factors)",
          "[real_roots][random]") {
  const unsigned long seed = cuspidal_test::seed(2828);
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  long finer = 0;  // rounds where some basis element was isolated in more than one piece
  for (int round = 0; round < 25; ++round) {
    CAPTURE(round);
    // A pool of factors: planted rational roots and small dense polynomials.
    std::vector<ZPoly> pool;
    for (int k = 0; k < 6; ++k) {
      if (rng() % 3 == 0) {
        pool.push_back(root_at(long(rng() % 41) - 10, 1 + long(rng() % 9)));
        continue;
      }
      std::vector<long> c(3 + rng() % 6);
      for (auto& v : c) v = long(rng() % 31) - 15;
      if (c.back() == 0) c.back() = 1;
      pool.push_back(zpoly(c));
    }
    std::vector<ZPoly> inputs;
    for (int i = 0, n = 2 + int(rng() % 3); i < n; ++i) {
      ZPoly f = zpoly({1});
      for (const ZPoly& p : pool)
        if (rng() % 2) f = f * power(p, 1 + int(rng() % 3));
      if (rng() % 4 == 0) f = f * zpoly({0, 1});  // the root 0, ignored
      inputs.push_back(f);
    }
    const PositiveRoots whole = positive_real_roots(inputs, 10, 1, {}, RootRoute::Whole);
    const PositiveRoots pieces = positive_real_roots(inputs, 10, 2, {}, RootRoute::Pieces);
    REQUIRE(whole.ok());
    REQUIRE(pieces.ok());
    check_exactly(inputs, pieces);
    REQUIRE(pieces.basis.size() == whole.basis.size());
    for (size_t b = 0; b < whole.basis.size(); ++b) {
      CHECK(pieces.basis[b] == whole.basis[b]);
      CHECK(pieces.basis_of[b] == whole.basis_of[b]);
    }
    REQUIRE(pieces.roots.size() == whole.roots.size());
    for (size_t k = 0; k < whole.roots.size(); ++k) {
      CAPTURE(k, whole.roots[k].lo.get_str(), whole.roots[k].hi.get_str());
      CHECK(pieces.roots[k].lo == whole.roots[k].lo);
      CHECK(pieces.roots[k].hi == whole.roots[k].hi);
      CHECK(pieces.roots[k].of == whole.roots[k].of);
      CHECK(pieces.roots[k].degree == whole.roots[k].degree);
      CHECK(pieces.roots[k].basis == whole.roots[k].basis);
    }
    // The pieces split the basis elements: the same total degree, in more polynomials when an
    // input has a repeated factor beside a simple one.
    long total = 0, in_pieces = 0;
    for (const auto& f : whole.basis) total += f.degree();
    for (const ZPoly& f : pieces.isolated) in_pieces += f.degree();
    CHECK(in_pieces == total);
    CHECK(whole.isolated.size() == whole.basis.size());
    finer += pieces.isolated.size() > whole.basis.size();
  }
  CHECK(finer >= 10);
}
