// MPFR numbers for the tests' own high-precision routes (the leg equations, det dF, Whitney's
// condition written out from the six design numbers): just enough arithmetic, no certification.
// New numbers take the precision of the innermost MpfrBits scope (256 bits outside any).
#pragma once
#include <gmpxx.h>
#include <mpfr.h>

#include <string>

namespace cuspidal_test {

inline mpfr_prec_t& mpfr_bits() {
  static mpfr_prec_t bits = 256;
  return bits;
}

// Sets the precision of the numbers made in its lifetime; restores the outer one.
class MpfrBits {
 public:
  explicit MpfrBits(mpfr_prec_t bits) : outer_(mpfr_bits()) { mpfr_bits() = bits; }
  ~MpfrBits() { mpfr_bits() = outer_; }
  void set(mpfr_prec_t bits) { mpfr_bits() = bits; }

 private:
  mpfr_prec_t outer_;
};

struct M {
  mpfr_t v;
  M() { mpfr_init2(v, mpfr_bits()); mpfr_set_zero(v, 1); }
  explicit M(const std::string& s) { mpfr_init2(v, mpfr_bits()); mpfr_set_str(v, s.c_str(), 10, MPFR_RNDN); }
  explicit M(double d) { mpfr_init2(v, mpfr_bits()); mpfr_set_d(v, d, MPFR_RNDN); }
  M(const M& o) { mpfr_init2(v, mpfr_bits()); mpfr_set(v, o.v, MPFR_RNDN); }
  M& operator=(const M& o) { mpfr_set(v, o.v, MPFR_RNDN); return *this; }
  ~M() { mpfr_clear(v); }
  double d() const { return mpfr_get_d(v, MPFR_RNDN); }
};
inline M operator+(const M& a, const M& b) { M r; mpfr_add(r.v, a.v, b.v, MPFR_RNDN); return r; }
inline M operator-(const M& a, const M& b) { M r; mpfr_sub(r.v, a.v, b.v, MPFR_RNDN); return r; }
inline M operator*(const M& a, const M& b) { M r; mpfr_mul(r.v, a.v, b.v, MPFR_RNDN); return r; }
inline M operator/(const M& a, const M& b) { M r; mpfr_div(r.v, a.v, b.v, MPFR_RNDN); return r; }
inline bool operator<=(const M& a, const M& b) { return mpfr_lessequal_p(a.v, b.v); }
inline M msqrt(const M& a) { M r; mpfr_sqrt(r.v, a.v, MPFR_RNDN); return r; }
inline M mcos(const M& a) { M r; mpfr_cos(r.v, a.v, MPFR_RNDN); return r; }
inline M msin(const M& a) { M r; mpfr_sin(r.v, a.v, MPFR_RNDN); return r; }
inline M mabs(const M& a) { M r; mpfr_abs(r.v, a.v, MPFR_RNDN); return r; }
inline M pow10(long e) { M r, ten("10"); mpfr_pow_si(r.v, ten.v, e, MPFR_RNDN); return r; }
inline M of(const mpq_class& q) { return M(q.get_num().get_str()) / M(q.get_den().get_str()); }

}  // namespace cuspidal_test
