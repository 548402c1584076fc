#include "elimination/resultant.hpp"

#include <flint/fmpz_poly.h>
#include <flint/nmod_poly.h>
#include <flint/nmod_vec.h>
#include <flint/ulong_extras.h>

#include <stdexcept>
#include <thread>
#include <vector>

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

}  // namespace

std::vector<NmodPoly> image_mod(const ZwPoly2& f, ulong p, ulong root) {
  const int dt = f.deg2(), d1 = f.deg1();
  std::vector<NmodPoly> out;
  out.reserve(dt + 1);
  nmod_t mod;
  nmod_init(&mod, p);
  for (int j = 0; j <= dt; ++j) {
    out.emplace_back(p);
    for (int i = 0; i <= d1; ++i) {
      ulong a = mpz_fdiv_ui(f.a.get(i, j).get_mpz_t(), p);
      ulong b = mpz_fdiv_ui(f.b.get(i, j).get_mpz_t(), p);
      ulong v = nmod_add(a, nmod_mul(b, root, mod), mod);
      if (v) nmod_poly_set_coeff_ui(out[j].get(), i, v);
    }
  }
  return out;
}

namespace {

// Values of Res_t at the points, or false if a leading coefficient vanishes at one of them.
bool resultant_values(const std::vector<NmodPoly>& f, const std::vector<NmodPoly>& g,
                      const std::vector<ulong>& xs, ulong p, std::vector<ulong>* values) {
  // Raw coefficient arrays and FLINT's underscore resultant: this loop is the hot path.
  const int m = int(f.size()) - 1, n = int(g.size()) - 1;
  nmod_t mod;
  nmod_init(&mod, p);
  std::vector<ulong> fu(m + 1), gu(n + 1);
  values->resize(xs.size());
  // Res(f, g) = (-1)^(m n) Res(g, f); FLINT wants the longer polynomial first.
  const bool swap = m < n;
  const bool negate = swap && (long(m) * n) % 2 == 1;
  for (size_t k = 0; k < xs.size(); ++k) {
    for (int j = 0; j <= m; ++j) fu[j] = _nmod_poly_evaluate_nmod(f[j].get()->coeffs, f[j].get()->length, xs[k], mod);
    for (int j = 0; j <= n; ++j) gu[j] = _nmod_poly_evaluate_nmod(g[j].get()->coeffs, g[j].get()->length, xs[k], mod);
    if (fu[m] == 0 || gu[n] == 0) return false;
    ulong r;
    if (m == 0 && n == 0) r = 1;
    else if (m == 0) r = nmod_pow_ui(fu[0], ulong(n), mod);
    else if (n == 0) r = nmod_pow_ui(gu[0], ulong(m), mod);
    else if (swap) r = _nmod_poly_resultant(gu.data(), n + 1, fu.data(), m + 1, mod);
    else r = _nmod_poly_resultant(fu.data(), m + 1, gu.data(), n + 1, mod);
    (*values)[k] = negate ? nmod_neg(r, mod) : r;
  }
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

// The images of Res_t(f, g) (a and b parts) modulo one prime, or false for an unlucky prime.
struct PrimeImage {
  ulong p = 0, root = 0;
  bool ok = false;
  std::vector<ulong> a, b;  // coefficient vectors
};

void image_of_resultant(const ZwPoly2& f, const ZwPoly2& g, long N, bool rational, PrimeImage* out) {
  const ulong p = out->p, root = out->root;
  const int m = f.deg2(), n = g.deg2();
  const auto fp = image_mod(f, p, root), gp = image_mod(g, p, root);
  std::vector<NmodPoly> fm, gm;
  if (!rational) {
    fm = image_mod(f, p, p - root);
    gm = image_mod(g, p, p - root);
  }
  // Points 1, 2, ... skipping those where a leading coefficient vanishes.
  bool ok = true;
  std::vector<ulong> xs, vplus, vminus;
  for (ulong x = 1; long(xs.size()) <= N; ++x) {
    if (x > ulong(40 * (N + 10))) { ok = false; break; }
    bool good = nmod_poly_evaluate_nmod(fp[m].get(), x) != 0 && nmod_poly_evaluate_nmod(gp[n].get(), x) != 0;
    if (good && !rational)
      good = nmod_poly_evaluate_nmod(fm[m].get(), x) != 0 && nmod_poly_evaluate_nmod(gm[n].get(), x) != 0;
    if (good) xs.push_back(x);
  }
  if (ok) ok = resultant_values(fp, gp, xs, p, &vplus);
  if (ok && !rational) ok = resultant_values(fm, gm, xs, p, &vminus);
  if (ok) {
    NmodPoly ia(p), ib(p);
    if (rational) {
      nmod_poly_interpolate_nmod_vec_fast(ia.get(), xs.data(), vplus.data(), long(xs.size()));
    } else {
      nmod_t mod;
      nmod_init(&mod, p);
      std::vector<ulong> va(xs.size()), vb(xs.size());
      const ulong half = n_invmod(2, p), inv2root = n_invmod(nmod_mul(2, root, mod), p);
      for (size_t k = 0; k < xs.size(); ++k) {
        va[k] = nmod_mul(nmod_add(vplus[k], vminus[k], mod), half, mod);
        vb[k] = nmod_mul(nmod_sub(vplus[k], vminus[k], mod), inv2root, mod);
      }
      nmod_poly_interpolate_nmod_vec_fast(ia.get(), xs.data(), va.data(), long(xs.size()));
      nmod_poly_interpolate_nmod_vec_fast(ib.get(), xs.data(), vb.data(), long(xs.size()));
    }
    out->a.assign(ia.get()->coeffs, ia.get()->coeffs + ia.get()->length);
    out->b.assign(ib.get()->coeffs, ib.get()->coeffs + ib.get()->length);
  }
  out->ok = ok;
}

void crt_accumulate(ZPoly* acc, const Fmpz& modulus, const std::vector<ulong>& image, ulong p, bool first) {
  NmodPoly x(p);
  for (size_t k = 0; k < image.size(); ++k) nmod_poly_set_coeff_ui(x.get(), slong(k), image[k]);
  if (first) fmpz_poly_set_nmod_poly(acc->get(), x.get());  // symmetric residues
  else fmpz_poly_CRT_ui(acc->get(), acc->get(), modulus.get(), x.get(), 1);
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

  ZwPoly R;  // accumulated by CRT over the primes
  Fmpz modulus;
  fmpz_one(modulus.get());
  int primes = 0;
  ulong p = (UWORD(1) << 62);
  threads = std::max(1, threads);
  while (long(fmpz_bits(modulus.get())) <= bound_bits) {
    // The primes still needed (each adds 62 bits), computed in parallel, combined in order.
    const long missing = (bound_bits - long(fmpz_bits(modulus.get()))) / 62 + 1;
    std::vector<PrimeImage> batch;
    while (long(batch.size()) < missing) {
      p = n_nextprime(p, 1);
      ulong root = 0;
      if (!rational) {
        const ulong Dp = mpz_fdiv_ui(K.D().get_mpz_t(), p);
        if (Dp == 0) continue;
        root = n_sqrtmod(Dp, p);
        if (root == 0) continue;  // D is not a square mod p
      }
      PrimeImage im;
      im.p = p;
      im.root = root;
      batch.push_back(std::move(im));
    }
    if (threads == 1 || batch.size() == 1) {
      for (auto& im : batch) image_of_resultant(f, g, N, rational, &im);
    } else {
      std::vector<std::thread> pool;
      const size_t T = std::min<size_t>(size_t(threads), batch.size());
      for (size_t t = 0; t < T; ++t)
        pool.emplace_back([&, t] {
          for (size_t k = t; k < batch.size(); k += T) image_of_resultant(f, g, N, rational, &batch[k]);
        });
      for (auto& th : pool) th.join();
    }
    for (const auto& im : batch) {
      if (!im.ok) continue;
      crt_accumulate(&R.a, modulus, im.a, im.p, primes == 0);
      if (!rational) crt_accumulate(&R.b, modulus, im.b, im.p, primes == 0);
      fmpz_mul_ui(modulus.get(), modulus.get(), im.p);
      ++primes;
    }
  }
  if (stats) {
    stats->primes = primes;
    stats->points = int(N + 1);
    stats->bound_bits = bound_bits;
  }
  return R;
}

}  // namespace cuspidal
