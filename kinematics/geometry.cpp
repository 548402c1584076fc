#include "kinematics/geometry.hpp"

namespace cuspidal {

Geometry Geometry::from_strings(const GeometryInput& input) {
  Geometry g;
  g.input_ = input;
  for (int i = 0; i < 6; ++i) g.v_[i] = parse_exact_number(input.text[i], GeometryInput::kKeys[i]);
  if (g.a2() <= 0)
    throw InputError("a2", "must be positive (A2 = (a2, 0) lies on the positive x-axis), got " + input.text[0]);
  if (g.a3y() == 0)
    throw InputError("a3y", "is 0: the base A1, A2, A3 is collinear (a degenerate base, not a 3-RPR design)");
  for (int i = 3; i < 6; ++i)
    if (g.v_[i] <= 0)
      throw InputError(GeometryInput::kKeys[i], "platform side must be positive, got " + input.text[i]);
  for (int i = 3; i < 6; ++i) {
    const int j = 3 + (i - 3 + 1) % 3, k = 3 + (i - 3 + 2) % 3;
    if (g.v_[i] > g.v_[j] + g.v_[k])
      throw InputError(GeometryInput::kKeys[i],
                       std::string("violates the triangle inequality: ") + GeometryInput::kKeys[i] + " > " +
                           GeometryInput::kKeys[j] + " + " + GeometryInput::kKeys[k] + " (no platform triangle)");
  }
  return g;
}

mpq_class Geometry::p() const { return (d1() * d1() + d3() * d3() - d2() * d2()) / (2 * d1()); }

mpq_class Geometry::q_squared() const {
  const mpq_class pp = p();
  return d3() * d3() - pp * pp;
}

}  // namespace cuspidal
