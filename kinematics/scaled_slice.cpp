#include "kinematics/scaled_slice.hpp"

#include <stdexcept>

namespace cuspidal {

void split_square(const mpz_class& n, mpz_class* s, mpz_class* core, unsigned long limit) {
  mpz_class rest = n;
  *s = 1;
  // Trial divisors 2, 3, 5 and then only the integers prime to 30 (a wheel: 8 in every 30).
  // Skipping composites is safe: once every p^2 has been divided out, no composite f has
  // f^2 | rest (each of its primes then divides rest at most once). No sieve, no allocation.
  static const unsigned long gaps[8] = {6, 4, 2, 4, 2, 4, 6, 2};  // 1, 7, 11, 13, 17, 19, 23, 29, 31, ...
  auto strip = [&](unsigned long f) {
    while (mpz_divisible_ui_p(rest.get_mpz_t(), f * f)) {
      rest /= f * f;
      *s *= f;
    }
  };
  for (unsigned long f : {2ul, 3ul, 5ul})
    if (f <= limit && f * f <= rest) strip(f);
  for (unsigned long f = 7, k = 1; f <= limit && f * f <= rest; f += gaps[k], k = (k + 1) % 8) strip(f);
  if (mpz_perfect_square_p(rest.get_mpz_t())) {
    mpz_class r;
    mpz_sqrt(r.get_mpz_t(), rest.get_mpz_t());
    *s *= r;
    rest = 1;
  }
  *core = rest;
}

void check_length_ratio(const Geometry& g, const mpq_class& L1, const char* L1_name) {
  const mpq_class values[7] = {g.a2(), g.a3x(), g.a3y(), g.d1(), g.d2(), g.d3(), L1};
  const char* names[7] = {"a2", "a3x", "a3y", "d1", "d2", "d3", L1_name};
  mpq_class largest = 0;
  int smallest = -1;
  for (int i = 0; i < 7; ++i) {
    const mpq_class v = abs(values[i]);
    if (v == 0) continue;
    if (v > largest) largest = v;
    if (smallest < 0 || v < abs(values[smallest])) smallest = i;
  }
  mpz_class limit;
  mpz_ui_pow_ui(limit.get_mpz_t(), 10, (unsigned long)kMaxLengthRatioExponent);
  if (smallest >= 0 && largest > abs(values[smallest]) * limit)
    throw InputError(names[smallest], "the lengths of a design and its L1 must lie within a factor 10^" +
                                          std::to_string(int(kMaxLengthRatioExponent)) +
                                          " of each other (the input limits, docs/architecture.md)");
}

AdmissibleL1 admissible_L1(const Geometry& g) {
  const mpq_class values[6] = {g.a2(), g.a3x(), g.a3y(), g.d1(), g.d2(), g.d3()};
  mpq_class largest = 0, smallest = 0;
  for (const auto& x : values) {
    const mpq_class v = abs(x);
    if (v == 0) continue;
    if (v > largest) largest = v;
    if (smallest == 0 || v < smallest) smallest = v;
  }
  mpz_class limit;
  mpz_ui_pow_ui(limit.get_mpz_t(), 10, (unsigned long)kMaxLengthRatioExponent);
  return {largest / limit, smallest * limit};
}

IntegerLengths IntegerLengths::make(const Geometry& g, const mpq_class& L1, const mpz_class& extra) {
  const mpq_class values[7] = {g.a2(), g.a3x(), g.a3y(), g.d1(), g.d2(), g.d3(), L1};
  IntegerLengths n;
  n.lambda = extra;
  for (const auto& v : values) mpz_lcm(n.lambda.get_mpz_t(), n.lambda.get_mpz_t(), v.get_den().get_mpz_t());
  mpz_class* out[7] = {&n.a2, &n.a3x, &n.a3y, &n.d1, &n.d2, &n.d3, &n.L1};
  for (int i = 0; i < 7; ++i) *out[i] = values[i].get_num() * (n.lambda / values[i].get_den());
  return n;
}

PlatformSide PlatformSide::make(const mpz_class& d1, const mpz_class& d2, const mpz_class& d3,
                                unsigned long trial_limit) {
  PlatformSide side;
  side.p = d1 * d1 + d3 * d3 - d2 * d2;
  const mpz_class delta = 4 * d1 * d1 * d3 * d3 - side.p * side.p;
  // Geometry validation (the strict triangle inequality, or a flat platform) rules this out.
  if (delta < 0) throw std::logic_error("platform side: the triangle inequality is violated");
  if (delta == 0) {
    side.flat = true;
    side.s = 0;
  } else {
    mpz_class core;
    split_square(delta, &side.s, &core, trial_limit);
    side.field = QuadraticField::from_radicand(core);
  }
  return side;
}

ScaledSlice ScaledSlice::make(const Geometry& g, const mpq_class& L1) {
  // Lengths times 2 d1' as well, so that B3 - B1 = R(alpha) (p, s w) has integer coordinates.
  const IntegerLengths n = IntegerLengths::make(g, L1);
  const mpz_class two_d1 = 2 * n.d1;
  ScaledSlice s;
  s.lambda = n.lambda * two_d1;
  s.a2 = n.a2 * two_d1;
  s.a3x = n.a3x * two_d1;
  s.a3y = n.a3y * two_d1;
  s.d1 = n.d1 * two_d1;
  s.d2 = n.d2 * two_d1;
  s.d3 = n.d3 * two_d1;
  s.L1 = n.L1 * two_d1;
  const PlatformSide side = PlatformSide::make(n.d1, n.d2, n.d3, 100000);
  s.p = side.p;
  s.s = side.s;
  s.field = side.field;
  s.flat = side.flat;
  return s;
}

ScaledSlice turned_alpha(const ScaledSlice& s) {
  ScaledSlice r = s;
  r.d1 = -s.d1;
  r.p = -s.p;
  r.s = -s.s;
  return r;
}

ScaledSlice turned_theta1(const ScaledSlice& s) {
  ScaledSlice r = s;
  r.L1 = -s.L1;
  return r;
}

}  // namespace cuspidal
