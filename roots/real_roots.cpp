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

// f without its factor x^k (the root 0); 0 when nothing of positive degree is left.
ZPoly without_zero(const ZPoly& f) {
  ZPoly g = f;
  while (!g.is_zero() && g.degree() > 0 && g.coeff(0) == 0) {
    ZPoly q;
    fmpz_poly_shift_right(q.get(), g.get(), 1);
    g = q;
  }
  return g.degree() <= 0 ? ZPoly() : g;
}

// The square-free decomposition of f without the root 0, as pairwise coprime square-free
// polynomials (primitive, positive leading coefficients) whose product has the roots of f but 0.
// One gcd does it when the repeated part is square-free, the case of the critical norms (a
// discriminant's norm g = s1 s2^2): h = gcd(g, g') = s2 s3^2 s4^3 ... is then s2, and g / h^2 = s1;
// FLINT's complete decomposition (Yun's, several more gcds of the same size) only otherwise.
std::vector<ZPoly> squarefree_factors_without_zero(const ZPoly& f) {
  ZPoly g = without_zero(f);
  std::vector<ZPoly> out;
  if (g.degree() <= 0) return out;
  fmpz_poly_primitive_part(g.get(), g.get());
  ZPoly h;
  const ZPoly dg = g.derivative();
  fmpz_poly_gcd(h.get(), g.get(), dg.get());
  fmpz_poly_primitive_part(h.get(), h.get());
  if (h.degree() <= 0) {
    out.push_back(std::move(g));
    return out;
  }
  ZPoly simple;
  if (fmpz_poly_is_squarefree(h.get()) && fmpz_poly_divides(simple.get(), g.get(), (h * h).get())) {
    fmpz_poly_primitive_part(simple.get(), simple.get());
    if (simple.degree() > 0) out.push_back(std::move(simple));
    out.push_back(std::move(h));
    return out;
  }
  FmpzPolyFactor fac;
  fmpz_poly_factor_squarefree(fac.get(), g.get());
  for (slong i = 0; i < fac.get()->num; ++i) {
    ZPoly p;
    fmpz_poly_set(p.get(), fac.get()->p + i);
    fmpz_poly_primitive_part(p.get(), p.get());
    if (p.degree() > 0) out.push_back(std::move(p));
  }
  return out;
}

