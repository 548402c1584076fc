// Exact polynomial arithmetic for tests, written from scratch on GMP rationals (no FLINT, no
// project code): the independent route the direct module tests check against. Polynomials over
// Q are coefficient vectors (lowest first, no trailing zeros; the zero polynomial is empty);
// over K = Q(w), w^2 = D, each coefficient is a pair a + w b.
#pragma once
#include <flint/fmpz_poly.h>
#include <gmpxx.h>

#include <stdexcept>
#include <utility>
#include <vector>

#include "algebra/zw_poly.hpp"

namespace exact_test {

using QPoly = std::vector<mpq_class>;

inline void trim(QPoly* p) {
  while (!p->empty() && p->back() == 0) p->pop_back();
}
inline long deg(const QPoly& p) { return long(p.size()) - 1; }

inline QPoly from_z(const cuspidal::ZPoly& z) {
  QPoly p;
  for (long i = 0; i <= z.degree(); ++i) p.push_back(mpq_class(z.coeff(i)));
  trim(&p);
  return p;
}

// Integer coefficients, lowest first.
inline cuspidal::ZPoly zpoly(const std::vector<long>& c) {
  cuspidal::ZPoly z;
  for (size_t i = 0; i < c.size(); ++i) z.set_coeff(long(i), c[i]);
  return z;
}
inline cuspidal::ZPoly zpoly_mpz(const std::vector<mpz_class>& c) {
  cuspidal::ZPoly z;
  for (size_t i = 0; i < c.size(); ++i) z.set_coeff(long(i), c[i]);
  return z;
}
// q x - p: the root p / q.
inline cuspidal::ZPoly root_at(const mpz_class& p, const mpz_class& q) { return zpoly_mpz({-p, q}); }
inline cuspidal::ZPoly power(const cuspidal::ZPoly& f, int e) {
  cuspidal::ZPoly r = zpoly({1});
  for (int i = 0; i < e; ++i) r = r * f;
  return r;
}

inline mpq_class eval(const QPoly& p, const mpq_class& x) {
  mpq_class v = 0;
  for (size_t i = p.size(); i-- > 0;) v = v * x + p[i];
  return v;
}
inline int sign(const mpq_class& v) { return sgn(v); }

inline QPoly derivative(const QPoly& p) {
  QPoly d;
  for (size_t i = 1; i < p.size(); ++i) d.push_back(p[i] * long(i));
  trim(&d);
  return d;
}

inline QPoly mul(const QPoly& x, const QPoly& y) {
  if (x.empty() || y.empty()) return {};
  QPoly r(x.size() + y.size() - 1, 0);
  for (size_t i = 0; i < x.size(); ++i)
    for (size_t j = 0; j < y.size(); ++j) r[i + j] += x[i] * y[j];
  trim(&r);
  return r;
}

// x = q y + r, deg r < deg y (y nonzero).
inline void divrem(const QPoly& x, const QPoly& y, QPoly* q, QPoly* r) {
  if (y.empty()) throw std::invalid_argument("division by zero polynomial");
  *r = x;
  q->assign(x.size() >= y.size() ? x.size() - y.size() + 1 : 0, 0);
  while (!r->empty() && r->size() >= y.size()) {
    const size_t k = r->size() - y.size();
    const mpq_class c = r->back() / y.back();
    (*q)[k] = c;
    for (size_t i = 0; i < y.size(); ++i) (*r)[k + i] -= c * y[i];
    trim(r);
  }
  trim(q);
}

inline QPoly monic(QPoly p) {
  if (p.empty()) return p;
  const mpq_class l = p.back();
  for (auto& c : p) c /= l;
  return p;
}

inline QPoly gcd(QPoly x, QPoly y) {
  while (!y.empty()) {
    QPoly q, r;
    divrem(x, y, &q, &r);
    x = std::move(y);
    y = std::move(r);
  }
  return monic(x);
}

inline QPoly squarefree(const QPoly& p) {
  const QPoly g = gcd(p, derivative(p));
  QPoly q, r;
  divrem(p, g, &q, &r);
  return monic(q);
}

// A Sturm sequence of a square-free p: its sign variations V(x), and V(a) - V(b) = the number of
// distinct real roots in (a, b].
struct Sturm {
  std::vector<QPoly> seq;
  explicit Sturm(const QPoly& p) {
    seq.push_back(p);
    seq.push_back(derivative(p));
    while (!seq.back().empty()) {
      QPoly q, r;
      divrem(seq[seq.size() - 2], seq.back(), &q, &r);
      for (auto& c : r) c = -c;
      if (r.empty()) break;
      seq.push_back(std::move(r));
    }
    if (seq.back().empty()) seq.pop_back();
  }
  int variations(const mpq_class& x) const {
    int v = 0, last = 0;
    for (const auto& s : seq) {
      const int g = sign(eval(s, x));
      if (g == 0) continue;
      if (last != 0 && g != last) ++v;
      last = g;
    }
    return v;
  }
  // Roots in the closed interval [a, b] (a <= b).
  int count_closed(const mpq_class& a, const mpq_class& b) const {
    return variations(a) - variations(b) + (sign(eval(seq[0], a)) == 0 ? 1 : 0);
  }
};

// 1 + max |p_i / p_n|: every root is smaller in absolute value.
inline mpq_class cauchy_bound(const QPoly& p) {
  mpq_class m = 0;
  for (size_t i = 0; i + 1 < p.size(); ++i) {
    const mpq_class r = abs(p[i] / p.back());
    if (r > m) m = r;
  }
  return m + 1;
}

// ------------------------------------------------------------------ over K = Q(w), w^2 = D

struct KNum {
  mpq_class a, b;  // a + w b
  bool is_zero() const { return a == 0 && b == 0; }
};
using KPoly = std::vector<KNum>;

inline void trim(KPoly* p) {
  while (!p->empty() && p->back().is_zero()) p->pop_back();
}

inline KNum kmul(const KNum& x, const KNum& y, const mpz_class& D) {
  return {x.a * y.a + mpq_class(D) * x.b * y.b, x.a * y.b + x.b * y.a};
}
inline KNum kinv(const KNum& x, const mpz_class& D) {
  const mpq_class n = x.a * x.a - mpq_class(D) * x.b * x.b;
  if (n == 0) throw std::invalid_argument("inverse of zero in K");
  return {x.a / n, -x.b / n};
}

inline KPoly from_zw(const cuspidal::ZwPoly& z) {
  KPoly p(size_t(std::max<long>(z.degree() + 1, 0)));
  for (long i = 0; i <= z.a.degree(); ++i) p[size_t(i)].a = z.a.coeff(i);
  for (long i = 0; i <= z.b.degree(); ++i) p[size_t(i)].b = z.b.coeff(i);
  trim(&p);
  return p;
}

// Integer a and b parts, lowest first, as a ZwPoly.
inline cuspidal::ZwPoly zw(const std::vector<long>& a, const std::vector<long>& b) {
  return {zpoly(a), zpoly(b)};
}

inline KPoly kmul(const KPoly& x, const KPoly& y, const mpz_class& D) {
  if (x.empty() || y.empty()) return {};
  KPoly r(x.size() + y.size() - 1, KNum{0, 0});
  for (size_t i = 0; i < x.size(); ++i)
    for (size_t j = 0; j < y.size(); ++j) {
      const KNum t = kmul(x[i], y[j], D);
      r[i + j].a += t.a;
      r[i + j].b += t.b;
    }
  trim(&r);
  return r;
}

inline void kdivrem(const KPoly& x, const KPoly& y, const mpz_class& D, KPoly* q, KPoly* r) {
  if (y.empty()) throw std::invalid_argument("division by zero polynomial");
  *r = x;
  q->assign(x.size() >= y.size() ? x.size() - y.size() + 1 : 0, KNum{0, 0});
  const KNum inv = kinv(y.back(), D);
  while (!r->empty() && r->size() >= y.size()) {
    const size_t k = r->size() - y.size();
    const KNum c = kmul(r->back(), inv, D);
    (*q)[k] = c;
    for (size_t i = 0; i < y.size(); ++i) {
      const KNum t = kmul(c, y[i], D);
      (*r)[k + i].a -= t.a;
      (*r)[k + i].b -= t.b;
    }
    r->back() = KNum{0, 0};  // exactly cancelled
    trim(r);
  }
  trim(q);
}

// y divides x in K[x] (y nonzero).
inline bool kdivides(const KPoly& y, const KPoly& x, const mpz_class& D) {
  KPoly q, r;
  kdivrem(x, y, D, &q, &r);
  return r.empty();
}

// x = c y for a nonzero constant c of K (both nonzero).
inline bool k_associate(const KPoly& x, const KPoly& y, const mpz_class& D) {
  if (x.size() != y.size() || x.empty()) return false;
  const KNum c = kmul(x.back(), kinv(y.back(), D), D);
  for (size_t i = 0; i < x.size(); ++i) {
    const KNum t = kmul(c, y[i], D);
    if (t.a != x[i].a || t.b != x[i].b) return false;
  }
  return true;
}

inline KPoly kconj(KPoly p) {
  for (auto& c : p) c.b = -c.b;
  return p;
}

// The number of times y divides x in K[x] (y of positive degree, x nonzero).
inline int kmultiplicity(const KPoly& y, KPoly x, const mpz_class& D) {
  int m = 0;
  for (;;) {
    KPoly q, r;
    kdivrem(x, y, D, &q, &r);
    if (!r.empty()) return m;
    ++m;
    x = std::move(q);
  }
}

// Divides out of n every factor it shares with m, as often as it goes; what is left.
inline cuspidal::ZPoly strip_common(cuspidal::ZPoly n, const cuspidal::ZPoly& m) {
  for (;;) {
    cuspidal::ZPoly g;
    fmpz_poly_gcd(g.get(), n.get(), m.get());
    if (g.degree() <= 0) return n;
    cuspidal::ZPoly q;
    if (!n.divisible_by(g, &q)) throw std::logic_error("strip_common: a gcd that does not divide");
    n = q;
  }
}

// The norm of a polynomial over K given as a KPoly with rational coefficients, made integral and
// primitive.
inline cuspidal::ZPoly integral_norm(const KPoly& p, const mpz_class& D) {
  const KPoly n = kmul(p, kconj(p), D);
  mpz_class den = 1;
  for (const auto& c : n) {
    if (c.b != 0) throw std::logic_error("integral_norm: a norm with an irrational coefficient");
    den = lcm(den, c.a.get_den());
  }
  cuspidal::ZPoly out;
  for (size_t i = 0; i < n.size(); ++i) {
    const mpq_class v = n[i].a * mpq_class(den);
    out.set_coeff(long(i), v.get_num());
  }
  fmpz_poly_primitive_part(out.get(), out.get());
  return out;
}

inline mpz_class zpow(const mpz_class& x, long e) {
  mpz_class r;
  mpz_pow_ui(r.get_mpz_t(), x.get_mpz_t(), (unsigned long)e);
  return r;
}

// Q(t1, n/d) * d^deg1(Q) for Q in (u, t1) (first variable u): its slice at u = c, integral.
inline cuspidal::ZwPoly Q_at(const cuspidal::ZwPoly2& Q, const mpq_class& c) {
  const mpz_class n = c.get_num(), d = c.get_den();
  const int D1 = Q.deg1();
  cuspidal::ZwPoly out;
  for (int j = 0; j <= Q.deg2(); ++j) {
    mpz_class a = 0, b = 0;
    for (int i = 0; i <= D1; ++i) {
      const mpz_class w = zpow(n, i) * zpow(d, D1 - i);
      a += Q.a.get(i, j) * w;
      b += Q.b.get(i, j) * w;
    }
    out.a.set_coeff(j, a);
    out.b.set_coeff(j, b);
  }
  return out;
}

}  // namespace exact_test
