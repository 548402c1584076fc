// The lockstep modular resultant (elimination/resultant.cpp) against FLINT's own resultant, one
// pair at a time: random pairs over a small prime, where remainders often lose more than one
// degree or vanish (the cases that leave the lockstep), with a fixed seed.
#include <catch2/catch.hpp>

#include <flint/nmod_poly.h>
#include <flint/ulong_extras.h>

#include <random>

#include "elimination/resultant.hpp"
#include "test_seed.hpp"

using namespace cuspidal;

TEST_CASE("modular resultant: the lockstep Euclidean algorithm equals FLINT's resultant pair by pair") {
  const unsigned long seed = cuspidal_test::seed(20261220);
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  for (ulong p : {ulong(7), ulong(101), ulong(4611686018427388039ULL)}) {
    nmod_t mod;
    nmod_init(&mod, p);
    for (int shape = 0; shape < 12; ++shape) {
      const int a = 1 + int(rng() % 9), b = 1 + int(rng() % size_t(a));
      const int K = 40;
      std::vector<std::vector<ulong>> A(K, std::vector<ulong>(a + 1)), B(K, std::vector<ulong>(b + 1));
      for (int k = 0; k < K; ++k) {
        for (auto& c : A[k]) c = rng() % p;
        for (auto& c : B[k]) c = rng() % p;
        if (B[k][b] == 0) B[k][b] = 1;
        if (k % 7 == 3) {
          // A = B * C: B divides A, the resultant is 0 (a remainder that vanishes).
          std::vector<ulong> C(a - b + 1);
          for (auto& c : C) c = rng() % p;
          C.back() = 1;
          std::fill(A[k].begin(), A[k].end(), 0);
          for (int i = 0; i <= a - b; ++i)
            for (int j = 0; j <= b; ++j) A[k][i + j] = nmod_add(A[k][i + j], nmod_mul(C[i], B[k][j], mod), mod);
        }
        if (A[k][a] == 0) A[k][a] = 1;
        if (B[k][b] == 0) B[k][b] = 1;
      }
      std::vector<ulong> expected(K);
      for (int k = 0; k < K; ++k)
        expected[k] = _nmod_poly_resultant(A[k].data(), a + 1, B[k].data(), b + 1, mod);
      std::vector<ulong> got;
      auto A2 = A, B2 = B;
      lockstep_resultants(&A2, &B2, mod, &got);
      for (int k = 0; k < K; ++k) {
        CAPTURE(p, a, b, k);
        CHECK(got[k] == expected[k]);
      }
    }
  }
}

TEST_CASE("next_prime_above: the table of the engine's primes is FLINT's n_nextprime", "[elimination]") {
  // From 2^62 and 2^61 onwards, prime by prime past the end of the table, and between primes.
  for (ulong start : {UWORD(1) << 62, UWORD(1) << 61}) {
    ulong p = start;
    for (int i = 0; i < 80; ++i) {
      const ulong q = next_prime_above(p);
      REQUIRE(q == n_nextprime(p, 1));
      CHECK(n_is_prime(q));
      CHECK(next_prime_above(q - 1) == q);
      if (q - p > 2) CHECK(next_prime_above(p + 1) == q);
      p = q;
    }
  }
  CHECK(next_prime_above(1000) == 1009);
}
