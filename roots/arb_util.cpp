#include "roots/arb_util.hpp"

#include "roots/univariate_kernel.hpp"

#include <flint/fmpq.h>
#include <flint/fmpz.h>

#include <cmath>

namespace cuspidal {

Arb ball(const mpz_class& v, slong prec) {
  Arb r;
  Fmpz f;
  fmpz_set_mpz(f.get(), v.get_mpz_t());
  arb_set_round_fmpz(r.get(), f.get(), prec);
  return r;
}

Arb ball(const mpq_class& v, slong prec) {
  Arb r;
  Fmpq q;
  fmpq_set_mpq(q.get(), v.get_mpq_t());
  arb_set_fmpq(r.get(), q.get(), prec);
  return r;
}

Arb evaluate(const ZPoly& P, const Arb& x, slong prec) {
  Arb r;
  arb_fmpz_poly_evaluate_arb(r.get(), P.get(), x.get(), prec);
  return r;
}

Acb evaluate(const ZPoly& P, const Acb& x, slong prec) {
  Acb r;
  arb_fmpz_poly_evaluate_acb(r.get(), P.get(), x.get(), prec);
  return r;
}

Arb evaluate(const ZwPoly& P, const Arb& x, const Arb& w, slong prec) {
  Arb a = evaluate(P.a, x, prec);
  if (P.b.is_zero()) return a;
  Arb b = evaluate(P.b, x, prec);
  arb_addmul(a.get(), b.get(), w.get(), prec);
  return a;
}

Acb evaluate(const ZwPoly& P, const Acb& x, const Arb& w, slong prec) {
  Acb a = evaluate(P.a, x, prec);
  if (P.b.is_zero()) return a;
  Acb b = evaluate(P.b, x, prec);
  acb_mul_arb(b.get(), b.get(), w.get(), prec);
  acb_add(a.get(), a.get(), b.get(), prec);
  return a;
}

std::string decimal_string(const Arb& x, int digits) {
  char* s = arb_get_str(x.get(), digits, ARB_STR_NO_RADIUS);
  std::string r(s);
  flint_free(s);
  // Arb writes "1.234e+5"/"1.234e-5"; make the exponent plain ("e5", "e-5").
  const size_t e = r.find('e');
  if (e != std::string::npos) {
    std::string mant = r.substr(0, e), ex = r.substr(e + 1);
    if (!ex.empty() && ex[0] == '+') ex = ex.substr(1);
    r = mant + "e" + ex;
  }
  return r;
}

double accurate_digits(const Arb& x) {
  const slong bits = arb_rel_accuracy_bits(x.get());
  return double(bits) * std::log10(2.0);
}

double mid_double(const Arb& x) { return arf_get_d(arb_midref(x.get()), ARF_RND_NEAR); }

void ball_endpoints(const Arb& x, mpq_class* lo, mpq_class* hi) {
  Arf l, h;
  arb_get_lbound_arf(l.get(), x.get(), ARF_PREC_EXACT);
  arb_get_ubound_arf(h.get(), x.get(), ARF_PREC_EXACT);
  Fmpq q;
  arf_get_fmpq(q.get(), l.get());
  fmpq_get_mpq(lo->get_mpq_t(), q.get());
  arf_get_fmpq(q.get(), h.get());
  fmpq_get_mpq(hi->get_mpq_t(), q.get());
}

Arb real_part(const Acb& z) {
  Arb r;
  arb_set(r.get(), acb_realref(z.get()));
  return r;
}

Arb two_atan(const Arb& t, slong prec) {
  Arb a;
  arb_atan(a.get(), t.get(), prec);
  arb_mul_2exp_si(a.get(), a.get(), 1);
  return a;
}

bool enough_digits(const Arb& x, int digits) {
  // Near zero, relative accuracy is meaningless: accept an absolute radius below 10^-(digits+2).
  if (arb_contains_zero(x.get())) {
    Mag m;
    arb_get_mag(m.get(), x.get());
    // 10^-(digits+2) underflows a double beyond about 300 digits: compare with a power of two
    // there (2^-ceil((digits+2) log2 10) is below 10^-(digits+2), so the test is only stricter).
    if (digits + 2 > 300) return mag_cmp_2exp_si(m.get(), -slong(std::ceil((digits + 2) * 3.3219280948873623))) < 0;
    return mag_get_d(m.get()) < std::pow(10.0, -(digits + 2));
  }
  return accurate_digits(x) >= digits + 2;
}

std::string format_value(const Arb& x, int digits) {
  if (arb_contains_zero(x.get())) return "0";
  return decimal_string(x, digits);
}

bool exact_sign_change(const ZPoly& f, const mpq_class& lo, const mpq_class& hi) {
  const KPolynomial P(ZwPoly{f, ZPoly()}, QuadraticField::rationals());
  return opposite_signs(P.sign_at(lo), P.sign_at(hi));
}

}  // namespace cuspidal
