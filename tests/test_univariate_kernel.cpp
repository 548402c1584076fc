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

// ---------------------------------------------------------------- signs at algebraic numbers
// Every expected answer below is known by hand (the roots are sqrt 2, sqrt 3, 1/3, the
// eighth roots of unity, convergents of sqrt 2): the kernel's route is exact gcds and
// refined balls, the check is the arithmetic of those numbers.

namespace {

ZPoly zpoly(std::initializer_list<long> coeffs) {  // constant term first
  ZPoly p;
  long k = 0;
  for (long c : coeffs) p.set_coeff(k++, c);
  return p;
}

ZwPoly over_K(const ZPoly& a, const ZPoly& b) { return ZwPoly{a, b}; }

std::vector<RealRootOf> real_roots(const ZPoly& f, slong prec = precision::kIsolationStart) {
  std::vector<RealRootOf> r;
  std::string why;
  REQUIRE(real_roots_of(f, &r, &why, prec));
  return r;
}

// p/q -> (p + 2q)/(p + q): the convergents of sqrt 2, |p/q - sqrt 2| < 1/q^2.
mpq_class sqrt2_convergent(int steps) {
  mpz_class p = 1, q = 1;
  for (int i = 0; i < steps; ++i) {
    const mpz_class np = p + 2 * q;
    q = p + q;
    p = np;
  }
  return mpq_class(p, q);
}

// A root of f that may be complex, refined as a resultant's factor is: all of f's roots
// re-isolated at the next precision, this one followed by overlap.
class ComplexRootOf final : public IsolatedRoot {
 public:
  ComplexRootOf(ZPoly f, const Acb& z, slong prec) : f_(std::move(f)), z_(z), prec_(prec) {}
  const ZPoly& polynomial() const override { return f_; }
  Acb box() const override { return z_; }
  slong precision() const override { return prec_; }
  bool refine() override {
    const slong next = precision::next(prec_);
    if (next > precision::kMax) return false;
    const Isolation iso = isolate_squarefree(f_, next);
    int hits = 0;
    for (const Acb& r : iso.roots)
      if (acb_overlaps(r.get(), z_.get())) {
        z_ = r;
        ++hits;
      }
    prec_ = next;
    return hits == 1;
  }

 private:
  ZPoly f_;
  Acb z_;
  slong prec_;
};

}  // namespace

TEST_CASE("kernel: signs at the roots of x^2 - 3, over Q and over K, as known by hand", "[kernel][signs]") {
  const ZPoly f = zpoly({-3, 0, 1});
  std::vector<RealRootOf> r = real_roots(f);  // -sqrt 3, sqrt 3
  REQUIRE(r.size() == 2);
  CHECK(arb_is_negative(r[0].enclosure().get()));
  CHECK(arb_is_positive(r[1].enclosure().get()));
  for (RealRootOf& x : r) {
    CHECK(sign_at(KPolynomial(zpoly({-2, 0, 1})), x).sign == Sign::Positive);  // 3 - 2
    CHECK(sign_at(KPolynomial(zpoly({-7, 4})), x).sign == Sign::Negative);     // 4x - 7: sqrt 3 < 7/4
    CHECK(sign_at(KPolynomial(f), x).sign == Sign::Zero);
  }
  CHECK(sign_at(KPolynomial(zpoly({-17, 10})), r[1]).sign == Sign::Positive);  // sqrt 3 > 1.7
  CHECK(sign_at(KPolynomial(zpoly({-17, 10})), r[0]).sign == Sign::Negative);
  // Over Q(sqrt 3): x - w vanishes at +sqrt 3 only, x + w at -sqrt 3 only.
  const QuadraticField K3 = QuadraticField::adjoin_sqrt(3);
  const KPolynomial minus_w(over_K(zpoly({0, 1}), zpoly({-1})), K3), plus_w(over_K(zpoly({0, 1}), zpoly({1})), K3);
  CHECK(sign_at(minus_w, r[1]).sign == Sign::Zero);
  CHECK(sign_at(minus_w, r[0]).sign == Sign::Negative);  // -2 sqrt 3
  CHECK(sign_at(plus_w, r[1]).sign == Sign::Positive);
  CHECK(sign_at(plus_w, r[0]).sign == Sign::Zero);
  CHECK(is_zero_at(minus_w, r[1]).zero);
  CHECK_FALSE(is_zero_at(minus_w, r[0]).zero);
  CHECK(is_zero_at(minus_w, r[0]).decided);
  // Over Q(sqrt 2): x - w is sqrt 3 - sqrt 2 > 0 and -sqrt 3 - sqrt 2 < 0.
  const KPolynomial minus_w2(over_K(zpoly({0, 1}), zpoly({-1})), QuadraticField::adjoin_sqrt(2));
  CHECK(sign_at(minus_w2, r[1]).sign == Sign::Positive);
  CHECK(sign_at(minus_w2, r[0]).sign == Sign::Negative);
}

