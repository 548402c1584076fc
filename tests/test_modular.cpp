// The modular lifting (elimination/modular): the split primes and both embeddings of Z[w],
// planted polynomials rebuilt exactly (from the primes a proven bound asks for, or accepted by an
// exact check), reconstructions that fail (too few primes, a stable but wrong reconstruction)
// detected and never returned, the same outcome for any thread count.
#include <catch2/catch.hpp>

#include <flint/fmpq.h>
#include <flint/ulong_extras.h>

#include <random>

#include "elimination/modular.hpp"
#include "test_seed.hpp"

using namespace cuspidal;

namespace {

const mpz_class kD("4264957983");  // zein2006's field

mpz_class random_integer(std::mt19937_64& rng, int bits) {
  mpz_class x = 0;
  for (int b = 0; b < bits; b += 32) x = (x << 32) + mpz_class(static_cast<unsigned long>(rng() & 0xffffffffu));
  return (rng() & 1) ? mpz_class(-x) : x;
}

// a + w b with random coefficients of about `bits` bits.
ZwPoly random_zw_poly(std::mt19937_64& rng, int degree, int bits) {
  ZwPoly p;
  for (int i = 0; i <= degree; ++i) {
    p.a.set_coeff(i, random_integer(rng, bits));
    p.b.set_coeff(i, random_integer(rng, bits));
  }
  return p;
}

// The images of p's coefficients in both embeddings, combined into its a and b parts modulo q.p:
// what a modular algorithm over Z[w] computes at one prime.
struct PartImages {
  std::vector<ulong> a, b;
};
PartImages part_images(const ZwPoly& p, const SplitPrime& q) {
  nmod_t mod;
  nmod_init(&mod, q.p);
  const PartsFromEmbeddings parts(q);
  PartImages out;
  for (long i = 0; i <= p.degree(); ++i) {
    const ulong plus = image_mod(p.a.coeff(i), p.b.coeff(i), q.plus(), mod);
    const ulong minus = image_mod(p.a.coeff(i), p.b.coeff(i), q.minus(), mod);
    out.a.push_back(parts.a(plus, minus));
    out.b.push_back(parts.b(plus, minus));
  }
  return out;
}

long max_bits(const ZwPoly& p) {
  long bits = 0;
  for (long i = 0; i <= p.degree(); ++i)
    bits = std::max({bits, long(mpz_sizeinbase(p.a.coeff(i).get_mpz_t(), 2)),
                     long(mpz_sizeinbase(p.b.coeff(i).get_mpz_t(), 2))});
  return bits;
}

// A vector of rationals and its residues modulo p (none of its denominators divisible by p).
std::vector<mpq_class> random_rationals(std::mt19937_64& rng, int n, int bits) {
  std::vector<mpq_class> v;
  for (int i = 0; i < n; ++i) {
    mpq_class x(random_integer(rng, bits), abs(random_integer(rng, bits)) + 1);
    x.canonicalize();
    v.push_back(x);
  }
  return v;
}
std::vector<ulong> residues_of(const std::vector<mpq_class>& v, ulong p) {
  std::vector<ulong> out;
  for (const auto& x : v) {
    const ulong num = mpz_fdiv_ui(x.get_num_mpz_t(), p), den = mpz_fdiv_ui(x.get_den_mpz_t(), p);
    out.push_back(n_mulmod2_preinv(num, n_invmod(den, p), p, n_preinvert_limb(p)));
  }
  return out;
}
bool equal(const std::vector<Fmpq>& got, const std::vector<mpq_class>& want) {
  if (got.size() != want.size()) return false;
  for (size_t i = 0; i < got.size(); ++i) {
    mpq_class x;
    fmpq_get_mpq(x.get_mpq_t(), got[i].get());
    if (x != want[i]) return false;
  }
  return true;
}

// What lift_until_accepted needs of an image.
struct TestImage {
  bool ok = false;
  std::vector<ulong> residues;
  int degree = 0;  // its luck: a smaller degree is an unlucky prime's
  bool saw_hint = false;
};

Luck by_degree(const TestImage& x, const TestImage& first) {
  if (x.degree == first.degree) return Luck::Alike;
  return x.degree < first.degree ? Luck::Unlucky : Luck::Luckier;
}

}  // namespace

