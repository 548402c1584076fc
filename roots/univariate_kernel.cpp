#include "roots/univariate_kernel.hpp"

#include <flint/fmpq.h>

#include <algorithm>
#include <stdexcept>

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

// Interval Newton where it contracts, exact bisection before: the enclosure *x of a simple
// real root of P (real coefficients), with f and df the balls of P and P' at `prec` bits, cut
// to about `prec` bits inside the old one. False, *x untouched, when the ends of *x do not
// bracket the root (an end is a root of P, or P has the same sign at both).
bool tighten_real_root(const KPolynomial& P, const ArbPoly& f, const ArbPoly& df, Arb* x, slong prec) {
  mpq_class lo, hi;
  ball_endpoints(*x, &lo, &hi);
  const Sign s_lo = P.sign_at(lo), s_hi = P.sign_at(hi);
  if (s_lo == Sign::Zero || s_hi == Sign::Zero || s_lo == s_hi) return false;  // not a bracket
  Arb y;
  for (int it = 0; it < 400; ++it) {
    y = ball_between(lo, hi, prec);
    if (newton_tighten(f, df, &y, prec)) break;
    const mpq_class mid = (lo + hi) / 2;
    const Sign s_mid = P.sign_at(mid);
    if (s_mid == Sign::Zero) {
      y = ball(mid, prec);
      break;
    }
    (s_mid == s_lo ? lo : hi) = mid;
    y = ball_between(lo, hi, prec);
  }
  // Both the old box and y hold the root: their intersection does (y may stick out of the old
  // box by a rounding of ball_between).
  Arb cut;
  if (arb_intersection(cut.get(), y.get(), x->get(), prec)) *x = std::move(cut);
  return true;
}

}  // namespace

bool refine_real_root(const ZPoly& f, Arb* x, slong prec) {
  if (arb_rel_accuracy_bits(x->get()) >= prec) return true;
  // Newton stops about 8 bits short of its working precision, and a polynomial of high degree
  // loses more to cancellation in its evaluation: the working precision starts with a margin
  // and grows by the policy until the enclosure has the bits asked.
  for (slong wp = prec + 32; wp <= std::max(precision::kMax, prec + 32); wp = precision::next(wp)) {
    ArbPoly fb, dfb;
    arb_poly_set_fmpz_poly(fb.get(), f.get(), wp);
    arb_poly_derivative(dfb.get(), fb.get(), wp);
    if (!tighten_real_root(KPolynomial(f), fb, dfb, x, wp)) return false;
    if (arb_rel_accuracy_bits(x->get()) >= prec) return true;
  }
  return false;
}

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
    if (tighten_real_root(P_, f, df, &x, target_prec)) arb_set(acb_realref(iso_.roots[k].get()), x.get());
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

// ---------------------------------------------------------------- signs at algebraic numbers

RealRootOf::RealRootOf(ZPoly f, const Arb& enclosure, slong prec, slong cap)
    : f_(std::move(f)), x_(enclosure), prec_(prec), cap_(std::max(cap, prec)) {}

RealRootOf::RealRootOf(const mpq_class& value) : x_(ball(value, precision::kIsolationStart)),
                                                 prec_(precision::kIsolationStart), cap_(precision::kIsolationStart) {
  f_.set_coeff(0, -value.get_num());
  f_.set_coeff(1, value.get_den());
}

Acb RealRootOf::box() const {
  Acb z;
  acb_set_arb(z.get(), x_.get());
  return z;
}

bool RealRootOf::refine() {
  const slong next = precision::next(prec_);
  if (next > cap_ || f_.degree() <= 1) return false;  // a rational root is decided exactly
  // An end of the interval at a root of f: that root is this one (the only one inside), and
  // Newton, which needs a sign change, is not needed.
  Arf ends[2];
  arb_get_lbound_arf(ends[0].get(), x_.get(), ARF_PREC_EXACT);
  arb_get_ubound_arf(ends[1].get(), x_.get(), ARF_PREC_EXACT);
  const KPolynomial f(f_);
  const Arf* root = nullptr;
  for (const Arf& e : ends) {
    Fmpq q;
    arf_get_fmpq(q.get(), e.get());
    mpq_class v;
    fmpq_get_mpq(v.get_mpq_t(), q.get());
    if (f.sign_at(v) == Sign::Zero) root = &e;
  }
  if (root) {
    arb_set_arf(x_.get(), root->get());
  } else if (!refine_real_root(f_, &x_, next)) {
    return false;
  }
  prec_ = next;
  return true;
}

bool real_roots_of(const ZPoly& f, std::vector<RealRootOf>* roots, std::string* why, slong prec) {
  roots->clear();
  const Isolation iso = isolate_squarefree(f, prec);
  if (!iso.ok()) {
    if (why) *why = iso.why;
    return false;
  }
  // Arb's order: the real roots first, ascending.
  for (size_t k = 0; k < iso.roots.size(); ++k)
    if (iso.real[k]) roots->emplace_back(f, real_part(iso.roots[k]), prec);
  return true;
}

