// The paper's two manipulators and a helper to build a geometry from six exact strings,
// shared by the tests.
#pragma once
#include <array>
#include <string>

#include "kinematics/geometry.hpp"

namespace cuspidal_test {

inline cuspidal::Geometry geometry(const std::array<std::string, 6>& v) {
  cuspidal::GeometryInput in;
  in.text = v;
  return cuspidal::Geometry::from_strings(in);
}

const std::array<std::string, 6> kZein2006 = {"15.91", "0", "10", "17.04", "16.54", "20.84"};
const std::array<std::string, 6> kZein2006b = {"3", "1.1", "2.7", "1.3", "0.9", "0.4"};

}  // namespace cuspidal_test