// The square-free part of f, with its factor x (the root 0) removed.
ZPoly squarefree_without_zero(const ZPoly& f) {
  const std::vector<ZPoly> parts = squarefree_factors_without_zero(f);
  if (parts.empty()) return ZPoly();
  ZPoly out;
  out.set_coeff(0, 1);
  for (const ZPoly& p : parts) out = out * p;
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

// Square-free, pairwise coprime polynomials with the same roots as the inputs: one element per
// set S of inputs, the product of the irreducible factors that divide exactly the inputs in S
// (each input's square-free part, refined by gcds against the elements so far, in input order).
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

// The same basis as coprime_basis, each element also as a product of smaller pairwise coprime
// square-free pieces, isolated one by one (the cost of Arb's complex root finder grows much
// faster than the degree). The pieces come for free: the square-free decomposition of each
// input is kept apart instead of multiplied (a discriminant's norm has squared factors), and
// each piece is refined by gcds against the pieces so far. The elements are the products of the
// pieces with the same set of inputs, in coprime_basis's order.
struct PieceBasis {
  std::vector<Element> elements;
  std::vector<ZPoly> pieces;
  std::vector<size_t> element_of;  // per piece
};

// decomposed[i]: the square-free decomposition of input i (squarefree_factors_without_zero).
PieceBasis coprime_pieces(const std::vector<std::vector<ZPoly>>& decomposed) {
  std::vector<Element> fine;
  for (size_t i = 0; i < decomposed.size(); ++i) {
    const size_t before = fine.size();  // the pieces of earlier inputs (later ones are coprime to f below)
    for (ZPoly f : decomposed[i]) {
      std::vector<Element> split;
      for (size_t k = 0; k < before && f.degree() > 0; ++k) {
        Element& b = fine[k];
        if (b.f.degree() <= 0) continue;
        ZPoly g;
        fmpz_poly_gcd(g.get(), f.get(), b.f.get());
        if (g.degree() <= 0) continue;
        Element common{g, b.of};
        common.of.insert(int(i));
        b.f = exact_quotient(b.f, g);
        f = exact_quotient(f, g);
        split.push_back(std::move(common));
      }
      for (auto& c : split) fine.push_back(std::move(c));
      if (f.degree() > 0) fine.push_back(Element{f, {int(i)}});
    }
  }
  PieceBasis out;
  std::vector<std::set<int>> sets;  // of the pieces left
  for (auto& e : fine)
    if (e.f.degree() > 0) {
      sets.push_back(e.of);
      out.pieces.push_back(std::move(e.f));
    }
  // coprime_basis's order of the sets: after input i, each element S of the list becomes S
  // (factors not dividing input i) then S + {i} (those dividing it), each when it has factors,
  // then {i} (input i's factors new to the basis). A set at stage i is a final set cut to [0, i].
  auto cut = [](const std::set<int>& s, int i) {
    std::set<int> c;
    for (int j : s)
      if (j <= i) c.insert(j);
    return c;
  };
  std::vector<std::set<int>> order;
  for (int i = 0; i < int(decomposed.size()); ++i) {
    std::set<std::set<int>> present;
    for (const auto& s : sets) {
      std::set<int> c = cut(s, i);
      if (!c.empty()) present.insert(std::move(c));
    }
    std::vector<std::set<int>> next;
    for (const auto& s : order) {
      if (present.count(s)) next.push_back(s);
      std::set<int> with = s;
      with.insert(i);
      if (present.count(with)) next.push_back(with);
    }
    if (present.count({i})) next.push_back({i});
    order = std::move(next);
  }
  // Each element: the product of its pieces (primitive with positive leading coefficients, as
  // coprime_basis's gcds and exact quotients are, so the very same polynomial).
  out.element_of.resize(out.pieces.size());
  for (const auto& s : order) {
    Element e;
    e.of = s;
    e.f.set_coeff(0, 1);
    for (size_t p = 0; p < sets.size(); ++p)
      if (sets[p] == s) {
        e.f = e.f * out.pieces[p];
        out.element_of[p] = out.elements.size();
      }
    out.elements.push_back(std::move(e));
  }
  return out;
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

// An isolation at the start precision done ahead of the basis.
struct Ahead {
  ZPoly f;
  std::vector<Interval> roots;
  bool isolated = false;  // isolate_positive's answer: false, more precision needed
};

// The inputs' square-free decompositions, with the time of the largest one put to use: while one
// thread decomposes the largest input (a discriminant's norm: one gcd of degree ~700 with
// 12k-bit coefficients, most of the basis's time), another decomposes the others, forms their
// coprime pieces alone, and isolates those at the start precision into *ahead, until the largest
// is done. The pieces of the whole basis that are among them (the largest input shares little)
// are then not isolated again. What is computed does not depend on the schedule: the same
// polynomial at the same precision has the same isolation.
std::vector<std::vector<ZPoly>> decompose_and_isolate_ahead(const std::vector<ZPoly>& polys, int threads,
                                                            slong prec, std::vector<Ahead>* ahead) {
  std::vector<std::vector<ZPoly>> decomposed(polys.size());
  size_t largest = 0;
  for (size_t i = 1; i < polys.size(); ++i)
    if (polys[i].degree() > polys[largest].degree()) largest = i;
  std::atomic<bool> largest_done{false};
  parallel_for(std::min(threads, 2), polys.empty() ? 0 : 2, [&](size_t item) {
    if (item == 0) {
      decomposed[largest] = squarefree_factors_without_zero(polys[largest]);
      largest_done = true;
      return;
    }
    std::vector<std::vector<ZPoly>> others(polys.size());
    for (size_t i = 0; i < polys.size(); ++i)
      if (i != largest) others[i] = decomposed[i] = squarefree_factors_without_zero(polys[i]);
    if (threads < 2) return;
    std::vector<ZPoly> pieces = coprime_pieces(others).pieces;
    std::sort(pieces.begin(), pieces.end(), [](const ZPoly& x, const ZPoly& y) { return x.degree() > y.degree(); });
    for (ZPoly& f : pieces) {
      if (largest_done) break;
      stop_point();
      Ahead a;
      a.isolated = isolate_positive(f, prec, &a.roots, -1);
      a.f = std::move(f);
      ahead->push_back(std::move(a));
    }
  });
  return decomposed;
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
                                  const std::function<void(int done, int total)>& progress, RootRoute route) {
  std::mutex progress_lock;
  std::atomic<int> isolated{0};
  PositiveRoots out;
  // The units isolated one by one: the pieces of the basis elements, or the elements themselves.
  PieceBasis pb;
  const slong start_prec = precision::bits_for_digits(digits, 16);
  // Isolations at the start precision done ahead, by polynomial (see decompose_and_isolate_ahead).
  std::vector<Ahead> ahead;
  if (route == RootRoute::Pieces) {
    pb = coprime_pieces(decompose_and_isolate_ahead(polys, threads, start_prec, &ahead));
  } else {
    pb.elements = coprime_basis(polys);
    for (size_t e = 0; e < pb.elements.size(); ++e) {
      pb.pieces.push_back(pb.elements[e].f);
      pb.element_of.push_back(e);
    }
  }
  const std::vector<Element>& basis = pb.elements;
  const std::vector<ZPoly>& unit = pb.pieces;
  std::vector<slong> prec(unit.size(), start_prec);
  std::vector<std::vector<Interval>> per(unit.size());
  std::vector<char> redo(unit.size(), 1);  // char: written by worker threads
  // Why a unit could not be isolated (the precision cap), written by its own thread.
  std::vector<std::string> undecided(unit.size());
  // Messages name the basis element's degree (whatever the route).
  auto element_degree = [&](size_t u) { return std::to_string(basis[pb.element_of[u]].f.degree()); };
  auto finish = [&] {
    for (const auto& e : basis) {
      out.basis.push_back(e.f);
      out.basis_of.emplace_back(e.of.begin(), e.of.end());
    }
    for (slong p : prec) out.max_prec = std::max<long>(out.max_prec, p);
    out.isolated = unit;
    return out;
  };
  for (int round = 0;; ++round) {
    // The units to (re)isolate, largest first, over the threads.
    std::vector<size_t> todo;
    for (size_t u = 0; u < unit.size(); ++u)
      if (redo[u]) todo.push_back(u);
    std::sort(todo.begin(), todo.end(), [&](size_t x, size_t y) { return unit[x].degree() > unit[y].degree(); });
    auto isolate_one = [&](size_t u) {
      for (;;) {
        stop_point();
        per[u].clear();
        const Ahead* done = nullptr;
        if (prec[u] == start_prec)
          for (const Ahead& a : ahead)
            if (a.f == unit[u]) done = &a;
        if (done) {
          // The same polynomial at the same precision: the same answer (isolation is deterministic).
          for (Interval x : done->roots) {
            x.basis = int(u);
            per[u].push_back(std::move(x));
          }
          if (done->isolated) break;
        } else if (isolate_positive(unit[u], prec[u], &per[u], int(u))) {
          break;
        }
        if (precision::next(prec[u]) > precision::kMax) {
          undecided[u] = "a positive root of a polynomial of degree " + element_degree(u) +
                         " could not be told from 0 at " + std::to_string(prec[u]) + " bits (the precision cap)";
          return;
        }
        prec[u] = precision::next(prec[u]);
      }
      redo[u] = 0;
      if (progress) {
        std::lock_guard<std::mutex> hold(progress_lock);
        progress(++isolated, int(unit.size()));
      }
    };
    parallel_for(threads, todo.size(), [&](size_t k) { isolate_one(todo[k]); });
    // The lowest-numbered unit's reason, whatever the thread count.
    for (const std::string& why : undecided)
      if (!why.empty()) {
        out.why = why;
        return finish();
      }
    std::vector<Interval> all;
    for (const auto& v : per) all.insert(all.end(), v.begin(), v.end());
    std::sort(all.begin(), all.end(), [](const Interval& x, const Interval& y) { return x.lo < y.lo; });
    bool overlap = false;
    std::vector<size_t> met(unit.size());  // for a unit to redo: the unit it met
    for (size_t k = 1; k < all.size(); ++k)
      if (all[k].lo <= all[k - 1].hi) {
        // Only roots of different units can meet (one unit's balls are disjoint).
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
        // Disjoint from every other unit's real roots, the ball holds no other real root of its
        // basis element either.
        const size_t element = pb.element_of[size_t(x.basis)];
        LabelledRoot r;
        r.lo = x.lo;
        r.hi = x.hi;
        r.basis = int(element);
        arb_set(r.ball.get(), x.ball.get());
        r.degree = x.lo == x.hi ? 1 : basis[element].f.degree();  // a rational root: L1 - r
        r.of.assign(basis[element].of.begin(), basis[element].of.end());
        out.roots.push_back(std::move(r));
      }
      break;
    }
    for (size_t u = 0; u < unit.size(); ++u)
      if (redo[u]) {
        if (precision::next(prec[u]) > precision::kMax) {
          out.why = "two positive roots, of polynomials of degrees " + element_degree(u) + " and " +
                    element_degree(met[u]) + ", could not be separated at " + std::to_string(prec[u]) +
                    " bits (the precision cap)";
          return finish();
        }
        prec[u] = precision::next(prec[u]);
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