TEST_CASE("modular: the split primes carry both embeddings of Z[w] (root^2 = D), skip exactly the primes where D "
          "is not a nonzero square, and every prime for K = Q", "[modular]") {
  CHECK(next_prime_above(UWORD(1) << 61) == n_nextprime(UWORD(1) << 61, 1));
  for (const mpz_class& D : {kD, mpz_class(2), mpz_class(5)}) {
    CAPTURE(D.get_str());
    const QuadraticField K = QuadraticField::adjoin_sqrt(D);
    SplitPrimes primes(K, UWORD(1) << 62);
    ulong p = UWORD(1) << 62;
    for (int k = 0; k < 40; ++k) {
      const SplitPrime q = primes.next();
      // Every prime passed over has D as a non-residue (or divides D).
      for (p = n_nextprime(p, 1); p < q.p; p = n_nextprime(p, 1))
        CHECK(n_jacobi(long(mpz_fdiv_ui(D.get_mpz_t(), p)), p) != 1);
      REQUIRE(p == q.p);
      nmod_t mod;
      nmod_init(&mod, q.p);
      CHECK(q.root != 0);
      CHECK(nmod_mul(q.plus(), q.plus(), mod) == mpz_fdiv_ui(D.get_mpz_t(), q.p));
      CHECK(nmod_mul(q.minus(), q.minus(), mod) == mpz_fdiv_ui(D.get_mpz_t(), q.p));
      CHECK(q.plus() != q.minus());
    }
  }
  SplitPrimes rational(QuadraticField::rationals(), UWORD(1) << 62);
  ulong p = UWORD(1) << 62;
  for (int k = 0; k < 10; ++k) {
    const SplitPrime q = rational.next();
    p = n_nextprime(p, 1);
    CHECK(q.p == p);
    CHECK(q.root == 0);
    CHECK(q.minus() == 0);
  }
}

TEST_CASE("modular: both embeddings give back the a and b parts of x = a + w b modulo p", "[modular]") {
  const unsigned long seed = cuspidal_test::seed(20261222);
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  const QuadraticField K = QuadraticField::adjoin_sqrt(kD);
  SplitPrimes primes(K, UWORD(1) << 62);
  for (int k = 0; k < 20; ++k) {
    const SplitPrime q = primes.next();
    nmod_t mod;
    nmod_init(&mod, q.p);
    const PartsFromEmbeddings parts(q);
    for (int i = 0; i < 20; ++i) {
      const mpz_class a = random_integer(rng, 200), b = random_integer(rng, 200);
      const ulong plus = image_mod(a, b, q.plus(), mod), minus = image_mod(a, b, q.minus(), mod);
      CHECK(plus != minus);  // for b != 0 mod p: the embeddings differ
      CHECK(parts.a(plus, minus) == mpz_fdiv_ui(a.get_mpz_t(), q.p));
      CHECK(parts.b(plus, minus) == mpz_fdiv_ui(b.get_mpz_t(), q.p));
    }
  }
  // K = Q: one embedding, the b part zero.
  const SplitPrime q = SplitPrimes(QuadraticField::rationals(), UWORD(1) << 62).next();
  nmod_t mod;
  nmod_init(&mod, q.p);
  const PartsFromEmbeddings parts(q);
  const mpz_class a("-123456789012345678901234567890");
  const ulong x = image_mod(a, mpz_class(0), q.plus(), mod);
  CHECK(parts.a(x, 0) == mpz_fdiv_ui(a.get_mpz_t(), q.p));
  CHECK(parts.b(x, 0) == 0);
}

