// elimination/quotient on its own: gcd over K = Q(sqrt D) and the exact quotient
// Q = R / prod P_i^a_i. The answers are planted (common factors and quotients built by hand,
// coprimality proved independently by Euclid over Q on the norms, or over K by the test's own
// arithmetic in tests/exact_poly.hpp) and compared up to a constant of K.
#include <catch2/catch.hpp>
#include <random>

#include "elimination/quotient.hpp"
#include "exact_poly.hpp"
#include "test_seed.hpp"

using namespace cuspidal;
using namespace exact_test;

namespace {

// The norm a^2 - D b^2 by the test's own arithmetic, as a polynomial over Q.
QPoly knorm(const KPoly& p, const mpz_class& D) {
  const KPoly n = kmul(p, kconj(p), D);
  QPoly q;
  for (const auto& c : n) {
    REQUIRE(c.b == 0);
    q.push_back(c.a);
  }
  trim(&q);
  return q;
}

// Euclid over K by the test's own arithmetic (monic).
KPoly kgcd(KPoly x, KPoly y, const mpz_class& D) {
  while (!y.empty()) {
    KPoly q, r;
    kdivrem(x, y, D, &q, &r);
    x = std::move(y);
    y = std::move(r);
  }
  if (x.empty()) return x;
  const KNum inv = kinv(x.back(), D);
  for (auto& c : x) c = kmul(c, inv, D);
  return x;
}

ZwPoly zmul(const ZwPoly& x, const ZwPoly& y, const QuadraticField& K) { return mul(x, y, K); }
ZwPoly zpow(const ZwPoly& x, int e, const QuadraticField& K) {
  ZwPoly r = zw({1}, {});
  for (int i = 0; i < e; ++i) r = zmul(r, x, K);
  return r;
}

// Primitive over Z[w]: the gcd of every integer coefficient of both parts is 1.
bool primitive(const ZwPoly& z) {
  mpz_class g = 0;
  for (long i = 0; i <= z.a.degree(); ++i) g = gcd(g, z.a.coeff(i));
  for (long i = 0; i <= z.b.degree(); ++i) g = gcd(g, z.b.coeff(i));
  return g == 1;
}

// A random polynomial of degree d over Z[w] (b part zero for K = Q), nonzero leading coefficient.
ZwPoly random_zw(std::mt19937_64& rng, int d, bool with_w) {
  ZwPoly z;
  for (int i = 0; i <= d; ++i) {
    z.a.set_coeff(i, long(rng() % 19) - 9);
    if (with_w) z.b.set_coeff(i, long(rng() % 9) - 4);
  }
  if (z.a.coeff(d) == 0 && (z.b.degree() < d)) z.a.set_coeff(d, 1);
  return z;
}

ResultantFactor removed(const ZPoly& f, long multiplicity, bool divides_R, long degree_over_K, int locus = 0) {
  ResultantFactor F;
  F.f = f;
  F.multiplicity = multiplicity;
  F.divides_R = divides_R;
  F.degree_over_K = degree_over_K;
  F.exponent_in_norm = divides_R ? 2 * multiplicity : multiplicity;
  F.loci = {locus};
  return F;
}

ResultantFactor kept(const ZPoly& f, long multiplicity) {
  ResultantFactor F;
  F.f = f;
  F.multiplicity = multiplicity;
  F.divides_R = true;
  F.degree_over_K = f.degree();
  return F;
}

const QuadraticField kQ = QuadraticField::rationals();

}  // namespace

