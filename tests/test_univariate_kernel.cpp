// The certified univariate kernel (roots/univariate_kernel): planted roots over Q and over
// K = Q(sqrt D), clustered roots, a non-square-free input that must fail instead of lying,
// exact signs against GMP arithmetic, and refinement that keeps order and nesting.
#include <catch2/catch.hpp>

#include <random>

#include <arb_fmpz_poly.h>

#include <cmath>
#include <complex>

#include "roots/precision.hpp"
#include "roots/root_guide.hpp"
#include "roots/univariate_kernel.hpp"
#include "test_seed.hpp"

using namespace cuspidal;

namespace {

// (x - (a + w b)) products in Z[w][x], w^2 = D, written out here (not the engine's helpers).
ZwPoly times_linear(const ZwPoly& P, const mpz_class& a, const mpz_class& b, const mpz_class& D, const mpz_class& q) {
  // P * (q x - a - w b)
  ZwPoly R;
  const long n = P.degree();
  for (long k = 0; k <= n + 1; ++k) {
    const mpz_class pa_k1 = k >= 1 ? P.a.coeff(k - 1) : mpz_class(0), pb_k1 = k >= 1 ? P.b.coeff(k - 1) : mpz_class(0);
    const mpz_class pa = P.a.coeff(k), pb = P.b.coeff(k);
    R.a.set_coeff(k, q * pa_k1 - a * pa - D * b * pb);
    R.b.set_coeff(k, q * pb_k1 - a * pb - b * pa);
  }
  return R;
}

ZwPoly one() {
  ZwPoly P;
  P.a.set_coeff(0, 1);
  return P;
}

Arb planted(const mpz_class& a, const mpz_class& b, const mpz_class& q, const mpz_class& D, slong prec) {
  Arb r = ball(mpq_class(a, q), prec), s = QuadraticField::adjoin_sqrt(D).generator(prec), bb = ball(mpq_class(b, q), prec);
  arb_addmul(r.get(), bb.get(), s.get(), prec);
  return r;
}

// Exactly one isolated box holds the planted real root, and that box is real.
void check_planted(const KRoots& R, const Arb& root) {
  int hits = 0;
  for (size_t i = 0; i < R.roots().size(); ++i) {
    const Acb& z = R.roots()[i];
    if (arb_overlaps(acb_realref(z.get()), root.get()) && arb_contains_zero(acb_imagref(z.get()))) {
      ++hits;
      CHECK(R.real()[i]);
    }
  }
  CHECK(hits == 1);
}

mpq_class horner(const ZPoly& p, const mpq_class& x) {
  mpq_class v = 0;
  for (long k = p.degree(); k >= 0; --k) v = v * x + mpq_class(p.coeff(k));
  return v;
}

}  // namespace

TEST_CASE("kernel: planted rational roots are found, real, and compare exactly", "[kernel]") {
  const unsigned long seed = cuspidal_test::seed(20261216);
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> num(-400, 400), den(1, 60);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<mpq_class> r;
    ZwPoly P = one();
    const int n = 1 + trial % 8;
    while (int(r.size()) < n) {
      mpq_class x(num(rng), den(rng));
      x.canonicalize();
      if (std::find(r.begin(), r.end(), x) != r.end()) continue;
      r.push_back(x);
      P = times_linear(P, x.get_num(), 0, 1, x.get_den());
    }
    KRoots R(KPolynomial(P, QuadraticField::rationals()));
    REQUIRE(R.isolate(precision::kIsolationStart));
    REQUIRE(int(R.roots().size()) == n);
    for (const auto& x : r) {
      check_planted(R, ball(x, 256));
      int zero = 0;
      for (size_t i = 0; i < R.roots().size(); ++i) zero += R.compare(i, x) == Sign::Zero;
      CHECK(zero == 1);
      CHECK(R.polynomial().sign_at(x) == Sign::Zero);
    }
  }
}

