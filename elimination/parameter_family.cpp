#include "elimination/parameter_family.hpp"

#include <stdexcept>

namespace cuspidal {

ScaledSlice scaled_by(const ScaledSlice& s, const mpz_class& b) {
  ScaledSlice r = s;
  for (mpz_class* x : {&r.lambda, &r.a2, &r.a3x, &r.a3y, &r.d1, &r.d2, &r.d3, &r.L1, &r.p, &r.s}) *x *= b;
  return r;
}

namespace {

const char* name_of(DesignVariable v) {
  switch (v) {
    case DesignVariable::A2: return "a2";
    case DesignVariable::A3x: return "a3x";
    case DesignVariable::A3y: return "a3y";
    case DesignVariable::InverseScale: return "scale";
  }
  return "?";
}

// The slice of the family at u = num / den, scaled by den from the base slice (one scale for every
// integer u: den = 1).
ScaledSlice slice_at(const ScaledSlice& base, DesignVariable v, long offset, const mpz_class& num, const mpz_class& den) {
  ScaledSlice s = scaled_by(base, den);
  const mpz_class coordinate = (offset * den + num) * base.lambda;  // (offset + u) lambda den
  switch (v) {
    case DesignVariable::A2: s.a2 = coordinate; break;
    case DesignVariable::A3x: s.a3x = coordinate; break;
    case DesignVariable::A3y: s.a3y = coordinate; break;
    case DesignVariable::InverseScale:
      // (base u, platform, L1 u) times den: the base and L1 times num, the platform times den.
      s.a2 = base.a2 * num;
      s.a3x = base.a3x * num;
      s.a3y = base.a3y * num;
      s.L1 = base.L1 * num;
      break;
  }
  return s;
}

}  // namespace

mpq_class ParameterFamily::value_at(const mpq_class& u) const {
  if (variable == DesignVariable::InverseScale) {
    if (u == 0) throw std::logic_error("parameter family: scale at u = 0");
    return 1 / u;
  }
  return offset + u;
}

mpq_class ParameterFamily::u_at(const mpq_class& value) const {
  if (variable == DesignVariable::InverseScale) {
    if (value == 0) throw std::logic_error("parameter family: u at scale 0");
    return 1 / value;
  }
  return value - offset;
}

ParameterFamily parameter_family(const Geometry& g, DesignVariable v, const mpq_class& L1, long offset) {
  ParameterFamily f;
  f.variable = v;
  f.name = name_of(v);
  f.offset = v == DesignVariable::InverseScale ? 0 : offset;
  f.L1 = L1;
  const ScaledSlice base = ScaledSlice::make(g, L1);
  const long off = f.offset;
  f.slices.variable = f.name == "scale" ? "1/scale" : f.name;
  f.slices.integer_slice = [base, v, off](long c) { return slice_at(base, v, off, mpz_class(c), mpz_class(1)); };
  f.slices.rational_slice = [base, v, off](const mpq_class& u) {
    return slice_at(base, v, off, u.get_num(), u.get_den());
  };
  f.slices.bounds = SliceFamily::Bounds::Homogeneous;
  f.slices.skip_special_nodes = true;
  return f;
}

}  // namespace cuspidal
