// Exact results over Z[w] (w^2 = D) rebuilt from their images modulo word-size primes: the one
// module for the modular resultant (elimination/resultant), the cusp polynomial Q(t1, L1) of the
// family over L1 (elimination/l1_family) and the quick t-content test (elimination/special_lines).
//
//  - the primes: p where D is a nonzero square, so that w -> root and w -> -root (root^2 = D
//    mod p) are the two embeddings of Z[w] into F_p (for K = Q every prime, and root = 0);
//  - images modulo p in one embedding, and the a and b parts of x = a + w b from its images in
//    both: a = (x+ + x-) / 2, b = (x+ - x-) / (2 root);
//  - Chinese remaindering (FLINT's fmpz_multi_CRT_ui, fmpz_CRT_ui) and rational reconstruction
//    (fmpq_reconstruct_fmpz);
//  - two ways to decide how many primes, each computing its primes' images on parallel_for (an
//    image depends on its prime only, so the result never depends on the thread count):
//      images_for_bound: until the product of the primes exceeds a proven bound on the result's
//        coefficients; then the combination is the result, exactly;
//      lift_until_accepted: for results of unknown size; a reconstruction unchanged by one more
//        prime only stops the search: it is returned only when the caller's exact check accepts it.
#pragma once
#include <flint/fmpz.h>
#include <flint/nmod_poly.h>

#include <functional>
#include <vector>

#include "algebra/owners.hpp"
#include "algebra/parallel.hpp"
#include "algebra/quadratic_field.hpp"
#include "algebra/stop.hpp"
#include "algebra/zw_poly.hpp"

namespace cuspidal {

// ---- primes and embeddings ----------------------------------------------------------------

// The smallest prime above p, as n_nextprime(p, 1). The primes the engine uses, those just above
// 2^62 (the resultants) and 2^61 (division counts, the t-content test), come from a table: the
// primality tests were 1.6 M instructions of a slice.
ulong next_prime_above(ulong p);

// A prime p where D is a nonzero square, with root^2 = D mod p (root = 0 for K = Q).
struct SplitPrime {
  ulong p = 0, root = 0;
  // The images of w in the two embeddings of Z[w] into F_p (the same, 0, for K = Q).
  ulong plus() const { return root; }
  ulong minus() const { return root == 0 ? 0 : p - root; }
};

// The split primes above `after`, in increasing order (every prime for K = Q).
class SplitPrimes {
 public:
  SplitPrimes(const QuadraticField& K, ulong after);
  SplitPrime next();
 private:
  bool rational_;
  mpz_class D_;
  ulong p_;
};

// x = a + w b modulo mod.n in the embedding w -> root.
ulong image_mod(const mpz_class& a, const mpz_class& b, ulong root, nmod_t mod);
// f modulo p with w -> root, one polynomial in t1 per power of t (index = power).
std::vector<NmodPoly> image_mod(const ZwPoly2& f, ulong p, ulong root);

// The a and b parts of x = a + w b modulo p from its images x+ (w -> root) and x- (w -> -root).
// For K = Q (root = 0), a = x+ and b = 0.
class PartsFromEmbeddings {
 public:
  explicit PartsFromEmbeddings(const SplitPrime& q);
  ulong a(ulong plus, ulong minus) const;
  ulong b(ulong plus, ulong minus) const;

 private:
  nmod_t mod_;
  bool rational_;
  ulong half_ = 0, inv_2root_ = 0;
};

// ---- Chinese remaindering and rational reconstruction ------------------------------------

// The integers congruent to images[j][k] modulo primes[j] for every j (an entry past the end of
// an image is 0), as symmetric residues modulo the product of the primes: one product tree for
// every coefficient (folding the primes in one at a time costs quadratically in their count).
ZPoly combine_images(const std::vector<const std::vector<ulong>*>& images, const std::vector<ulong>& primes);

// The residues of a vector of rationals modulo a growing product of primes (fmpz_CRT_ui as each
// prime comes), and their rational reconstruction.
class RationalLift {
 public:
  RationalLift() { clear(); }
  void clear();
  // residues: one per coefficient, in [0, p), as many as at the first prime.
  void add(ulong p, const std::vector<ulong>& residues);
  int primes() const { return primes_; }
  const Fmpz& modulus() const { return modulus_; }  // 1 before any prime
  // Every coefficient as the fraction n/d with |n|, d <= sqrt(modulus / 2) congruent to it
  // (fmpq_reconstruct_fmpz); false when one has none: more primes are needed.
  bool reconstruct(std::vector<Fmpq>* out) const;