TEST_CASE("kernel: planted roots a + b sqrt D over K, and non-real pairs decided", "[kernel]") {
  const unsigned long seed = cuspidal_test::seed(7321);
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> c(-30, 30), den(1, 9);
  const mpz_class Ds[] = {2, 3, 5, 4264957983};
  for (const auto& D : Ds) {
    const QuadraticField K = QuadraticField::adjoin_sqrt(D);
    for (int trial = 0; trial < 5; ++trial) {
      ZwPoly P = one();
      std::vector<Arb> roots;
      const int n = 2 + trial;
      for (int k = 0; k < n; ++k) {
        const mpz_class a = c(rng) + 100 * k, b = c(rng) | 1, q = den(rng);  // distinct: a spread by k
        P = times_linear(P, a, b, D, q);
        roots.push_back(planted(a, b, q, D, 256));
      }
      // times (x^2 + 1): a non-real pair.
      ZwPoly Pc;
      ZPoly circ;
      circ.set_coeff(0, 1);
      circ.set_coeff(2, 1);
      Pc.a = P.a * circ;
      Pc.b = P.b * circ;
      KRoots R(KPolynomial(Pc, K));
      REQUIRE(R.isolate(precision::kIsolationStart));
      REQUIRE(int(R.roots().size()) == n + 2);
      int real = 0;
      for (bool x : R.real()) real += x;
      CHECK(real == n);
      for (const auto& r : roots) check_planted(R, r);
    }
  }
}

TEST_CASE("kernel: clustered roots (Mignotte) are separated, each a certified sign change", "[kernel]") {
  // x^d - 2 (a x - 1)^2: two real roots within about a^-(d+2)/2 of 1/a.
  for (int d : {5, 9, 14}) {
    const mpz_class a = 64;
    ZPoly m;
    m.set_coeff(d, 1);
    m.set_coeff(2, m.coeff(2) - 2 * a * a);
    m.set_coeff(1, 4 * a);
    m.set_coeff(0, -2);
    KRoots R(KPolynomial(ZwPoly{m, ZPoly()}, QuadraticField::rationals()));
    REQUIRE(R.isolate(precision::kIsolationStart));
    for (size_t i = 0; i < R.roots().size(); ++i) {
      if (!R.real()[i]) continue;
      Arb re;
      arb_set(re.get(), acb_realref(R.roots()[i].get()));
      mpq_class lo, hi;
      ball_endpoints(re, &lo, &hi);
      INFO("d " << d << " root " << i);
      CHECK(horner(m, lo) * horner(m, hi) < 0);  // exact GMP: a simple real root inside
      CHECK(R.compare(i, lo) != Sign::Negative);
      CHECK(R.compare(i, hi) != Sign::Positive);
    }
    // The two roots near 1/a are both found and certainly distinct.
    int near = 0;
    Arb inv = ball(mpq_class(1, 64), 256), tol;
    arb_set_d(tol.get(), 1e-3);
    for (size_t i = 0; i < R.roots().size(); ++i) {
      Arb dist;
      arb_sub(dist.get(), acb_realref(R.roots()[i].get()), inv.get(), 256);
      arb_abs(dist.get(), dist.get());
      near += R.real()[i] && arb_lt(dist.get(), tol.get());
    }
    CHECK(near == 2);
  }
}

TEST_CASE("kernel: a non-square-free input fails with a reason instead of lying", "[kernel]") {
  // (3x - 1)^2 (x + 2) (x^2 + 5) over Q, and a square over Q(sqrt 2).
  ZwPoly P = times_linear(times_linear(one(), 1, 0, 1, 3), 1, 0, 1, 3);
  P = times_linear(P, -2, 0, 1, 1);
  KRoots R(KPolynomial(P, QuadraticField::rationals()));
  CHECK_FALSE(R.isolate(precision::kIsolationStart));
  CHECK_FALSE(R.why().empty());
  CHECK_FALSE(R.refine(1024));
  const Isolation iso = isolate_squarefree(P.a, 128);
  CHECK_FALSE(iso.ok());
  CHECK_FALSE(iso.why.empty());
  ZwPoly S = times_linear(times_linear(one(), 3, 1, 2, 1), 3, 1, 2, 1);
  KRoots RS(KPolynomial(S, QuadraticField::adjoin_sqrt(2)));
  CHECK_FALSE(RS.isolate(precision::kIsolationStart));
  CHECK_FALSE(RS.why().empty());
}

