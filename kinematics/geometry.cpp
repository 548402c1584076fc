#include "kinematics/geometry.hpp"

#include "kinematics/scaled_slice.hpp"

namespace cuspidal {

Geometry Geometry::from_strings(const GeometryInput& input) {
  Geometry g;
  g.input_ = input;
  for (int i = 0; i < 6; ++i) g.v_[i] = parse_exact_number(input.text[i], GeometryInput::kKeys[i]);
  if (g.a2() <= 0)
    throw InputError("a2", "must be positive (A2 = (a2, 0) lies on the positive x-axis), got " + input.text[0]);
  // A collinear base (a3y = 0) is a 3-RPR design as long as its three points are distinct.
  if (g.a3y() == 0 && g.a3x() == 0)
    throw InputError("a3x", "A3 = A1 = (0, 0): coincident base points (a collinear base needs three distinct points)");
  if (g.a3y() == 0 && g.a3x() == g.a2())
    throw InputError("a3x", "A3 = A2: coincident base points (a collinear base needs three distinct points)");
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
  // The scale limit among the design's own lengths (with L1 it is checked per slice).
  check_length_ratio(g, g.d1());
  return g;
}

mpq_class Geometry::p() const { return (d1() * d1() + d3() * d3() - d2() * d2()) / (2 * d1()); }

mpq_class Geometry::q_squared() const {
  const mpq_class pp = p();
  return d3() * d3() - pp * pp;
}

}  // namespace cuspidal
