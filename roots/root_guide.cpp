#include "roots/root_guide.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cuspidal {
namespace {

using C = std::complex<double>;

// The midpoint of a real ball times 2^-shift, rounded to a double (0 below its range).
double scaled_midpoint(const arb_t x, slong shift) {
  arf_t m;
  arf_init(m);
  arf_mul_2exp_si(m, arb_midref(x), -shift);
  const double d = arf_get_d(m, ARF_RND_NEAR);
  arf_clear(m);
  return d;
}

// Bini's start: the upper convex hull of the points (k, log|c_k|); each edge from k_a to k_b
// contributes k_b - k_a points on the circle of radius (|c_ka| / |c_kb|)^(1/(k_b - k_a)),
// the moduli the roots would have if the polynomial were those two terms alone.
bool newton_polygon_start(const std::vector<C>& c, std::vector<C>* z) {
  const int n = int(c.size()) - 1;
  std::vector<int> hull;
  std::vector<double> lg(size_t(n) + 1);
  for (int k = 0; k <= n; ++k) lg[size_t(k)] = c[size_t(k)] == C(0) ? -INFINITY : std::log(std::abs(c[size_t(k)]));
  for (int k = 0; k <= n; ++k) {
    if (std::isinf(lg[size_t(k)])) continue;
    // Pop while the last two and k make a non-right turn (the middle point lies below).
    while (hull.size() >= 2) {
      const int a = hull[hull.size() - 2], b = hull.back();
      const double cross = (lg[size_t(b)] - lg[size_t(a)]) * (k - a) - (lg[size_t(k)] - lg[size_t(a)]) * (b - a);
      if (cross <= 0) hull.pop_back();
      else break;
    }
    hull.push_back(k);
  }
  if (hull.empty() || hull.front() != 0 || hull.back() != n) return false;
  z->clear();
  const double two_pi = 2 * M_PI, sigma = 0.7;
  for (size_t e = 0; e + 1 < hull.size(); ++e) {
    const int a = hull[e], b = hull[e + 1], m = b - a;
    const double log_r = (lg[size_t(a)] - lg[size_t(b)]) / m;
    if (!(std::abs(log_r) < 700)) return false;
    const double r = std::exp(log_r);
    for (int j = 0; j < m; ++j)
      z->push_back(std::polar(r, two_pi * j / m + two_pi * a / n + sigma));
  }
  return int(z->size()) == n;
}

// Aberth's iteration converges cubically once near: well-conditioned polynomials settle in a
// few dozen sweeps. One that has not settled by then is ill-conditioned for double precision,
// and its unsettled approximations are still starting points.
constexpr int kMaxSweeps = 60;

// p(x)/p'(x), evaluated on the reversed polynomial when |x| > 1 so that no power of x is
// formed: p(x) = x^n q(1/x) gives p/p' = x q / (n q - y q') with y = 1/x. *at_noise: the
// value is within the rounding error of Horner's rule (Bini's stopping test), so that
// iterating further cannot improve x.
C newton_correction(const std::vector<C>& c, C x, bool* at_noise) {
  const int n = int(c.size()) - 1;
  const double noise = 4 * (n + 1) * std::numeric_limits<double>::epsilon();
  if (std::abs(x) <= 1) {
    const double ax = std::abs(x);
    C p = c[size_t(n)], dp = 0;
    double bound = std::abs(c[size_t(n)]);
    for (int k = n - 1; k >= 0; --k) {
      dp = dp * x + p;
      p = p * x + c[size_t(k)];
      bound = bound * ax + std::abs(c[size_t(k)]);
    }
    *at_noise = std::abs(p) <= noise * bound;
    return p / dp;
  }
  const C y = 1.0 / x;
  const double ay = std::abs(y);
  C q = c[0], dq = 0;
  double bound = std::abs(c[0]);
  for (int k = 1; k <= n; ++k) {
    dq = dq * y + q;
    q = q * y + c[size_t(k)];
    bound = bound * ay + std::abs(c[size_t(k)]);
  }
  *at_noise = std::abs(q) <= noise * bound;
  return x * q / (double(n) * q - y * dq);
}

bool finite(C x) { return std::isfinite(x.real()) && std::isfinite(x.imag()); }

}  // namespace

bool approximate_roots(const AcbPoly& p, std::vector<C>* roots) {
  roots->clear();
  const slong n = acb_poly_degree(p.get());
  if (n <= 0) return n == 0;
  // One power of two for all coefficients: the largest becomes about 1.
  slong top = WORD_MIN;
  for (slong k = 0; k <= n; ++k) {
    const acb_srcptr ck = acb_poly_get_coeff_ptr(p.get(), k);
    for (const arb_srcptr part : {acb_realref(ck), acb_imagref(ck)})
      if (!arf_is_zero(arb_midref(part))) {
        if (!arf_is_finite(arb_midref(part))) return false;
        top = std::max(top, slong(arf_abs_bound_lt_2exp_si(arb_midref(part))));
      }
  }
  if (top == WORD_MIN) return false;
  std::vector<C> c(size_t(n) + 1);
  for (slong k = 0; k <= n; ++k) {
    const acb_srcptr ck = acb_poly_get_coeff_ptr(p.get(), k);
    c[size_t(k)] = C(scaled_midpoint(acb_realref(ck), top), scaled_midpoint(acb_imagref(ck), top));
  }
  if (c[size_t(n)] == C(0)) return false;
  // A root at 0 (t = 0 is a common case): guide it as 0 and iterate on the rest.
  const bool zero_root = c[0] == C(0);
  if (zero_root) {
    c.erase(c.begin());
    if (c[0] == C(0)) return false;
  }
  const slong m = slong(c.size()) - 1;
  std::vector<C> z;
  if (m > 0 && !newton_polygon_start(c, &z)) return false;
  // Aberth-Ehrlich, Gauss-Seidel style (each update used at once). A root stops moving when
  // its value is at Horner's rounding level or its correction at the rounding level of its
  // modulus; after the sweeps allowed, unsettled roots are still usable starting points.
  const double tol = 8 * std::numeric_limits<double>::epsilon();
  std::vector<bool> settled(size_t(m), false);
  int open = int(m);
  for (int it = 0; it < kMaxSweeps && open > 0; ++it) {
    for (slong i = 0; i < m; ++i) {
      if (settled[size_t(i)]) continue;
      bool at_noise = false;
      const C N = newton_correction(c, z[size_t(i)], &at_noise);
      C s = 0;
      for (slong j = 0; j < m; ++j)
        if (j != i) s += 1.0 / (z[size_t(i)] - z[size_t(j)]);
      const C w = N / (1.0 - N * s);
      if (!finite(w)) return false;
      z[size_t(i)] -= w;
      if (at_noise || std::abs(w) <= tol * std::abs(z[size_t(i)])) {
        settled[size_t(i)] = true;
        --open;
      }
    }
  }
  if (zero_root) z.push_back(0);
  // Arb's Durand-Kerner divides by differences of the starting points: they must be distinct.
  for (slong i = 0; i < n; ++i)
    for (slong j = i + 1; j < n; ++j)
      if (std::abs(z[size_t(i)] - z[size_t(j)]) <= 64 * tol * std::max(std::abs(z[size_t(i)]), std::abs(z[size_t(j)])))
        return false;
  *roots = std::move(z);
  return true;
}

}  // namespace cuspidal
