// Sparse polynomials over Z in the leg coordinates X_i = L_i cos(theta_i), Y_i = L_i sin(theta_i)
// (i = 1, 2, 3; variables ordered X1, Y1, X2, Y2, X3, Y3). The constraint equations are
// polynomial in them, and d/dtheta_i acts as the derivation X_i -> -Y_i, Y_i -> X_i, so the
// Jacobian, its adjugate and the Hessians stay polynomial: no power of L_i is ever left over.
#pragma once
#include <gmpxx.h>

#include <array>
#include <functional>
#include <map>
#include <vector>

namespace cuspidal {

class LegPolynomial {
 public:
  static constexpr int kVars = 6;
  using Exponents = std::array<unsigned char, kVars>;

  LegPolynomial() = default;
  static LegPolynomial constant(const mpz_class& c);
  static LegPolynomial variable(int index);  // 0..5 = X1, Y1, X2, Y2, X3, Y3
  static LegPolynomial X(int leg) { return variable(2 * (leg - 1)); }
  static LegPolynomial Y(int leg) { return variable(2 * (leg - 1) + 1); }

  LegPolynomial operator+(const LegPolynomial& o) const;
  LegPolynomial operator-(const LegPolynomial& o) const;
  LegPolynomial operator*(const LegPolynomial& o) const;
  LegPolynomial operator*(const mpz_class& s) const;
  LegPolynomial operator-() const { return *this * mpz_class(-1); }
  bool operator==(const LegPolynomial& o) const { return terms_ == o.terms_; }
  bool is_zero() const { return terms_.empty(); }

  // d/dtheta_leg, leg = 1, 2, 3.
  LegPolynomial d_theta(int leg) const;

  const std::map<Exponents, mpz_class>& terms() const { return terms_; }

  // Evaluates with values in any commutative ring T given by the callbacks.
  template <class T>
  T evaluate(const std::array<T, kVars>& values, const std::function<T(const mpz_class&)>& from_int,
             const std::function<T(const T&, const T&)>& add,
             const std::function<T(const T&, const T&)>& mul) const;

 private:
  void add_term(const Exponents& e, const mpz_class& c);
  std::map<Exponents, mpz_class> terms_;
};

template <class T>
T LegPolynomial::evaluate(const std::array<T, kVars>& values,
                          const std::function<T(const mpz_class&)>& from_int,
                          const std::function<T(const T&, const T&)>& add,
                          const std::function<T(const T&, const T&)>& mul) const {
  // Multivariate Horner: the terms are sorted lexicographically by exponents (X1 first), so
  // the terms sharing exponents of the first v variables are contiguous and sorted by the
  // exponent of variable v; each such group is a polynomial in variable v whose coefficients
  // are evaluated recursively. One product per trie node instead of up to six per term.
  std::array<std::vector<T>, kVars> powers;
  for (int v = 0; v < kVars; ++v) powers[v].push_back(from_int(1));
  auto power = [&](int v, int e) -> const T& {
    while (int(powers[v].size()) <= e) powers[v].push_back(mul(powers[v].back(), values[v]));
    return powers[v][e];
  };
  using Iter = typename std::map<Exponents, mpz_class>::const_iterator;
  std::function<T(Iter, Iter, int)> horner = [&](Iter begin, Iter end, int v) -> T {
    if (v == kVars) return from_int(begin->second);  // one term: the exponents are all equal
    // The groups of equal exponent of v, highest first: r = r x^(gap) + group.
    std::vector<std::pair<Iter, Iter>> groups;
    for (Iter it = begin; it != end;) {
      Iter next = it;
      while (next != end && next->first[v] == it->first[v]) ++next;
      groups.emplace_back(it, next);
      it = next;
    }
    T r = horner(groups.back().first, groups.back().second, v + 1);
    for (size_t g = groups.size() - 1; g-- > 0;) {
      const int gap = groups[g + 1].first->first[v] - groups[g].first->first[v];
      r = add(mul(r, power(v, gap)), horner(groups[g].first, groups[g].second, v + 1));
    }
    const int lowest = groups.front().first->first[v];
    return lowest ? mul(r, power(v, lowest)) : r;
  };
  if (terms_.empty()) return from_int(0);
  return horner(terms_.begin(), terms_.end(), 0);
}

}  // namespace cuspidal