TEST_CASE("modular: a planted polynomial over Z[sqrt D] is rebuilt exactly from the primes its proven bound asks "
          "for, the same with 1, 2 and 3 threads, an unlucky prime replaced", "[modular]") {
  const unsigned long seed = cuspidal_test::seed(20261223);
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  const QuadraticField K = QuadraticField::adjoin_sqrt(kD);
  for (int bits : {20, 300, 1000}) {
    CAPTURE(bits);
    const ZwPoly planted = random_zw_poly(rng, 12, bits);
    const long bound_bits = max_bits(planted) + 1;  // 2 |c| < 2^bound_bits
    for (int threads : {1, 2, 3}) {
      CAPTURE(threads);
      SplitPrimes primes(K, UWORD(1) << 62);
      const BoundedImages<PartImages> got = images_for_bound<PartImages>(
          bound_bits, &primes, threads, [&](const SplitPrime& q, PartImages* out) {
            *out = part_images(planted, q);
            return true;
          });
      // The bound is met, by the fewest primes.
      Fmpz product, without_last;
      fmpz_one(product.get());
      for (size_t k = 0; k < got.primes.size(); ++k) {
        if (k + 1 == got.primes.size()) fmpz_set(without_last.get(), product.get());
        fmpz_mul_ui(product.get(), product.get(), got.primes[k]);
      }
      CHECK(long(fmpz_bits(product.get())) > bound_bits);
      CHECK(long(fmpz_bits(without_last.get())) <= bound_bits);
      // Primes just above 2^62: k of them have 62 k + 1 bits.
      CHECK(long(got.primes.size()) == (bound_bits - 1) / 62 + 1);
      std::vector<const std::vector<ulong>*> a, b;
      for (const auto& im : got.images) a.push_back(&im.a), b.push_back(&im.b);
      CHECK(combine_images(a, got.primes) == planted.a);
      CHECK(combine_images(b, got.primes) == planted.b);
    }
    // An unlucky prime (its image refused) is left out and replaced: still exact.
    SplitPrimes primes(K, UWORD(1) << 62);
    const ulong unlucky = SplitPrimes(K, UWORD(1) << 62).next().p;
    const BoundedImages<PartImages> got =
        images_for_bound<PartImages>(bound_bits, &primes, 2, [&](const SplitPrime& q, PartImages* out) {
          if (q.p == unlucky) return false;
          *out = part_images(planted, q);
          return true;
        });
    CHECK(std::find(got.primes.begin(), got.primes.end(), unlucky) == got.primes.end());
    std::vector<const std::vector<ulong>*> a, b;
    for (const auto& im : got.images) a.push_back(&im.a), b.push_back(&im.b);
    CHECK(combine_images(a, got.primes) == planted.a);
    CHECK(combine_images(b, got.primes) == planted.b);
  }
}

TEST_CASE("modular: too few primes for the coefficient size: the combination under a bound that is too small is "
          "wrong (the bound must be proven), the rational reconstruction fails and says so", "[modular]") {
  const unsigned long seed = cuspidal_test::seed(20261224);
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  const QuadraticField K = QuadraticField::adjoin_sqrt(kD);
  const ZwPoly planted = random_zw_poly(rng, 6, 400);
  SplitPrimes primes(K, UWORD(1) << 62);
  const BoundedImages<PartImages> got =
      images_for_bound<PartImages>(100, &primes, 1, [&](const SplitPrime& q, PartImages* out) {
        *out = part_images(planted, q);
        return true;
      });
  CHECK(got.primes.size() == 2);
  std::vector<const std::vector<ulong>*> a;
  for (const auto& im : got.images) a.push_back(&im.a);
  CHECK_FALSE(combine_images(a, got.primes) == planted.a);

  // Rationals of 2 x 300 bits need a modulus of more than 600 bits: with fewer primes there is no
  // reconstruction at all, with enough it is the planted one.
  const std::vector<mpq_class> values = random_rationals(rng, 8, 300);
  RationalLift lift;
  SplitPrimes rational(QuadraticField::rationals(), UWORD(1) << 62);
  std::vector<Fmpq> out;
  for (int k = 0; k < 9; ++k) {
    const ulong p = rational.next().p;
    lift.add(p, residues_of(values, p));
    CHECK_FALSE(lift.reconstruct(&out));
  }
  for (int k = 0; k < 2; ++k) {
    const ulong p = rational.next().p;
    lift.add(p, residues_of(values, p));
  }
  REQUIRE(lift.reconstruct(&out));
  CHECK(equal(out, values));
}

