#include "elimination/resultant.hpp"

#include <flint/fmpz_poly.h>
#include <flint/nmod_poly.h>
#include <flint/nmod_vec.h>
#include <flint/ulong_extras.h>

#include <algorithm>
#include <array>
#include <stdexcept>
#include <vector>

#include "algebra/parallel.hpp"
#include "elimination/modular.hpp"

namespace cuspidal {
namespace {

// |f_j(z)| <= sum |a| + |b| ceil(sqrt D) for |z| = 1, per t-coefficient f_j.
std::vector<mpz_class> one_norms_in_t(const ZwPoly2& f, const mpz_class& sqrtD_ceil) {
  const int dt = f.deg2();
  std::vector<mpz_class> n(dt + 1);
  for (int j = 0; j <= dt; ++j) {
    mpz_class s = 0;
    for (int i = 0; i <= f.deg1(); ++i) s += abs(f.a.get(i, j)) + abs(f.b.get(i, j)) * sqrtD_ceil;
    n[j] = s;
  }
  return n;
}

mpz_class sum_of_squares(const std::vector<mpz_class>& v) {
  mpz_class s = 0;
  for (const auto& x : v) s += x * x;
  return s;
}

// p(x) mod p by Horner with the inline reduction (FLINT's evaluation calls a double-word
// reduction function per coefficient, which was a tenth of a slice).
inline ulong horner(const ulong* c, slong len, ulong x, nmod_t mod) {
  ulong r = 0;
  for (slong i = len - 1; i >= 0; --i) r = nmod_add(nmod_mul(r, x, mod), c[i], mod);
  return r;
}

// Inverts every entry of v in place with one modular inverse (Montgomery's trick); the
// entries must be nonzero.
void batch_invert(std::vector<ulong>* v, nmod_t mod) {
  const size_t k = v->size();
  if (k == 0) return;
  std::vector<ulong> prefix(k);
  prefix[0] = (*v)[0];
  for (size_t i = 1; i < k; ++i) prefix[i] = nmod_mul(prefix[i - 1], (*v)[i], mod);
  ulong inv = n_invmod(prefix[k - 1], mod.n);
  for (size_t i = k - 1; i > 0; --i) {
    const ulong vi = (*v)[i];
    (*v)[i] = nmod_mul(inv, prefix[i - 1], mod);
    inv = nmod_mul(inv, vi, mod);
  }
  (*v)[0] = inv;
}

}  // namespace

// Res(A, B) for many points at once, deg A = a >= deg B = b >= 1 at every point, by the
// Euclidean algorithm run in lockstep: Res(A, B) = (-1)^(deg A deg B) lc(B)^(deg A - deg R)
// Res(B, R) with R = A mod B. While every point's remainder has the generic degree (one less
// than its divisor) the leading coefficients of all points are inverted together, one modular
// inverse per step instead of one per point (the inverses were most of a slice's resultant
// time); a point whose remainder drops further is finished by FLINT's resultant on its own.
// A[k], B[k]: the coefficient vectors of point k (lowest first), consumed.
void lockstep_resultants(std::vector<std::vector<ulong>>* A, std::vector<std::vector<ulong>>* B, nmod_t mod,
                         std::vector<ulong>* out) {
  const size_t K = A->size();
  out->assign(K, 1);
  std::vector<char> active(K, 1);
  std::vector<ulong> inv(K);
  std::vector<size_t> live;
  std::vector<ulong> lc;
  auto finish_alone = [&](size_t k) {
    // Res(A, B) * (factor so far): FLINT on the point's current pair.
    const auto& a = (*A)[k];
    const auto& b = (*B)[k];
    ulong r = _nmod_poly_resultant(a.data(), slong(a.size()), b.data(), slong(b.size()), mod);
    (*out)[k] = nmod_mul((*out)[k], r, mod);
    active[k] = 0;
  };
  for (;;) {
    live.clear();
    for (size_t k = 0; k < K; ++k)
      if (active[k]) live.push_back(k);
    if (live.empty()) return;
    const size_t da = (*A)[live[0]].size() - 1, db = (*B)[live[0]].size() - 1;
    if (db == 0) {
      // Res(A, c) = c^deg A.
      for (size_t k : live) {
        (*out)[k] = nmod_mul((*out)[k], nmod_pow_ui((*B)[k][0], da, mod), mod);
        active[k] = 0;
      }
      return;
    }
    lc.resize(live.size());
    for (size_t i = 0; i < live.size(); ++i) lc[i] = (*B)[live[i]][db];
    batch_invert(&lc, mod);
    for (size_t i = 0; i < live.size(); ++i) {
      const size_t k = live[i];
      std::vector<ulong>& a = (*A)[k];
      const std::vector<ulong>& b = (*B)[k];
      // a <- a mod b (schoolbook: b is short).
      // (The top coefficient itself cancels and is dropped, so its update is skipped.)
      for (size_t top = da; top + 1 > db; --top) {
        const ulong q = nmod_mul(a[top], lc[i], mod);
        if (q != 0) {
          ulong* at = a.data() + (top - db);
          for (size_t j = 0; j < db; ++j) at[j] = nmod_sub(at[j], nmod_mul(q, b[j], mod), mod);
        }
        if (top == db) break;
      }
      a.resize(db);  // the remainder, formal degree db - 1
      const ulong lcb = b[db];
      if (a.back() == 0) {
        // Not the generic degree (or R = 0): this point goes on alone. Res(A, B) with deg A = da
        // and R of true degree r: factor (-1)^(da db) lc(B)^(da - r) Res(B, R), R = 0 gives 0.
        size_t r = a.size();
        while (r > 0 && a[r - 1] == 0) --r;
        if (r == 0) {
          (*out)[k] = 0;
          active[k] = 0;
          continue;
        }
        a.resize(r);
        ulong f = nmod_pow_ui(lcb, da - (r - 1), mod);
        if ((da * db) % 2 == 1) f = nmod_neg(f, mod);
        (*out)[k] = nmod_mul((*out)[k], f, mod);
        std::swap((*A)[k], (*B)[k]);  // now A = B (degree db), B = R
        finish_alone(k);
        continue;
      }
      ulong f = nmod_pow_ui(lcb, da - (db - 1), mod);
      if ((da * db) % 2 == 1) f = nmod_neg(f, mod);
      (*out)[k] = nmod_mul((*out)[k], f, mod);
      std::swap((*A)[k], (*B)[k]);  // A = B, B = R
    }
  }
}

namespace {

// Values of Res_t at the points, or false if a leading coefficient vanishes at one of them.
bool resultant_values(const std::vector<NmodPoly>& f, const std::vector<NmodPoly>& g,
                      const std::vector<ulong>& xs, ulong p, std::vector<ulong>* values) {
  // Raw coefficient arrays: this loop is the hot path.
  const int m = int(f.size()) - 1, n = int(g.size()) - 1;
  nmod_t mod;
  nmod_init(&mod, p);
  values->resize(xs.size());
  // Res(f, g) = (-1)^(m n) Res(g, f): the longer polynomial first.
  const bool swap = m < n;
  const bool negate = swap && (long(m) * n) % 2 == 1;
  const std::vector<NmodPoly>& big = swap ? g : f;
  const std::vector<NmodPoly>& small = swap ? f : g;
  const int a = swap ? n : m, b = swap ? m : n;
  std::vector<std::vector<ulong>> A(xs.size(), std::vector<ulong>(a + 1)), B(xs.size(), std::vector<ulong>(b + 1));
  for (size_t k = 0; k < xs.size(); ++k) {
    for (int j = 0; j <= a; ++j) A[k][j] = horner(big[j].get()->coeffs, big[j].get()->length, xs[k], mod);
    for (int j = 0; j <= b; ++j) B[k][j] = horner(small[j].get()->coeffs, small[j].get()->length, xs[k], mod);
    if (A[k][a] == 0 || B[k][b] == 0) return false;
  }
  if (b == 0) {
    for (size_t k = 0; k < xs.size(); ++k) (*values)[k] = a == 0 ? 1 : nmod_pow_ui(B[k][0], ulong(a), mod);
  } else {
    lockstep_resultants(&A, &B, mod, values);
  }
  if (negate)
    for (auto& v : *values) v = nmod_neg(v, mod);
  return true;
}

}  // namespace

bool resultant_image(const std::vector<NmodPoly>& f, const std::vector<NmodPoly>& g, long N, NmodPoly* out) {
  const ulong p = f.back().get()->mod.n;
  const int m = int(f.size()) - 1, n = int(g.size()) - 1;
  if (nmod_poly_is_zero(f[m].get()) || nmod_poly_is_zero(g[n].get())) return false;
  std::vector<ulong> xs, values;
  for (ulong x = 1; long(xs.size()) <= N; ++x) {
    if (x >= p || x > ulong(40 * (N + 10))) return false;
    if (nmod_poly_evaluate_nmod(f[m].get(), x) != 0 && nmod_poly_evaluate_nmod(g[n].get(), x) != 0) xs.push_back(x);
  }
  if (!resultant_values(f, g, xs, p, &values)) return false;
  nmod_poly_interpolate_nmod_vec_fast(out->get(), xs.data(), values.data(), long(xs.size()));
  return true;
}

long resultant_bound_bits(const ZwPoly2& f, const ZwPoly2& g, const QuadraticField& K) {
  mpz_class r;  // ceil(sqrt D) bounds |w| (w = 1 stands in for K = Q, where every b part is zero)
  mpz_sqrt(r.get_mpz_t(), K.D().get_mpz_t());
  r += 1;
  const mpz_class sf = sum_of_squares(one_norms_in_t(f, r)), sg = sum_of_squares(one_norms_in_t(g, r));
  const int m = f.deg2(), n = g.deg2();
  mpz_class b2;  // bound^2 = sf^n sg^m
  mpz_class x, y;
  mpz_pow_ui(x.get_mpz_t(), sf.get_mpz_t(), n);
  mpz_pow_ui(y.get_mpz_t(), sg.get_mpz_t(), m);
  b2 = x * y;
  return long(mpz_sizeinbase(b2.get_mpz_t(), 2) / 2 + 2);
}

namespace {

// The images of Res_t(f, g) (a and b parts) modulo one prime.
struct PrimeImage {
  std::vector<ulong> a, b;  // coefficient vectors
};

// One part of one coefficient polynomial (in t1) mod p, split into its even and odd
// coefficients: c(+-u) = E(u^2) +- u O(u^2), each a dot product with the powers of u^2, which
// FLINT sums with one reduction per dot product instead of one per Horner step.
struct SplitPoly {
  std::vector<ulong> even, odd;
};

// f mod p as its a part and b part (f = a + b w), one polynomial in t1 per power of t.
struct PartsMod {
  std::vector<SplitPoly> a, b;
  size_t half = 0;  // the longest even or odd part
};

PartsMod parts_mod(const ZwPoly2& f, ulong p, bool rational) {
  PartsMod r;
  const int dt = f.deg2(), d1 = f.deg1();
  auto split = [&](const IntPoly2& part, int j) {
    SplitPoly s;
    s.even.assign(size_t(d1 + 2) / 2, 0);
    s.odd.assign(size_t(d1 + 1) / 2, 0);
    if (j > part.deg2()) return s;
    for (int i = 0; i <= std::min(d1, part.deg1()); ++i)
      (i % 2 ? s.odd : s.even)[size_t(i / 2)] = mpz_fdiv_ui(part.at(i, j).get_mpz_t(), p);
    return s;
  };
  for (int j = 0; j <= dt; ++j) {
    r.a.push_back(split(f.a, j));
    if (!rational) r.b.push_back(split(f.b, j));
  }
  r.half = size_t(d1 + 2) / 2;
  return r;
}

// The powers 1, u^2, u^4, ... of a point pair, shared by every coefficient polynomial.
struct PointPowers {
  ulong u = 0;
  std::vector<ulong> of_u2;
};

// Products summed exactly in 128 bits, reduced once per 8 of them: 8 p^2 < 2^128 for the
// primes of resultant_in_t (just above 2^62; the caller checks p < 2^62 + 2^60), and
// NMOD2_RED2 takes any 128-bit value.
constexpr ulong kDotPrimeLimit = (UWORD(1) << 62) + (UWORD(1) << 60);
inline ulong dot(const std::vector<ulong>& c, const PointPowers& pw, nmod_t mod) {
  ulong r = 0;
  const size_t n = c.size();
  for (size_t k0 = 0; k0 < n; k0 += 8) {
    unsigned __int128 acc = 0;
    for (size_t k = k0; k < std::min(n, k0 + 8); ++k) acc += (unsigned __int128)c[k] * pw.of_u2[k];
    ulong part;
    NMOD2_RED2(part, ulong(acc >> 64), ulong(acc), mod);
    r = nmod_add(r, part, mod);
  }
  return r;
}

// The coefficient vectors in t of f at t1 = u and t1 = -u, in both embeddings w -> +-root:
// out[0] = (+root, u), out[1] = (+root, -u), out[2] = (-root, u), out[3] = (-root, -u). One
// evaluation of each part serves the two points and the two embeddings.
void coefficients_at_pm(const PartsMod& f, const PointPowers& pw, ulong root, bool rational, nmod_t mod,
                        std::array<std::vector<ulong>, 4>* out) {
  const size_t m = f.a.size();
  for (auto& v : *out) v.resize(m);
  for (size_t j = 0; j < m; ++j) {
    const ulong ae = dot(f.a[j].even, pw, mod), ao = nmod_mul(pw.u, dot(f.a[j].odd, pw, mod), mod);
    const ulong ap = nmod_add(ae, ao, mod), am = nmod_sub(ae, ao, mod);
    if (rational) {
      (*out)[0][j] = ap;
      (*out)[1][j] = am;
      continue;
    }
    const ulong be = dot(f.b[j].even, pw, mod), bo = nmod_mul(pw.u, dot(f.b[j].odd, pw, mod), mod);
    const ulong rbp = nmod_mul(root, nmod_add(be, bo, mod), mod), rbm = nmod_mul(root, nmod_sub(be, bo, mod), mod);
    (*out)[0][j] = nmod_add(ap, rbp, mod);
    (*out)[1][j] = nmod_add(am, rbm, mod);
    (*out)[2][j] = nmod_sub(ap, rbp, mod);
    (*out)[3][j] = nmod_sub(am, rbm, mod);
  }
}

// Points +-1, +-2, ... (a pair is skipped when a leading coefficient vanishes at either point in
// either embedding, so no degree drop changes the Sylvester resultant), at least N + 1 of them.
// False for an unlucky prime (too few such points).
bool image_of_resultant(const SplitPrime& q, const ZwPoly2& f, const ZwPoly2& g, long N, bool rational,
                        PrimeImage* out) {
  const ulong p = q.p, root = q.root;
  if (p >= kDotPrimeLimit) throw std::logic_error("image_of_resultant: a prime beyond the range of dot()");
  nmod_t mod;
  nmod_init(&mod, p);
  const PartsMod fp = parts_mod(f, p, rational), gp = parts_mod(g, p, rational);
  const int m = f.deg2(), n = g.deg2();
  // Res(f, g) = (-1)^(m n) Res(g, f): the longer polynomial first.
  const bool swap = m < n;
  const bool negate = swap && (long(m) * n) % 2 == 1;
  const PartsMod& big = swap ? gp : fp;
  const PartsMod& small = swap ? fp : gp;
  const int E = rational ? 1 : 2;  // embeddings
  std::vector<ulong> xs;
  std::vector<std::vector<ulong>> A[2], B[2];  // per embedding, per point
  std::array<std::vector<ulong>, 4> ca, cb;
  PointPowers pw;
  const size_t powers = std::max<size_t>(1, std::max(big.half, small.half));
  pw.of_u2.resize(powers);
  for (ulong u = 1; long(xs.size()) <= N; ++u) {
    if (u > ulong(40 * (N + 10)) || 2 * u >= p) return false;
    pw.u = u;
    const ulong u2 = nmod_mul(u, u, mod);
    pw.of_u2[0] = 1;
    for (size_t k = 1; k < powers; ++k) pw.of_u2[k] = nmod_mul(pw.of_u2[k - 1], u2, mod);
    coefficients_at_pm(big, pw, root, rational, mod, &ca);
    coefficients_at_pm(small, pw, root, rational, mod, &cb);
    bool good = true;
    for (int k = 0; k < 2 * E; ++k) good = good && ca[k].back() != 0 && cb[k].back() != 0;
    if (!good) continue;
    xs.push_back(u);
    xs.push_back(p - u);
    for (int e = 0; e < E; ++e)
      for (int side = 0; side < 2; ++side) {
        A[e].push_back(std::move(ca[2 * e + side]));
        B[e].push_back(std::move(cb[2 * e + side]));
      }
  }
  std::vector<ulong> v[2];
  for (int e = 0; e < E; ++e) {
    const int a = int(A[e][0].size()) - 1, b = int(B[e][0].size()) - 1;
    if (b == 0) {
      v[e].resize(xs.size());
      for (size_t k = 0; k < xs.size(); ++k) v[e][k] = a == 0 ? 1 : nmod_pow_ui(B[e][k][0], ulong(a), mod);
    } else {
      lockstep_resultants(&A[e], &B[e], mod, &v[e]);
    }
    if (negate)
      for (auto& x : v[e]) x = nmod_neg(x, mod);
  }
  // The a and b parts from the two embeddings, then each split into its even and odd parts
  // from the values at +-u: R(t1) = E(t1^2) + t1 O(t1^2), interpolated at the M points u^2
  // with one subproduct tree for the four interpolations.
  const size_t M = xs.size() / 2;
  std::vector<ulong> va(xs.size()), vb(rational ? 0 : xs.size());
  if (rational) {
    va = v[0];
  } else {
    const PartsFromEmbeddings parts(q);
    for (size_t k = 0; k < xs.size(); ++k) {
      va[k] = parts.a(v[0][k], v[1][k]);
      vb[k] = parts.b(v[0][k], v[1][k]);
    }
  }
  std::vector<ulong> squares(M), inv2u(M);
  for (size_t k = 0; k < M; ++k) {
    squares[k] = nmod_mul(xs[2 * k], xs[2 * k], mod);
    inv2u[k] = nmod_add(xs[2 * k], xs[2 * k], mod);
  }
  batch_invert(&inv2u, mod);
  const ulong half = n_invmod(2, p);
  struct Tree {  // freed on every path, a bad_alloc included
    mp_ptr* t;
    slong n;
    ~Tree() { _nmod_poly_tree_free(t, n); }
  } owner{_nmod_poly_tree_alloc(slong(M)), slong(M)};
  mp_ptr* tree = owner.t;
  _nmod_poly_tree_build(tree, squares.data(), slong(M), mod);
  std::vector<ulong> weights(M);
  _nmod_poly_interpolation_weights(weights.data(), tree, slong(M), mod);
  auto interpolate = [&](const std::vector<ulong>& vals, std::vector<ulong>* coeffs) {
    std::vector<ulong> e(M), o(M), pe(M), po(M);
    for (size_t k = 0; k < M; ++k) {
      e[k] = nmod_mul(nmod_add(vals[2 * k], vals[2 * k + 1], mod), half, mod);
      o[k] = nmod_mul(nmod_sub(vals[2 * k], vals[2 * k + 1], mod), inv2u[k], mod);
    }
    _nmod_poly_interpolate_nmod_vec_fast_precomp(pe.data(), e.data(), tree, weights.data(), slong(M), mod);
    _nmod_poly_interpolate_nmod_vec_fast_precomp(po.data(), o.data(), tree, weights.data(), slong(M), mod);
    coeffs->assign(2 * M, 0);
    for (size_t k = 0; k < M; ++k) {
      (*coeffs)[2 * k] = pe[k];
      (*coeffs)[2 * k + 1] = po[k];
    }
    while (!coeffs->empty() && coeffs->back() == 0) coeffs->pop_back();
  };
  interpolate(va, &out->a);
  if (!rational) interpolate(vb, &out->b);
  else out->b.clear();
  return true;
}

}  // namespace

ZwPoly resultant_in_t(const ZwPoly2& f_in, const ZwPoly2& g_in, const QuadraticField& K, ResultantStats* stats,
                      int threads) {
  const bool rational = K.is_rational();
  // Exact degrees: a nominal leading coefficient that is zero would never be found nonzero.
  ZwPoly2 f = f_in, g = g_in;
  f.trim();
  g.trim();
  const int m = f.deg2(), n = g.deg2();
  if (m < 0 || n < 0) throw std::logic_error("resultant_in_t: zero polynomial");
  const long N = long(m) * g.deg1() + long(n) * f.deg1();  // degree bound in t1
  const long bound_bits = resultant_bound_bits(f, g, K) + 1;  // sign

  // The primes (those just above 2^62, within the range of dot()) computed in parallel,
  // combined in order.
  SplitPrimes primes(K, UWORD(1) << 62);
  const BoundedImages<PrimeImage> good = images_for_bound<PrimeImage>(
      bound_bits, &primes, threads,
      [&](const SplitPrime& q, PrimeImage* im) { return image_of_resultant(q, f, g, N, rational, im); });
  std::vector<const std::vector<ulong>*> a_images, b_images;
  for (const auto& im : good.images) {
    a_images.push_back(&im.a);
    b_images.push_back(&im.b);
  }
  ZwPoly R;
  parallel_for(threads, rational ? 1 : 2, [&](size_t part) {
    (part == 0 ? R.a : R.b) = combine_images(part == 0 ? a_images : b_images, good.primes);
  });
  if (stats) {
    stats->primes = int(good.primes.size());
    stats->points = int(N + 1);
    stats->bound_bits = bound_bits;
  }
  return R;
}

}  // namespace cuspidal
