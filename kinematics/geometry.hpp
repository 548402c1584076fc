// The 3-RPR design: A1 = (0, 0), A2 = (a2, 0), A3 = (a3x, a3y); platform sides
// d1 = |B1B2|, d2 = |B2B3|, d3 = |B3B1|. All exact rationals, validated once, immutable.
#pragma once
#include <gmpxx.h>

#include <array>
#include <string>

#include "algebra/exact_number.hpp"

namespace cuspidal {

struct GeometryInput {
  // The six numbers as the user wrote them (kept for output), in the order below.
  std::array<std::string, 6> text;
  static constexpr std::array<const char*, 6> kKeys = {"a2", "a3x", "a3y", "d1", "d2", "d3"};
};

class Geometry {
 public:
  // Parses and validates; throws InputError naming the field.
  static Geometry from_strings(const GeometryInput& input);

  const mpq_class& a2() const { return v_[0]; }
  const mpq_class& a3x() const { return v_[1]; }
  const mpq_class& a3y() const { return v_[2]; }
  const mpq_class& d1() const { return v_[3]; }
  const mpq_class& d2() const { return v_[4]; }
  const mpq_class& d3() const { return v_[5]; }
  const GeometryInput& input() const { return input_; }

  // B3 = B1 + R(alpha) (p, q): p = (d1^2 + d3^2 - d2^2) / (2 d1), q^2 = d3^2 - p^2 >= 0, q >= 0.
  mpq_class p() const;
  mpq_class q_squared() const;
  // B3 on the segment B1B2 (d_i = d_j + d_k): q = 0, the distance Jacobian is singular everywhere.
  bool flat_platform() const { return q_squared() == 0; }

 private:
  std::array<mpq_class, 6> v_;
  GeometryInput input_;
};

}  // namespace cuspidal
