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
  // Powers are cached per variable: the derivation produces many shared monomials.
  std::array<std::vector<T>, kVars> powers;
  for (int v = 0; v < kVars; ++v) powers[v].push_back(from_int(1));
  auto power = [&](int v, int e) -> const T& {
    while (int(powers[v].size()) <= e) powers[v].push_back(mul(powers[v].back(), values[v]));
    return powers[v][e];
  };
  T sum = from_int(0);
  for (const auto& [e, c] : terms_) {
    T term = from_int(c);
    for (int v = 0; v < kVars; ++v)
      if (e[v]) term = mul(term, power(v, e[v]));
    sum = add(sum, term);
  }
  return sum;
}

}  // namespace cuspidal
