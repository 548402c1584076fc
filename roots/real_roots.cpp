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

// gcd(f mod l, x^l - x): the product of the distinct linear factors of f over F_l (l prime, not
// dividing the leading coefficient of f).
NmodPoly linear_part_mod(const ZPoly& f, mp_limb_t l) {
  NmodPoly fl(l), xl(l), g(l), finv(l), x(l);
  fmpz_poly_get_nmod_poly(fl.get(), f.get());
  const slong n = fl.get()->length;
  nmod_poly_reverse(finv.get(), fl.get(), n);
  nmod_poly_inv_series(finv.get(), finv.get(), n);
  nmod_poly_powmod_x_ui_preinv(xl.get(), l, fl.get(), finv.get());
  nmod_poly_set_coeff_ui(x.get(), 1, 1);
  nmod_poly_sub(xl.get(), xl.get(), x.get());
  nmod_poly_gcd(g.get(), xl.get(), fl.get());
  return g;
}

// f at x modulo m (Horner, reduced at each step), into *out in [0, m).
void evaluate_mod(fmpz_t out, const ZPoly& f, const fmpz_t x, const fmpz_t m) {
  fmpz_zero(out);
  for (slong i = f.degree(); i >= 0; --i) {
    fmpz_mul(out, out, x);
    fmpz_add(out, out, f.get()->coeffs + i);
    fmpz_mod(out, out, m);
  }
}

// The rational roots of f (square-free, degree >= 2, f(0) != 0), exactly, found by algebra
// alone: how close they lie to each other or to other roots plays no part. A root p/q in lowest
// terms has p | f(0) and q | lc(f), and reduces modulo a prime l not dividing lc(f) to a root of
// f mod l. Modulo a prime where every root of f mod l is simple, Hensel's lifting carries each
// root to the modulus l^(2^k) > 2 |f(0)| |lc(f)|, where rational reconstruction has at most one
// answer with |p| <= |f(0)| and 0 < q <= |lc(f)|; an exact evaluation accepts it or not. A prime
// where f mod l has no root at all proves that f has no rational root; of the first primes tried,
// the one with the fewest roots is lifted (every rational root is among them).
std::vector<mpq_class> rational_roots(const ZPoly& f) {
  const fmpz* lc = f.get()->coeffs + f.degree();
  const fmpz* c0 = f.get()->coeffs;
  if (f.degree() < 2 || fmpz_is_zero(c0)) throw std::logic_error("real roots: rational roots of a polynomial with the root 0");
  constexpr int kTries = 12;
  const ZPoly df = f.derivative();
  std::vector<mp_limb_t> best;  // the roots of f modulo best_l, each simple
  mp_limb_t l = 1000003, best_l = 0;
  // Ends: a prime with no root, or kTries primes tried and one of them fit to lift. Only the
  // primes dividing lc(f) disc(f) are unfit (finitely many), so a fit one comes.
  for (int tried = 0; tried < kTries || best_l == 0; ++tried) {
    l = n_nextprime(l, 1);
    if (fmpz_fdiv_ui(lc, l) == 0) continue;
    const NmodPoly g = linear_part_mod(f, l);
    if (nmod_poly_degree(g.get()) <= 0) return {};
    if (best_l != 0 && nmod_poly_degree(g.get()) >= slong(best.size())) continue;
    NmodPolyFactor linear;
    nmod_poly_roots(linear.get(), g.get(), 0);
    NmodPoly dfl(l);
    fmpz_poly_get_nmod_poly(dfl.get(), df.get());
    std::vector<mp_limb_t> roots;
    bool simple = true;
    for (slong k = 0; k < linear.get()->num && simple; ++k) {
      // The monic factor x - r.
      const mp_limb_t r = nmod_neg(nmod_poly_get_coeff_ui(linear.get()->p + k, 0), dfl.get()->mod);
      simple = nmod_poly_evaluate_nmod(dfl.get(), r) != 0;
      roots.push_back(r);
    }
    if (!simple) continue;  // l divides the discriminant: a root there cannot be lifted
    best = std::move(roots);
    best_l = l;
  }
  Fmpz N, D, bound;
  fmpz_abs(N.get(), c0);
  fmpz_abs(D.get(), lc);
  fmpz_mul(bound.get(), N.get(), D.get());
  fmpz_mul_2exp(bound.get(), bound.get(), 1);
  std::vector<mpq_class> out;
  for (const mp_limb_t r : best) {
    Fmpz x, m, v, dv;
    fmpz_set_ui(x.get(), r);
    fmpz_set_ui(m.get(), best_l);
    while (fmpz_cmp(m.get(), bound.get()) <= 0) {
      // Newton's step modulo m^2: x - f(x) / f'(x), f'(x) a unit (it is one modulo l).
      fmpz_mul(m.get(), m.get(), m.get());
      evaluate_mod(v.get(), f, x.get(), m.get());
      evaluate_mod(dv.get(), df, x.get(), m.get());
      if (!fmpz_invmod(dv.get(), dv.get(), m.get())) throw std::logic_error("real roots: a simple root modulo l did not lift");
      fmpz_mul(v.get(), v.get(), dv.get());
      fmpz_sub(x.get(), x.get(), v.get());
      fmpz_mod(x.get(), x.get(), m.get());
    }
    Fmpq q, value;
    if (!fmpq_reconstruct_fmpz_2(q.get(), x.get(), m.get(), N.get(), D.get())) continue;
    fmpz_poly_evaluate_fmpq(value.get(), f.get(), q.get());
    if (!fmpq_is_zero(value.get())) continue;
    mpq_class root;
    fmpq_get_mpq(root.get_mpq_t(), q.get());
    out.push_back(root);
  }
  return out;
}

