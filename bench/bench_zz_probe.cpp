#include <cstdio>
#include "apps/edges/io/geometry_input.hpp"
#include "elimination/quotient.hpp"
#include "elimination/resultant.hpp"
#include "kinematics/constraints.hpp"
#include "kinematics/slice_equations.hpp"
using namespace cuspidal;
int main(int argc, char** argv) {
  Geometry g = resolve_geometry(argv[1]);
  ScaledSlice s = ScaledSlice::make(g, mpq_class(argv[2]));
  auto e = paper_equations(s, derive_constraints(s));
  ZwPoly R = resultant_in_t(e.eq6, e.eq11, s.field);
  ZwPoly c0 = coefficient_in_t(e.eq6, 0), cm = coefficient_in_t(e.eq6, e.eq6.deg2());
  ZwPoly h0 = coefficient_in_t(e.eq11, 0), hm = coefficient_in_t(e.eq11, e.eq11.deg2());
  printf("field %s eq6 (%d,%d) eq11 (%d,%d) R deg %ld\n", s.field.describe().c_str(), e.eq6.deg1(), e.eq6.deg2(), e.eq11.deg1(), e.eq11.deg2(), R.degree());
  ZwPoly a = gcd_over_K(c0, cm, s.field); printf("gcd(c0, cm) deg %ld\n", a.degree());
  ZwPoly b = gcd_over_K(c0, h0, s.field); printf("gcd(c0, h0) deg %ld\n", b.degree());
  ZwPoly c = gcd_over_K(cm, hm, s.field); printf("gcd(cm, hm) deg %ld\n", c.degree());
  ZwPoly d = gcd_over_K(a, gcd_over_K(h0, hm, s.field), s.field); printf("gcd(all four) deg %ld: %s\n", d.degree(), d.a.to_string("t1").c_str());
}
