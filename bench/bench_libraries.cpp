// The measurement behind the library choice (docs/libraries.md): the paper's resultant
// Res_t(L1 L2 L3 Eq. 6, Eq. 11) of the zein2006 slice L1 = 14.98 over Z[sqrt(D)], computed by
// the engine's modular evaluation/interpolation (FLINT nmod arithmetic, 1 and 2 threads) and
// by CGAL's generic resultant on CGAL::Polynomial over CGAL::Sqrt_extension<Gmpz, Gmpz>.
// Both results are compared coefficient by coefficient.
#include <CGAL/Gmpz.h>
#include <CGAL/Polynomial.h>
#include <CGAL/Polynomial_traits_d.h>
#include <CGAL/Sqrt_extension.h>

#include "apps/edges/io/geometry_input.hpp"
#include "elimination/resultant.hpp"
#include "harness.hpp"
#include "kinematics/slice_equations.hpp"

using namespace cuspidal;
using Ext = CGAL::Sqrt_extension<CGAL::Gmpz, CGAL::Gmpz>;
using Poly1 = CGAL::Polynomial<Ext>;
using Poly2 = CGAL::Polynomial<Poly1>;  // outer variable t, inner t1

static CGAL::Gmpz gz(const mpz_class& v) { return CGAL::Gmpz(v.get_mpz_t()); }

// f(t1, t) with t outermost: sum_j (sum_i c_ij t1^i) t^j.
static Poly2 to_cgal(const ZwPoly2& f, const mpz_class& D) {
  std::vector<Poly1> outer;
  for (int j = 0; j <= f.deg2(); ++j) {
    std::vector<Ext> inner;
    for (int i = 0; i <= f.deg1(); ++i) inner.push_back(Ext(gz(f.a.get(i, j)), gz(f.b.get(i, j)), gz(D)));
    outer.push_back(Poly1(inner.begin(), inner.end()));
  }
  return Poly2(outer.begin(), outer.end());
}

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::atoi(argv[1]) : 5;
  const Geometry g = resolve_geometry("zein2006");
  const ScaledSlice s = ScaledSlice::make(g, parse_exact_number("14.98", "L1"));
  const ConstraintSystem sys = derive_constraints(s);
  const PaperEquations e = paper_equations(s, sys);
  ZwPoly R1;
  cuspidal_bench::measure("modular resultant (FLINT nmod), 1 thread", runs,
                          [&] { R1 = resultant_in_t(e.eq6, e.eq11, s.field, nullptr, 1); });
  cuspidal_bench::measure("modular resultant (FLINT nmod), 2 threads", runs,
                          [&] { R1 = resultant_in_t(e.eq6, e.eq11, s.field, nullptr, 2); });
  const Poly2 F = to_cgal(e.eq6, s.field.D()), G = to_cgal(e.eq11, s.field.D());
  Poly1 R2;
  cuspidal_bench::measure("CGAL::resultant over Sqrt_extension", std::max(1, runs / 5),
                          [&] { R2 = CGAL::resultant(F, G); }, 0);
  // The two must agree exactly (up to the sign convention of the variable order).
  bool same = R2.degree() == R1.degree(), negated = same;
  for (int i = 0; same || negated; ++i) {
    if (i > R2.degree()) break;
    const Ext c = R2[i];
    const mpz_class a(c.a0().mpz()), b(c.a1().mpz());
    same = same && a == R1.a.coeff(i) && b == R1.b.coeff(i);
    negated = negated && a == -R1.a.coeff(i) && b == -R1.b.coeff(i);
  }
  std::printf("results agree: %s\n", (same || negated) ? "yes" : "NO");
  return (same || negated) ? 0 : 1;
}