TEST_CASE("quotient: gcd over Q of planted common factors, coprime inputs give a constant", "[quotient]") {
  const mpz_class D = 1;
  // g = (2x - 3)(x^2 + x + 5), a = x^3 - 2, b = (x + 7)^2 (x - 1): coprime by Euclid over Q.
  const ZwPoly g = zw({-15, 7, -1, 2}, {});  // (2x - 3)(x^2 + x + 5) = 2x^3 - x^2 + 7x - 15
  REQUIRE(k_associate(from_zw(g), kmul(from_zw(zw({-3, 2}, {})), from_zw(zw({5, 1, 1}, {})), D), D));
  const ZwPoly a = zw({-2, 0, 0, 1}, {}), b = zw({-49, 35, 13, 1}, {});  // (x+7)^2 (x-1) = x^3 + 13x^2 + 35x - 49
  REQUIRE(deg(gcd(from_z(a.a), from_z(b.a))) == 0);
  const ZwPoly x = scale(zmul(g, a, kQ), 6), y = scale(zmul(g, b, kQ), -4);
  const ZwPoly r = gcd_over_K(x, y, kQ);
  CHECK(k_associate(from_zw(r), from_zw(g), D));
  CHECK(primitive(r));
  CHECK(r.b.is_zero());
  CHECK(r.a.coeff(r.a.degree()) > 0);
  // Symmetric, and a common factor to a power: gcd(g^3 a, g^2 b) = g^2.
  CHECK(k_associate(from_zw(gcd_over_K(y, x, kQ)), from_zw(g), D));
  const ZwPoly g2 = zpow(g, 2, kQ);
  CHECK(k_associate(from_zw(gcd_over_K(zmul(zpow(g, 3, kQ), a, kQ), zmul(g2, b, kQ), kQ)), from_zw(g2), D));
  // Coprime inputs: a constant.
  CHECK(gcd_over_K(a, b, kQ).degree() == 0);
  // One input zero: the other, up to a constant.
  CHECK(k_associate(from_zw(gcd_over_K(x, ZwPoly{}, kQ)), from_zw(x), D));
  CHECK(k_associate(from_zw(gcd_over_K(ZwPoly{}, y, kQ)), from_zw(y), D));
}

TEST_CASE("quotient: gcd over Q(sqrt D) of planted factors with a w part, the mirror's factor is not common",
          "[quotient]") {
  for (const long d : {2L, 3L, 5L, 1155L}) {
    CAPTURE(d);
    const QuadraticField K = QuadraticField::adjoin_sqrt(d);
    const mpz_class D = d;
    // g = x^2 + (1 + w) x - 3w: a factor with a w part; a, b with coprime norms.
    const ZwPoly g = zw({0, 1, 1}, {-3, 1});
    const ZwPoly a = zw({1, -2, 0, 1}, {0, 1}), b = zw({-7, 0, 2}, {1, 0, 1});
    REQUIRE(deg(gcd(knorm(from_zw(a), D), knorm(from_zw(b), D))) == 0);
    const ZwPoly x = zmul(g, a, K), y = zmul(g, b, K);
    const ZwPoly r = gcd_over_K(x, y, K);
    CHECK(k_associate(from_zw(r), from_zw(g), D));
    CHECK(primitive(r));
    // Over K the gcd of a common factor and of its conjugate: nothing in common (their norms are).
    const ZwPoly cg = conjugate(g);
    CHECK(gcd_over_K(zmul(g, a, K), zmul(cg, b, K), K).degree() == 0);
    REQUIRE(knorm(from_zw(g), D) == knorm(from_zw(cg), D));
    // A factor over K of a rational polynomial: x^2 - D = (x - w)(x + w) against (x - w)(x + 1).
    const ZwPoly x2 = zw({-d, 0, 1}, {}), xw = zmul(zw({0, 1}, {-1}), zw({1, 1}, {}), K);
    CHECK(k_associate(from_zw(gcd_over_K(x2, xw, K)), from_zw(zw({0, 1}, {-1})), D));
    CHECK(k_associate(from_zw(gcd_over_K(xw, x2, K)), from_zw(zw({0, 1}, {-1})), D));
  }
}

