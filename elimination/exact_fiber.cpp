#include "elimination/exact_fiber.hpp"

#include "elimination/factors.hpp"

namespace cuspidal {

ZwPoly homogeneous_fiber(const ZwPoly2& f, const mpz_class& n, const mpz_class& d) {
  const int d1 = f.deg1();
  ZwPoly r;
  std::vector<mpz_class> npow(d1 + 1), dpow(d1 + 1);
  npow[0] = dpow[0] = 1;
  for (int i = 1; i <= d1; ++i) { npow[i] = npow[i - 1] * n; dpow[i] = dpow[i - 1] * d; }
  for (int j = 0; j <= f.deg2(); ++j) {
    mpz_class a = 0, b = 0;
    for (int i = 0; i <= d1; ++i) {
      const mpz_class weight = npow[i] * dpow[d1 - i];
      if (weight == 0) continue;
      a += f.a.get(i, j) * weight;
      b += f.b.get(i, j) * weight;
    }
    r.a.set_coeff(j, a);
    r.b.set_coeff(j, b);
  }
  return r;
}

namespace {

bool divides(const ZPoly& f, const ZwPoly& P) {
  return (P.a.is_zero() || P.a.divisible_by(f)) && (P.b.is_zero() || P.b.divisible_by(f));
}

}  // namespace

bool exact_common_roots(const ZwPoly& g, int m, const ZwPoly& h, int n, const QuadraticField& K, slong prec, std::vector<ExactCommonRoot>* out, std::string* why) {
  out->clear();
  if (g.is_zero()) {
    *why = "the curve's fiber polynomial vanishes identically (the whole line t1 = const lies on the curve)";
    return false;
  }
  // h = 0 on the whole fiber (e.g. a factor k_i vanishing along it): every point of g counts.
  const bool h_vanishes = h.is_zero();
  // alpha = pi is a common root iff both drop below their formal degree.
  if (g.degree() < m && (h_vanishes || h.degree() < n)) {
    ExactCommonRoot r;
    r.real = true;
    r.at_infinity = true;
    out->push_back(r);
  }
  if (g.degree() <= 0) return true;
  std::vector<ResultantFactor> factors;
  FactorOptions opt;
  opt.root_prec = prec;
  if (!split_resultant(g, K, {}, &factors, why, opt)) return false;
  const ZPoly Nh = norm(h, K);
  for (auto& F : factors) {
    if (!h_vanishes && !Nh.divisible_by(F.f)) continue;  // h is nonzero at every root of F.f
    const bool whole = h_vanishes || divides(F.f, h);
    for (auto& root : F.roots) {
      if (!root.this_platform) continue;
      bool common = whole;
      if (!whole) {
        // Exactly one of h, conj(h) vanishes at the root: decide which.
        int side = 0;
        for (slong p = prec; p <= 16384 && side == 0; p *= 2) {
          const Arb w = K.generator(p);
          ZwPoly hc = h;
          fmpz_poly_neg(hc.b.get(), hc.b.get());
          Acb v = evaluate(hc, root.value, w, p);
          if (!acb_contains_zero(v.get())) side = 1;
          else if (!acb_contains_zero(evaluate(h, root.value, w, p).get())) side = -1;
        }
        if (side == 0) {
          *why = "could not decide whether the cusp condition vanishes at an exact fiber root";
          return false;
        }
        common = side > 0;
      }
      if (!common) continue;
      ExactCommonRoot r;
      acb_set(r.t.get(), root.value.get());
      r.real = root.real;
      r.poly = F.f;
      if (F.f.degree() == 1) {
        r.rational = true;
        r.value = mpq_class(-F.f.coeff(0), F.f.coeff(1));
        r.value.canonicalize();
      }
      out->push_back(r);
    }
  }
  return true;
}

}  // namespace cuspidal
