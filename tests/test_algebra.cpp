// Exact numbers, bivariate arithmetic, half-angle forms, the modular resultant: each checked
// against an identity or an independent computation (randomized with a fixed seed).
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include <random>

#include "algebra/parallel.hpp"
#include "algebra/exact_number.hpp"
#include "algebra/half_angle.hpp"
#include "elimination/resultant.hpp"
#include "test_seed.hpp"

using namespace cuspidal;

namespace {

IntPoly2 random_poly(std::mt19937_64& rng, int d1, int d2, int range = 50) {
  std::uniform_int_distribution<int> c(-range, range);
  IntPoly2 p(d1, d2);
  for (int i = 0; i <= d1; ++i)
    for (int j = 0; j <= d2; ++j) p.at(i, j) = c(rng);
  return p;
}

mpz_class eval(const IntPoly2& p, const mpz_class& x, const mpz_class& y) {
  mpz_class s = 0, xp = 1;
  for (int i = 0; i <= p.deg1(); ++i, xp *= x) {
    mpz_class yp = 1;
    for (int j = 0; j <= p.deg2(); ++j, yp *= y) s += p.at(i, j) * xp * yp;
  }
  return s;
}

// (a + w b) at a point, as the pair (a, b).
std::pair<mpz_class, mpz_class> eval(const ZwPoly2& p, const mpz_class& x, const mpz_class& y) {
  return {eval(p.a, x, y), eval(p.b, x, y)};
}

}  // namespace

TEST_CASE("exact numbers are read exactly, bad ones are named", "[algebra]") {
  CHECK(parse_exact_number("15.91", "f") == mpq_class(1591, 100));
  CHECK(parse_exact_number("-2.5e-3", "f") == mpq_class(-1, 400));
  CHECK(parse_exact_number("1e3", "f") == 1000);
  CHECK(parse_exact_number(".5", "f") == mpq_class(1, 2));
  CHECK(parse_exact_number(" 6/4 ", "f") == mpq_class(3, 2));
  for (const char* bad : {"", "abc", "1/0", "1e999999", "1.2.3", "--1", "1/", "/2", "1e", "0x10", "nan", "inf"})
    CHECK_THROWS_AS(parse_exact_number(bad, "field"), InputError);
  try {
    parse_exact_number("abc", "L1");
  } catch (const InputError& e) {
    CHECK(e.field() == "L1");
  }
  CHECK(exact_decimal_or_fraction(mpq_class(1591, 100)) == "15.91");
  CHECK(exact_decimal_or_fraction(mpq_class(-1, 8)) == "-0.125");
  CHECK(exact_decimal_or_fraction(mpq_class(1, 3)) == "1/3");
}

TEST_CASE("bivariate products agree with products of values", "[algebra]") {
  std::mt19937_64 rng(cuspidal_test::seed(11));
  const mpz_class D = 7;
  const QuadraticField K = QuadraticField::adjoin_sqrt(D);
  for (int trial = 0; trial < 30; ++trial) {
    ZwPoly2 f{random_poly(rng, 3, 2), random_poly(rng, 3, 2)}, g{random_poly(rng, 2, 4), random_poly(rng, 2, 4)};
    const ZwPoly2 h = mul(f, g, K);
    const mpz_class x = int(rng() % 9) - 4, y = int(rng() % 9) - 4;
    auto [fa, fb] = eval(f, x, y);
    auto [ga, gb] = eval(g, x, y);
    auto [ha, hb] = eval(h, x, y);
    INFO("seed " << cuspidal_test::seed(11) << " trial " << trial);
    CHECK(ha == fa * ga + D * fb * gb);
    CHECK(hb == fa * gb + fb * ga);
  }
}

TEST_CASE("division by 1 + t^2 inverts multiplication and refuses a remainder", "[algebra]") {
  std::mt19937_64 rng(cuspidal_test::seed(12));
  for (int trial = 0; trial < 20; ++trial) {
    const IntPoly2 f = random_poly(rng, 3, 3);
    for (int var = 1; var <= 2; ++var) {
      IntPoly2 q;
      REQUIRE(f.times_one_plus_square_power(var, 2).divide_by_one_plus_square(var, &q));
      IntPoly2 q2;
      REQUIRE(q.divide_by_one_plus_square(var, &q2));
      CHECK(q2 == f);
      IntPoly2 g = f.times_one_plus_square_power(var, 1);
      g.at(0, 0) += 1;  // now not divisible
      CHECK_FALSE(g.divide_by_one_plus_square(var, &q));
    }
  }
}

