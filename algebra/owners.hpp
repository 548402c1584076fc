// The one family of C++ owners for FLINT and Arb objects: init in the constructor, clear in the
// destructor, deep copies through *_set, moves through *_swap (a moved-from owner is a valid,
// initialised zero). Every FLINT/Arb object the project keeps beyond one statement is held by
// one of these, so that no path (an exception included) leaks or double-frees.
#pragma once
#include <acb.h>
#include <acb_poly.h>
#include <arb.h>
#include <arb_poly.h>
#include <arf.h>
#include <flint/fmpq.h>
#include <flint/fmpq_poly.h>
#include <flint/fmpz.h>
#include <flint/fmpz_mpoly.h>
#include <flint/fmpz_poly.h>
#include <flint/fmpz_poly_factor.h>
#include <flint/nmod_poly.h>
#include <flint/nmod_poly_factor.h>
#include <mag.h>

#include <utility>

namespace cuspidal {

// Traits: the C type and its init / clear / set / swap functions.
template <class Traits>
class Owner {
 public:
  using c_type = typename Traits::type;
  Owner() { Traits::init(x_); }
  Owner(const Owner& o) {
    Traits::init(x_);
    Traits::set(x_, o.x_);
  }
  Owner(Owner&& o) noexcept {
    Traits::init(x_);
    Traits::swap(x_, o.x_);
  }
  Owner& operator=(const Owner& o) {
    if (this != &o) Traits::set(x_, o.x_);
    return *this;
  }
  Owner& operator=(Owner&& o) noexcept {
    Traits::swap(x_, o.x_);
    return *this;
  }
  ~Owner() { Traits::clear(x_); }

  c_type* get() { return x_; }
  const c_type* get() const { return x_; }
  void swap(Owner& o) noexcept { Traits::swap(x_, o.x_); }

