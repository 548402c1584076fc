#include "elimination/modular.hpp"

#include <flint/fmpq.h>
#include <flint/fmpz_poly.h>
#include <flint/ulong_extras.h>

#include <algorithm>
#include <stdexcept>

namespace cuspidal {

ulong next_prime_above(ulong p) {
  // n_nextprime from 2^62 onwards (tests/test_modular_resultant.cpp checks the table against it).
  static const ulong above_2_62[] = {
      0x4000000000000087ul, 0x40000000000000a9ul, 0x40000000000000b1ul, 0x40000000000000bbul, 0x40000000000000bdul,
      0x40000000000000c1ul, 0x40000000000000fdul, 0x4000000000000115ul, 0x400000000000012ful, 0x4000000000000157ul,
      0x4000000000000171ul, 0x4000000000000177ul, 0x4000000000000181ul, 0x4000000000000183ul, 0x400000000000019ful,
      0x40000000000001abul, 0x40000000000001bdul, 0x40000000000001c9ul, 0x40000000000001e3ul, 0x400000000000020dul,
      0x400000000000021ful, 0x400000000000022ful, 0x400000000000023dul, 0x4000000000000261ul, 0x4000000000000267ul,
      0x40000000000002b9ul, 0x40000000000002c1ul, 0x400000000000031bul, 0x4000000000000331ul, 0x4000000000000373ul,
      0x4000000000000379ul, 0x40000000000003b5ul, 0x40000000000003f7ul, 0x4000000000000423ul, 0x4000000000000487ul,
      0x4000000000000505ul, 0x4000000000000511ul, 0x4000000000000517ul, 0x400000000000053bul, 0x4000000000000555ul,
      0x4000000000000561ul, 0x4000000000000573ul, 0x400000000000058bul, 0x40000000000005d7ul, 0x40000000000005eful,
      0x4000000000000645ul, 0x4000000000000657ul, 0x4000000000000681ul, 0x40000000000006c1ul, 0x40000000000006cful,
      0x40000000000006d3ul, 0x400000000000071bul, 0x400000000000074dul, 0x4000000000000771ul, 0x4000000000000799ul,
      0x400000000000079bul, 0x40000000000007ddul, 0x4000000000000825ul, 0x400000000000089bul, 0x40000000000008bful,
      0x400000000000091ful, 0x4000000000000931ul, 0x4000000000000945ul, 0x4000000000000973ul};
  const ulong* end = above_2_62 + sizeof above_2_62 / sizeof above_2_62[0];
  if (p >= (UWORD(1) << 62) && p < end[-1]) return *std::upper_bound(above_2_62, end, p);
  if (p == (UWORD(1) << 61)) return 0x200000000000000ful;
  return n_nextprime(p, 1);
}

SplitPrimes::SplitPrimes(const QuadraticField& K, ulong after) : rational_(K.is_rational()), D_(K.D()), p_(after) {}

SplitPrime SplitPrimes::next() {
  for (;;) {
    p_ = next_prime_above(p_);
    if (rational_) return {p_, 0};
    const ulong Dp = mpz_fdiv_ui(D_.get_mpz_t(), p_);
    if (Dp == 0) continue;  // w -> 0 would identify the embeddings
    const ulong root = n_sqrtmod(Dp, p_);
    if (root != 0) return {p_, root};  // 0: D is not a square mod p
  }
}

ulong image_mod(const mpz_class& a, const mpz_class& b, ulong root, nmod_t mod) {
  const ulong x = mpz_fdiv_ui(a.get_mpz_t(), mod.n);
  if (root == 0) return x;
  return nmod_add(x, nmod_mul(mpz_fdiv_ui(b.get_mpz_t(), mod.n), root, mod), mod);
}

std::vector<NmodPoly> image_mod(const ZwPoly2& f, ulong p, ulong root) {
  const int dt = f.deg2(), d1 = f.deg1();
  std::vector<NmodPoly> out;
  out.reserve(dt + 1);
  nmod_t mod;
  nmod_init(&mod, p);
  for (int j = 0; j <= dt; ++j) {
    out.emplace_back(p);
    for (int i = 0; i <= d1; ++i) {
      const ulong v = image_mod(f.a.get(i, j), f.b.get(i, j), root, mod);
      if (v) nmod_poly_set_coeff_ui(out[j].get(), i, v);
    }
  }
  return out;
}

PartsFromEmbeddings::PartsFromEmbeddings(const SplitPrime& q) : rational_(q.root == 0) {
  nmod_init(&mod_, q.p);
  if (rational_) return;
  half_ = n_invmod(2, q.p);
  inv_2root_ = n_invmod(nmod_mul(2, q.root, mod_), q.p);
}

ulong PartsFromEmbeddings::a(ulong plus, ulong minus) const {
  return rational_ ? plus : nmod_mul(nmod_add(plus, minus, mod_), half_, mod_);
}

ulong PartsFromEmbeddings::b(ulong plus, ulong minus) const {
  return rational_ ? 0 : nmod_mul(nmod_sub(plus, minus, mod_), inv_2root_, mod_);
}

ZPoly combine_images(const std::vector<const std::vector<ulong>*>& images, const std::vector<ulong>& primes) {
  ZPoly out;
  size_t len = 0;
  for (const auto* v : images) len = std::max(len, v->size());
  if (len == 0) return out;
  // FLINT's comb has no owner of its own: it is freed on every path, a bad_alloc included.
  struct Comb {
    fmpz_comb_t comb;
    fmpz_comb_temp_t temp;
    explicit Comb(const std::vector<ulong>& primes) {
      fmpz_comb_init(comb, primes.data(), slong(primes.size()));
      fmpz_comb_temp_init(temp, comb);
    }
    ~Comb() {
      fmpz_comb_temp_clear(temp);
      fmpz_comb_clear(comb);
    }
  } c(primes);
  std::vector<ulong> residues(primes.size());
  fmpz_poly_fit_length(out.get(), slong(len));
  for (size_t k = 0; k < len; ++k) {
    for (size_t j = 0; j < images.size(); ++j) residues[j] = k < images[j]->size() ? (*images[j])[k] : 0;
    fmpz_multi_CRT_ui(out.get()->coeffs + k, residues.data(), c.comb, c.temp, 1);
  }
  _fmpz_poly_set_length(out.get(), slong(len));
  _fmpz_poly_normalise(out.get());
  return out;
}

void RationalLift::clear() {
  residues_.clear();
  fmpz_one(modulus_.get());
  primes_ = 0;
}

void RationalLift::add(ulong p, const std::vector<ulong>& residues) {
  if (primes_ == 0) {
    residues_.assign(residues.size(), Fmpz());
    for (size_t k = 0; k < residues.size(); ++k) fmpz_set_ui(residues_[k].get(), residues[k]);
    fmpz_set_ui(modulus_.get(), p);
  } else {
    if (residues.size() != residues_.size()) throw std::logic_error("RationalLift: images of different sizes");
    for (size_t k = 0; k < residues.size(); ++k)
      fmpz_CRT_ui(residues_[k].get(), residues_[k].get(), modulus_.get(), residues[k], p, 0);
    fmpz_mul_ui(modulus_.get(), modulus_.get(), p);
  }
  ++primes_;
}

bool RationalLift::reconstruct(std::vector<Fmpq>* out) const {
  out->assign(residues_.size(), Fmpq());
  for (size_t k = 0; k < residues_.size(); ++k)
    if (!fmpq_reconstruct_fmpz((*out)[k].get(), residues_[k].get(), modulus_.get())) return false;
  return true;
}

}  // namespace cuspidal