TEST_CASE("half-angle forms: cos^2 + sin^2 = 1 and d/dtheta sin = cos", "[algebra]") {
  HalfAngleAlgebra A(QuadraticField::rationals());
  for (int var = 1; var <= 2; ++var) {
    const HalfAngleForm c = var == 1 ? HalfAngleForm::cos_theta1() : HalfAngleForm::cos_alpha();
    const HalfAngleForm s = var == 1 ? HalfAngleForm::sin_theta1() : HalfAngleForm::sin_alpha();
    HalfAngleForm one = A.add(A.mul(c, c), A.mul(s, s));
    A.reduce(&one);
    CHECK(one.m == 0);
    CHECK(one.n == 0);
    CHECK(one.num.a == IntPoly2::constant(1));
    // 2 d/dtheta sin = 2 cos, 2 d/dtheta cos = -2 sin.
    HalfAngleForm ds = A.sub(A.twice_derivative(s, var), A.scale(c, 2));
    HalfAngleForm dc = A.add(A.twice_derivative(c, var), A.scale(s, 2));
    A.reduce(&ds);
    A.reduce(&dc);
    CHECK(ds.num.is_zero());
    CHECK(dc.num.is_zero());
  }
}

TEST_CASE("modular resultant: Res_t(t - a(t1), g) = g(t1, a(t1)) and multiplicativity", "[algebra]") {
  std::mt19937_64 rng(cuspidal_test::seed(13));
  for (bool rational : {true, false}) {
    const QuadraticField K = rational ? QuadraticField::rationals() : QuadraticField::adjoin_sqrt(13);
    const mpz_class& D = K.D();
    for (int trial = 0; trial < 8; ++trial) {
      // f = t - a(t1): Res_t(f, g) = g(t1, a(t1)) exactly.
      ZwPoly2 f;
      f.a = IntPoly2(2, 1);
      f.b = IntPoly2(2, 1);
      std::uniform_int_distribution<int> c(-30, 30);
      for (int i = 0; i <= 2; ++i) {
        f.a.at(i, 0) = -c(rng);
        if (!rational) f.b.at(i, 0) = -c(rng);
      }
      f.a.at(0, 1) = 1;
      ZwPoly2 g{random_poly(rng, 3, 3), rational ? IntPoly2::constant(0) : random_poly(rng, 3, 3)};
      const ZwPoly R = resultant_in_t(f, g, K);
      INFO("rational " << rational << " trial " << trial << " seed " << cuspidal_test::seed(13));
      for (int x = -3; x <= 3; ++x) {
        // a(x) as a + w b, then g(x, a(x)) by Horner in Z[w].
        mpz_class aa = 0, ab = 0, xp = 1;
        for (int i = 0; i <= 2; ++i, xp *= x) { aa -= f.a.at(i, 0) * xp; ab -= f.b.get(i, 0) * xp; }
        mpz_class va = 0, vb = 0;
        for (int j = g.deg2(); j >= 0; --j) {
          mpz_class ca = 0, cb = 0, xq = 1;
          for (int i = 0; i <= g.deg1(); ++i, xq *= x) { ca += g.a.get(i, j) * xq; cb += g.b.get(i, j) * xq; }
          const mpz_class na = va * aa + D * vb * ab + ca, nb = va * ab + vb * aa + cb;
          va = na;
          vb = nb;
        }
        ZPoly Ra = R.a, Rb = R.b;
        mpz_class ra = 0, rb = 0, xr = 1;
        for (long i = 0; i <= std::max(Ra.degree(), Rb.degree()); ++i, xr *= x) { ra += Ra.coeff(i) * xr; rb += Rb.coeff(i) * xr; }
        CHECK(ra == va);
        CHECK(rb == vb);
      }
      // Res(f1 f2, g) = Res(f1, g) Res(f2, g).
      ZwPoly2 f2{random_poly(rng, 1, 2), rational ? IntPoly2::constant(0) : random_poly(rng, 1, 2)};
      ZwPoly2 g2{random_poly(rng, 2, 2), rational ? IntPoly2::constant(0) : random_poly(rng, 2, 2)};
      const ZwPoly lhs = resultant_in_t(mul(f, f2, K), g2, K);
      const ZwPoly r1 = resultant_in_t(f, g2, K), r2 = resultant_in_t(f2, g2, K);
      ZPoly Da;  // D as a constant polynomial
      Da.set_coeff(0, D);
      const ZPoly pa = r1.a * r2.a + Da * r1.b * r2.b, pb = r1.a * r2.b + r1.b * r2.a;
      CHECK(lhs.a == pa);
      CHECK(lhs.b == pb);
    }
  }
}

