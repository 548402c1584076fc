#include "elimination/factors.hpp"
#include "algebra/stopwatch.hpp"

#include <flint/fmpz_poly_factor.h>
#include <flint/nmod_poly.h>
#include <flint/ulong_extras.h>

#include <chrono>
#include <stdexcept>

#include "algebra/parallel.hpp"
#include "elimination/resultant.hpp"
#include "roots/precision.hpp"
#include "roots/univariate_kernel.hpp"

namespace cuspidal {

int ResultantFactor::real_platform_roots() const {
  int n = 0;
  for (const auto& r : roots) n += r.real && r.this_platform;
  return n;
}

Locus half_angle_locus() {
  Locus l;
  l.name = "half-angle";
  l.reason = "half-angle artefact: 1 + t1^2 vanishes only at t1 = +-i, no real configuration";
  l.poly.a.set_coeff(0, 1);
  l.poly.a.set_coeff(2, 1);
  l.norm = l.poly.a * l.poly.a;
  l.norm_factors = irreducible_factors(l.norm);
  return l;
}

std::vector<ZPoly> irreducible_factors(const ZPoly& f) {
  std::vector<ZPoly> out;
  if (f.degree() <= 0) return out;
  FmpzPolyFactor lf;
  fmpz_poly_factor(lf.get(), f.get());
  for (slong i = 0; i < lf.get()->num; ++i) {
    ZPoly c;
    fmpz_poly_set(c.get(), lf.get()->p + i);
    out.push_back(std::move(c));
  }
  return out;
}

namespace {

// f is an irreducible factor (square-free), so isolation cannot fail.
std::vector<FactorRoot> complex_roots(const ZPoly& f, slong target_prec) {
  const Isolation iso = isolate_squarefree(f, target_prec);
  if (!iso.ok()) throw std::logic_error("resultant factor: " + iso.why);
  std::vector<FactorRoot> out(iso.roots.size());
  for (size_t i = 0; i < out.size(); ++i) {
    out[i].value = iso.roots[i];
    out[i].real = iso.real[i];
  }
  return out;
}

// Root k of a factor, for the kernel's decisions: refined with the factor's other roots
// (refine_factor_roots), a precision step at a time, up to precision::kMax.
class FactorRootRef final : public IsolatedRoot {
 public:
  FactorRootRef(ResultantFactor* F, size_t k) : F_(F), k_(k) {}
  const ZPoly& polynomial() const override { return F_->f; }
  Acb box() const override { return F_->roots[k_].value; }
  slong precision() const override { return F_->root_prec; }
  bool refine() override {
    const slong next = precision::next(F_->root_prec);
    return next <= precision::kMax && refine_factor_roots(F_, next);
  }

