#include "elimination/factors.hpp"
#include "algebra/stopwatch.hpp"

#include <flint/fmpz_poly_factor.h>
#include <flint/nmod_poly.h>
#include <flint/nmod_poly_factor.h>
#include <flint/ulong_extras.h>

#include <chrono>
#include <stdexcept>

#include "algebra/parallel.hpp"
#include "algebra/stop.hpp"
#include "elimination/quotient.hpp"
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

// How often f divides R over K (both parts), at most `at_most` times.
long multiplicity_in(const ZwPoly& R, const ZPoly& f, long at_most) {
  if (at_most <= 0) return 0;
  ZwPoly q = R;
  long m = at_most;
  for (ZPoly* part : {&q.a, &q.b})
    if (!part->is_zero()) m = part->divide_out(f, m);
  return m;
}

// P(x + s w) over Z[w].
ZwPoly shifted(const ZwPoly& P, long s, const QuadraticField& K) {
  ZwPoly step;  // x + s w
  step.a.set_coeff(1, 1);
  step.b.set_coeff(0, s);
  ZwPoly acc;
  for (long i = P.degree(); i >= 0; --i) {
    acc = mul(acc, step, K);
    acc.a.set_coeff(0, acc.a.coeff(0) + P.a.coeff(i));
    acc.b.set_coeff(0, acc.b.coeff(0) + P.b.coeff(i));
  }
  return acc;
}

// False when f (irreducible over Q, of even degree) certainly stays irreducible over K. Modulo a
// prime p that is inert in K (D not a square modulo p) and keeps f square-free of its degree,
// a split f = c g conj(g) has irreducible factors of even degree only: the Frobenius maps the
// roots of g to those of conj(g) and back, so each of its orbits is of even length. A factor of
// odd degree there proves that f does not split. True: none among the primes tried (f may split).
bool may_split_over_K(const ZPoly& f, const QuadraticField& K) {
  constexpr int kInertPrimes = 12;
  const slong n = f.degree();
  int inert = 0;
  for (ulong p = UWORD(1) << 20; inert < kInertPrimes;) {
    p = n_nextprime(p, 1);
    const ulong d = mpz_fdiv_ui(K.D().get_mpz_t(), p);
    if (d == 0 || n_jacobi_unsigned(d, p) != -1 || fmpz_fdiv_ui(fmpz_poly_lead(f.get()), p) == 0) continue;
    NmodPoly fp(p);
    fmpz_poly_get_nmod_poly(fp.get(), f.get());
    nmod_poly_make_monic(fp.get(), fp.get());
    if (!nmod_poly_is_squarefree(fp.get())) continue;
    ++inert;
    NmodPolyFactor by_degree;
    std::vector<slong> degrees(size_t(n) + 1);
    slong* degrees_ptr = degrees.data();
    nmod_poly_factor_distinct_deg(by_degree.get(), fp.get(), &degrees_ptr);
    for (slong i = 0; i < by_degree.get()->num; ++i)
      if (degrees[size_t(i)] % 2 == 1) return false;
  }
  return true;
}

// The K-factor g of f (irreducible over Q) with f = c g conj(g) when f splits over K; zero when
// f is irreducible over K. Trager's method: for a shift s with N(h) square-free, h = f(x + s w),
// the irreducible factors of N(h) over Q are the norms of h's irreducible factors over K, one
// each, and gcd_K(h, p) is the factor under p; g is that factor shifted back. The answer is
// checked: N(g) is a rational multiple of f.
ZwPoly split_over_K(const ZPoly& f, const QuadraticField& K) {
  const long n = f.degree();
  // N(f(x + s w)) = f(x + s sqrt D) f(x - s sqrt D) has a multiple root only where two roots of f
  // differ by 2 s sqrt D: at most n (n - 1) / 2 values of s.
  for (long s = 1; s <= n * n + 1; ++s) {
    stop_point();
    const ZwPoly h = shifted(ZwPoly{f, ZPoly()}, s, K);
    const ZPoly N = norm(h, K);
    if (!fmpz_poly_is_squarefree(N.get())) continue;
    FmpzPolyFactor fac;
    fmpz_poly_factor(fac.get(), N.get());
    if (fac.get()->num == 1) return ZwPoly();
    if (fac.get()->num != 2) throw std::logic_error("resultant factor: an irreducible factor with more than two factors over K");
    ZwPoly p;
    fmpz_poly_set(p.a.get(), fac.get()->p + 0);
    const ZwPoly g = shifted(gcd_over_K(h, p, K), -s, K);
    const ZPoly Ng = norm(g, K);
    const mpz_class lf = f.coeff(n), lg = Ng.degree() == n ? Ng.coeff(n) : mpz_class(0);
    if (2 * g.degree() != n || !(f * lg == Ng * lf))
      throw std::logic_error("resultant factor: a K-factor found by Trager's method is no factor");
    return g;
  }
  throw std::logic_error("resultant factor: no shift with a square-free norm");
}

