#include "elimination/limit_crossings.hpp"

#include <flint/fmpz_poly.h>
#include <flint/fmpz_poly_factor.h>
#include <flint/nmod_poly.h>
#include <flint/nmod_poly_factor.h>

#include <algorithm>
#include <stdexcept>

#include "algebra/half_angle.hpp"
#include "algebra/parallel.hpp"
#include "algebra/stop.hpp"
#include "algebra/stopwatch.hpp"
#include "elimination/modular.hpp"
#include "elimination/resultant.hpp"
#include "kinematics/scaled_slice.hpp"
#include "kinematics/slice_equations.hpp"

namespace cuspidal {
namespace {

// (1 + t1^2)(1 + t^2) den^2 (L_leg^2 - b^2) in the slice's scaled units (lengths times lambda),
// den the denominator of lambda b: L_leg^2 has trigonometric degree (1, 1), so its reduced form
// has at most these denominators, and the numerator over exactly them is, for every L1, the value
// of one polynomial in L1 of degree 2 (X_i = x_i + L1 cos(theta1), Y_i = y_i + L1 sin(theta1)).
ZwPoly2 leg_at_bound(const ScaledSlice& s, int leg, const mpq_class& b) {
  const SliceForms forms(s);
  const HalfAngleAlgebra& A = forms.algebra;
  const HalfAngleForm& X = forms.legs[size_t(2 * (leg - 1))];
  const HalfAngleForm& Y = forms.legs[size_t(2 * (leg - 1) + 1)];
  HalfAngleForm l2 = A.add(A.mul(X, X), A.mul(Y, Y));
  A.reduce(&l2);
  if (l2.m > 1 || l2.n > 1) throw std::logic_error("limit crossings: a leg's square beyond trigonometric degree (1, 1)");
  mpq_class B = mpq_class(s.lambda) * b;
  B.canonicalize();
  HalfAngleForm f = A.sub(A.scale(l2, B.get_den() * B.get_den()), HalfAngleForm::constant(B.get_num() * B.get_num()));
  f = A.lift(f, 1, 1);
  f.num.trim();
  return f.num;
}

// Newton's divided differences at the integer nodes xs, expanded to monomials. The values of an
// integer polynomial give back its integer coefficients; anything else is a bug.
std::vector<mpz_class> interpolate(const std::vector<long>& xs, const std::vector<mpz_class>& ys) {
  const size_t M = xs.size();
  std::vector<mpq_class> d(ys.begin(), ys.end());
  for (size_t k = 1; k < M; ++k)
    for (size_t i = M - 1; i >= k; --i) d[i] = (d[i] - d[i - 1]) / mpq_class(xs[i] - xs[i - k]);
  // p(x) = d0 + d1 (x - x0) + d2 (x - x0)(x - x1) + ...: Horner from the top.
  std::vector<mpq_class> c(M, 0);
  for (size_t i = M; i-- > 0;) {
    // c <- c * (x - xs[i]) + d[i]
    for (size_t k = M - 1; k > 0; --k) c[k] = c[k - 1] - c[k] * xs[i];
    c[0] = -c[0] * xs[i] + d[i];
  }
  std::vector<mpz_class> out(M);
  for (size_t k = 0; k < M; ++k) {
    c[k].canonicalize();
    if (c[k].get_den() != 1) throw std::logic_error("limit crossings: a non-integral coefficient in L1");
    out[k] = c[k].get_num();
  }
  while (!out.empty() && out.back() == 0) out.pop_back();
  return out;
}

// Polynomials in t1 at the nodes -> one polynomial in (L1, t1); false when its degree in L1
// exceeds `bound` (the extra nodes do not lie on an interpolant of that degree).
bool interpolate_in_L1(const std::vector<long>& xs, const std::vector<ZwPoly>& at, int bound, ZwPoly2* out) {
  long dt = 0;
  for (const auto& p : at) dt = std::max({dt, p.a.degree(), p.b.degree()});
  std::vector<std::vector<mpz_class>> a(size_t(dt + 1)), b(size_t(dt + 1));
  int deg = 0;
  for (long j = 0; j <= dt; ++j) {
    std::vector<mpz_class> va, vb;
    for (const auto& p : at) va.push_back(p.a.coeff(j)), vb.push_back(p.b.coeff(j));
    a[size_t(j)] = interpolate(xs, va);
    b[size_t(j)] = interpolate(xs, vb);
    deg = std::max({deg, int(a[size_t(j)].size()) - 1, int(b[size_t(j)].size()) - 1});
  }
  if (deg > bound) return false;
  ZwPoly2 z{IntPoly2(deg, int(dt)), IntPoly2(deg, int(dt))};
  for (long j = 0; j <= dt; ++j) {
    for (size_t k = 0; k < a[size_t(j)].size(); ++k) z.a.at(int(k), int(j)) = a[size_t(j)][k];
    for (size_t k = 0; k < b[size_t(j)].size(); ++k) z.b.at(int(k), int(j)) = b[size_t(j)][k];
  }
  z.trim();
  *out = std::move(z);
  return true;
}

// Polynomials in (t1, t) at the nodes -> sum_k L1^k by_power[k](t1, t); false when the degree in
// L1 exceeds `bound`.
bool interpolate_family_at(const std::vector<long>& xs, const std::vector<ZwPoly2>& at, int bound, L1Polynomial* out) {
  int d1 = 0, d2 = 0;
  for (const auto& p : at) d1 = std::max(d1, p.deg1()), d2 = std::max(d2, p.deg2());
  int deg = 0;
  std::vector<std::vector<mpz_class>> ca, cb;
  for (int i = 0; i <= d1; ++i)
    for (int j = 0; j <= d2; ++j) {
      std::vector<mpz_class> va, vb;
      for (const auto& p : at) va.push_back(p.a.get(i, j)), vb.push_back(p.b.get(i, j));
      ca.push_back(interpolate(xs, va));
      cb.push_back(interpolate(xs, vb));
      deg = std::max({deg, int(ca.back().size()) - 1, int(cb.back().size()) - 1});
    }
  if (deg > bound) return false;
  out->by_power.assign(size_t(deg + 1), ZwPoly2{IntPoly2(d1, d2), IntPoly2(d1, d2)});
  size_t idx = 0;
  for (int i = 0; i <= d1; ++i)
    for (int j = 0; j <= d2; ++j, ++idx) {
      for (size_t k = 0; k < ca[idx].size(); ++k) out->by_power[k].a.at(i, j) = ca[idx][k];
      for (size_t k = 0; k < cb[idx].size(); ++k) out->by_power[k].b.at(i, j) = cb[idx][k];
    }
  for (auto& z : out->by_power) z.trim();
  return true;
}

// Divides out of R(L1, t1) the powers of L1 and of 1 + t1^2 that divide it exactly: they vanish at
// no real t1 with L1 > 0. Returns "L1^a (1 + t1^2)^m" ("" when none).
std::string without_unreal_factors(ZwPoly2* R) {
  int m = 0;
  for (;;) {
    IntPoly2 qa, qb;
    if (R->is_zero() || !R->a.divide_by_one_plus_square(2, &qa) || !R->b.divide_by_one_plus_square(2, &qb)) break;
    if (qa.deg1() < 0) qa = IntPoly2::constant(0);
    if (qb.deg1() < 0) qb = IntPoly2::constant(0);
    *R = ZwPoly2{std::move(qa), std::move(qb)};
    R->trim();
    ++m;
  }
  int a = 0;
  const auto row_zero = [&](int i) {
    for (int j = 0; j <= R->deg2(); ++j)
      if (R->a.get(i, j) != 0 || R->b.get(i, j) != 0) return false;
    return true;
  };
  while (a < R->deg1() && row_zero(a)) ++a;
  if (a > 0) {
    ZwPoly2 s{IntPoly2(R->deg1() - a, R->deg2()), IntPoly2(R->deg1() - a, R->deg2())};
    for (int i = a; i <= R->deg1(); ++i)
      for (int j = 0; j <= R->deg2(); ++j) {
        s.a.at(i - a, j) = R->a.get(i, j);
        s.b.at(i - a, j) = R->b.get(i, j);
      }
    s.trim();
    *R = std::move(s);
  }
  std::string what;
  if (a > 0) what += "L1^" + std::to_string(a);
  if (m > 0) what += std::string(what.empty() ? "" : " ") + "(1 + t1^2)^" + std::to_string(m);
  return what;
}

}  // namespace

std::vector<LimitCrossing> limit_crossings(const Geometry& g, const L1FamilyEquations& family,
                                           const std::vector<LegBound>& bounds, int threads, LimitCrossingStats* stats) {
  const auto t0 = SteadyClock::now();
  std::vector<LimitCrossing> out;
  if (bounds.empty()) return out;
  const int curve_t = family.curve.t_degree();
  const int pb_t = 2, pb_L1 = 2;  // P_b: degree 2 in t, at most 2 in L1 (by construction)
  // Sylvester: deg_L1 Res_t(curve, P_b) <= deg_t P_b deg_L1 curve + deg_t curve deg_L1 P_b.
  const int bound = pb_t * family.curve.degree() + curve_t * pb_L1;
  const size_t nodes_needed = size_t(bound) + 3;
  const ScaledSlice first = ScaledSlice::make(g, mpq_class(1));
  // The nodes: integer slices where the curve keeps its degree in t (P_b is checked below).
  std::vector<long> nodes;
  std::vector<ZwPoly2> curves;
  for (long c = 1; nodes.size() < nodes_needed; ++c) {
    if (c > long(4 * nodes_needed + 100))
      throw FamilyUndecided("limit crossings: too few integer slices where the curve keeps its degree in t");
    ZwPoly2 f = family.curve.at(c);
    if (f.deg2() != curve_t) continue;
    nodes.push_back(c);
    curves.push_back(std::move(f));
  }
  std::vector<ScaledSlice> slices;
  for (long c : nodes) {
    ScaledSlice s = ScaledSlice::make(g, mpq_class(c));
    if (s.lambda != first.lambda || s.field != family.field)
      throw FamilyUndecided("limit crossings: the slice L1 = " + std::to_string(c) +
                            " is not scaled like L1 = 1 (a leg's length would not be one polynomial in L1)");
    slices.push_back(std::move(s));
  }
  // Every (bound, node) resultant, side by side.
  const size_t N = nodes.size();
  std::vector<ZwPoly> values(bounds.size() * N);
  std::vector<ZwPoly2> legs(bounds.size() * N);
  std::vector<char> degree_kept(bounds.size() * N, 1);
  parallel_for(threads, values.size(), [&](size_t k) {
    stop_point();
    const size_t i = k / N, n = k % N;
    legs[k] = leg_at_bound(slices[n], bounds[i].leg, bounds[i].b);
    if (legs[k].deg2() != pb_t) {
      degree_kept[k] = 0;
      return;
    }
    values[k] = resultant_in_t(curves[n], legs[k], family.field);
  });
  for (size_t i = 0; i < bounds.size(); ++i) {
    std::vector<long> xs;
    std::vector<ZwPoly> ys;
    for (size_t n = 0; n < N; ++n)
      if (degree_kept[i * N + n]) xs.push_back(nodes[n]), ys.push_back(values[i * N + n]);
    // P_b drops degree in t only where L_i^2 at alpha = pi is b^2 for every theta1: at L1 = 0.
    if (xs.size() < size_t(bound) + 3)
      throw FamilyUndecided("limit crossings: " + bounds[i].kind() + ": too few integer slices where L_" +
                            std::to_string(bounds[i].leg) + "^2 - b^2 keeps its degree in t");
    LimitCrossing x;
    x.bound = bounds[i];
    x.crossing.kind = bounds[i].kind();
    x.crossing.meaning = "a cusp's leg L" + std::to_string(bounds[i].leg) + " reaches its joint limit " +
                         bounds[i].text + ": a cusp enters or leaves the joint range (Res_t1 of Q and Res_t(curve, L" +
                         std::to_string(bounds[i].leg) + "^2 - " + bounds[i].text + "^2))";
    if (!interpolate_in_L1(xs, ys, bound, &x.crossing.poly))
      throw std::logic_error("limit crossings: Res_t(curve, P_b) exceeds its Sylvester bound in L1");
    x.unreal = without_unreal_factors(&x.crossing.poly);
    // P_b itself: degree <= 2 in L1, so the first nodes give it (the others check it).
    std::vector<ZwPoly2> at;
    for (size_t n = 0; n < N; ++n) at.push_back(legs[i * N + n]);
    if (!interpolate_family_at(nodes, at, pb_L1, &x.leg))
      throw std::logic_error("limit crossings: L_i^2 - b^2 is not quadratic in L1");
    out.push_back(std::move(x));
  }
  if (stats) {
    stats->degree_bound = bound;
    stats->slices = int(nodes_needed);
    stats->ms = ms_since(t0);
  }
  return out;
}

std::vector<CriticalPolynomial> aligned_limit_polynomials(const Geometry& g, const std::vector<LegBound>& bounds) {
  std::vector<CriticalPolynomial> out;
  if (g.a3y() != 0 || !g.flat_platform()) return out;
  for (const auto& bd : bounds) {
    // L2 = |s1 L1 + s2 d1 - a2|, L3 = |s1 L1 + s2 p - a3x|: = b at L1 = s1 (e b + a - s2 side).
    const mpq_class side = bd.leg == 2 ? g.d1() : g.p(), base = bd.leg == 2 ? g.a2() : g.a3x();
    std::vector<mpq_class> seen;
    for (int s1 : {1, -1})
      for (int s2 : {1, -1})
        for (int e : {1, -1}) {
          const mpq_class v = s1 * (e * bd.b + base - s2 * side);
          if (v <= 0 || std::find(seen.begin(), seen.end(), v) != seen.end()) continue;
          seen.push_back(v);
          CriticalPolynomial c;
          c.kind = bd.kind();
          c.meaning = "an aligned (rank-0) cusp point's leg L" + std::to_string(bd.leg) + " reaches its joint limit " +
                      bd.text;
          c.poly.a.set_coeff(0, -v.get_num());  // den L1 - num
          c.poly.a.set_coeff(1, v.get_den());
          out.push_back(std::move(c));
        }
  }
  return out;
}


// ---- the part of Res_t1(Q, R_b) that carries the cusps -------------------------------------

namespace {

int t1_degree(const L1Polynomial& f) {
  int d = 0;
  for (const auto& p : f.by_power) d = std::max(d, p.deg1());
  return d;
}

// C = Res_t1(Q, R), R = Res_t(condition, P_b), modulo p in the embedding w -> root, with the
// formal degrees (Q: its degree in t1; R: Sylvester's bound N in t1). R itself first, as a
// polynomial in (L1, t1) modulo p: from its values at L1 = c where neither equation loses its
// formal degree in t (resultant_image: each a polynomial in t1), interpolated in L1 with
// Sylvester's bound (one more value checks it). Then C from its values at L1 = c where Q keeps its
// degree, interpolated with Sylvester's bound on deg_L1 C (one more value checks it). False when
// too few such c exist.
bool condition_crossings_image(const CuspFamily& family, const LimitCrossing& x, ulong p, ulong root, NmodPoly* out) {
  const L1Polynomial& cond = family.equations.condition;
  const int n_cond = cond.t_degree(), n_leg = 2;
  const long N = long(n_cond) * t1_degree(x.leg) + long(n_leg) * t1_degree(cond);
  const long L1_R = long(n_leg) * cond.degree() + long(n_cond) * x.leg.degree();
  const ZwPoly2& Q = family.Q;
  const long dQ = Q.deg2();
  const long bound = N * Q.deg1() + dQ * L1_R;
  const auto cond_im = image_family(cond, p, root, n_cond), leg_im = image_family(x.leg, p, root, n_leg);
  nmod_t mod;
  nmod_init(&mod, p);
  // R(c, t1) at L1_R + 2 values of c.
  std::vector<ulong> rc;
  std::vector<std::vector<ulong>> rv;  // [point][power of t1]
  NmodPoly R(p);
  for (ulong c = 1; long(rc.size()) < L1_R + 2; ++c) {
    if (c >= p || long(c) > 40 * (L1_R + 10)) return false;
    if (!resultant_image(at_L1(cond_im, c, p), at_L1(leg_im, c, p), N, &R)) continue;
    std::vector<ulong> v(size_t(N + 1), 0);
    for (slong k = 0; k < R.get()->length; ++k) v[size_t(k)] = R.get()->coeffs[k];
    rc.push_back(c);
    rv.push_back(std::move(v));
  }
  std::vector<NmodPoly> Rj;  // [power of t1] -> polynomial in L1
  {
    std::vector<ulong> ys(rc.size());
    for (long j = 0; j <= N; ++j) {
      for (size_t k = 0; k < rc.size(); ++k) ys[k] = rv[k][size_t(j)];
      Rj.emplace_back(p);
      nmod_poly_interpolate_nmod_vec_fast(Rj.back().get(), rc.data(), ys.data(), L1_R + 1);
      if (nmod_poly_evaluate_nmod(Rj.back().get(), rc.back()) != ys.back())
        throw std::logic_error("limit crossings: Res_t(condition, P_b) exceeds its Sylvester bound in L1");
    }
  }
  const std::vector<NmodPoly> Q_im = image_mod(Q, p, root);  // [power of t1] -> polynomial in L1
  std::vector<ulong> xs, ys;
  NmodPoly Qc(p), Rc(p);
  for (ulong c = 1; long(xs.size()) < bound + 2; ++c) {
    if (c >= p || long(c) > 4 * bound + 1000) return false;
    if ((c & 255) == 0) stop_point();
    nmod_poly_zero(Qc.get());
    for (long i = 0; i <= dQ && i < long(Q_im.size()); ++i)
      nmod_poly_set_coeff_ui(Qc.get(), i, nmod_poly_evaluate_nmod(Q_im[size_t(i)].get(), c));
    if (nmod_poly_degree(Qc.get()) != dQ) continue;
    nmod_poly_zero(Rc.get());
    for (long j = 0; j <= N; ++j) nmod_poly_set_coeff_ui(Rc.get(), j, nmod_poly_evaluate_nmod(Rj[size_t(j)].get(), c));
    ulong v = 0;
    if (!nmod_poly_is_zero(Rc.get())) {
      v = nmod_poly_resultant(Qc.get(), Rc.get());
      // Res with R's formal degree N: lc(Q)^(N - deg R) Res(Q, R).
      v = nmod_mul(v, nmod_pow_ui(nmod_poly_lead(Qc.get())[0], ulong(N - nmod_poly_degree(Rc.get())), mod), mod);
    }
    xs.push_back(c);
    ys.push_back(v);
  }
  const long n = bound + 1;
  nmod_poly_interpolate_nmod_vec_fast(out->get(), xs.data(), ys.data(), n);
  if (nmod_poly_evaluate_nmod(out->get(), xs[size_t(n)]) != ys[size_t(n)])
    throw std::logic_error("limit crossings: Res_t1(Q, Res_t(condition, P_b)) exceeds its Sylvester bound in L1");
  return true;
}

// G / L1^k with k as large as divides.
ZwPoly without_power_of_L1(const ZwPoly& G) {
  long k = 0;
  while (k <= G.degree() && G.a.coeff(k) == 0 && G.b.coeff(k) == 0) ++k;
  ZwPoly out = G;
  fmpz_poly_shift_right(out.a.get(), G.a.get(), k);
  fmpz_poly_shift_right(out.b.get(), G.b.get(), k);
  return out;
}

ZPoly squarefree_part(const ZPoly& f) {
  ZPoly d = f.derivative(), g, q;
  fmpz_poly_gcd(g.get(), f.get(), d.get());
  if (g.degree() <= 0) return f;
  fmpz_poly_div(q.get(), f.get(), g.get());
  fmpz_poly_primitive_part(q.get(), q.get());
  return q;
}

void reduce(const ZPoly& f, ulong p, NmodPoly* out) {
  NmodPoly r(p);
  fmpz_poly_get_nmod_poly(r.get(), f.get());
  nmod_poly_swap(out->get(), r.get());
}

// The symmetric residue of x modulo m.
void symmetric_mod(fmpz* x, const fmpz* m) {
  Fmpz h;
  fmpz_mod(x, x, m);
  fmpz_fdiv_q_2exp(h.get(), m, 1);
  if (fmpz_cmp(x, h.get()) > 0) fmpz_sub(x, x, m);
}

// One attempt with the split prime q: "" and *out filled when it proves the split, else why not.
std::string split_with(const CuspFamily& family, const LimitCrossing& x, const ZPoly& S, const SplitPrime& q,
                       CrossingFactor* out) {
  const ulong p = q.p;
  if (fmpz_fdiv_ui(S.get()->coeffs + S.degree(), p) == 0) return "the prime divides lc(S)";
  NmodPoly Sp(p);
  reduce(S, p, &Sp);
  if (!nmod_poly_is_squarefree(Sp.get())) return "S is not square-free modulo the prime";
  NmodPoly W(p), minus(p);
  if (!condition_crossings_image(family, x, p, q.plus(), &W)) return "too few points for the condition's resultant";
  if (!family.equations.field.is_rational()) {
    if (!condition_crossings_image(family, x, p, q.minus(), &minus)) return "too few points for the condition's resultant";
    nmod_poly_mul(W.get(), W.get(), minus.get());
  }
  if (nmod_poly_is_zero(W.get())) return "N(C) vanishes modulo the prime";
  // T: the factors of S mod p prime to N(C); F = S / T.
  NmodPoly T(p), g(p), t(p), F(p);
  nmod_poly_make_monic(T.get(), Sp.get());
  for (;;) {
    nmod_poly_gcd(g.get(), T.get(), W.get());
    if (nmod_poly_degree(g.get()) <= 0) break;
    nmod_poly_div(t.get(), T.get(), g.get());
    nmod_poly_swap(t.get(), T.get());
  }
  nmod_poly_make_monic(t.get(), Sp.get());
  nmod_poly_div(F.get(), t.get(), T.get());
  out->prime = p;
  if (nmod_poly_degree(F.get()) <= 0) {
    // gcd(S, N(C)) = 1 modulo p: no root of S is a crossing.
    out->factor = ZPoly();
    out->factor.set_coeff(0, 1);
    out->cofactor_degree = S.degree();
    return "";
  }
  if (nmod_poly_degree(T.get()) <= 0) {
    out->factor = S;  // every factor of S may carry a crossing
    out->cofactor_degree = 0;
    return "";
  }
  // Hensel: S = lc(S) F~ T~ modulo p^e (F~ monic). If f is the primitive factor of S that F comes
  // from, lc(S) F~ = lc(S)/lc(f) f modulo p^e, so its symmetric residues are those integers once p^e
  // exceeds twice them: first tried at p^e about the size of S's coefficients (f's are about as
  // large, lc(S)/lc(f) small), then beyond twice lc(S) 2^deg(S) |S|_2 (Mignotte's bound). The exact
  // division decides.
  Fmpz norm2, height;
  fmpz_poly_2norm(norm2.get(), S.get());
  fmpz_poly_height(height.get(), S.get());
  const slong pbits = slong(FLINT_BIT_COUNT(p)) - 1;
  const slong e_max =
      (slong(fmpz_bits(S.get()->coeffs + S.degree())) + S.degree() + slong(fmpz_bits(norm2.get())) + 2) / pbits + 2;
  const slong e_first = std::min(e_max, (slong(fmpz_bits(height.get())) + S.degree() + 64) / pbits + 2);
  NmodPolyFactor local;
  nmod_poly_factor_insert(local.get(), F.get(), 1);
  nmod_poly_factor_insert(local.get(), T.get(), 1);
  ZPoly Fz;
  bool lifted_factor = false;
  for (slong e : {e_first, e_max}) {
    stop_point();
    FmpzPolyFactor lifted;
    fmpz_poly_hensel_lift_once(lifted.get(), S.get(), local.get(), e);
    Fmpz pe;
    fmpz_set_ui(pe.get(), p);
    fmpz_pow_ui(pe.get(), pe.get(), ulong(e));
    const fmpz_poly_struct* Fl = nullptr;  // the lifted factor that reduces to F
    for (slong i = 0; i < lifted.get()->num; ++i) {
      NmodPoly r(p);
      fmpz_poly_get_nmod_poly(r.get(), lifted.get()->p + i);
      nmod_poly_make_monic(r.get(), r.get());
      if (nmod_poly_equal(r.get(), F.get())) Fl = lifted.get()->p + i;
    }
    if (!Fl) return "the lifted factor was not found";
    ZPoly cand;
    fmpz_poly_scalar_mul_fmpz(cand.get(), Fl, S.get()->coeffs + S.degree());
    for (slong k = 0; k <= cand.degree(); ++k) symmetric_mod(cand.get()->coeffs + k, pe.get());
    _fmpz_poly_normalise(cand.get());
    if (cand.degree() == nmod_poly_degree(F.get())) {
      fmpz_poly_primitive_part(cand.get(), cand.get());
      ZPoly quotient;
      if (fmpz_poly_divides(quotient.get(), S.get(), cand.get())) {
        Fz = cand;
        lifted_factor = true;
        break;
      }
    }
    if (e == e_max) break;
  }
  if (!lifted_factor) return "the part modulo the prime is not a factor over Z";
  ZPoly H;
  if (!fmpz_poly_divides(H.get(), S.get(), Fz.get())) throw std::logic_error("limit crossings: a factor stopped dividing");
  // The proof: H mod p is prime to N(C) mod p, and p does not divide lc(H).
  if (fmpz_fdiv_ui(H.get()->coeffs + H.degree(), p) == 0) return "the prime divides lc(H)";
  NmodPoly Hp(p);
  reduce(H, p, &Hp);
  nmod_poly_gcd(g.get(), Hp.get(), W.get());
  if (nmod_poly_degree(g.get()) > 0) return "the cofactor shares a factor with N(C) modulo the prime";
  out->factor = Fz;
  out->cofactor_degree = H.degree();
  return "";
}

}  // namespace

CrossingFactor crossing_factor(const CuspFamily& family, const LimitCrossing& x, const ZwPoly& G) {
  const auto t0 = SteadyClock::now();
  CrossingFactor out;
  const ZwPoly Gk = without_power_of_L1(G);
  ZPoly S = norm(Gk, family.equations.field);
  out.norm_degree = S.degree();
  if (S.degree() <= 0) {
    out.found = true;
    out.factor.set_coeff(0, 1);
    out.ms = ms_since(t0);
    return out;
  }
  fmpz_poly_primitive_part(S.get(), S.get());
  SplitPrimes primes(family.equations.field, UWORD(1) << 62);
  bool squarefree_taken = false;
  for (int attempt = 0; attempt < 6 && !out.found; ++attempt) {
    stop_point();
    const SplitPrime q = primes.next();
    const std::string why = split_with(family, x, S, q, &out);
    if (why.empty()) {
      out.found = true;
      break;
    }
    out.why = why;
    if (why == "S is not square-free modulo the prime" && !squarefree_taken) {
      S = squarefree_part(S);  // a repeated factor over Z: no prime makes it square-free
      squarefree_taken = true;
    }
  }
  out.ms = ms_since(t0);
  return out;
}

}  // namespace cuspidal