TEST_CASE("kernel: exact signs at rationals agree with GMP evaluation, ball signs never contradict", "[kernel]") {
  const unsigned long seed = cuspidal_test::seed(99);
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> c(-50, 50), den(1, 20);
  const mpz_class D = 7;
  const QuadraticField K = QuadraticField::adjoin_sqrt(D);
  int zeros = 0;
  for (int trial = 0; trial < 300; ++trial) {
    ZwPoly P;
    for (int k = 0; k <= 4; ++k) {
      P.a.set_coeff(k, c(rng));
      P.b.set_coeff(k, c(rng) / 5);
    }
    mpq_class x(c(rng), den(rng));
    x.canonicalize();
    if (trial % 10 == 0) P = times_linear(P, x.get_num(), 0, 1, x.get_den());  // plant P(x) = 0
    const KPolynomial KP(P, K);
    // GMP: a(x), b(x) exact; a + b sqrt 7 = 0 only when a = b = 0, else a high-precision ball decides.
    const mpq_class a = horner(P.a, x), b = horner(P.b, x);
    Sign expected;
    if (a == 0 && b == 0) {
      expected = Sign::Zero;
      ++zeros;
    } else {
      Arb v = ball(a, 4000), bb = ball(b, 4000), w = QuadraticField::adjoin_sqrt(D).generator(4000);
      arb_addmul(v.get(), bb.get(), w.get(), 4000);
      expected = sign_of(v);
      REQUIRE(expected != Sign::Undecided);
    }
    CHECK(KP.sign_at(x) == expected);
    const Sign ball_sign = KP.sign_at(ball(x, 64), 64);
    CHECK((ball_sign == Sign::Undecided || ball_sign == expected));
  }
  CHECK(zeros >= 30);
}

TEST_CASE("kernel: refinement keeps the order, nests the boxes and keeps realness", "[kernel]") {
  ZwPoly P = one();
  for (int k = -3; k <= 3; ++k) P = times_linear(P, 10 * k + 1, 1, 3, 7);
  ZPoly circ;
  circ.set_coeff(0, 2);
  circ.set_coeff(2, 1);
  P.a = P.a * circ;
  P.b = P.b * circ;
  KRoots R(KPolynomial(P, QuadraticField::adjoin_sqrt(3)));
  REQUIRE(R.isolate(precision::kIsolationStart));
  std::vector<Acb> before = R.roots();
  const std::vector<bool> real_before = R.real();
  for (slong prec : {256, 512, 2048}) {
    REQUIRE(R.refine(prec));
    REQUIRE(R.roots().size() == before.size());
    CHECK(R.precision() == prec);
    for (size_t i = 0; i < before.size(); ++i) {
      CHECK(acb_contains(before[i].get(), R.roots()[i].get()));
      CHECK(R.real()[i] == real_before[i]);
    }
    CHECK(acb_rel_accuracy_bits(R.roots()[0].get()) > prec - 20);
    before = R.roots();
  }
  CHECK(R.refine(64));  // below the current precision: nothing to do
}

TEST_CASE("kernel: ball signs and comparisons are certain or Undecided", "[kernel]") {
  Arb x = ball(mpq_class(1, 3), 64), y = ball(mpq_class(1, 3), 64), z = ball(mpz_class(2), 64), zero;
  CHECK(sign_of(x) == Sign::Positive);
  CHECK(sign_of(zero) == Sign::Zero);
  Arb d;
  arb_sub(d.get(), x.get(), y.get(), 64);
  CHECK(sign_of(d) == Sign::Undecided);  // 1/3 is inexact: x - y only contains 0
  CHECK(compare(x, y) == Sign::Undecided);
  CHECK(compare(z, z) == Sign::Zero);
  CHECK(compare(x, z) == Sign::Negative);
  CHECK(opposite_signs(Sign::Positive, Sign::Negative));
  CHECK_FALSE(opposite_signs(Sign::Positive, Sign::Undecided));
  CHECK_FALSE(opposite_signs(Sign::Zero, Sign::Negative));
}

