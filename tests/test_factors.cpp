// elimination/factors on its own: the split R = prod P_i^a_i * Q over K = Q(sqrt D), done on the
// norm. Every R is a planted product of factors whose irreducibility is known by hand (rational
// polynomials with no rational root or Eisenstein's criterion; linear K-factors with a w part,
// whose norms have a discriminant 4 D b^2 that is no square), so the expected pieces, exponents,
// multiplicities, real roots and platform sides are known before the module runs. Which roots
// belong to this platform is checked against the planted K-factor, and the mirror platform
// (conj(R)) must come out with the sides swapped.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "elimination/factors.hpp"
#include "elimination/quotient.hpp"
#include "exact_poly.hpp"
#include "roots/arb_util.hpp"
#include "test_seed.hpp"

using namespace cuspidal;
using namespace exact_test;

namespace {

ZwPoly zmul(const ZwPoly& x, const ZwPoly& y, const QuadraticField& K) { return mul(x, y, K); }
ZwPoly zpow(const ZwPoly& x, int e, const QuadraticField& K) {
  ZwPoly r = zw({1}, {});
  for (int i = 0; i < e; ++i) r = zmul(r, x, K);
  return r;
}
ZwPoly rational(const ZPoly& f) { return ZwPoly{f, ZPoly()}; }

// f up to its sign (FLINT's factors have a positive leading coefficient; the planted ones too).
bool same_poly(const ZPoly& a, const ZPoly& b) { return a == b || a == b * mpz_class(-1); }

struct Expected {
  ZPoly f;
  long exponent_in_norm, multiplicity, degree_over_K;
  bool divides_R;
  int real_roots, real_platform_roots;
  int platform_roots;  // this platform's roots among all (complex included)
};

const ResultantFactor* find(const std::vector<ResultantFactor>& fs, const ZPoly& f) {
  const ResultantFactor* hit = nullptr;
  for (const auto& F : fs)
    if (same_poly(F.f, f)) {
      CHECK(hit == nullptr);  // each irreducible factor once
      hit = &F;
    }
  return hit;
}

// The split has exactly the expected pieces, each with its numbers, and its root enclosures are
// roots: each real one holds exactly one root of f (Sturm over Q), each complex one a zero of f.
void check_split(const std::vector<ResultantFactor>& got, const std::vector<Expected>& want) {
  CHECK(got.size() == want.size());
  for (const auto& w : want) {
    CAPTURE(w.f.to_string());
    const ResultantFactor* F = find(got, w.f);
    REQUIRE(F != nullptr);
    CHECK(F->exponent_in_norm == w.exponent_in_norm);
    CHECK(F->multiplicity == w.multiplicity);
    CHECK(F->degree_over_K == w.degree_over_K);
    CHECK(F->divides_R == w.divides_R);
    CHECK_FALSE(F->unfactored);
    REQUIRE(F->roots.size() == size_t(F->f.degree()));
    int real = 0, platform = 0;
    const Sturm sturm(from_z(F->f));
    for (const auto& r : F->roots) {
      real += r.real;
      platform += r.this_platform;
      if (r.real) {
        CHECK(arb_is_zero(acb_imagref(r.value.get())));
        mpq_class lo, hi;
        ball_endpoints(real_part(r.value), &lo, &hi);
        CHECK(sturm.count_closed(lo, hi) == 1);
      } else {
        const Acb v = evaluate(F->f, r.value, 256);
        CHECK(acb_contains_zero(v.get()));
      }
    }
    CHECK(real == w.real_roots);
    CHECK(F->real_platform_roots() == w.real_platform_roots);
    CHECK(platform == w.platform_roots);
    // The real roots that the planted factor count says exist, independently of the module.
    CHECK(sturm.variations(-cauchy_bound(from_z(F->f))) - sturm.variations(cauchy_bound(from_z(F->f))) == w.real_roots);
  }
}

// Every root of the factor that is a root of `g` (a planted K-factor of R) is this platform's,
// and one that is a root of conj(g) only is the mirror's: decided here by evaluating g and
// conj(g) at the enclosures in Arb, at a precision where one of them is certified nonzero.
void check_sides_against(const ResultantFactor& F, const ZwPoly& g, const QuadraticField& K) {
  for (const auto& r : F.roots) {
    const Arb w = K.generator(512);
    const Acb on_g = evaluate(g, r.value, w, 512), on_conj = evaluate(conjugate(g), r.value, w, 512);
    const bool zero_g = acb_contains_zero(on_g.get()), zero_conj = acb_contains_zero(on_conj.get());
    REQUIRE(zero_g != zero_conj);
    CHECK(r.this_platform == zero_g);
  }
}

Locus locus(const std::string& name, const ZwPoly& poly, const QuadraticField& K) {
  Locus l;
  l.name = name;
  l.reason = "reason of " + name;
  l.poly = poly;
  l.norm = norm(poly, K);
  return l;  // norm_factors left empty: the module factors them itself
}

const QuadraticField kQ = QuadraticField::rationals();

}  // namespace

