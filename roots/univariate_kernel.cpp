#include "roots/univariate_kernel.hpp"

#include <flint/fmpq.h>

#include <algorithm>

#include "algebra/stop.hpp"
#include "roots/precision.hpp"
#include "roots/root_guide.hpp"

namespace cuspidal {

Sign sign_of(const Arb& x) {
  if (arb_is_positive(x.get())) return Sign::Positive;
  if (arb_is_negative(x.get())) return Sign::Negative;
  if (arb_is_zero(x.get())) return Sign::Zero;
  return Sign::Undecided;
}

Sign compare(const Arb& x, const Arb& y) {
  if (arb_gt(x.get(), y.get())) return Sign::Positive;
  if (arb_lt(x.get(), y.get())) return Sign::Negative;
  if (arb_is_exact(x.get()) && arb_equal(x.get(), y.get())) return Sign::Zero;
  return Sign::Undecided;
}

bool opposite_signs(Sign a, Sign b) {
  return (a == Sign::Positive && b == Sign::Negative) || (a == Sign::Negative && b == Sign::Positive);
}

AcbPoly KPolynomial::balls(slong prec) const {
  const long n = degree();
  const Arb w = K_.generator(prec);
  AcbPoly p;
  Arb c, b;
  for (long k = 0; k <= n; ++k) {
    const fmpz* ak = fmpz_poly_get_coeff_ptr(P_.a.get(), k);  // null past the length
    if (ak)
      arb_set_round_fmpz(c.get(), ak, prec);
    else
      arb_zero(c.get());
    const fmpz* bk = fmpz_poly_get_coeff_ptr(P_.b.get(), k);
    if (bk && !fmpz_is_zero(bk)) {
      arb_set_round_fmpz(b.get(), bk, prec);
      arb_addmul(c.get(), b.get(), w.get(), prec);
    }
    Acb z;
    acb_set_arb(z.get(), c.get());
    acb_poly_set_coeff_acb(p.get(), k, z.get());
  }
  return p;
}

Sign KPolynomial::sign_at(const mpq_class& x) const {
  Fmpq xq, va, vb;
  fmpq_set_mpq(xq.get(), x.get_mpq_t());
  {
    // A ball that excludes 0 has the exact value's sign. At twice the point's bits plus a
    // margin that decides all but points very close to a root of P, at a fraction of the cost
    // of the exact rational evaluation below.
    const slong prec = 2 * slong(fmpz_bits(fmpq_numref(xq.get())) + fmpz_bits(fmpq_denref(xq.get()))) + 64;
    Arb xb;
    arb_set_fmpq(xb.get(), xq.get(), prec);
    const Sign quick = sign_at(xb, prec);
    if (quick != Sign::Undecided) return quick;
  }
  fmpz_poly_evaluate_fmpq(va.get(), P_.a.get(), xq.get());
  fmpz_poly_evaluate_fmpq(vb.get(), P_.b.get(), xq.get());
  mpq_class a, b;
  fmpq_get_mpq(a.get_mpq_t(), va.get());
  fmpq_get_mpq(b.get_mpq_t(), vb.get());
  // a + w b with w = +sqrt D > 0: with opposite signs, compare a^2 with D b^2.
  const int sa = sgn(a), sb = sgn(b);
  int s;
  if (sb == 0 || sa == sb) s = sa != 0 ? sa : sb;
  else if (sa == 0) s = sb;
  else {
    const int d = sgn(a * a - mpq_class(K_.D()) * b * b);
    s = d == 0 ? 0 : (d > 0 ? sa : sb);
  }
  return s > 0 ? Sign::Positive : s < 0 ? Sign::Negative : Sign::Zero;
}

Sign KPolynomial::sign_at(const Arb& x, slong prec) const {
  return sign_of(evaluate(P_, x, K_.generator(prec), prec));
}

namespace {

// Real coefficients: the conjugate of a root is a root, inside the conjugate box. When that
// box meets no other root's box, the conjugate root is this root: it is real.
bool decide_realness(Isolation* iso) {
  const size_t n = iso->roots.size();
  iso->real.assign(n, false);
  for (size_t i = 0; i < n; ++i) {
    if (!arb_contains_zero(acb_imagref(iso->roots[i].get()))) continue;
    Acb conj;
    acb_conj(conj.get(), iso->roots[i].get());
    for (size_t j = 0; j < n; ++j)
      if (j != i && acb_overlaps(conj.get(), iso->roots[j].get())) {
        iso->why = "the realness of a root is undecided at " + std::to_string(iso->prec) + " bits";
        return false;
      }
    iso->real[i] = true;
    arb_zero(acb_imagref(iso->roots[i].get()));
  }
  return true;
}

}  // namespace

namespace {

// Every box's radius within 2^(24 - prec) of the largest root's size (at least 1): what
// Arb's own stopping rule reaches when it converges.
bool tight(acb_srcptr roots, slong n, slong prec) {
  slong top = 0;
  for (slong k = 0; k < n; ++k)
    for (const arb_srcptr part : {acb_realref(roots + k), acb_imagref(roots + k)})
      if (!arf_is_zero(arb_midref(part))) top = std::max(top, slong(arf_abs_bound_lt_2exp_si(arb_midref(part))));
  for (slong k = 0; k < n; ++k)
    for (const arb_srcptr part : {acb_realref(roots + k), acb_imagref(roots + k)})
      if (mag_cmp_2exp_si(arb_radref(part), top - prec + 24) > 0) return false;
  return true;
}

}  // namespace

bool isolate_boxes(const AcbPoly& p, slong prec, std::vector<Acb>* boxes, std::string* why,
                   const std::vector<Acb>* initial, Boxes goal) {
  boxes->clear();
  const slong n = acb_poly_degree(p.get());
  if (n <= 0) return true;
  if (acb_contains_zero(acb_poly_get_coeff_ptr(p.get(), n))) {
    if (why) *why = "the leading coefficient may vanish";
    return false;
  }
  AcbVec out(n);
  const bool seeded = initial && slong(initial->size()) == n;
  AcbVec init(n);
  if (seeded) {
    for (slong k = 0; k < n; ++k) {
      acb_set(init.get() + k, (*initial)[k].get());
      mag_zero(arb_radref(acb_realref(init.get() + k)));
      mag_zero(arb_radref(acb_imagref(init.get() + k)));
    }
  }
  bool have_start = seeded;
  if (!seeded) {
    // Durand-Kerner converges from its default start in many iterations. Approximations from
    // a double-precision Aberth iteration (or, when that does not settle, from Arb's own
    // iteration at 53 bits) leave the full-precision run a few. Only the start changes: the
    // boxes are validated at `prec` as before.
    std::vector<std::complex<double>> guide;
    if (approximate_roots(p, &guide)) {
      for (slong k = 0; k < n; ++k) {
        acb_zero(init.get() + k);
        arf_set_d(arb_midref(acb_realref(init.get() + k)), guide[size_t(k)].real());
        arf_set_d(arb_midref(acb_imagref(init.get() + k)), guide[size_t(k)].imag());
      }
      have_start = true;
    } else if (prec > 2 * 53) {
      AcbPoly rough;
      acb_poly_set_round(rough.get(), p.get(), 53);
      acb_poly_find_roots(init.get(), rough.get(), nullptr, 0, 53);
      for (slong k = 0; k < n; ++k) {
        mag_zero(arb_radref(acb_realref(init.get() + k)));
        mag_zero(arb_radref(acb_imagref(init.get() + k)));
      }
      have_start = true;
    }
  }
  // Arb stops iterating only when the corrections fall below half the precision relative to
  // the largest root, which roots of very different sizes never reach: from a close start its
  // default count (2n + sqrt(prec) iterations) is mostly wasted. Validating after 1, 2, 4, ...
  // iterations within that count stops as soon as every root is isolated in a box about as
  // tight as the precision allows (callers read digits off the boxes); when the boxes never get
  // that tight, the last isolation found stands, as Arb's own count would have given.
  slong isolated = 0;
  if (have_start) {
    const slong budget = 2 * n + slong(n_sqrt(ulong(prec)));
    AcbVec best(n);
    bool have_best = false;
    for (slong done = 0, chunk = 1; done < budget; done += chunk, chunk *= 2) {
      chunk = std::min(chunk, budget - done);
      isolated = acb_poly_find_roots(out.get(), p.get(), init.get(), chunk, prec);
      if (isolated == n) {
        if (goal == Boxes::Isolating || tight(out.get(), n, prec)) break;
        _acb_vec_set(best.get(), out.get(), n);
        have_best = true;
      }
      for (slong k = 0; k < n; ++k) {
        acb_set(init.get() + k, out.get() + k);
        mag_zero(arb_radref(acb_realref(init.get() + k)));
        mag_zero(arb_radref(acb_imagref(init.get() + k)));
      }
    }
    if (isolated != n && have_best) {
      _acb_vec_set(out.get(), best.get(), n);
      isolated = n;
    }
  } else {
    isolated = acb_poly_find_roots(out.get(), p.get(), nullptr, 0, prec);
  }
  if (isolated != n && have_start && !seeded) isolated = acb_poly_find_roots(out.get(), p.get(), nullptr, 0, prec);
  if (isolated == n) {
    boxes->resize(n);
    for (slong k = 0; k < n; ++k) acb_set((*boxes)[k].get(), out.get() + k);
  } else if (why) {
    *why = "the roots could not be isolated at " + std::to_string(prec) + " bits (a multiple root or a cluster)";
  }
  return isolated == n;
}

Isolation isolate_once(const AcbPoly& p, slong prec, const std::vector<Acb>* initial, Boxes goal) {
  Isolation iso;
  iso.prec = prec;
  if (isolate_boxes(p, prec, &iso.roots, &iso.why, initial, goal)) decide_realness(&iso);
  return iso;
}

namespace {

constexpr slong kGuidedDegreeMax = 32;

// The fast path of isolate_squarefree: the guided isolation of f's balls at a working precision
// with a margin, accepted only with what Arb's solver guarantees (every root to prec bits of
// relative accuracy, real roots exactly real) and in its order (real roots ascending, then the
// conjugate pairs, upper root first). False: use Arb's solver.
bool guided_squarefree_roots(const ZPoly& f, slong prec, Isolation* out) {
  const slong n = f.degree(), wp = prec + 64;
  // Beyond small degrees Arb's solver (deflation, its own precision steps) is the better tool;
  // the guide pays where the polynomial is small and the call frequent (fibers, dk, factors).
  if (n > kGuidedDegreeMax) return false;
  AcbPoly p;
  acb_poly_fit_length(p.get(), n + 1);
  for (slong k = 0; k <= n; ++k) acb_set_round_fmpz(p.get()->coeffs + k, f.get()->coeffs + k, wp);
  _acb_poly_set_length(p.get(), n + 1);
  Isolation iso = isolate_once(p, wp);
  if (!iso.ok()) return false;
  for (slong k = 0; k < n; ++k)
    if (acb_rel_accuracy_bits(iso.roots[size_t(k)].get()) < prec) return false;
  std::vector<size_t> real, upper, lower;
  for (size_t k = 0; k < size_t(n); ++k) {
    if (iso.real[k]) real.push_back(k);
    else (arb_is_positive(acb_imagref(iso.roots[k].get())) ? upper : lower).push_back(k);
  }
  if (upper.size() != lower.size()) return false;
  auto re_less = [&](size_t a, size_t b) {
    return arf_cmp(arb_midref(acb_realref(iso.roots[a].get())), arb_midref(acb_realref(iso.roots[b].get()))) < 0;
  };
  std::sort(real.begin(), real.end(), re_less);
  std::vector<bool> taken(lower.size(), false);
  Isolation sorted;
  sorted.prec = prec;
  for (size_t k : real) {
    sorted.roots.push_back(iso.roots[k]);
    sorted.real.push_back(true);
  }
  for (size_t k : upper) {
    // Its conjugate: the lower box that holds the conjugate point (boxes are disjoint).
    Acb conj;
    acb_conj(conj.get(), iso.roots[k].get());
    size_t match = lower.size();
    for (size_t j = 0; j < lower.size(); ++j)
      if (acb_overlaps(conj.get(), iso.roots[lower[j]].get())) {
        if (match != lower.size()) return false;
        match = j;
      }
    if (match == lower.size() || taken[match]) return false;
    taken[match] = true;
    for (size_t q : {k, lower[match]}) {
      sorted.roots.push_back(iso.roots[q]);
      sorted.real.push_back(false);
    }
  }
  if (sorted.roots.size() != size_t(n)) return false;
  *out = std::move(sorted);
  return true;
}

}  // namespace

Isolation isolate_squarefree(const ZPoly& f, slong prec) {
  stop_point();  // each factor, at each precision, of the direct kinematics and the engine
  Isolation iso;
  iso.prec = prec;
  const slong n = f.degree();
  if (n <= 0) return iso;
  if (!fmpz_poly_is_squarefree(f.get())) {
    iso.why = "the polynomial is not square-free";
    return iso;
  }
  if (guided_squarefree_roots(f, prec, &iso)) return iso;
  AcbVec r(n);
  arb_fmpz_poly_complex_roots(r.get(), f.get(), 0, prec);
  iso.roots.resize(n);
  iso.real.resize(n);
  for (slong k = 0; k < n; ++k) {
    acb_set(iso.roots[k].get(), r.get() + k);
    iso.real[k] = arb_is_zero(acb_imagref(r.get() + k));  // Arb's solver makes real roots exactly real
  }
  return iso;
}

bool KRoots::isolate(slong target_prec, slong cap) {
  // At least one attempt, at the precision asked even when it is above the isolation cap.
  for (slong prec = target_prec;; prec = precision::next(prec)) {
    // The real roots this class hands out are tightened by interval Newton on demand, so the
    // first isolation is all it needs.
    iso_ = isolate_once(P_.balls(prec), prec, nullptr, Boxes::Isolating);
    if (iso_.ok()) return true;
    if (precision::next(prec) > std::max(cap, target_prec)) return false;
  }
}

namespace {

// The interval [lo, hi] as a ball (it contains both ends).
Arb ball_between(const mpq_class& lo, const mpq_class& hi, slong prec) {
  Arb r;
  arb_union(r.get(), ball(lo, prec).get(), ball(hi, prec).get(), prec);
  return r;
}

// Interval Newton on the simple real root inside x (P real): every root in x is in
// N(x) = m - P(m)/P'(x), so x stays an enclosure as it is cut to N(x), until it has about prec
// bits or stops shrinking. False when P' may vanish on x.
bool newton_tighten(const ArbPoly& f, const ArbPoly& df, Arb* x, slong prec) {
  for (int it = 0; it < 200 && arb_rel_accuracy_bits(x->get()) < prec - 8; ++it) {
    Arb m, fm, dx, n;
    arb_set_arf(m.get(), arb_midref(x->get()));
    arb_poly_evaluate(fm.get(), f.get(), m.get(), prec);
    arb_poly_evaluate(dx.get(), df.get(), x->get(), prec);
    if (arb_contains_zero(dx.get())) return false;
    arb_div(n.get(), fm.get(), dx.get(), prec);
    arb_sub(n.get(), m.get(), n.get(), prec);
    Arb cut;
    if (!arb_intersection(cut.get(), x->get(), n.get(), prec)) return true;  // cannot happen with a root in x
    if (mag_cmp(arb_radref(cut.get()), arb_radref(x->get())) >= 0) return true;  // no progress
    *x = cut;
  }
  return true;
}

}  // namespace

// A box from an isolation at high precision can still be wide (a cluster of roots). Each real
// root's interval is bisected with exact signs until P' is nonzero on it, then cut by interval
// Newton: as tight as the precision asks.
void KRoots::tighten_real_roots(slong target_prec) {
  const AcbPoly P = P_.balls(target_prec);
  ArbPoly f, df;
  for (slong k = 0; k <= acb_poly_degree(P.get()); ++k)
    arb_poly_set_coeff_arb(f.get(), k, acb_realref(acb_poly_get_coeff_ptr(P.get(), k)));
  arb_poly_derivative(df.get(), f.get(), target_prec);
  for (size_t k = 0; k < iso_.roots.size(); ++k) {
    if (!iso_.real[k]) continue;
    Arb x;
    arb_set(x.get(), acb_realref(iso_.roots[k].get()));
    if (arb_rel_accuracy_bits(x.get()) >= target_prec - 8) continue;
    mpq_class lo, hi;
    ball_endpoints(x, &lo, &hi);
    const Sign s_lo = P_.sign_at(lo), s_hi = P_.sign_at(hi);
    if (s_lo == Sign::Zero || s_hi == Sign::Zero || s_lo == s_hi) continue;  // not a bracket: keep the box
    for (int it = 0; it < 400; ++it) {
      Arb y = ball_between(lo, hi, target_prec);
      if (newton_tighten(f, df, &y, target_prec)) {
        x = y;
        break;
      }
      const mpq_class mid = (lo + hi) / 2;
      const Sign s_mid = P_.sign_at(mid);
      if (s_mid == Sign::Zero) {
        x = ball(mid, target_prec);
        break;
      }
      (s_mid == s_lo ? lo : hi) = mid;
      x = ball_between(lo, hi, target_prec);
    }
    // Both the old box and x hold the root: their intersection does (x may stick out of the
    // old box by a rounding of ball_between).
    Arb cut;
    if (arb_intersection(cut.get(), x.get(), acb_realref(iso_.roots[k].get()), target_prec))
      arb_set(acb_realref(iso_.roots[k].get()), cut.get());
  }
}

bool KRoots::refine(slong target_prec) {
  if (iso_.ok() && iso_.prec >= target_prec) {
    tighten_real_roots(target_prec);
    return true;
  }
  if (!iso_.ok()) return false;
  Isolation fresh = isolate_once(P_.balls(target_prec), target_prec, &iso_.roots, Boxes::Isolating);
  if (!fresh.ok()) {
    iso_.why = fresh.why;
    return false;
  }
  // The previous order. Old and fresh boxes each hold exactly one root and are disjoint among
  // themselves, so a fresh box that meets exactly one old box holds that box's root; a
  // bijection of such matches keeps the order, and the intersection of matched boxes still
  // holds the root (a fresh box that sticks out is cut to the old one).
  const size_t n = iso_.roots.size();
  if (fresh.roots.size() != n) {
    iso_.why = "refinement lost track of a root";
    return false;
  }
  std::vector<long> old_of(n, -1), fresh_of(n, -1);
  for (size_t j = 0; j < n; ++j) {
    for (size_t k = 0; k < n; ++k) {
      if (!acb_overlaps(iso_.roots[k].get(), fresh.roots[j].get())) continue;
      if (old_of[j] >= 0) old_of[j] = -2;  // meets two old boxes: its root is not placed
      else if (old_of[j] == -1) old_of[j] = long(k);
    }
    if (old_of[j] < 0 || fresh_of[size_t(old_of[j])] >= 0) {
      iso_.why = "refinement lost track of a root";
      return false;
    }
    fresh_of[size_t(old_of[j])] = long(j);
  }
  Isolation next;
  next.prec = target_prec;
  next.roots.resize(n);
  next.real.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const Acb& old = iso_.roots[k];
    const size_t j = size_t(fresh_of[k]);
    Acb& box = next.roots[k];
    box = fresh.roots[j];
    next.real[k] = fresh.real[j];
    if (!acb_contains(old.get(), box.get()) &&
        !(arb_intersection(acb_realref(box.get()), acb_realref(box.get()), acb_realref(old.get()), target_prec) &&
          arb_intersection(acb_imagref(box.get()), acb_imagref(box.get()), acb_imagref(old.get()), target_prec))) {
      iso_.why = "refinement lost track of a root";
      return false;
    }
  }
  iso_ = std::move(next);
  tighten_real_roots(target_prec);
  return true;
}

Sign KRoots::compare(size_t i, const mpq_class& x) const {
  if (!iso_.ok() || i >= iso_.roots.size() || !iso_.real[i]) return Sign::Undecided;
  Arb re;
  arb_set(re.get(), acb_realref(iso_.roots[i].get()));
  mpq_class lo, hi;
  ball_endpoints(re, &lo, &hi);
  if (x < lo) return Sign::Positive;
  if (x > hi) return Sign::Negative;
  // x in the box, which holds exactly one root: that root is x exactly when P(x) = 0.
  return P_.sign_at(x) == Sign::Zero ? Sign::Zero : Sign::Undecided;
}

}  // namespace cuspidal
