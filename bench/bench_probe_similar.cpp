#include <cstdio>
#include "apps/io/geometry_input.hpp"
#include "elimination/resultant.hpp"
#include "kinematics/constraints.hpp"
#include "kinematics/scaled_slice.hpp"
#include "kinematics/slice_equations.hpp"
using namespace cuspidal;
int main(int argc, char** argv) {
  Geometry g = resolve_geometry(argv[1]);
  ScaledSlice s = ScaledSlice::make(g, mpq_class(argv[2]));
  auto sys = derive_constraints(s);
  auto e = paper_equations(s, sys);
  printf("field %s flat %d\n", s.field.describe().c_str(), s.flat);
  printf("eq6 bideg (%d,%d); eq11 (%d,%d)\n", e.eq6.deg1(), e.eq6.deg2(), e.eq11.deg1(), e.eq11.deg2());
  for (int j = 0; j <= e.eq6.deg2(); ++j) { ZwPoly c = coefficient_in_t(e.eq6, j); printf(" eq6 t^%d coeff: deg %ld zero %d\n", j, c.degree(), c.is_zero()); }
  ZwPoly g0 = coefficient_in_t(e.eq11, 0), gl = coefficient_in_t(e.eq11, e.eq11.deg2());
  printf(" eq11 t^0 coeff deg %ld; lc deg %ld\n", g0.degree(), gl.degree());
  printf(" eq6 t^0: %s\n", coefficient_in_t(e.eq6, 0).a.to_string("t1").substr(0, 300).c_str());
}