 private:
  ResultantFactor* F_;
  size_t k_;
};

bool divides_exactly(const ZPoly& f, const ZwPoly& P) {
  return (P.a.is_zero() || P.a.divisible_by(f)) && (P.b.is_zero() || P.b.divisible_by(f));
}

// How often c divides *rest, dividing it out. The count modulo a prime not dividing lc(c) is an
// upper bound (a division over Z survives the reduction), and exact divisions (by c^e, or e
// schoolbook divisions by a small c) then prove it; the failing exact division of dividing one
// factor at a time until it fails is saved. An unlucky prime (the bound too high) falls back on
// one division at a time.
long divide_out(ZPoly* rest, const ZPoly& c) {
  // A prime dividing neither lc(c) nor lc(rest): the reductions keep their degrees, so the
  // count of divisions modulo p bounds the one over Z.
  ulong p = UWORD(1) << 61;
  do p = next_prime_above(p);
  while (fmpz_fdiv_ui(fmpz_poly_lead(c.get()), p) == 0 || fmpz_fdiv_ui(fmpz_poly_lead(rest->get()), p) == 0);
  NmodPoly r(p), d(p), q(p), rem(p);
  fmpz_poly_get_nmod_poly(r.get(), rest->get());
  fmpz_poly_get_nmod_poly(d.get(), c.get());
  long bound = 0;
  while (nmod_poly_degree(r.get()) >= nmod_poly_degree(d.get())) {
    nmod_poly_divrem(q.get(), rem.get(), r.get(), d.get());
    if (!nmod_poly_is_zero(rem.get())) break;
    nmod_poly_swap(r.get(), q.get());
    ++bound;
  }
  if (bound == 0) return 0;
  // A small factor: up to `bound` schoolbook divisions cost less than one by its power, and
  // the bound is never below the multiplicity, so they end with it.
  if (c.degree() <= 8) return rest->divide_out(c, bound);
  ZPoly power, quotient;
  fmpz_poly_pow(power.get(), c.get(), ulong(bound));
  if (rest->divisible_by(power, &quotient)) {
    *rest = std::move(quotient);
    return bound;
  }
  return rest->divide_out(c, bound);  // an unlucky prime: one division at a time
}

// How often a rational c divides P = a + w b over K (c divides both parts), dividing it out.
// Dividing the loci's rational factors out of R's two parts before forming the norm is the
// cheap side: half the degree and half the coefficient size of N(R), half the divisions.
long divide_out_of_parts(ZwPoly* P, const ZPoly& c) {
  if (P->a.is_zero() && P->b.is_zero()) return 0;
  ZPoly* first = P->a.is_zero() ? &P->b : &P->a;
  ZPoly* second = P->a.is_zero() ? nullptr : (P->b.is_zero() ? nullptr : &P->b);
  const long e1 = divide_out(first, c);
  if (!second || e1 == 0) return e1;
  // The second part: at most e1 times.
  const long e2 = second->divide_out(c, e1);
  if (e2 < e1) {
    ZPoly power;
    fmpz_poly_pow(power.get(), c.get(), ulong(e1 - e2));
    *first = *first * power;  // back to c^e2 divided out of both
  }
  return e2;
}

}  // namespace

bool ensure_platform_roots(ResultantFactor* F, const ZwPoly& R, const QuadraticField& K, slong root_prec,
                           std::string* why) {
  if (F->root_prec > 0) return true;
  F->roots = complex_roots(F->f, root_prec);
  F->root_prec = root_prec;
  // This platform's roots: all of them when f | R; otherwise (f | N(R): R or conj(R) vanishes
  // at each root) those where R does, decided by the kernel, which refines the whole factor's
  // enclosures only while a root is undecided.
  if (F->divides_R) {
    for (auto& r : F->roots) r.this_platform = true;
    return true;
  }
  const PolynomialAtRoots R_at_roots(KPolynomial(R, K), F->f, PolynomialAtRoots::DividesNorm{});
  for (size_t k = 0; k < F->roots.size(); ++k) {
    FactorRootRef root(F, k);
    const RootZero on_R = R_at_roots.is_zero_at(root);
    if (!on_R.decided) {
      *why = "could not decide whether a root of a factor of degree " + std::to_string(F->f.degree()) +
             " belongs to this platform or to the mirror platform";
      return false;
    }
    F->roots[k].this_platform = on_R.zero;
  }
  return true;
}

bool split_resultant(const ZwPoly& R, const QuadraticField& K, const std::vector<Locus>& loci,
                     std::vector<ResultantFactor>* factors, std::string* why, const FactorOptions& opt,
                     FactorStats* stats) {
  using Clock = SteadyClock;
  FactorStats local;
  FactorStats& st = stats ? *stats : local;
  factors->clear();
  auto t0 = Clock::now();
  // The irreducible factors of N(R): first those of the loci (small polynomials, factored
  // cheaply) divided out as often as they go, then the factorisation of what is left.
  // Each irreducible factor of N(R) with its exponent, and whether it divides R when that is
  // already known (+1 / 0; -1: to be decided).
  struct Piece {
    ZPoly f;
    long exponent;
    int divides_R;
  };
  std::vector<Piece> pieces;
  const bool rational = K.is_rational();
  ZPoly rest;
  {
    std::vector<ZPoly> candidates;
    for (const Locus& L : loci) {
      if (L.norm.degree() <= 0) continue;
      // A locus made elsewhere may come unfactored.
      const std::vector<ZPoly> computed = L.norm_factors.empty() ? irreducible_factors(L.norm) : std::vector<ZPoly>();
      for (const ZPoly& c : L.norm_factors.empty() ? computed : L.norm_factors) {
        bool seen = false;
        for (const auto& d : candidates) seen = seen || d == c;
        if (!seen) candidates.push_back(c);
      }
    }
    // c^e | R gives c^(2e) | N(R) (c^e when K = Q, where N(R) = R); what is left of c in
    // N(R / c^e) comes from one conjugate factor of c over K dividing R.
    ZwPoly reduced = R;
    std::vector<long> in_parts(candidates.size(), 0);
    for (size_t i = 0; i < candidates.size(); ++i) in_parts[i] = divide_out_of_parts(&reduced, candidates[i]);
    rest = norm(reduced, K);
    for (size_t i = 0; i < candidates.size(); ++i)
      if (const long e = (rational ? 1 : 2) * in_parts[i] + divide_out(&rest, candidates[i]))
        pieces.push_back({candidates[i], e, in_parts[i] > 0 ? 1 : 0});
  }
  if (rest.degree() > 0 && opt.lazy_kept_factors) {
    ResultantFactor F;
    F.f = std::move(rest);
    F.unfactored = true;
    factors->push_back(std::move(F));
  } else if (rest.degree() > 0) {
    FmpzPolyFactor fac;
    fmpz_poly_factor(fac.get(), rest.get());
    for (slong i = 0; i < fac.get()->num; ++i) {
      ZPoly c;
      fmpz_poly_set(c.get(), fac.get()->p + i);
      pieces.push_back({std::move(c), fac.get()->exp[i], -1});
    }
  }
  st.factor_ms += ms_since(t0);
  // Each piece on its own (shared out when threads > 1): its factor, the loci it lies on, its
  // roots. The outcomes are then taken in order up to the first failure, as one thread would.
  struct Outcome {
    ResultantFactor F;
    bool loci_ok = true, roots_ok = true;
    std::string why;
    double loci_ms = 0, isolate_ms = 0;
  };
  std::vector<Outcome> outcomes(pieces.size());
  parallel_for(opt.threads, pieces.size(), [&](size_t i) {
    Outcome& out = outcomes[i];
    ResultantFactor& F = out.F;
    F.f = pieces[i].f;
    F.exponent_in_norm = pieces[i].exponent;
    F.divides_R = rational || (pieces[i].divides_R >= 0 ? pieces[i].divides_R == 1 : divides_exactly(F.f, R));
    F.degree_over_K = F.divides_R ? F.f.degree() : F.f.degree() / 2;
    F.multiplicity = (F.divides_R && !rational) ? F.exponent_in_norm / 2 : F.exponent_in_norm;
    auto t = Clock::now();
    // Loci: f | L exactly when f divides R; otherwise f | N(L) and L(r) = 0 at a platform root.
    for (size_t j = 0; j < loci.size(); ++j) {
      const Locus& L = loci[j];
      if (F.divides_R) {
        if (divides_exactly(F.f, L.poly)) F.loci.push_back(int(j));
        continue;
      }
      if (!L.norm.divisible_by(F.f)) continue;
      if (!(out.loci_ok = ensure_platform_roots(&F, R, K, opt.root_prec, &out.why))) break;
      // f | N(L): L vanishes at all of this platform's roots or at none (f is irreducible), so
      // one of them decides; undecided, the factor stays (never a wrong removal).
      size_t platform_root = 0;
      while (platform_root < F.roots.size() && !F.roots[platform_root].this_platform) ++platform_root;
      if (platform_root == F.roots.size()) continue;
      FactorRootRef root(&F, platform_root);
      const PolynomialAtRoots L_at_roots(KPolynomial(L.poly, K), F.f, PolynomialAtRoots::DividesNorm{});
      if (L_at_roots.is_zero_at(root).zero) F.loci.push_back(int(j));
    }
    out.loci_ms = ms_since(t);
    if (!out.loci_ok) return;
    if (F.removed()) {
      F.check = F.divides_R ? "exact division: the factor divides the locus polynomial"
                            : "the factor divides the locus's norm, and the locus vanishes at this platform's roots "
                              "(certified nonzero conjugate)";
    }
    // Removed factors' real roots are re-examined; kept ones are isolated here unless the
    // caller isolates Q over K itself.
    if (F.removed() || !opt.lazy_kept_roots) {
      t = Clock::now();
      out.roots_ok = ensure_platform_roots(&F, R, K, opt.root_prec, &out.why);
      out.isolate_ms = ms_since(t);
    }
  });
  for (auto& out : outcomes) {
    st.loci_ms += out.loci_ms;
    st.isolate_ms += out.isolate_ms;
    if (!out.loci_ok) {
      *why = out.why;
      return false;
    }
    factors->push_back(std::move(out.F));
    if (!out.roots_ok) {
      *why = out.why;
      return false;
    }
  }
  return true;
}

bool factor_kept(const ZwPoly& R, const QuadraticField& K, std::vector<ResultantFactor>* factors, std::string* why,
                 const FactorOptions& opt) {
  for (size_t i = 0; i < factors->size(); ++i) {
    if (!(*factors)[i].unfactored) continue;
    const ZPoly rest = (*factors)[i].f;
    factors->erase(factors->begin() + long(i));
    // The kept part as a "resultant" of its own: its factors, none of them on a locus (those
    // were divided out), classified against R by the same code.
    FmpzPolyFactor fac;
    fmpz_poly_factor(fac.get(), rest.get());
    const bool rational = K.is_rational();
    for (slong k = 0; k < fac.get()->num; ++k) {
      ResultantFactor F;
      fmpz_poly_set(F.f.get(), fac.get()->p + k);
      F.exponent_in_norm = fac.get()->exp[k];
      F.divides_R = rational || divides_exactly(F.f, R);
      F.degree_over_K = F.divides_R ? F.f.degree() : F.f.degree() / 2;
      F.multiplicity = (F.divides_R && !rational) ? F.exponent_in_norm / 2 : F.exponent_in_norm;
      if (!opt.lazy_kept_roots && !ensure_platform_roots(&F, R, K, opt.root_prec, why)) return false;
      factors->push_back(std::move(F));
    }
    return true;
  }
  return true;
}

bool refine_factor_roots(ResultantFactor* factor, slong target_prec) {
  if (factor->root_prec == 0) return false;  // never isolated: see ensure_platform_roots
  if (factor->root_prec >= target_prec) return true;
  factor->root_prec = target_prec;
  auto fresh = complex_roots(factor->f, target_prec);
  for (auto& old : factor->roots) {
    bool found = false;
    for (auto& t : fresh)
      if (acb_overlaps(t.value.get(), old.value.get())) {
        acb_set(old.value.get(), t.value.get());
        found = true;
        break;
      }
    if (!found) return false;
  }
  return true;
}

}  // namespace cuspidal
