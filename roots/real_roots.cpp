#include "roots/real_roots.hpp"

#include <flint/fmpq.h>
#include <flint/fmpz_poly_factor.h>
#include <flint/nmod_poly.h>
#include <flint/ulong_extras.h>

#include <algorithm>
#include <sstream>
#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>

#include "algebra/owners.hpp"
#include "algebra/parallel.hpp"
#include "algebra/stop.hpp"
#include "roots/arb_util.hpp"
#include "roots/precision.hpp"
#include "roots/univariate_kernel.hpp"

#include <arb.h>

namespace cuspidal {
namespace {

mpq_class pow10(long e) {
  mpz_class t;
  mpz_ui_pow_ui(t.get_mpz_t(), 10, (unsigned long)std::labs(e));
  return e >= 0 ? mpq_class(t) : mpq_class(mpz_class(1), t);
}

mpz_class floor_q(const mpq_class& x) {
  mpz_class r;
  mpz_fdiv_q(r.get_mpz_t(), x.get_num_mpz_t(), x.get_den_mpz_t());
  return r;
}
mpz_class ceil_q(const mpq_class& x) {
  mpz_class r;
  mpz_cdiv_q(r.get_mpz_t(), x.get_num_mpz_t(), x.get_den_mpz_t());
  return r;
}

// The largest e with 10^e <= x (x > 0).
long floor_log10(const mpq_class& x) {
  long e = long(mpz_sizeinbase(x.get_num_mpz_t(), 10)) - long(mpz_sizeinbase(x.get_den_mpz_t(), 10));
  while (pow10(e) > x) --e;
  while (pow10(e + 1) <= x) ++e;
  return e;
}

// Square-free parts of f, with its factor x (the root 0) removed.
ZPoly squarefree_without_zero(const ZPoly& f) {
  ZPoly g = f;
  while (!g.is_zero() && g.degree() > 0 && g.coeff(0) == 0) {
    ZPoly q;
    fmpz_poly_shift_right(q.get(), g.get(), 1);
    g = q;
  }
  if (g.degree() <= 0) return ZPoly();
  FmpzPolyFactor fac;
  fmpz_poly_factor_squarefree(fac.get(), g.get());
  ZPoly out;
  out.set_coeff(0, 1);
  for (slong i = 0; i < fac.get()->num; ++i) {
    ZPoly p;
    fmpz_poly_set(p.get(), fac.get()->p + i);
    out = out * p;
  }
  fmpz_poly_primitive_part(out.get(), out.get());
  return out;
}

ZPoly exact_quotient(const ZPoly& a, const ZPoly& b) {
  ZPoly q;
  if (!a.divisible_by(b, &q)) throw std::logic_error("real roots: inexact division in the coprime basis");
  return q;
}

struct Element {
  ZPoly f;
  std::set<int> of;
};

// Square-free, pairwise coprime polynomials with the same roots as the inputs.
std::vector<Element> coprime_basis(const std::vector<ZPoly>& polys) {
  std::vector<Element> basis;
  for (size_t i = 0; i < polys.size(); ++i) {
    ZPoly f = squarefree_without_zero(polys[i]);
    if (f.degree() <= 0) continue;
    std::vector<Element> next;
    for (auto& b : basis) {
      ZPoly g;
      fmpz_poly_gcd(g.get(), f.get(), b.f.get());
      if (g.degree() <= 0) {
        next.push_back(std::move(b));
        continue;
      }
      Element common{g, b.of};
      common.of.insert(int(i));
      ZPoly rest = exact_quotient(b.f, g);
      f = exact_quotient(f, g);
      if (rest.degree() > 0) next.push_back(Element{rest, b.of});
      next.push_back(std::move(common));
    }
    if (f.degree() > 0) next.push_back(Element{f, {int(i)}});
    basis = std::move(next);
  }
  return basis;
}

struct Interval {
  mpq_class lo, hi;
  int basis;
  Arb ball;
};

// False when f certainly has no rational root: f mod l has no root in F_l for a prime l that
// does not divide its leading coefficient (a rational root p/q would reduce to one). True means
// "maybe": then each real root is tested exactly (rational_root_at).
bool may_have_rational_root(const ZPoly& f) {
  if (f.degree() <= 1) return true;
  mp_limb_t l = 1000003;
  for (int tried = 0; tried < 12; ++tried) {
    l = n_nextprime(l, 1);
    if (fmpz_fdiv_ui(f.get()->coeffs + f.degree(), l) == 0) continue;
    NmodPoly fl(l), xl(l), g(l), finv(l), x(l);
    fmpz_poly_get_nmod_poly(fl.get(), f.get());
    // gcd(f, x^l - x): the product of f's linear factors over F_l.
    const slong n = fl.get()->length;
    nmod_poly_reverse(finv.get(), fl.get(), n);
    nmod_poly_inv_series(finv.get(), finv.get(), n);
    nmod_poly_powmod_x_ui_preinv(xl.get(), l, fl.get(), finv.get());
    nmod_poly_set_coeff_ui(x.get(), 1, 1);
    nmod_poly_sub(xl.get(), xl.get(), x.get());
    nmod_poly_gcd(g.get(), xl.get(), fl.get());
    if (nmod_poly_degree(g.get()) <= 0) return false;
  }
  return true;
}

// The real root of f (square-free, degree >= 2) in the ball x, exactly, if it is rational. A
// rational root p/q in lowest terms has q | lc(f), so q <= |lc|; two rationals with denominators
// at most |lc| differ by at least 1/lc^2. Once the enclosure is narrower than that, the simplest
// rational inside it is the only candidate, and an exact evaluation decides.
bool rational_root_at(const ZPoly& f, const Arb& x, mpq_class* root) {
  const mpz_class lc = f.coeff(f.degree());
  Arb r;
  arb_set(r.get(), x.get());
  mpq_class lo, hi;
  ball_endpoints(r, &lo, &hi);
  const long magnitude = long(mpz_sizeinbase(ceil_q(abs(hi) + 1).get_mpz_t(), 2));
  const slong bits = slong(2 * mpz_sizeinbase(lc.get_mpz_t(), 2) + magnitude + 8);
  if (!refine_real_root(f, &r, bits)) return false;  // not a simple root in x: not ours to decide
  ball_endpoints(r, &lo, &hi);
  Fmpq l, h, mid;
  fmpq_set_mpq(l.get(), lo.get_mpq_t());
  fmpq_set_mpq(h.get(), hi.get_mpq_t());
  if (lo == hi) fmpq_set(mid.get(), l.get());
  else fmpq_simplest_between(mid.get(), l.get(), h.get());
  Fmpq v;
  fmpz_poly_evaluate_fmpq(v.get(), f.get(), mid.get());
  if (!fmpq_is_zero(v.get())) return false;
  fmpq_get_mpq(root->get_mpq_t(), mid.get());
  return true;
}

// The positive real roots of one square-free element at `prec` bits; false when a real ball
// still contains 0 (more precision needed). Rational roots come out exact (lo == hi), whatever
// the degree of the element: a count at a critical value needs an exact L1.
bool isolate_positive(const ZPoly& f, slong prec, std::vector<Interval>* out, int index) {
  if (f.degree() == 1) {
    const mpq_class r(-f.coeff(0), f.coeff(1));
    if (r > 0) out->push_back({r, r, index, ball(r, 64)});
    return true;
  }
  const Isolation iso = isolate_squarefree(f, prec);
  if (!iso.ok()) throw std::logic_error("real roots: " + iso.why);
  const bool maybe_rational = may_have_rational_root(f);
  for (size_t k = 0; k < iso.roots.size(); ++k) {
    if (!iso.real[k]) continue;
    mpq_class lo, hi;
    ball_endpoints(real_part(iso.roots[k]), &lo, &hi);
    if (hi <= 0) continue;
    if (lo <= 0) return false;
    mpq_class exact;
    if (maybe_rational && rational_root_at(f, real_part(iso.roots[k]), &exact)) {
      out->push_back({exact, exact, index, ball(exact, 64)});
      continue;
    }
    out->push_back({lo, hi, index, real_part(iso.roots[k])});
  }
  return true;
}

}  // namespace

mpq_class shortest_decimal_between(const mpq_class& lo, const mpq_class& hi) {
  if (!(lo < hi)) throw std::logic_error("shortest_decimal_between: empty interval");
  // Coarsest granularity first: 10^e with e from above the width downwards.
  const mpq_class width = hi - lo;
  for (long e = floor_log10(width) + 1;; --e) {
    const mpq_class step = pow10(e);
    // The multiple of step with the fewest digits: the smallest one above lo.
    const mpq_class m = mpq_class(floor_q(lo / step) + 1) * step;
    if (m < hi) return m;
  }
}

mpq_class shortest_decimal_above(const mpq_class& x) {
  if (x < 0) return 0;
  const mpq_class base = x == 0 ? mpq_class(1) : x;
  // The next power of ten's multiples: 10^e with 10^e > x has one significant digit.
  return shortest_decimal_between(x, base * 2 + 1);
}

PositiveRoots positive_real_roots(const std::vector<ZPoly>& polys, int digits, int threads,
                                  const std::function<void(int done, int total)>& progress) {
  std::mutex progress_lock;
  std::atomic<int> isolated{0};
  PositiveRoots out;
  const std::vector<Element> basis = coprime_basis(polys);
  std::vector<slong> prec(basis.size(), precision::bits_for_digits(digits, 16));
  std::vector<std::vector<Interval>> per(basis.size());
  std::vector<char> redo(basis.size(), 1);  // char: written by worker threads
  for (int round = 0;; ++round) {
    // The elements to (re)isolate, largest first, over the threads.
    std::vector<size_t> todo;
    for (size_t b = 0; b < basis.size(); ++b)
      if (redo[b]) todo.push_back(b);
    std::sort(todo.begin(), todo.end(),
              [&](size_t x, size_t y) { return basis[x].f.degree() > basis[y].f.degree(); });
    auto isolate_one = [&](size_t b) {
      for (;;) {
        stop_point();
        per[b].clear();
        if (isolate_positive(basis[b].f, prec[b], &per[b], int(b))) break;
        prec[b] = precision::next(prec[b]);
        if (prec[b] > precision::kMax) throw std::runtime_error("real roots: a root could not be told from 0");
      }
      redo[b] = 0;
      if (progress) {
        std::lock_guard<std::mutex> hold(progress_lock);
        progress(++isolated, int(basis.size()));
      }
    };
    parallel_for(threads, todo.size(), [&](size_t k) { isolate_one(todo[k]); });
    std::vector<Interval> all;
    for (const auto& v : per) all.insert(all.end(), v.begin(), v.end());
    std::sort(all.begin(), all.end(), [](const Interval& x, const Interval& y) { return x.lo < y.lo; });
    bool overlap = false;
    for (size_t k = 1; k < all.size(); ++k)
      if (all[k].lo <= all[k - 1].hi) {
        // Only roots of different elements can meet (one element's balls are disjoint).
        for (int b : {all[k].basis, all[k - 1].basis}) {
          if (all[k].lo == all[k].hi && all[k - 1].lo == all[k - 1].hi) continue;
          redo[size_t(b)] = 1;
        }
        overlap = true;
      }
    if (!overlap) {
      // Widen each interval to short decimals, never reaching a neighbour.
      for (size_t k = 0; k < all.size(); ++k) {
        Interval& x = all[k];
        if (x.lo == x.hi) continue;
        const mpq_class left = k > 0 ? all[k - 1].hi : mpq_class(0);
        const mpq_class right = k + 1 < all.size() ? all[k + 1].lo : x.hi * 2 + 1;
        // Granularity: 10^-digits relative, or the ball's own width when that is wider.
        const long e0 = std::max(floor_log10(x.hi - x.lo), floor_log10(x.lo) - digits);
        for (long e = e0;; --e) {
          const mpq_class step = pow10(e);
          const mpq_class lo = mpq_class(floor_q(x.lo / step)) * step, hi = mpq_class(ceil_q(x.hi / step)) * step;
          if (lo > left && hi < right) {
            x.lo = lo;
            x.hi = hi;
            break;
          }
          if (e < e0 - 60) break;  // keep the ball's own endpoints
        }
      }
      for (const auto& x : all) {
        LabelledRoot r;
        r.lo = x.lo;
        r.hi = x.hi;
        r.basis = x.basis;
        arb_set(r.ball.get(), x.ball.get());
        r.degree = x.lo == x.hi ? 1 : basis[size_t(x.basis)].f.degree();  // a rational root: L1 - r
        r.of.assign(basis[size_t(x.basis)].of.begin(), basis[size_t(x.basis)].of.end());
        out.roots.push_back(std::move(r));
      }
      break;
    }
    for (size_t b = 0; b < basis.size(); ++b)
      if (redo[b]) {
        prec[b] = precision::next(prec[b]);
        if (prec[b] > precision::kMax) throw std::runtime_error("real roots: two roots could not be separated");
      }
  }
  for (const auto& e : basis) {
    out.basis.push_back(e.f);
    out.basis_of.emplace_back(e.of.begin(), e.of.end());
  }
  for (slong p : prec) out.max_prec = std::max<long>(out.max_prec, p);
  return out;
}

namespace {

std::string z32(const mpz_class& z) { return z.get_str(32); }
mpz_class from32(const std::string& t) { return mpz_class(t, 32); }

}  // namespace

std::string serialize(const PositiveRoots& r) {
  std::ostringstream o;
  o << r.basis.size() << "\n";
  for (size_t b = 0; b < r.basis.size(); ++b) {
    const ZPoly& f = r.basis[b];
    o << f.degree() + 1;
    for (long i = 0; i <= f.degree(); ++i) o << ' ' << z32(f.coeff(i));
    o << "\n" << r.basis_of[b].size();
    for (int i : r.basis_of[b]) o << ' ' << i;
    o << "\n";
  }
  o << r.roots.size() << "\n";
  for (const auto& x : r.roots) {
    o << z32(x.lo.get_num()) << ' ' << z32(x.lo.get_den()) << ' ' << z32(x.hi.get_num()) << ' ' << z32(x.hi.get_den())
      << ' ' << x.degree << ' ' << x.basis << ' ' << x.of.size();
    for (int i : x.of) o << ' ' << i;
    char* dump = arb_dump_str(x.ball.get());
    o << "\n" << dump << "\n";
    flint_free(dump);
  }
  o << r.max_prec << "\n";
  return o.str();
}

PositiveRoots deserialize_positive_roots(const std::string& text) {
  std::istringstream in(text);
  PositiveRoots r;
  size_t nb = 0;
  if (!(in >> nb)) throw std::runtime_error("positive roots: malformed text");
  for (size_t b = 0; b < nb; ++b) {
    long len = 0;
    in >> len;
    ZPoly f;
    for (long i = 0; i < len; ++i) {
      std::string c;
      in >> c;
      f.set_coeff(i, from32(c));
    }
    r.basis.push_back(std::move(f));
    size_t k = 0;
    in >> k;
    std::vector<int> of(k);
    for (auto& i : of) in >> i;
    r.basis_of.push_back(std::move(of));
  }
  size_t nr = 0;
  in >> nr;
  for (size_t j = 0; j < nr; ++j) {
    LabelledRoot x;
    std::string a, b, c, d;
    size_t k = 0;
    in >> a >> b >> c >> d >> x.degree >> x.basis >> k;
    x.lo = mpq_class(from32(a), from32(b));
    x.hi = mpq_class(from32(c), from32(d));
    x.of.resize(k);
    for (auto& i : x.of) in >> i;
    std::string line;
    std::getline(in, line);  // the rest of the root's line
    std::getline(in, line);  // the ball
    if (arb_load_str(x.ball.get(), line.c_str()) != 0) throw std::runtime_error("positive roots: malformed ball");
    r.roots.push_back(std::move(x));
  }
  in >> r.max_prec;
  if (!in) throw std::runtime_error("positive roots: truncated text");
  return r;
}

}  // namespace cuspidal
