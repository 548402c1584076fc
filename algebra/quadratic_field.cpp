#include "algebra/quadratic_field.hpp"

#include <stdexcept>

namespace cuspidal {

QuadraticField QuadraticField::adjoin_sqrt(const mpz_class& D) {
  if (D <= 1 || mpz_perfect_square_p(D.get_mpz_t()))
    throw std::invalid_argument("QuadraticField: D = " + D.get_str() + " is not an integer > 1 without a square root");
  QuadraticField K;
  K.D_ = D;
  K.rational_ = false;
  return K;
}

QuadraticField QuadraticField::from_radicand(const mpz_class& D) {
  if (D <= 0) throw std::invalid_argument("QuadraticField: D = " + D.get_str() + " is not positive");
  return D == 1 ? rationals() : adjoin_sqrt(D);
}

Arb QuadraticField::generator(long prec) const {
  Arb w;
  if (rational_) {
    arb_one(w.get());
  } else {
    Fmpz d;
    fmpz_set_mpz(d.get(), D_.get_mpz_t());
    arb_sqrt_fmpz(w.get(), d.get(), prec);
  }
  return w;
}

std::string QuadraticField::describe() const { return rational_ ? "Q" : "Q(sqrt(" + D_.get_str() + "))"; }

}  // namespace cuspidal
