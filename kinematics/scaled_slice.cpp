#include "kinematics/scaled_slice.hpp"

namespace cuspidal {

void split_square(const mpz_class& n, mpz_class* s, mpz_class* core, unsigned long limit) {
  mpz_class rest = n;
  *s = 1;
  for (unsigned long f = 2; f <= limit && f * f <= rest; ++f) {
    while (mpz_divisible_ui_p(rest.get_mpz_t(), f * f)) {
      rest /= f * f;
      *s *= f;
    }
  }
  if (mpz_perfect_square_p(rest.get_mpz_t())) {
    mpz_class r;
    mpz_sqrt(r.get_mpz_t(), rest.get_mpz_t());
    *s *= r;
    rest = 1;
  }
  *core = rest;
}

ScaledSlice ScaledSlice::make(const Geometry& g, const mpq_class& L1) {
  const mpq_class values[7] = {g.a2(), g.a3x(), g.a3y(), g.d1(), g.d2(), g.d3(), L1};
  mpz_class lcm = 1;
  for (const auto& v : values) mpz_lcm(lcm.get_mpz_t(), lcm.get_mpz_t(), v.get_den().get_mpz_t());
  mpz_class ints[7];
  for (int i = 0; i < 7; ++i) ints[i] = values[i].get_num() * (lcm / values[i].get_den());
  const mpz_class two_d1 = 2 * ints[3];
  ScaledSlice s;
  s.lambda = lcm * two_d1;
  s.a2 = ints[0] * two_d1;
  s.a3x = ints[1] * two_d1;
  s.a3y = ints[2] * two_d1;
  s.d1 = ints[3] * two_d1;
  s.d2 = ints[4] * two_d1;
  s.d3 = ints[5] * two_d1;
  s.L1 = ints[6] * two_d1;
  s.p = ints[3] * ints[3] + ints[5] * ints[5] - ints[4] * ints[4];
  const mpz_class delta = two_d1 * two_d1 * ints[5] * ints[5] - s.p * s.p;
  if (delta == 0) {
    s.flat = true;
    s.s = 0;
  } else {
    mpz_class core;
    split_square(delta, &s.s, &core);
    s.field = QuadraticField::from_radicand(core);
  }
  return s;
}

}  // namespace cuspidal