TEST_CASE("kernel: a polynomial sharing a factor with f is exactly zero at its roots, with no refinement allowed",
          "[kernel][signs]") {
  // f = (x^2 - 2)(x^2 - 3): roots -sqrt 3, -sqrt 2, sqrt 2, sqrt 3. Each root's cap is its start,
  // so no ball can decide a zero: only the exact split of f can.
  const ZPoly f = zpoly({-2, 0, 1}) * zpoly({-3, 0, 1});
  const std::vector<RealRootOf> isolated = real_roots(f);
  REQUIRE(isolated.size() == 4);
  auto frozen = [&](size_t k) { return RealRootOf(f, isolated[k].enclosure(), 128, 128); };
  const KPolynomial common(zpoly({-2, 0, 1}) * zpoly({5, 1}));  // (x^2 - 2)(x + 5)
  const Sign over_Q[4] = {Sign::Positive, Sign::Zero, Sign::Zero, Sign::Positive};
  for (size_t k = 0; k < 4; ++k) {
    RealRootOf x = frozen(k);
    const RootSign s = sign_at(common, x);
    CHECK(s.sign == over_Q[k]);
    CHECK(s.why.empty());
    CHECK(x.precision() == 128);
  }
  // Over Q(sqrt 2): (x^2 - 3)(x - w) vanishes at +-sqrt 3 (both conjugates do) and at +sqrt 2
  // (only x - w does); at -sqrt 2 it is (2 - 3)(-2 sqrt 2) > 0.
  const ZPoly q3 = zpoly({-3, 0, 1});
  const KPolynomial mixed(over_K(q3 * zpoly({0, 1}), q3 * zpoly({-1})), QuadraticField::adjoin_sqrt(2));
  const Sign over_K2[4] = {Sign::Zero, Sign::Positive, Sign::Zero, Sign::Zero};
  for (size_t k = 0; k < 4; ++k) {
    RealRootOf x = frozen(k);
    CHECK(sign_at(mixed, x).sign == over_K2[k]);
    RealRootOf y = frozen(k);
    const RootZero z = is_zero_at(mixed, y);
    CHECK(z.decided);
    CHECK(z.zero == (over_K2[k] == Sign::Zero));
  }
}

TEST_CASE("kernel: zero at complex roots: x^2 + w x + 1 over Q(sqrt 2) at the roots of x^4 + 1", "[kernel][signs]") {
  // x^4 + 1 = (x^2 + sqrt2 x + 1)(x^2 - sqrt2 x + 1): the first factor's roots are the two with
  // a negative real part (exp(+-3 i pi / 4)), the second's the two others.
  const ZPoly f = zpoly({1, 0, 0, 0, 1});
  const Isolation iso = isolate_squarefree(f, 128);
  REQUIRE(iso.ok());
  REQUIRE(iso.roots.size() == 4);
  const KPolynomial Q(over_K(zpoly({1, 0, 1}), zpoly({0, 1})), QuadraticField::adjoin_sqrt(2));
  // f is N(Q) here: the split computed, and the split told so, answer alike.
  const PolynomialAtRoots computed(Q, f), told(Q, f, PolynomialAtRoots::DividesNorm{});
  int zeros = 0;
  for (const PolynomialAtRoots* at : {&computed, &told})
    for (const Acb& z : iso.roots) {
      CHECK_FALSE(arb_contains_zero(acb_realref(z.get())));
      ComplexRootOf x(f, z, 128);
      const RootZero v = at->is_zero_at(x);
      REQUIRE(v.decided);
      CHECK(v.zero == arb_is_negative(acb_realref(z.get())));
      zeros += v.zero;
    }
  CHECK(zeros == 4);
  // x^2 + 1 shares no root with x^4 + 1: certainly nonzero at all four.
  for (const Acb& z : iso.roots) {
    ComplexRootOf x(f, z, 128);
    const RootZero v = is_zero_at(KPolynomial(zpoly({1, 0, 1})), x);
    CHECK(v.decided);
    CHECK_FALSE(v.zero);
  }
}