// The ball handed out with a rational root r found in the enclosure `around` of f's root: r
// itself, rounded at a precision where the ball still lies inside `around` (so that, like the
// enclosure, it holds no other root of f), or `around` when no such rounding is found.
Arb rational_ball(const mpq_class& r, const Arb& around) {
  const slong start = std::max<slong>(64, arb_rel_accuracy_bits(around.get()) + 64);
  for (slong prec = start; prec <= 4 * start; prec = precision::next(prec)) {
    Arb b = ball(r, prec);
    if (arb_contains(around.get(), b.get())) return b;
  }
  return around;
}

// The positive real roots of one square-free element at `prec` bits; false when a real ball
// still contains 0 (more precision needed). Rational roots come out exact (lo == hi), whatever
// the degree of the element and however close its roots are: a count at a critical value
// needs an exact L1.
bool isolate_positive(const ZPoly& f, slong prec, std::vector<Interval>* out, int index) {
  if (f.degree() == 1) {
    const mpq_class r(-f.coeff(0), f.coeff(1));
    if (r > 0) out->push_back({r, r, index, ball(r, 64)});
    return true;
  }
  // Not a precision cap: the basis is square-free by construction, and isolate_squarefree fails
  // only on a polynomial that is not (Arb's solver raises its own precision until it isolates).
  const Isolation iso = isolate_squarefree(f, prec);
  if (!iso.ok()) throw std::logic_error("real roots: a basis element could not be isolated: " + iso.why);
  std::vector<mpq_class> rational;
  for (const mpq_class& r : rational_roots(f))
    if (r > 0) rational.push_back(r);
  size_t placed = 0;
  for (size_t k = 0; k < iso.roots.size(); ++k) {
    if (!iso.real[k]) continue;
    const Arb x = real_part(iso.roots[k]);
    mpq_class lo, hi;
    ball_endpoints(x, &lo, &hi);
    if (hi <= 0) continue;
    if (lo <= 0) return false;
    // The ball holds exactly one root of f: a rational root inside it is that root.
    const auto exact = std::find_if(rational.begin(), rational.end(),
                                    [&](const mpq_class& r) { return lo <= r && r <= hi; });
    if (exact != rational.end()) {
      out->push_back({*exact, *exact, index, rational_ball(*exact, x)});
      ++placed;
      continue;
    }
    out->push_back({lo, hi, index, x});
  }
  if (placed != rational.size()) throw std::logic_error("real roots: a rational root outside every real root's ball");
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
  // Why an element could not be isolated (the precision cap), written by its own thread.
  std::vector<std::string> undecided(basis.size());
  auto finish = [&] {
    for (const auto& e : basis) {
      out.basis.push_back(e.f);
      out.basis_of.emplace_back(e.of.begin(), e.of.end());
    }
    for (slong p : prec) out.max_prec = std::max<long>(out.max_prec, p);
    return out;
  };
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
        if (precision::next(prec[b]) > precision::kMax) {
          undecided[b] = "a positive root of a polynomial of degree " + std::to_string(basis[b].f.degree()) +
                         " could not be told from 0 at " + std::to_string(prec[b]) + " bits (the precision cap)";
          return;
        }
        prec[b] = precision::next(prec[b]);
      }
      redo[b] = 0;
      if (progress) {
        std::lock_guard<std::mutex> hold(progress_lock);
        progress(++isolated, int(basis.size()));
      }
    };
    parallel_for(threads, todo.size(), [&](size_t k) { isolate_one(todo[k]); });
    // The lowest-numbered element's reason, whatever the thread count.
    for (const std::string& why : undecided)
      if (!why.empty()) {
        out.why = why;
        return finish();
      }
    std::vector<Interval> all;
    for (const auto& v : per) all.insert(all.end(), v.begin(), v.end());
    std::sort(all.begin(), all.end(), [](const Interval& x, const Interval& y) { return x.lo < y.lo; });
    bool overlap = false;
    std::vector<size_t> met(basis.size());  // for an element to redo: the element it met
    for (size_t k = 1; k < all.size(); ++k)
      if (all[k].lo <= all[k - 1].hi) {
        // Only roots of different elements can meet (one element's balls are disjoint).
        for (const auto& [b, other] : {std::make_pair(all[k].basis, all[k - 1].basis),
                                       std::make_pair(all[k - 1].basis, all[k].basis)}) {
          if (all[k].lo == all[k].hi && all[k - 1].lo == all[k - 1].hi) continue;
          redo[size_t(b)] = 1;
          met[size_t(b)] = size_t(other);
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
        // Granularity: 10^-digits relative, or the ball's own width when that is wider; finer
        // only as a neighbour requires. A step of at most a tenth of the gap to the nearer
        // neighbour always fits (the ends move outwards by less than a step), however close
        // the neighbour is.
        const long e0 = std::max(floor_log10(x.hi - x.lo), floor_log10(x.lo) - digits);
        const long e_fits = floor_log10(std::min(x.lo - left, right - x.hi)) - 1;
        for (long e = e0;; --e) {
          const mpq_class step = pow10(e);
          const mpq_class lo = mpq_class(floor_q(x.lo / step)) * step, hi = mpq_class(ceil_q(x.hi / step)) * step;
          if (lo > left && hi < right) {
            x.lo = lo;
            x.hi = hi;
            break;
          }
          if (e <= e_fits) throw std::logic_error("real roots: a decimal step below the gap to a neighbour does not fit");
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
        if (precision::next(prec[b]) > precision::kMax) {
          out.why = "two positive roots, of polynomials of degrees " + std::to_string(basis[b].f.degree()) + " and " +
                    std::to_string(basis[met[b]].f.degree()) + ", could not be separated at " +
                    std::to_string(prec[b]) + " bits (the precision cap)";
          return finish();
        }
        prec[b] = precision::next(prec[b]);
      }
  }
  return finish();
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
  o << r.max_prec << "\n" << r.why << "\n";  // why: one line (possibly empty)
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
  std::string rest;
  std::getline(in, rest);  // the end of the max_prec line
  if (!std::getline(in, r.why)) throw std::runtime_error("positive roots: truncated text");
  return r;
}

}  // namespace cuspidal