bool rational_value(const IsolatedRoot& x, mpq_class* value) {
  const ZPoly& f = x.polynomial();
  if (f.degree() == 1) {
    *value = mpq_class(-f.coeff(0), f.coeff(1));
    value->canonicalize();
    return true;
  }
  const Acb z = x.box();
  if (!acb_is_exact(z.get()) || !arb_is_zero(acb_imagref(z.get()))) return false;
  mpq_class lo, hi;
  ball_endpoints(real_part(z), &lo, &hi);
  if (KPolynomial(f).sign_at(lo) != Sign::Zero) return false;
  *value = lo;
  return true;
}

namespace {

bool is_real(const Acb& z) { return arb_is_zero(acb_imagref(z.get())); }

// P certainly nonzero at every point of the box (a real box is evaluated as a real ball).
bool excludes_zero(const ZwPoly& P, const Acb& z, const Arb& w, slong prec) {
  if (is_real(z)) return !arb_contains_zero(evaluate(P, real_part(z), w, prec).get());
  return !acb_contains_zero(evaluate(P, z, w, prec).get());
}
bool excludes_zero(const ZPoly& f, const Acb& z, slong prec) {
  if (is_real(z)) return !arb_contains_zero(evaluate(f, real_part(z), prec).get());
  return !acb_contains_zero(evaluate(f, z, prec).get());
}

ZPoly gcd(const ZPoly& f, const ZPoly& g) {
  ZPoly h;
  fmpz_poly_gcd(h.get(), f.get(), g.get());
  return h;
}

ZPoly quotient(const ZPoly& f, const ZPoly& d) {
  ZPoly q;
  if (!f.divisible_by(d, &q)) throw std::logic_error("univariate kernel: a gcd does not divide");
  return q;
}

std::string undecided(const char* what, const IsolatedRoot& x) {
  return std::string(what) + " at a root of a polynomial of degree " + std::to_string(x.polynomial().degree()) +
         " is undecided at " + std::to_string(x.precision()) + " bits (the precision cap)";
}

}  // namespace

PolynomialAtRoots::PolynomialAtRoots(KPolynomial Q, const ZPoly& f)
    : Q_(std::move(Q)), conjugate_(conjugate(Q_.coefficients())) {
  const ZwPoly& P = Q_.coefficients();
  // Over Q (w = 1) Q = a + b is its own norm.
  split(f, gcd(f, Q_.field().is_rational() ? P.a + P.b : norm(P, Q_.field())));
}

PolynomialAtRoots::PolynomialAtRoots(KPolynomial Q, const ZPoly& f, DividesNorm)
    : Q_(std::move(Q)), conjugate_(conjugate(Q_.coefficients())) {
  split(f, f);
}

// on_norm = gcd(f, N(Q)): the part of f where Q or conj(Q) vanishes.
void PolynomialAtRoots::split(const ZPoly& f, const ZPoly& on_norm) {
  if (f.degree() < 1) throw std::logic_error("univariate kernel: the roots of a constant polynomial");
  if (Q_.field().is_rational()) {
    vanishing_ = on_norm;
    one_conjugate_.set_coeff(0, 1);
  } else {
    // Both conjugates vanish where a and b do. The gcd with the small f first: FLINT's modular
    // gcd answers 1 after a prime or two.
    vanishing_ = gcd(gcd(f, Q_.coefficients().a), Q_.coefficients().b);
    one_conjugate_ = quotient(on_norm, vanishing_);
  }
  nonzero_ = quotient(f, on_norm);
}

RootSign PolynomialAtRoots::sign_at(IsolatedRoot& x) const {
  if (!is_real(x.box())) throw std::logic_error("univariate kernel: the sign at a root that is not real");
  return decide(x, Want::Sign);
}

RootZero PolynomialAtRoots::is_zero_at(IsolatedRoot& x) const {
  const RootSign s = decide(x, Want::Zero);
  RootZero z;
  z.decided = s.sign != Sign::Undecided;
  z.zero = s.sign == Sign::Zero;
  z.why = s.why;
  return z;
}