TEST_CASE("kernel: at a rational root the sign is exact, where a ball could not decide", "[kernel][signs]") {
  // Q = 2^300 (3x - 1) + 1 at x = 1/3: exactly 1. A 128-bit ball of 1/3 leaves Q's ball about
  // 2^172 wide; the root may not be refined (cap = start), so only exact arithmetic answers.
  ZPoly Q = zpoly({-1, 3}) * (mpz_class(1) << 300);
  Q.set_coeff(0, Q.coeff(0) + 1);
  RealRootOf third(zpoly({-1, 3}), ball(mpq_class(1, 3), 128), 128, 128);
  CHECK(sign_at(KPolynomial(Q), third).sign == Sign::Positive);
  CHECK(sign_at(KPolynomial(zpoly({-1, 0, 9})), third).sign == Sign::Zero);  // 9x^2 - 1
  RealRootOf point(mpq_class(1, 3));
  CHECK(sign_at(KPolynomial(zpoly({2, -6})), point).sign == Sign::Zero);  // 2 - 6x
  // A rational root of a polynomial of higher degree: 1/2 of (2x - 1)(x^2 - 2), found by
  // isolation, then known exactly.
  const ZPoly g = zpoly({-1, 2}) * zpoly({-2, 0, 1});
  std::vector<RealRootOf> r = real_roots(g);
  REQUIRE(r.size() == 3);
  CHECK(sign_at(KPolynomial(zpoly({-1, 2})), r[1]).sign == Sign::Zero);
  CHECK(sign_at(KPolynomial(zpoly({-1, 2})), r[2]).sign == Sign::Positive);
  CHECK(sign_at(KPolynomial(zpoly({-1, 2})), r[0]).sign == Sign::Negative);
}

TEST_CASE("kernel: roots of different polynomials compare in order, equal ones as equal", "[kernel][signs]") {
  // f = (x^2 - 2)(x - 3): -sqrt 2, sqrt 2, 3; g = (x^2 - 2)(x + 1): -sqrt 2, -1, sqrt 2.
  const ZPoly s2 = zpoly({-2, 0, 1});
  std::vector<RealRootOf> a = real_roots(s2 * zpoly({-3, 1})), b = real_roots(s2 * zpoly({1, 1}));
  REQUIRE(a.size() == 3);
  REQUIRE(b.size() == 3);
  const Sign expected[3][3] = {{Sign::Zero, Sign::Negative, Sign::Negative},
                               {Sign::Positive, Sign::Positive, Sign::Zero},
                               {Sign::Positive, Sign::Positive, Sign::Positive}};
  for (size_t i = 0; i < 3; ++i)
    for (size_t j = 0; j < 3; ++j) {
      RealRootOf x = a[i], y = b[j];
      const RootSign c = compare(x, y);
      CHECK(c.sign == expected[i][j]);
      CHECK(c.why.empty());
    }
  // sqrt 2 against the roots of x^4 - 10 x^2 + 1, +-sqrt 2 +- sqrt 3 (-3.15, -0.32, 0.32, 3.15).
  std::vector<RealRootOf> c = real_roots(zpoly({1, 0, -10, 0, 1}));
  REQUIRE(c.size() == 4);
  const Sign sqrt2_vs[4] = {Sign::Positive, Sign::Positive, Sign::Positive, Sign::Negative};
  for (size_t j = 0; j < 4; ++j) CHECK(compare(a[1], c[j]).sign == sqrt2_vs[j]);
  // sqrt 2 as a root of x^4 - 4 = (x^2 - 2)(x^2 + 2): equal to sqrt 2 of f.
  std::vector<RealRootOf> d = real_roots(zpoly({-4, 0, 0, 0, 1}));
  REQUIRE(d.size() == 2);
  CHECK(compare(a[1], d[1]).sign == Sign::Zero);
  CHECK(compare(d[0], a[1]).sign == Sign::Negative);
  // Against rationals: 7/5 < sqrt 2 < 3/2, and 3 = 3.
  RealRootOf seven_fifths(mpq_class(7, 5)), three_halves(mpq_class(3, 2)), three(mpq_class(3));
  CHECK(compare(seven_fifths, a[1]).sign == Sign::Negative);
  CHECK(compare(a[1], three_halves).sign == Sign::Negative);
  CHECK(compare(a[2], three).sign == Sign::Zero);
  CHECK(compare(three, b[2]).sign == Sign::Positive);
  // A convergent p/q within 2^-200 of sqrt 2: decided by refinement, in the order p^2 < 2 q^2 says.
  const mpq_class p_q = sqrt2_convergent(120);
  REQUIRE(abs(p_q * p_q - 2) < mpq_class(1, mpz_class(1) << 200));
  RealRootOf close(p_q), root = a[1];
  const Sign order = p_q * p_q < 2 ? Sign::Negative : Sign::Positive;
  CHECK(compare(close, root).sign == order);
}