// ZPoly::divide_out against its construction: f = c^e g with g not divisible by c (checked
// by FLINT's own division), for small divisors (the schoolbook path, monic and not) and a
// degree-10 divisor (FLINT's division), with and without a cap on the count.
TEST_CASE("ZPoly::divide_out finds the exact multiplicity of a divisor", "[algebra]") {
  std::mt19937_64 rng(cuspidal_test::seed(606));
  std::uniform_int_distribution<long> coeff(-50, 50);
  auto random_poly = [&](int deg, long lead) {
    ZPoly p;
    for (int k = 0; k < deg; ++k) p.set_coeff(k, coeff(rng));
    p.set_coeff(deg, lead);
    return p;
  };
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int dc = trial % 3 == 2 ? 10 : 1 + trial % 4;
    const ZPoly c = random_poly(dc, trial % 2 ? 1 : 3);
    ZPoly g = random_poly(5 + trial % 7, 7);
    if (g.divisible_by(c)) continue;
    const long e = 1 + trial % 6;
    ZPoly f = g;
    for (long k = 0; k < e; ++k) f = f * c;
    ZPoly all = f;
    CHECK(all.divide_out(c, 100) == e);
    CHECK(all == g);
    ZPoly capped = f;
    CHECK(capped.divide_out(c, e - 1) == e - 1);
    CHECK(capped == g * c);
    ++checked;
  }
  CHECK(checked >= 40);
}

// The fork-join of the engine's parallel steps: every item runs exactly once, whatever the
// threads, with or without a pool, for many jobs in a row (a worker must never run an item of
// a finished job); the lowest-numbered failure is the one rethrown; pools nest.
TEST_CASE("parallel_for and WorkerPool: each item once, the first failure rethrown", "[algebra]") {
  auto check_once = [](int threads, size_t n) {
    std::vector<std::atomic<int>> hits(n);
    for (auto& h : hits) h = 0;
    parallel_for(threads, n, [&](size_t k) { hits[k]++; });
    for (size_t k = 0; k < n; ++k) REQUIRE(hits[k].load() == 1);
  };
  for (int threads : {1, 2, 3}) {
    INFO("threads " << threads);
    check_once(threads, 0);
    check_once(threads, 1);
    check_once(threads, 37);
    WorkerPool pool(threads);
    CHECK(WorkerPool::of_this_thread() == &pool);
    CHECK(pool.threads() <= threads);
    for (int job = 0; job < 300; ++job) check_once(threads, size_t(1 + job % 9));
    // Work that lasts: the workers sleep after their spell of busy waiting and are woken.
    std::this_thread::sleep_for(std::chrono::milliseconds(WorkerPool::kSpinMillis + 20));
    check_once(threads, 50);
    // The lowest failing item's exception, after every item has run.
    std::vector<std::atomic<int>> hits(40);
    for (auto& h : hits) h = 0;
    try {
      parallel_for(threads, hits.size(), [&](size_t k) {
        hits[k]++;
        if (k == 7 || k == 30) throw std::runtime_error("item " + std::to_string(k));
      });
      FAIL("no exception");
    } catch (const std::runtime_error& e) {
      CHECK(std::string(e.what()) == "item 7");
    }
    for (auto& h : hits) CHECK(h.load() == 1);
    {
      WorkerPool inner(2);  // a nested pool serves while it lives, then the outer one again
      CHECK(WorkerPool::of_this_thread() == &inner);
      check_once(2, 20);
    }
    CHECK(WorkerPool::of_this_thread() == &pool);
  }
  CHECK(WorkerPool::of_this_thread() == nullptr);
}
