#include "algebra/leg_polynomial.hpp"

namespace cuspidal {

void LegPolynomial::add_term(const Exponents& e, const mpz_class& c) {
  if (c == 0) return;
  auto it = terms_.find(e);
  if (it == terms_.end()) {
    terms_.emplace(e, c);
  } else {
    it->second += c;
    if (it->second == 0) terms_.erase(it);
  }
}

LegPolynomial LegPolynomial::constant(const mpz_class& c) {
  LegPolynomial p;
  p.add_term(Exponents{}, c);
  return p;
}

LegPolynomial LegPolynomial::variable(int index) {
  LegPolynomial p;
  Exponents e{};
  e[index] = 1;
  p.add_term(e, 1);
  return p;
}

LegPolynomial LegPolynomial::operator+(const LegPolynomial& o) const {
  LegPolynomial r = *this;
  for (const auto& [e, c] : o.terms_) r.add_term(e, c);
  return r;
}

LegPolynomial LegPolynomial::operator-(const LegPolynomial& o) const { return *this + (-o); }

LegPolynomial LegPolynomial::operator*(const LegPolynomial& o) const {
  LegPolynomial r;
  for (const auto& [e1, c1] : terms_)
    for (const auto& [e2, c2] : o.terms_) {
      Exponents e;
      for (int v = 0; v < kVars; ++v) e[v] = static_cast<unsigned char>(e1[v] + e2[v]);
      r.add_term(e, c1 * c2);
    }
  return r;
}

LegPolynomial LegPolynomial::operator*(const mpz_class& s) const {
  LegPolynomial r;
  if (s == 0) return r;
  for (const auto& [e, c] : terms_) r.terms_.emplace(e, c * s);
  return r;
}

LegPolynomial LegPolynomial::d_theta(int leg) const {
  // d/dtheta X = -Y, d/dtheta Y = X (X = L cos, Y = L sin).
  const int x = 2 * (leg - 1), y = x + 1;
  LegPolynomial r;
  for (const auto& [e, c] : terms_) {
    if (e[x] > 0) {
      Exponents f = e;
      --f[x];
      ++f[y];
      r.add_term(f, -c * e[x]);
    }
    if (e[y] > 0) {
      Exponents f = e;
      --f[y];
      ++f[x];
      r.add_term(f, c * e[y]);
    }
  }
  return r;
}

}  // namespace cuspidal