 private:
  std::vector<Fmpz> residues_;
  Fmpz modulus_;
  int primes_ = 0;
};

// ---- how many primes: a proven bound ------------------------------------------------------

template <class Image>
struct BoundedImages {
  std::vector<ulong> primes;  // those whose image was good, in increasing order
  std::vector<Image> images;  // their images
};

// Images modulo the primes of `primes` until the product of the good ones exceeds 2^bound_bits.
// image(q, &out) computes one (false: an unlucky prime, left out). The fewest primes that reach
// the bound are computed at once on parallel_for, then more if some were unlucky. With a
// proven bound (2 |c| < 2^bound_bits for every coefficient c of the result), combine_images of
// the images is the result, exactly.
template <class Image>
BoundedImages<Image> images_for_bound(long bound_bits, SplitPrimes* primes, int threads,
                                      const std::function<bool(const SplitPrime&, Image*)>& image) {
  BoundedImages<Image> out;
  Fmpz modulus;
  fmpz_one(modulus.get());
  while (long(fmpz_bits(modulus.get())) <= bound_bits) {
    // The fewest further primes that reach the bound if none of them is unlucky.
    std::vector<SplitPrime> batch;
    Fmpz reach = modulus;
    while (long(fmpz_bits(reach.get())) <= bound_bits) {
      batch.push_back(primes->next());
      fmpz_mul_ui(reach.get(), reach.get(), batch.back().p);
    }
    std::vector<Image> images(batch.size());
    std::vector<char> good(batch.size(), 0);
    stop_point();
    parallel_for(threads, batch.size(), [&](size_t k) { good[k] = image(batch[k], &images[k]); });
    for (size_t k = 0; k < batch.size(); ++k) {
      if (!good[k]) continue;
      fmpz_mul_ui(modulus.get(), modulus.get(), batch[k].p);
      out.primes.push_back(batch[k].p);
      out.images.push_back(std::move(images[k]));
    }
  }
  return out;
}

// ---- how many primes: until an exact check accepts ----------------------------------------

// How an image compares with the first one kept: of an unlucky prime (left out), alike (kept),
// or luckier (the ones kept so far were unlucky: they are dropped).
enum class Luck { Unlucky, Alike, Luckier };

// Image: a type with `bool ok` (false: no image modulo that prime) and `std::vector<ulong>
// residues` (the coefficients modulo p, in [0, p), in an order the caller fixes).
template <class Image>
struct LiftSearch {
  // The image modulo one prime. hint: the first image kept so far (nullptr before any); it may
  // save work (a degree found there) but must not change the image.
  std::function<void(const SplitPrime&, const Image* hint, Image*)> image;
  std::function<Luck(const Image& x, const Image& first)> compare;
  // The exact check of a candidate: the reconstructed coefficients and the first kept image
  // (which fixes their layout). True accepts it; false asks for more primes.
  std::function<bool(const std::vector<Fmpq>& values, const Image& first)> accept;
  std::function<void(int kept)> progress;  // before each batch of primes
  int max_primes = 4000;                   // primes tried before the search gives up
};

template <class Image>
struct LiftOutcome {
  bool accepted = false;
  int primes = 0;      // when accepted: the primes the accepted values rest on
  int tried = 0;       // primes whose image was computed
  int candidates = 0;  // reconstructions offered to accept (stable under one more prime)
  std::vector<Fmpq> values;  // when accepted: the accepted coefficients
  Image first;               // when accepted: the first kept image
};

// Primes from `primes`, `threads` at a time on parallel_for, kept in increasing order; after
// each kept prime every coefficient is reconstructed, and a reconstruction equal to the one
// before (unchanged by one more prime) is offered to accept. Stops at the first accepted one,
// or, not accepted, after max_primes primes. The outcome does not depend on `threads`.
template <class Image>
LiftOutcome<Image> lift_until_accepted(SplitPrimes* primes, int threads, const LiftSearch<Image>& search) {
  LiftOutcome<Image> out;
  threads = std::max(1, threads);
  RationalLift lift;
  Image first;
  std::vector<Fmpq> previous;
  bool have_previous = false;
  while (out.tried < search.max_primes) {
    std::vector<SplitPrime> batch;
    while (int(batch.size()) < threads) batch.push_back(primes->next());
    stop_point();
    if (search.progress) search.progress(lift.primes());
    std::vector<Image> images(batch.size());
    const Image* hint = lift.primes() > 0 ? &first : nullptr;
    parallel_for(threads, batch.size(), [&](size_t k) { search.image(batch[k], hint, &images[k]); });
    for (size_t k = 0; k < batch.size(); ++k) {
      ++out.tried;
      Image& x = images[k];
      if (!x.ok) continue;
      if (lift.primes() > 0) {
        const Luck luck = search.compare(x, first);
        if (luck == Luck::Unlucky) continue;
        if (luck == Luck::Luckier) lift.clear();
      }
      if (lift.primes() == 0) {
        first = x;
        have_previous = false;
      }
      lift.add(batch[k].p, x.residues);
      std::vector<Fmpq> now;
      const bool whole = lift.reconstruct(&now);
      bool stable = whole && have_previous && now.size() == previous.size();
      for (size_t i = 0; i < now.size() && stable; ++i) stable = fmpq_equal(now[i].get(), previous[i].get());
      previous = std::move(now);
      have_previous = whole;
      if (!stable) continue;
      // Only a candidate: stability stops the search, the exact check decides.
      ++out.candidates;
      if (!search.accept(previous, first)) continue;
      out.accepted = true;
      out.primes = lift.primes();
      out.values = std::move(previous);
      out.first = std::move(first);
      return out;
    }
  }
  return out;
}

}  // namespace cuspidal