TEST_CASE("quotient: gcd over K of random planted products agrees with an independent Euclid (seeded)",
          "[quotient][random]") {
  const unsigned long seed = cuspidal_test::seed(2525);
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  for (int round = 0; round < 40; ++round) {
    CAPTURE(round);
    const bool rational = round % 4 == 0;
    const long d = rational ? 1 : std::vector<long>{2, 3, 7, 10, 6}[size_t(round % 5)];
    const QuadraticField K = rational ? kQ : QuadraticField::adjoin_sqrt(d);
    const mpz_class D = d;
    const ZwPoly g = random_zw(rng, 1 + int(rng() % 4), !rational);
    const ZwPoly a = random_zw(rng, int(rng() % 5), !rational), b = random_zw(rng, int(rng() % 5), !rational);
    const ZwPoly x = zmul(g, a, K), y = zmul(g, b, K);
    const ZwPoly r = gcd_over_K(x, y, K);
    // The test's Euclid over K: g times gcd(a, b).
    const KPoly expect = kgcd(from_zw(x), from_zw(y), D);
    CHECK(k_associate(from_zw(r), expect, D));
    CHECK(kdivides(from_zw(g), from_zw(r), D));
    CHECK(primitive(r));
  }
}

TEST_CASE("quotient: R / prod P_i^a_i over Q, small and large factors, kept factors stay", "[quotient]") {
  const mpz_class D = 1;
  const ZPoly lin = zpoly({-2, 1}), quad = zpoly({1, 0, 1}), big = zpoly({1, 1, 0, 0, 0, 0, 0, 0, 0, 1});  // x^9 + x + 1
  const ZPoly kept_f = zpoly({-3, 0, 1});
  const ZwPoly Q0 = zw({5, -1, 0, 3, 1}, {});  // x^4 + 3x^3 - x + 5
  // R = 12 (x - 2)^3 (x^2 + 1) (x^9 + x + 1)^2 (x^2 - 3) Q0.
  ZwPoly R = zmul(Q0, ZwPoly{power(lin, 3) * quad * power(big, 2) * kept_f * mpz_class(12), ZPoly()}, kQ);
  const std::vector<ResultantFactor> factors = {removed(lin, 3, true, 1), removed(quad, 1, true, 2, 1),
                                                removed(big, 2, true, 9), kept(kept_f, 1)};
  ZwPoly Q;
  std::string why;
  REQUIRE(quotient_by_removed(R, factors, kQ, &Q, &why));
  CHECK(why.empty());
  const KPoly expect = kmul(from_zw(Q0), from_zw(ZwPoly{kept_f, ZPoly()}), D);
  CHECK(k_associate(from_zw(Q), expect, D));
  CHECK(primitive(Q));

  // A multiplicity claimed too high, for a small and for a large factor: refused, not a wrong Q.
  for (const auto& wrong : {std::vector<ResultantFactor>{removed(lin, 4, true, 1)},
                            std::vector<ResultantFactor>{removed(big, 3, true, 9)}}) {
    ZwPoly bad;
    std::string w;
    CHECK_FALSE(quotient_by_removed(R, wrong, kQ, &bad, &w));
    CHECK_FALSE(w.empty());
  }
  // Nothing removed: Q is R made primitive.
  CHECK(quotient_by_removed(R, {kept(lin, 3)}, kQ, &Q, &why));
  CHECK(k_associate(from_zw(Q), from_zw(R), D));
  CHECK(primitive(Q));
}