TEST_CASE("factors: a planted product of irreducible factors over Q comes back with its multiplicities and real "
          "roots", "[factors]") {
  // R = 6 (x - 2)^3 (x^2 - 3)^2 (x^3 - x - 1) (x^4 + 1) (2x - 5)^4.
  const ZPoly lin = zpoly({-2, 1}), quad = zpoly({-3, 0, 1}), cub = zpoly({-1, -1, 0, 1}), quart = zpoly({1, 0, 0, 0, 1}),
              lin2 = zpoly({-5, 2});
  const ZPoly R = power(lin, 3) * power(quad, 2) * cub * quart * power(lin2, 4) * mpz_class(6);
  std::vector<ResultantFactor> factors;
  std::string why;
  REQUIRE(split_resultant(rational(R), kQ, {}, &factors, &why));
  check_split(factors, {{lin, 3, 3, 1, true, 1, 1, 1},
                        {quad, 2, 2, 2, true, 2, 2, 2},
                        {cub, 1, 1, 3, true, 1, 1, 3},
                        {quart, 1, 1, 4, true, 0, 0, 4},
                        {lin2, 4, 4, 1, true, 1, 1, 1}});
  // Nothing removed without loci; the degrees add up to R's.
  long total = 0;
  for (const auto& F : factors) {
    CHECK_FALSE(F.removed());
    total += F.multiplicity * F.degree_over_K;
  }
  CHECK(total == R.degree());
  // irreducible_factors: the same distinct factors, each dividing R.
  const std::vector<ZPoly> distinct = irreducible_factors(R);
  CHECK(distinct.size() == 5);
  for (const auto& f : distinct) CHECK(R.divisible_by(f));
  CHECK(irreducible_factors(zpoly({7})).empty());
}

TEST_CASE("factors: over Q(sqrt 2), split factors g conj(g) and rational ones come back with the right "
          "multiplicities, and each root with its platform", "[factors]") {
  const QuadraticField K = QuadraticField::adjoin_sqrt(2);
  // g = x - 1 - w: N(g) = x^2 - 2x - 1 (roots 1 + sqrt 2 for this platform, 1 - sqrt 2 the mirror's).
  // q = x^2 - w: N(q) = x^4 - 2 (Eisenstein): this platform's roots +-2^(1/4) (real), the mirror's
  // +-i 2^(1/4). h = x^2 + x + 1 and x - 3: rational, irreducible over K (h's roots lie in Q(sqrt -3)).
  const ZwPoly g = zw({-1, 1}, {-1}), q = zw({0, 0, 1}, {-1}), h = zw({1, 1, 1}, {}), l = zw({-3, 1}, {});
  const ZwPoly R = scale(zmul(zmul(zmul(zpow(g, 2, K), zpow(h, 3, K), K), q, K), l, K), 3);
  const ZPoly Ng = zpoly({-1, -2, 1}), Nq = zpoly({-2, 0, 0, 0, 1});
  REQUIRE(norm(g, K) == Ng);
  REQUIRE(norm(q, K) == Nq);
  std::vector<ResultantFactor> factors;
  std::string why;
  REQUIRE(split_resultant(R, K, {}, &factors, &why));
  check_split(factors, {{Ng, 2, 2, 1, false, 2, 1, 1},
                        {h.a, 6, 3, 2, true, 0, 0, 2},
                        {Nq, 1, 1, 2, false, 2, 2, 2},
                        {l.a, 2, 1, 1, true, 1, 1, 1}});
  check_sides_against(*find(factors, Ng), g, K);
  check_sides_against(*find(factors, Nq), q, K);
  // The platform's real root of N(g) is 1 + sqrt 2, not 1 - sqrt 2.
  for (const auto& r : find(factors, Ng)->roots) {
    const double x = arf_get_d(arb_midref(acb_realref(r.value.get())), ARF_RND_NEAR);
    CHECK(r.this_platform == (std::fabs(x - (1 + std::sqrt(2.0))) < 1e-9));
  }
  long total = 0;
  for (const auto& F : factors) total += F.multiplicity * F.degree_over_K;
  CHECK(total == R.degree());
}