TEST_CASE("kernel: the precision cap gives Undecided with its reason, and the decision beyond it", "[kernel][signs]") {
  // q x - p at sqrt 2, p/q within 2^-200 of it: nonzero, undecidable from a 128-bit box.
  const mpq_class p_q = sqrt2_convergent(120);
  ZPoly Q;
  Q.set_coeff(0, -p_q.get_num());
  Q.set_coeff(1, p_q.get_den());
  const std::vector<RealRootOf> r = real_roots(zpoly({-2, 0, 1}));
  RealRootOf capped(zpoly({-2, 0, 1}), r[1].enclosure(), 128, 128);
  const RootSign undecided = sign_at(KPolynomial(Q), capped);
  CHECK(undecided.sign == Sign::Undecided);
  CHECK(undecided.why.find("128 bits") != std::string::npos);
  CHECK(undecided.why.find("precision cap") != std::string::npos);
  RealRootOf uncapped = r[1];
  const RootSign decided = sign_at(KPolynomial(Q), uncapped);
  // q sqrt 2 - p > 0 exactly when 2 q^2 > p^2.
  CHECK(decided.sign == (p_q * p_q < 2 ? Sign::Positive : Sign::Negative));
  CHECK(decided.why.empty());
  CHECK(uncapped.precision() > 128);
  // The comparison of the same two numbers, capped the same way.
  RealRootOf capped_again(zpoly({-2, 0, 1}), r[1].enclosure(), 128, 128), point(p_q);
  const RootSign c = compare(capped_again, point);
  CHECK(c.sign == Sign::Undecided);
  CHECK(c.why.find("precision cap") != std::string::npos);
}

TEST_CASE("kernel: refine_real_root tightens a simple root to the bits asked, inside its enclosure", "[kernel][signs]") {
  const std::vector<RealRootOf> r = real_roots(zpoly({-2, 0, 1}));
  Arb x = r[1].enclosure();
  const Arb before = x;
  REQUIRE(refine_real_root(zpoly({-2, 0, 1}), &x, 2000));
  CHECK(arb_rel_accuracy_bits(x.get()) >= 2000);
  CHECK(arb_contains(before.get(), x.get()));
  Arb sqrt2;
  arb_sqrt_ui(sqrt2.get(), 2, 4000);
  CHECK(arb_overlaps(x.get(), sqrt2.get()));
  // An interval with no sign change of f (no root inside) is not refined.
  Arb off = ball(mpq_class(10, 3), 64);
  CHECK_FALSE(refine_real_root(zpoly({-2, 0, 1}), &off, 200));
}