TEST_CASE("quotient: R / prod P_i^a_i over Q(sqrt D): rational factors, and split factors g conj(g) whose K-part g "
          "has a w part, found from a locus or from R", "[quotient]") {
  for (const long d : {2L, 5L, 13L}) {
    CAPTURE(d);
    const QuadraticField K = QuadraticField::adjoin_sqrt(d);
    const mpz_class D = d;
    // g1 = x - 1 - w (degree 1), g5 = x^5 + w x^2 - 3 (degree 5: its norm, degree 10, takes the
    // long division), h = x^2 + x + 1 (rational, irreducible over K).
    const ZwPoly g1 = zw({-1, 1}, {-1}), g5 = zw({-3, 0, 0, 0, 0, 1}, {0, 0, 1}), h = zw({1, 1, 1}, {});
    const QPoly n1 = knorm(from_zw(g1), D), n5 = knorm(from_zw(g5), D);
    const ZPoly f1 = norm(g1, K), f5 = norm(g5, K);
    REQUIRE(from_z(f1) == n1);
    REQUIRE(from_z(f5) == n5);
    const ZwPoly Q0 = zw({3, 2, 0, 1}, {1, 0, -1});  // a quotient with a w part, prime to all of them
    REQUIRE(kmultiplicity(from_zw(g1), from_zw(Q0), D) == 0);
    // R = g1^2 g5 h^3 Q0 (times 7).
    const ZwPoly R = scale(zmul(zmul(zmul(zpow(g1, 2, K), g5, K), zpow(h, 3, K), K), Q0, K), 7);
    const std::vector<ResultantFactor> factors = {removed(f1, 2, false, 1, 0), removed(f5, 1, false, 5, 1),
                                                  removed(h.a, 3, true, 2, 2)};
    // Loci that the K-parts divide (and their conjugates do not): g1 (x + 4), g5 itself, h.
    const ZwPoly L0 = zmul(g1, zw({4, 1}, {}), K), L1 = g5, L2 = h;
    for (const bool with_loci : {true, false}) {
      CAPTURE(with_loci);
      ZwPoly Q;
      std::string why;
      const std::vector<const ZwPoly*> loci = with_loci ? std::vector<const ZwPoly*>{&L0, &L1, &L2}
                                                        : std::vector<const ZwPoly*>{};
      REQUIRE(quotient_by_removed(R, factors, K, &Q, &why, loci));
      CHECK(k_associate(from_zw(Q), from_zw(Q0), D));
      CHECK(primitive(Q));
    }
    // A multiplicity claimed too high is refused; so is a locus of the mirror platform (against
    // the contract: it names conj(g1), which R does not hold), or the answer is still right.
    {
      ZwPoly Q;
      std::string why;
      CHECK_FALSE(quotient_by_removed(R, {removed(f1, 3, false, 1)}, K, &Q, &why));
      CHECK_FALSE(why.empty());
      const KPoly expect = kmul(kmul(from_zw(g5), from_zw(zpow(h, 3, K)), D), from_zw(Q0), D);
      REQUIRE(quotient_by_removed(R, {removed(f1, 2, false, 1)}, K, &Q, &why));
      CHECK(k_associate(from_zw(Q), expect, D));
      const ZwPoly mirror = conjugate(L0);
      why.clear();
      if (quotient_by_removed(R, {removed(f1, 2, false, 1)}, K, &Q, &why, {&mirror}))
        CHECK(k_associate(from_zw(Q), expect, D));
      else
        CHECK_FALSE(why.empty());
    }
    // Both conjugates in R (g1^2 conj(g1)): with a locus that names g1, R / g1^2 exactly; without
    // one, gcd_K(f, R) is f itself, and the module must refuse rather than divide the wrong part.
    {
      const ZwPoly R2 = zmul(zmul(zpow(g1, 2, K), conjugate(g1), K), Q0, K);
      ZwPoly Q;
      std::string why;
      REQUIRE(quotient_by_removed(R2, {removed(f1, 2, false, 1)}, K, &Q, &why, {&L0}));
      CHECK(k_associate(from_zw(Q), kmul(kconj(from_zw(g1)), from_zw(Q0), D), D));
      if (quotient_by_removed(R2, {removed(f1, 2, false, 1)}, K, &Q, &why))
        CHECK(k_associate(from_zw(Q), kmul(kconj(from_zw(g1)), from_zw(Q0), D), D));
      else
        CHECK_FALSE(why.empty());
    }
  }
}