TEST_CASE("factors: the mirror platform conj(R) has the same pieces with the sides of its split factors swapped",
          "[factors]") {
  for (const long d : {2L, 3L, 7L}) {
    CAPTURE(d);
    const QuadraticField K = QuadraticField::adjoin_sqrt(d);
    // g1 = x - 2 - 3w, g2 = x + 1 - w (real roots), q = x^2 - w x + 5 (a K-factor with complex roots
    // when D is small), and the rational x^2 + 1.
    const ZwPoly g1 = zw({-2, 1}, {-3}), g2 = zw({1, 1}, {-1}), q = zw({5, 0, 1}, {0, -1}), r = zw({1, 0, 1}, {});
    const ZwPoly R = zmul(zmul(zmul(zpow(g1, 3, K), g2, K), q, K), zpow(r, 2, K), K);
    const ZwPoly M = conjugate(R);
    std::vector<ResultantFactor> here, mirror;
    std::string why;
    REQUIRE(split_resultant(R, K, {}, &here, &why));
    REQUIRE(split_resultant(M, K, {}, &mirror, &why));
    REQUIRE(here.size() == mirror.size());
    for (const auto& F : here) {
      CAPTURE(F.f.to_string());
      const ResultantFactor* G = find(mirror, F.f);
      REQUIRE(G != nullptr);
      CHECK(G->multiplicity == F.multiplicity);
      CHECK(G->divides_R == F.divides_R);
      REQUIRE(G->roots.size() == F.roots.size());
      // The same roots (the same factor, isolated the same way), each on the other side when f
      // splits over K, on both sides when f divides R.
      for (size_t k = 0; k < F.roots.size(); ++k) {
        CHECK(acb_overlaps(G->roots[k].value.get(), F.roots[k].value.get()));
        if (F.divides_R) {
          CHECK(F.roots[k].this_platform);
          CHECK(G->roots[k].this_platform);
        } else {
          CHECK(G->roots[k].this_platform != F.roots[k].this_platform);
        }
      }
    }
    // Against the planted K-factors: the roots of g1, g2, q are this platform's in R, the
    // mirror's in conj(R).
    for (const ZwPoly* p : {&g1, &g2, &q}) {
      const ZPoly n = norm(*p, K);
      const ResultantFactor* F = find(here, n);
      const ResultantFactor* G = find(mirror, n);
      REQUIRE(F);
      REQUIRE(G);
      CHECK(F->degree_over_K == p->degree());
      CHECK_FALSE(F->divides_R);
      check_sides_against(*F, *p, K);
      check_sides_against(*G, conjugate(*p), K);
    }
    CHECK(find(here, norm(g1, K))->multiplicity == 3);
  }
}

