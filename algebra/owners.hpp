// The one family of C++ owners for FLINT and Arb objects: init in the constructor, clear in the
// destructor, deep copies through *_set, moves through *_swap (a moved-from owner is a valid,
// initialised zero). Every FLINT/Arb object the project keeps beyond one statement is held by
// one of these, so that no path (an exception included) leaks or double-frees.
#pragma once
#include <acb.h>
#include <acb_poly.h>
#include <arb.h>
#include <arb_poly.h>
#include <flint/fmpq.h>
#include <flint/fmpq_poly.h>
#include <flint/fmpz.h>
#include <flint/fmpz_poly.h>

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

}  // namespace cuspidal