 private:
  c_type x_[1];
};

#define CUSPIDAL_OWNER_TRAITS(Name, T, prefix)                              \
  struct Name {                                                             \
    using type = T;                                                         \
    static void init(T* x) { prefix##_init(x); }                            \
    static void clear(T* x) { prefix##_clear(x); }                          \
    static void set(T* x, const T* y) { prefix##_set(x, y); }               \
    static void swap(T* x, T* y) noexcept { prefix##_swap(x, y); }          \
  };

namespace owner_traits {
CUSPIDAL_OWNER_TRAITS(ArbTraits, arb_struct, arb)
CUSPIDAL_OWNER_TRAITS(AcbTraits, acb_struct, acb)
CUSPIDAL_OWNER_TRAITS(FmpzTraits, fmpz, fmpz)
CUSPIDAL_OWNER_TRAITS(FmpqTraits, fmpq, fmpq)
CUSPIDAL_OWNER_TRAITS(FmpzPolyTraits, fmpz_poly_struct, fmpz_poly)
CUSPIDAL_OWNER_TRAITS(FmpqPolyTraits, fmpq_poly_struct, fmpq_poly)
CUSPIDAL_OWNER_TRAITS(ArbPolyTraits, arb_poly_struct, arb_poly)
CUSPIDAL_OWNER_TRAITS(AcbPolyTraits, acb_poly_struct, acb_poly)
CUSPIDAL_OWNER_TRAITS(ArfTraits, arf_struct, arf)
CUSPIDAL_OWNER_TRAITS(MagTraits, mag_struct, mag)
CUSPIDAL_OWNER_TRAITS(NmodPolyFactorTraits, nmod_poly_factor_struct, nmod_poly_factor)

// FLINT has no fmpz_poly_factor_swap. The struct holds its storage through pointers (and an
// fmpz, itself a word that may point), so exchanging the structs exchanges the objects.
struct FmpzPolyFactorTraits {
  using type = fmpz_poly_factor_struct;
  static void init(type* x) { fmpz_poly_factor_init(x); }
  static void clear(type* x) { fmpz_poly_factor_clear(x); }
  static void set(type* x, const type* y) { fmpz_poly_factor_set(x, y); }
  static void swap(type* x, type* y) noexcept { std::swap(*x, *y); }
};
}  // namespace owner_traits
#undef CUSPIDAL_OWNER_TRAITS

using Arb = Owner<owner_traits::ArbTraits>;          // a real ball
using Acb = Owner<owner_traits::AcbTraits>;          // a complex ball
using Fmpz = Owner<owner_traits::FmpzTraits>;
using Fmpq = Owner<owner_traits::FmpqTraits>;
using FmpzPoly = Owner<owner_traits::FmpzPolyTraits>;
using FmpqPoly = Owner<owner_traits::FmpqPolyTraits>;
using ArbPoly = Owner<owner_traits::ArbPolyTraits>;
using AcbPoly = Owner<owner_traits::AcbPolyTraits>;
using Arf = Owner<owner_traits::ArfTraits>;          // an arbitrary-precision float
using Mag = Owner<owner_traits::MagTraits>;          // an upper bound (Arb's radius type)
using FmpzPolyFactor = Owner<owner_traits::FmpzPolyFactorTraits>;
using NmodPolyFactor = Owner<owner_traits::NmodPolyFactorTraits>;  // factors over Z/pZ, each with its modulus

// Owners whose init takes a parameter, so Owner<Traits> cannot hold them. Same rule: init in
// the constructor, clear in the destructor.

// A polynomial over Z/nZ: the modulus is fixed at construction (nmod_poly_set and _swap keep
// each side's modulus), so there is no assignment; moves are constructions with the modulus.
class NmodPoly {
 public:
  explicit NmodPoly(mp_limb_t n) { nmod_poly_init(x_, n); }
  NmodPoly(const NmodPoly&) = delete;
  NmodPoly(NmodPoly&& o) noexcept {
    nmod_poly_init(x_, o.x_->mod.n);
    nmod_poly_swap(x_, o.x_);
  }
  NmodPoly& operator=(const NmodPoly&) = delete;
  NmodPoly& operator=(NmodPoly&&) = delete;
  ~NmodPoly() { nmod_poly_clear(x_); }
  nmod_poly_struct* get() { return x_; }
  const nmod_poly_struct* get() const { return x_; }

 private:
  nmod_poly_t x_;
};

// n balls in one array, for Arb's vector functions (the root finders fill an acb_ptr, the dot
// products read an arb_srcptr).
template <class T, T* (*Init)(slong), void (*Clear)(T*, slong)>
class BallVec {
 public:
  explicit BallVec(slong n) : n_(n), v_(Init(n)) {}
  BallVec(const BallVec&) = delete;
  BallVec& operator=(const BallVec&) = delete;
  ~BallVec() { Clear(v_, n_); }
  T* get() { return v_; }
  const T* get() const { return v_; }
  slong size() const { return n_; }

 private:
  slong n_;
  T* v_;
};
using AcbVec = BallVec<acb_struct, _acb_vec_init, _acb_vec_clear>;
using ArbVec = BallVec<arb_struct, _arb_vec_init, _arb_vec_clear>;

// A multivariate polynomial over Z and its context (the context outlives its polynomials).
class FmpzMpolyCtx {
 public:
  FmpzMpolyCtx(slong nvars, ordering_t ord) { fmpz_mpoly_ctx_init(ctx_, nvars, ord); }
  FmpzMpolyCtx(const FmpzMpolyCtx&) = delete;
  FmpzMpolyCtx& operator=(const FmpzMpolyCtx&) = delete;
  ~FmpzMpolyCtx() { fmpz_mpoly_ctx_clear(ctx_); }
  const fmpz_mpoly_ctx_struct* get() const { return ctx_; }

 private:
  fmpz_mpoly_ctx_t ctx_;
};

// Copies and moves stay in the context of the source (assignment needs the same context).
class FmpzMpoly {
 public:
  explicit FmpzMpoly(const FmpzMpolyCtx& ctx) : ctx_(&ctx) { fmpz_mpoly_init(x_, ctx_->get()); }
  FmpzMpoly(const FmpzMpoly& o) : ctx_(o.ctx_) {
    fmpz_mpoly_init(x_, ctx_->get());
    fmpz_mpoly_set(x_, o.x_, ctx_->get());
  }
  FmpzMpoly(FmpzMpoly&& o) noexcept : ctx_(o.ctx_) {
    fmpz_mpoly_init(x_, ctx_->get());
    fmpz_mpoly_swap(x_, o.x_, ctx_->get());
  }
  FmpzMpoly& operator=(const FmpzMpoly& o) {
    if (this != &o) fmpz_mpoly_set(x_, o.x_, ctx_->get());
    return *this;
  }
  FmpzMpoly& operator=(FmpzMpoly&& o) noexcept {
    fmpz_mpoly_swap(x_, o.x_, ctx_->get());
    return *this;
  }
  ~FmpzMpoly() { fmpz_mpoly_clear(x_, ctx_->get()); }
  fmpz_mpoly_struct* get() { return x_; }
  const fmpz_mpoly_struct* get() const { return x_; }
  const FmpzMpolyCtx& context() const { return *ctx_; }

 private:
  const FmpzMpolyCtx* ctx_;
  fmpz_mpoly_t x_;
};

}  // namespace cuspidal