TEST_CASE("factors: a factor that divides a locus is removed with the locus (and its reason), one that does not, "
          "or divides only the mirror's locus, is kept", "[factors][loci]") {
  SECTION("over Q, with the half-angle locus") {
    const ZPoly lin = zpoly({-2, 1}), quad = zpoly({-3, 0, 1}), one_plus = zpoly({1, 0, 1});
    const ZPoly R = power(lin, 3) * power(quad, 2) * power(one_plus, 2) * zpoly({1, 1, 0, 1});  // x^3 + x + 1
    // A locus holding x - 2 (with a factor R lacks), one holding nothing of R, the half-angle one.
    const std::vector<Locus> loci = {locus("row1", rational(lin * zpoly({5, 0, 1})), kQ),
                                     locus("none", rational(zpoly({-7, 1})), kQ), half_angle_locus()};
    std::vector<ResultantFactor> factors;
    std::string why;
    REQUIRE(split_resultant(rational(R), kQ, loci, &factors, &why));
    REQUIRE(factors.size() == 4);
    const ResultantFactor* a = find(factors, lin);
    const ResultantFactor* b = find(factors, quad);
    const ResultantFactor* c = find(factors, one_plus);
    const ResultantFactor* e = find(factors, zpoly({1, 1, 0, 1}));
    REQUIRE((a && b && c && e));
    CHECK(a->loci == std::vector<int>{0});
    CHECK(a->multiplicity == 3);
    CHECK_FALSE(a->check.empty());
    CHECK(c->loci == std::vector<int>{2});
    CHECK(c->multiplicity == 2);
    CHECK(c->real_platform_roots() == 0);
    CHECK(loci[2].reason.find("half-angle") != std::string::npos);
    for (const ResultantFactor* k : {b, e}) {
      CHECK_FALSE(k->removed());
      CHECK(k->check.empty());
    }
    CHECK(b->multiplicity == 2);
    // A removed factor's real roots are examined too.
    CHECK(a->real_platform_roots() == 1);
  }
  SECTION("over Q(sqrt 5): a split factor on this platform's locus, one on the mirror's locus only, a rational one") {
    const QuadraticField K = QuadraticField::adjoin_sqrt(5);
    const ZwPoly g = zw({-1, 1}, {-1});      // x - 1 - w
    const ZwPoly q = zw({0, 0, 1}, {-1});    // x^2 - w: N = x^4 - 5 (Eisenstein)
    const ZwPoly l = zw({-3, 1}, {});        // x - 3
    const ZwPoly k = zw({2, 0, 1}, {0, 1});  // x^2 + w x + 2: on no locus
    const ZwPoly R = zmul(zmul(zmul(zpow(g, 2, K), q, K), zpow(l, 2, K), K), k, K);
    const std::vector<Locus> loci = {
        locus("this-platform", zmul(g, zw({7, 1}, {}), K), K),              // g (x + 7)
        locus("mirror-only", zmul(conjugate(q), zw({0, 1}, {1}), K), K),    // conj(q) (x + w)
        locus("rational", zmul(l, zw({1, 0, 1}, {}), K), K)};               // (x - 3)(x^2 + 1)
    REQUIRE(norm(loci[1].poly, K).divisible_by(norm(q, K)));  // the norms cannot tell them apart
    std::vector<ResultantFactor> factors;
    std::string why;
    REQUIRE(split_resultant(R, K, loci, &factors, &why));
    REQUIRE(factors.size() == 4);
    const ResultantFactor* fg = find(factors, norm(g, K));
    const ResultantFactor* fq = find(factors, norm(q, K));
    const ResultantFactor* fl = find(factors, l.a);
    const ResultantFactor* fk = find(factors, norm(k, K));
    REQUIRE((fg && fq && fl && fk));
    CHECK(fg->loci == std::vector<int>{0});
    CHECK(fg->multiplicity == 2);
    CHECK_FALSE(fg->check.empty());
    CHECK_FALSE(fq->removed());  // conj(q) vanishes at the mirror's roots only
    CHECK(fq->multiplicity == 1);
    CHECK(fl->loci == std::vector<int>{2});
    CHECK(fl->multiplicity == 2);
    CHECK_FALSE(fk->removed());
    // The mirror platform: now q's factor lies on the locus conj(q) (x + w), and g's does not.
    std::vector<ResultantFactor> mirror;
    REQUIRE(split_resultant(conjugate(R), K, loci, &mirror, &why));
    CHECK_FALSE(find(mirror, norm(g, K))->removed());
    CHECK(find(mirror, norm(q, K))->loci == std::vector<int>{1});
    CHECK(find(mirror, l.a)->loci == std::vector<int>{2});
  }
}