TEST_CASE("modular: the search accepts a planted vector of rationals only by its exact check, through unlucky and "
          "luckier primes, with the same outcome for 1, 2 and 3 threads", "[modular]") {
  const unsigned long seed = cuspidal_test::seed(20261225);
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  const std::vector<mpq_class> planted = random_rationals(rng, 10, 250);
  const std::vector<mpq_class> unlucky_values = random_rationals(rng, 10, 20);  // an unlucky prime's image
  const ulong first_prime = SplitPrimes(QuadraticField::rationals(), UWORD(1) << 62).next().p;
  std::vector<int> primes_used, tried, candidates;
  for (int threads : {1, 2, 3}) {
    CAPTURE(threads);
    LiftSearch<TestImage> search;
    search.image = [&](const SplitPrime& q, const TestImage* hint, TestImage* out) {
      // The first prime and every fifth after it are unlucky: a smaller degree, other residues.
      const ulong index = (q.p - first_prime) % 5;  // a fixed function of the prime
      const bool unlucky = q.p == first_prime || index == 3;
      out->ok = true;
      out->degree = unlucky ? 1 : 2;
      out->residues = residues_of(unlucky ? unlucky_values : planted, q.p);
      out->saw_hint = hint != nullptr;
    };
    search.compare = by_degree;
    int checks = 0;
    search.accept = [&](const std::vector<Fmpq>& values, const TestImage& first) {
      ++checks;
      CHECK(first.degree == 2);
      return equal(values, planted);  // the exact check
    };
    SplitPrimes primes(QuadraticField::rationals(), UWORD(1) << 62);
    const LiftOutcome<TestImage> got = lift_until_accepted(&primes, threads, search);
    REQUIRE(got.accepted);
    CHECK(equal(got.values, planted));
    CHECK(got.first.degree == 2);
    CHECK(checks == got.candidates);
    // 2 x 250-bit rationals: at least 9 primes of 62 bits, and one more to see it stable.
    CHECK(got.primes >= 10);
    CHECK(got.tried > got.primes);
    primes_used.push_back(got.primes);
    tried.push_back(got.tried);
    candidates.push_back(got.candidates);
  }
  CHECK(primes_used[0] == primes_used[1]);
  CHECK(primes_used[0] == primes_used[2]);
  CHECK(tried[0] == tried[1]);
  CHECK(tried[0] == tried[2]);
  CHECK(candidates[0] == candidates[1]);
  CHECK(candidates[0] == candidates[2]);
}

TEST_CASE("modular: a reconstruction that does not stabilise within the primes allowed, or is stable and wrong, is "
          "detected and never returned", "[modular]") {
  const unsigned long seed = cuspidal_test::seed(20261226);
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  const std::vector<mpq_class> planted = random_rationals(rng, 6, 400);
  // Too few primes for the size: never stable, accept never asked.
  {
    LiftSearch<TestImage> search;
    search.image = [&](const SplitPrime& q, const TestImage*, TestImage* out) {
      out->ok = true;
      out->residues = residues_of(planted, q.p);
    };
    search.compare = by_degree;
    int checks = 0;
    search.accept = [&](const std::vector<Fmpq>&, const TestImage&) { return ++checks, true; };
    search.max_primes = 8;
    SplitPrimes primes(QuadraticField::rationals(), UWORD(1) << 62);
    const LiftOutcome<TestImage> got = lift_until_accepted(&primes, 2, search);
    CHECK_FALSE(got.accepted);
    CHECK(got.values.empty());
    CHECK(got.tried == 8);
    CHECK(got.candidates == 0);
    CHECK(checks == 0);
  }
  // The images of small wrong values on the first primes, of the planted ones afterwards: the
  // wrong values are stable, refused by the exact check, and the mixed residues never give a
  // reconstruction the check accepts.
  {
    const std::vector<mpq_class> wrong = random_rationals(rng, 6, 10);
    SplitPrimes scan(QuadraticField::rationals(), UWORD(1) << 62);
    std::vector<ulong> first_four;
    for (int k = 0; k < 4; ++k) first_four.push_back(scan.next().p);
    LiftSearch<TestImage> search;
    search.image = [&](const SplitPrime& q, const TestImage*, TestImage* out) {
      const bool early = std::find(first_four.begin(), first_four.end(), q.p) != first_four.end();
      out->ok = true;
      out->residues = residues_of(early ? wrong : planted, q.p);
    };
    search.compare = by_degree;
    int refused = 0;
    search.accept = [&](const std::vector<Fmpq>& values, const TestImage&) {
      const bool right = equal(values, planted);
      refused += !right;
      return right;
    };
    search.max_primes = 40;
    SplitPrimes primes(QuadraticField::rationals(), UWORD(1) << 62);
    const LiftOutcome<TestImage> got = lift_until_accepted(&primes, 3, search);
    CHECK_FALSE(got.accepted);
    CHECK(got.values.empty());
    CHECK(refused >= 2);  // the wrong values, stable from the second prime on
    CHECK(refused == got.candidates);
  }
}