// The K-factors of R above an irreducible factor f of N(R), exponent E there, with f^m | R
// exactly (m < 0: found here), each as an entry with its numbers (no roots, no loci yet): see
// the header for the cases.
std::vector<ResultantFactor> k_factors_above(const ZPoly& f, long E, long m, const ZwPoly& R,
                                             const QuadraticField& K) {
  const long n = f.degree();
  auto entry = [&](bool divides_R, long mult, ZwPoly g) {
    ResultantFactor F;
    F.f = f;
    F.exponent_in_norm = E;
    F.divides_R = divides_R;
    F.degree_over_K = divides_R ? n : n / 2;
    F.multiplicity = mult;
    F.k_factor = std::move(g);
    return F;
  };
  std::vector<ResultantFactor> out;
  if (K.is_rational()) {
    out.push_back(entry(true, E, ZwPoly()));
    return out;
  }
  if (m < 0) m = multiplicity_in(R, f, E / 2);
  if (2 * m > E) throw std::logic_error("resultant factor: f^m divides R but not N(R) to the power 2m");
  if (m == 0) {
    // R holds one of g, conj(g) alone (f irreducible over K would divide R).
    out.push_back(entry(false, E, ZwPoly()));
    return out;
  }
  ZwPoly g;
  long a = m;
  if (2 * m == E) {
    // Irreducible over K (multiplicity m), or g and conj(g) both to the power m.
    if (n % 2 == 0 && may_split_over_K(f, K)) g = split_over_K(f, K);
    if (g.is_zero()) {
      out.push_back(entry(true, m, ZwPoly()));
      return out;
    }
  } else {
    // f splits: after f^m, R still holds one of g, conj(g) (E - 2m more times).
    ZwPoly rest = R;
    for (ZPoly* part : {&rest.a, &rest.b})
      if (!part->is_zero() && part->divide_out(f, m) != m) throw std::logic_error("resultant factor: f^m does not divide R");
    g = gcd_with_rational(f, rest, K);
    if (2 * g.degree() != n) throw std::logic_error("resultant factor: the K-factor left after f^m has the wrong degree");
    a = E - m;
  }
  out.push_back(entry(false, a, g));
  out.push_back(entry(false, m, conjugate(g)));
  return out;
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
  // R holds both K-factors of f: the entry's own K-factor decides (f | N(g) as well).
  const ZwPoly& on = F->k_factor.is_zero() ? R : F->k_factor;
  const PolynomialAtRoots R_at_roots(KPolynomial(on, K), F->f, PolynomialAtRoots::DividesNorm{});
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
    long in_R;  // f^in_R | R exactly, the highest such power (-1: not known yet)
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
        pieces.push_back({candidates[i], e, in_parts[i]});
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
  // Each piece on its own (shared out when threads > 1): its K-factors, the loci each lies on,
  // their roots. The outcomes are then taken in order up to the first failure, as one thread would.
  struct Outcome {
    std::vector<ResultantFactor> Fs;
    bool loci_ok = true, roots_ok = true;
    std::string why;
    double loci_ms = 0, isolate_ms = 0;
  };
  std::vector<Outcome> outcomes(pieces.size());
  parallel_for(opt.threads, pieces.size(), [&](size_t i) {
    Outcome& out = outcomes[i];
    out.Fs = k_factors_above(pieces[i].f, pieces[i].exponent, pieces[i].in_R, R, K);
    for (size_t e = 0; e < out.Fs.size(); ++e) {
      ResultantFactor& F = out.Fs[e];
      auto t = Clock::now();
      // Loci: f | L exactly when the K-factor is f; otherwise f | N(L) and L(r) = 0 at a platform root.
      for (size_t j = 0; j < loci.size(); ++j) {
        const Locus& L = loci[j];
        if (F.divides_R) {
          if (divides_exactly(F.f, L.poly)) F.loci.push_back(int(j));
          continue;
        }
        if (!L.norm.divisible_by(F.f)) continue;
        if (!(out.loci_ok = ensure_platform_roots(&F, R, K, opt.root_prec, &out.why))) break;
        // f | N(L): L vanishes at all of this platform's roots or at none (its K-factor is
        // irreducible over K), so one of them decides; undecided, the factor stays (never a
        // wrong removal).
        size_t platform_root = 0;
        while (platform_root < F.roots.size() && !F.roots[platform_root].this_platform) ++platform_root;
        if (platform_root == F.roots.size()) continue;
        FactorRootRef root(&F, platform_root);
        const PolynomialAtRoots L_at_roots(KPolynomial(L.poly, K), F.f, PolynomialAtRoots::DividesNorm{});
        if (L_at_roots.is_zero_at(root).zero) F.loci.push_back(int(j));
      }
      out.loci_ms += ms_since(t);
      if (!out.loci_ok) {
        out.Fs.resize(e);  // as one thread would leave them: the entries before the failure
        return;
      }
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
        out.isolate_ms += ms_since(t);
        if (!out.roots_ok) {
          out.Fs.resize(e + 1);
          return;
        }
      }
    }
  });
  for (auto& out : outcomes) {
    st.loci_ms += out.loci_ms;
    st.isolate_ms += out.isolate_ms;
    for (auto& F : out.Fs) factors->push_back(std::move(F));
    if (!out.loci_ok) {
      *why = out.why;
      return false;
    }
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
    for (slong k = 0; k < fac.get()->num; ++k) {
      ZPoly f;
      fmpz_poly_set(f.get(), fac.get()->p + k);
      for (ResultantFactor& F : k_factors_above(f, fac.get()->exp[k], -1, R, K)) {
        if (!opt.lazy_kept_roots && !ensure_platform_roots(&F, R, K, opt.root_prec, why)) return false;
        factors->push_back(std::move(F));
      }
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