TEST_CASE("factors: the lazy forms (kept part unfactored, then factor_kept, roots left to ensure_platform_roots) "
          "and two threads give the same split", "[factors]") {
  const QuadraticField K = QuadraticField::adjoin_sqrt(3);
  const ZwPoly g = zw({-1, 1}, {-1}), h = zw({1, 1, 1}, {}), q = zw({0, 0, 1}, {-1}), l = zw({-3, 1}, {});
  const ZwPoly R = zmul(zmul(zmul(zpow(g, 2, K), zpow(h, 3, K), K), q, K), l, K);
  const std::vector<Locus> loci = {locus("l", zmul(l, zw({1, 1}, {}), K), K)};
  std::vector<ResultantFactor> eager, lazy, two;
  std::string why;
  REQUIRE(split_resultant(R, K, loci, &eager, &why));
  FactorOptions opt;
  opt.lazy_kept_factors = true;
  opt.lazy_kept_roots = true;
  REQUIRE(split_resultant(R, K, loci, &lazy, &why, opt));
  int unfactored = 0;
  for (const auto& F : lazy) unfactored += F.unfactored;
  CHECK(unfactored == 1);
  REQUIRE(factor_kept(R, K, &lazy, &why, opt));
  for (auto& F : lazy) REQUIRE(ensure_platform_roots(&F, R, K, precision::kIsolationStart, &why));
  FactorOptions threads;
  threads.threads = 2;
  REQUIRE(split_resultant(R, K, loci, &two, &why, threads));
  for (const auto* other : {&lazy, &two}) {
    REQUIRE(other->size() == eager.size());
    for (const auto& F : eager) {
      CAPTURE(F.f.to_string());
      const ResultantFactor* G = find(*other, F.f);
      REQUIRE(G);
      CHECK(G->multiplicity == F.multiplicity);
      CHECK(G->exponent_in_norm == F.exponent_in_norm);
      CHECK(G->divides_R == F.divides_R);
      CHECK(G->degree_over_K == F.degree_over_K);
      CHECK(G->loci == F.loci);
      CHECK(G->real_platform_roots() == F.real_platform_roots());
    }
  }
  // Refined roots stay in their old enclosures' order and keep their sides.
  ResultantFactor F = *find(eager, norm(g, K));
  const std::vector<FactorRoot> before = F.roots;
  REQUIRE(refine_factor_roots(&F, 1024));
  for (size_t k = 0; k < before.size(); ++k) {
    CHECK(acb_overlaps(F.roots[k].value.get(), before[k].value.get()));
    CHECK(F.roots[k].this_platform == before[k].this_platform);
    CHECK(acb_rel_accuracy_bits(F.roots[k].value.get()) > 900);
  }
}

// Reported with issue 25, item 7: a factor f of N(R) that divides R was taken to be irreducible
// over K, which it is not when R holds a K-factor g and its conjugate, f = g conj(g). With
// different multiplicities (R = g^2 conj(g)) f got the multiplicity exponent / 2 = 3 / 2 = 1 and
// one degree of R was lost; with any multiplicities, a locus that g divides (and conj(g) does
// not) did not remove g's part, f being tested for exact division of the locus. g and conj(g)
// are now two entries with the same norm, each with its multiplicity and its roots.
TEST_CASE("factors: R = g^2 conj(g) over K: the multiplicities account for every degree of R", "[factors]") {
  const QuadraticField K = QuadraticField::adjoin_sqrt(2);
  const ZwPoly g = zw({-1, 1}, {-1});
  const ZwPoly R = zmul(zpow(g, 2, K), conjugate(g), K);
  std::vector<ResultantFactor> factors;
  std::string why;
  REQUIRE(split_resultant(R, K, {}, &factors, &why));
  long total = 0;
  for (const auto& F : factors) total += F.multiplicity * F.degree_over_K;
  CHECK(total == R.degree());
  // g (multiplicity 2) and conj(g) (multiplicity 1), each with its own root.
  REQUIRE(factors.size() == 2);
  for (const auto& F : factors) {
    CHECK(same_poly(F.f, norm(g, K)));
    CHECK(F.exponent_in_norm == 3);
    CHECK(F.degree_over_K == 1);
    CHECK_FALSE(F.divides_R);
    check_sides_against(F, F.multiplicity == 2 ? g : conjugate(g), K);
  }
  CHECK(factors[0].multiplicity + factors[1].multiplicity == 3);
  // With equal multiplicities too (R1 = g conj(g) (x - 5)): g lies on the locus g (x + 7), so its
  // part of R1 is removed, and conj(g)'s is kept.
  const ZwPoly R1 = zmul(zmul(g, conjugate(g), K), zw({-5, 1}, {}), K);
  const std::vector<Locus> loci = {locus("g", zmul(g, zw({7, 1}, {}), K), K)};
  REQUIRE(split_resultant(R1, K, loci, &factors, &why));
  int removed = 0, kept = 0;
  for (const auto& F : factors) {
    if (!same_poly(F.f, norm(g, K))) continue;
    CHECK(F.multiplicity == 1);
    CHECK(F.degree_over_K == 1);
    if (F.removed()) {
      ++removed;
      CHECK(F.loci == std::vector<int>{0});
      check_sides_against(F, g, K);
    } else {
      ++kept;
      check_sides_against(F, conjugate(g), K);
    }
  }
  CHECK(removed == 1);
  CHECK(kept == 1);
}

