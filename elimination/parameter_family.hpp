// The cusp problem at a fixed L1 with a design parameter as the variable u (docs/families.md,
// "Columns"): the slice family of elimination/l1_family.hpp with u in place of L1, so that
// Q(t1, u), its proof and the critical polynomials in u are built by the same code as over L1.
//  - a2, a3x, a3y: u is the coordinate minus an integer offset (value = offset + u; the offset
//    puts the range of interest at u > 0, where the critical values are isolated); the slice at
//    an integer u = c is the design's at L1 scaled once (the scale factor of the other lengths),
//    the coordinate c + offset times that scale: linear in c;
//  - scale (the platform scaled about B1 by s): the design (base, s x platform, L1) is similar to
//    (base / s, platform, L1 / s), so u = 1/s moves the base and L1 linearly and the platform
//    (so the field K = Q(sqrt(D))) not at all: value = 1/u.
// d1, d2, d3 are not variables of such a family: p = (d1^2 + d3^2 - d2^2) / (2 d1) is rational in
// them and q = sqrt(d3^2 - p^2) moves K with them (docs/families.md, "Columns").
#pragma once
#include <gmpxx.h>

#include <optional>
#include <string>

#include "elimination/l1_family.hpp"
#include "kinematics/geometry.hpp"

namespace cuspidal {

enum class DesignVariable { A2, A3x, A3y, InverseScale };

struct ParameterFamily {
  DesignVariable variable = DesignVariable::A3y;
  std::string name;        // "a2", "a3x", "a3y", "scale"
  long offset = 0;         // a2, a3x, a3y: value = offset + u
  mpq_class L1;
  SliceFamily slices;
  // The parameter's value at u, and u at a value (both exact; scale: 1/u).
  mpq_class value_at(const mpq_class& u) const;
  mpq_class u_at(const mpq_class& value) const;
};

// g: the base design (its own value of the parameter is replaced); L1 > 0 fixed. offset as above
// (ignored for scale).
ParameterFamily parameter_family(const Geometry& g, DesignVariable v, const mpq_class& L1, long offset = 0);

// The slice of `s` with every length (and the scale factor) times b > 0: the same design.
ScaledSlice scaled_by(const ScaledSlice& s, const mpz_class& b);

}  // namespace cuspidal