// Want::Zero answers Positive for "certainly nonzero" (at a root that need not be real).
RootSign PolynomialAtRoots::decide(IsolatedRoot& x, Want want) const {
  RootSign out;
  auto answer = [&](Sign s) {
    out.sign = s;
    return out;
  };
  if (Q_.coefficients().is_zero()) return answer(Sign::Zero);
  mpq_class r;
  if (rational_value(x, &r)) {
    const Sign s = Q_.sign_at(r);
    return answer(want == Want::Zero && s != Sign::Zero ? Sign::Positive : s);
  }
  // The parts x may lie in: those of positive degree, until a ball rules one out.
  bool in_vanishing = vanishing_.degree() > 0, in_one = one_conjugate_.degree() > 0, in_nonzero = nonzero_.degree() > 0;
  auto parts_left = [&] { return int(in_vanishing) + int(in_one) + int(in_nonzero); };
  for (;;) {
    if (!in_one && !in_nonzero) return answer(Sign::Zero);
    if (want == Want::Zero && !in_vanishing && !in_one) return answer(Sign::Positive);
    const slong prec = x.precision();
    const Acb z = x.box();
    const Arb w = Q_.field().generator(prec);
    // A ball that excludes 0 decides, whatever part x is in.
    if (want == Want::Sign) {
      const Sign s = sign_of(evaluate(Q_.coefficients(), real_part(z), w, prec));
      if (s != Sign::Undecided) return answer(s);
    } else if (excludes_zero(Q_.coefficients(), z, w, prec)) {
      return answer(Sign::Positive);
    }
    // Where Q conj(Q) vanishes, a nonzero conj(Q) leaves Q = 0.
    if (!in_nonzero && excludes_zero(conjugate_, z, w, prec)) return answer(Sign::Zero);
    if (parts_left() > 1) {
      if (in_vanishing && excludes_zero(vanishing_, z, prec)) in_vanishing = false;
      if (in_one && excludes_zero(one_conjugate_, z, prec)) in_one = false;
      if (in_nonzero && excludes_zero(nonzero_, z, prec)) in_nonzero = false;
      if (parts_left() == 0) throw std::logic_error("univariate kernel: the box holds no root of its polynomial");
      if (parts_left() == 1) continue;  // placed: decide again at this box
    }
    if (!x.refine()) {
      out.why = undecided(want == Want::Sign ? "the sign of a polynomial" : "whether a polynomial vanishes", x);
      return out;
    }
  }
}

RootSign sign_at(const KPolynomial& Q, IsolatedRoot& x) { return PolynomialAtRoots(Q, x.polynomial()).sign_at(x); }

RootZero is_zero_at(const KPolynomial& Q, IsolatedRoot& x) {
  return PolynomialAtRoots(Q, x.polynomial()).is_zero_at(x);
}

namespace {

// Whether x is a root of the factor h of its polynomial f: 1 yes, 0 no, -1 not yet known.
// x is a root of exactly one of h and f / h when f is square-free.
int root_of_factor(const IsolatedRoot& x, const ZPoly& h, const ZPoly& rest) {
  if (h.degree() <= 0) return 0;
  if (rest.degree() <= 0) return 1;
  const Acb z = x.box();
  if (excludes_zero(h, z, x.precision())) return 0;
  if (excludes_zero(rest, z, x.precision())) return 1;
  return -1;
}

}  // namespace

RootSign compare(IsolatedRoot& x, IsolatedRoot& y) {
  if (!is_real(x.box()) || !is_real(y.box())) throw std::logic_error("univariate kernel: comparing roots that are not real");
  RootSign out;
  // Each root's interval with exact ends: a rational root is the point itself.
  auto interval = [](const IsolatedRoot& r, mpq_class* lo, mpq_class* hi) {
    if (rational_value(r, lo)) *hi = *lo;
    else ball_endpoints(real_part(r.box()), lo, hi);
  };
  // Equal values are a common root: of h = gcd(f, g).
  const ZPoly h = gcd(x.polynomial(), y.polynomial());
  const ZPoly x_rest = h.degree() > 0 ? quotient(x.polynomial(), h) : ZPoly(),
              y_rest = h.degree() > 0 ? quotient(y.polynomial(), h) : ZPoly();
  const ZPoly dh = h.derivative();
  for (;;) {
    mpq_class xlo, xhi, ylo, yhi;
    interval(x, &xlo, &xhi);
    interval(y, &ylo, &yhi);
    if (xhi < ylo || xlo > yhi) {
      out.sign = xhi < ylo ? Sign::Negative : Sign::Positive;
      return out;
    }
    // Both roots of h, and h' nonzero on an interval holding both: h is monotone there, so they
    // are its one root there.
    if (root_of_factor(x, h, x_rest) == 1 && root_of_factor(y, h, y_rest) == 1) {
      const slong prec = std::max(x.precision(), y.precision());
      const Arb both = ball_between(std::min(xlo, ylo), std::max(xhi, yhi), prec);
      if (!arb_contains_zero(evaluate(dh, both, prec).get())) {
        out.sign = Sign::Zero;
        return out;
      }
    }
    // Both refined (a rational root is exact already: only the other one moves).
    const bool x_moved = x.refine(), y_moved = y.refine();
    if (!x_moved && !y_moved) {
      out.why = "the comparison of a root of a polynomial of degree " + std::to_string(x.polynomial().degree()) +
                " with a root of a polynomial of degree " + std::to_string(y.polynomial().degree()) +
                " is undecided at " + std::to_string(std::max(x.precision(), y.precision())) +
                " bits (the precision cap)";
      return out;
    }
  }
}

}  // namespace cuspidal