namespace {

// x * lc(y) == y * lc(x) over K, exactly (tests/exact_poly.hpp's arithmetic): x and y agree up
// to a factor in K.
bool proportional_over_K(const ZwPoly& x, const ZwPoly& y, const QuadraticField& K) {
  const KPoly a = from_zw(x), b = from_zw(y);
  if (a.empty() || b.empty() || a.size() != b.size()) return false;
  const KPoly l = kmul(a, KPoly{b.back()}, K.D()), r = kmul(b, KPoly{a.back()}, K.D());
  if (l.size() != r.size()) return false;
  for (size_t i = 0; i < l.size(); ++i)
    if (l[i].a != r[i].a || l[i].b != r[i].b) return false;
  return true;
}

// True when every root of F is this platform's exactly where it is a root of g (Arb at 512 bits
// tells g from conj(g) at each root).
bool sides_are(const ResultantFactor& F, const ZwPoly& g, const QuadraticField& K) {
  const Arb w = K.generator(512);
  for (const auto& r : F.roots) {
    const Acb on_g = evaluate(g, r.value, w, 512);
    if (r.this_platform != bool(acb_contains_zero(on_g.get()))) return false;
  }
  return true;
}

}  // namespace

// The same class by an independent route: R is built from planted K-factors (a fixed seed
// chooses them and their multiplicities, equal ones included) whose irreducibility is known by
// hand: x - p - q w (q != 0), x^2 - c w (norm x^4 - c^2 D, irreducible by Capelli), rational ones
// that stay irreducible over K (x^2 + 1, x^3 - 2, x^2 - p for a prime p not dividing D), and
// rational ones that split over K although planted whole (x^2 - 4 D = (x - 2w)(x + 2w)). Every
// planted K-factor must come back as one entry with its multiplicity and its roots; a locus
// through one K-factor of a pair removes that one only, and the quotient is the planted product
// without it.
TEST_CASE("factors: planted products of K-factors and their conjugates with seeded multiplicities come back with "
          "every multiplicity", "[factors]") {
  const unsigned long seed = cuspidal_test::seed(3461);
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  for (int round = 0; round < 16; ++round) {
    CAPTURE(round);
    const long D = std::vector<long>{2, 3, 5, 7, 11}[rng() % 5];
    CAPTURE(D);
    const QuadraticField K = QuadraticField::adjoin_sqrt(D);
    // The planted K-factors of R, each irreducible over K, with its multiplicity.
    struct Planted {
      ZwPoly g;
      long mult;
    };
    std::vector<Planted> planted;
    std::vector<ZPoly> norms;  // distinct norms only: a pair's two members share theirs
    // g and conj(g) with multiplicities a, b (equal ones when `equal`), unless a planted pair
    // has the same norm already.
    auto plant_pair = [&](const ZwPoly& g, bool equal) {
      const ZPoly n = norm(g, K);
      for (const auto& m : norms)
        if (same_poly(m, n)) return;
      norms.push_back(n);
      long a = 1 + long(rng() % 3), b = long(rng() % 4);
      // Equal multiplicities: E = 2m, where only the test of whether f splits over K can tell
      // g^m conj(g)^m from a rational factor irreducible over K.
      if (equal || rng() % 3 == 0) b = a;
      if (rng() % 2) std::swap(a, b);
      if (a > 0) planted.push_back({g, a});
      if (b > 0) planted.push_back({conjugate(g), b});
    };
    // The rational x^2 - 4D planted whole: its K-factors x -+ 2w, to the same power.
    if (rng() % 2) plant_pair(zw({0, 1}, {-2}), true);
    for (int k = 1 + int(rng() % 2); k > 0; --k) {
      long q = long(rng() % 5) - 2;
      if (q == 0) q = 1;
      plant_pair(zw({-long(rng() % 7) + 3, 1}, {-q}), false);
    }
    if (rng() % 2) plant_pair(zw({0, 0, 1}, {-(1 + long(rng() % 3))}), false);
    // Rational factors irreducible over K.
    const long prime = D == 3 ? 5 : 3;
    const std::vector<ZPoly> rational_irreducible = {zpoly({1, 0, 1}), zpoly({-2, 0, 0, 1}), zpoly({-prime, 0, 1})};
    std::vector<std::pair<ZPoly, long>> whole;
    for (const ZPoly& r : rational_irreducible)
      if (rng() % 2) whole.push_back({r, 1 + long(rng() % 3)});
    ZwPoly R = zw({3}, {});
    for (const auto& p : planted) R = zmul(R, zpow(p.g, int(p.mult), K), K);
    for (const auto& [r, m] : whole) R = zmul(R, zpow(rational(r), int(m), K), K);
    if (R.degree() <= 0) continue;
    // A locus through one member of a pair both of whose members divide R, if any.
    std::vector<Locus> loci;
    const Planted* on_locus = nullptr;
    for (const auto& p : planted)
      for (const auto& o : planted)
        if (&p != &o && same_poly(norm(p.g, K), norm(o.g, K)) && !on_locus) on_locus = &p;
    if (on_locus) loci.push_back(locus("one-of-a-pair", zmul(on_locus->g, zw({7, 1}, {}), K), K));

    for (const bool lazy : {false, true}) {
      CAPTURE(lazy);
      std::vector<ResultantFactor> factors;
      std::string why;
      FactorOptions opt;
      opt.lazy_kept_factors = lazy;
      opt.threads = lazy ? 2 : 1;
      REQUIRE(split_resultant(R, K, loci, &factors, &why, opt));
      REQUIRE(factor_kept(R, K, &factors, &why));
      long total = 0;
      for (const auto& F : factors) total += F.multiplicity * F.degree_over_K;
      CHECK(total == R.degree());
      // Each planted K-factor: exactly one entry over its norm whose roots are its roots on
      // this platform, with its multiplicity.
      for (const auto& p : planted) {
        CAPTURE(p.g.a.to_string(), p.g.b.to_string(), p.mult);
        int hits = 0;
        for (const auto& F : factors) {
          if (!same_poly(F.f, norm(p.g, K)) || F.divides_R) continue;
          REQUIRE(F.roots.size() == size_t(F.f.degree()));
          if (!sides_are(F, p.g, K)) continue;
          ++hits;
          CHECK(F.multiplicity == p.mult);
          CHECK(F.degree_over_K == p.g.degree());
          CHECK(F.removed() == (&p == on_locus));
        }
        CHECK(hits == 1);
      }
      for (const auto& [r, m] : whole) {
        CAPTURE(r.to_string());
        int hits = 0;
        for (const auto& F : factors)
          if (same_poly(F.f, r)) {
            ++hits;
            CHECK(F.divides_R);
            CHECK(F.multiplicity == m);
            CHECK(F.degree_over_K == r.degree());
            for (const auto& root : F.roots) CHECK(root.this_platform);
          }
        CHECK(hits == 1);
      }
      CHECK(factors.size() == planted.size() + whole.size());
      // The quotient by the removed K-factor: the planted product without it.
      if (on_locus) {
        ZwPoly Q;
        std::vector<const ZwPoly*> locus_polys = {&loci[0].poly};
        REQUIRE(quotient_by_removed(R, factors, K, &Q, &why, locus_polys));
        ZwPoly expected = zw({1}, {});
        for (const auto& p : planted)
          if (&p != on_locus) expected = zmul(expected, zpow(p.g, int(p.mult), K), K);
        for (const auto& [r, m] : whole) expected = zmul(expected, zpow(rational(r), int(m), K), K);
        CHECK(proportional_over_K(Q, expected, K));
      }
    }
  }
}