// The double-precision guide (roots/root_guide) only chooses where Arb's iteration starts, so
// it is tested on its own terms: planted roots from 1e-6 to 1e6 in modulus (real ones and
// conjugate pairs) are each approximated to 1e-9 relative, and it declines rather than return
// coinciding starts.
TEST_CASE("kernel: the double-precision guide finds planted roots of very different sizes", "[kernel][guide]") {
  std::mt19937_64 rng(cuspidal_test::seed(4242));
  std::uniform_real_distribution<double> exponent(-6, 6), angle(0.1, 3.0);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<std::complex<double>> planted;
    for (int k = 0; k < 6; ++k) planted.push_back(std::pow(10.0, exponent(rng)) * (rng() % 2 ? 1.0 : -1.0));
    for (int k = 0; k < 5; ++k) {
      const std::complex<double> z = std::polar(std::pow(10.0, exponent(rng)), angle(rng));
      planted.push_back(z);
      planted.push_back(std::conj(z));
    }
    // prod (x - r) with ball coefficients (exact enough: 53-bit inputs at 256 bits).
    AcbPoly p;
    acb_poly_one(p.get());
    for (const auto& r : planted) {
      AcbPoly linear;
      Acb c;
      arb_set_d(acb_realref(c.get()), -r.real());
      arb_set_d(acb_imagref(c.get()), -r.imag());
      acb_poly_set_coeff_acb(linear.get(), 0, c.get());
      acb_one(c.get());
      acb_poly_set_coeff_acb(linear.get(), 1, c.get());
      acb_poly_mul(p.get(), p.get(), linear.get(), 256);
    }
    std::vector<std::complex<double>> guide;
    REQUIRE(approximate_roots(p, &guide));
    REQUIRE(guide.size() == planted.size());
    for (const auto& r : planted) {
      double best = INFINITY;
      for (const auto& g : guide) best = std::min(best, std::abs(g - r) / std::abs(r));
      INFO("trial " << trial << " root " << r.real() << " + " << r.imag() << " i");
      CHECK(best < 1e-9);
    }
  }
  // A double root: Aberth's approximations converge to it slowly from two sides; the guide may
  // hand them out (they are distinct starts) but the isolation from them must still fail.
  AcbPoly square;
  Acb c;
  arb_set_d(acb_realref(c.get()), 1);
  acb_poly_set_coeff_acb(square.get(), 0, c.get());
  arb_set_d(acb_realref(c.get()), -2);
  acb_poly_set_coeff_acb(square.get(), 1, c.get());
  arb_set_d(acb_realref(c.get()), 1);
  acb_poly_set_coeff_acb(square.get(), 2, c.get());
  std::vector<std::complex<double>> guide;
  if (approximate_roots(square, &guide)) {
    REQUIRE(guide.size() == 2);
    CHECK(guide[0] != guide[1]);
  }
  std::vector<Acb> boxes;
  CHECK_FALSE(isolate_boxes(square, 256, &boxes));
}

// Two routes to the roots of an integer polynomial: the guided kernel (isolate_squarefree up
// to degree 32) and Arb's own solver for exact integer polynomials, called here directly. The
// real roots in the same ascending order, every non-real box meeting exactly one of Arb's
// non-real boxes (Arb orders the conjugate pairs arbitrarily), the accuracy asked.
TEST_CASE("kernel: guided isolation of integer polynomials agrees with Arb's solver", "[kernel][guide]") {
  std::mt19937_64 rng(cuspidal_test::seed(777));
  std::uniform_int_distribution<long> coeff(-1000000, 1000000);
  int compared = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 2 + trial % 30;
    ZPoly f;
    for (int k = 0; k <= n; ++k) f.set_coeff(k, coeff(rng));
    if (f.coeff(n) == 0) f.set_coeff(n, 1);
    if (!fmpz_poly_is_squarefree(f.get())) continue;
    const slong prec = 128;
    const Isolation iso = isolate_squarefree(f, prec);
    REQUIRE(iso.ok());
    AcbVec arb(n);
    arb_fmpz_poly_complex_roots(arb.get(), f.get(), 0, prec);
    REQUIRE(iso.roots.size() == size_t(n));
    int arb_real = 0;
    while (arb_real < n && arb_is_zero(acb_imagref(arb.get() + arb_real))) ++arb_real;
    for (int k = 0; k < n; ++k) {
      INFO("trial " << trial << " degree " << n << " root " << k);
      CHECK(acb_rel_accuracy_bits(iso.roots[size_t(k)].get()) >= prec);
      CHECK(iso.real[size_t(k)] == (k < arb_real));
      if (k < arb_real) {
        CHECK(acb_overlaps(iso.roots[size_t(k)].get(), arb.get() + k));
        continue;
      }
      int meets = 0;
      for (int j = arb_real; j < n; ++j) meets += acb_overlaps(iso.roots[size_t(k)].get(), arb.get() + j);
      CHECK(meets == 1);
      if ((k - arb_real) % 2 == 0 && k + 1 < n) {  // a pair: the upper root, then its conjugate
        Acb conj;
        acb_conj(conj.get(), iso.roots[size_t(k)].get());
        CHECK(arb_is_positive(acb_imagref(iso.roots[size_t(k)].get())));
        CHECK(acb_overlaps(conj.get(), iso.roots[size_t(k) + 1].get()));
      }
    }
    ++compared;
  }
  CHECK(compared >= 50);
}
