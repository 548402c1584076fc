// The engine's modular resultant against CGAL's generic subresultant-based resultant over
// CGAL::Sqrt_extension, on the real equations of the paper's slice and on the flat platform's
// pose-map equations: two independent implementations must agree coefficient by coefficient.
#include <catch2/catch.hpp>

#ifdef CUSPIDAL_HAVE_CGAL
#include <CGAL/Gmpz.h>
#include <CGAL/Polynomial.h>
#include <CGAL/Sqrt_extension.h>

#include "apps/edges/io/geometry_input.hpp"
#include "elimination/resultant.hpp"
#include "kinematics/slice_equations.hpp"

using namespace cuspidal;
using Ext = CGAL::Sqrt_extension<CGAL::Gmpz, CGAL::Gmpz>;
using Poly1 = CGAL::Polynomial<Ext>;
using Poly2 = CGAL::Polynomial<Poly1>;

namespace {

Poly2 to_cgal(const ZwPoly2& f, const mpz_class& D) {
  std::vector<Poly1> outer;
  for (int j = 0; j <= f.deg2(); ++j) {
    std::vector<Ext> inner;
    for (int i = 0; i <= f.deg1(); ++i)
      inner.push_back(Ext(CGAL::Gmpz(f.a.get(i, j).get_mpz_t()), CGAL::Gmpz(f.b.get(i, j).get_mpz_t()),
                          CGAL::Gmpz(D.get_mpz_t())));
    outer.push_back(Poly1(inner.begin(), inner.end()));
  }
  return Poly2(outer.begin(), outer.end());
}

bool agree_up_to_sign(const Poly1& c, const ZwPoly& r) {
  if (c.degree() != r.degree()) return false;
  bool same = true, negated = true;
  for (int i = 0; i <= c.degree(); ++i) {
    const mpz_class a(c[i].a0().mpz()), b(c[i].a1().mpz());
    same = same && a == r.a.coeff(i) && b == r.b.coeff(i);
    negated = negated && a == -r.a.coeff(i) && b == -r.b.coeff(i);
  }
  return same || negated;
}

}  // namespace

TEST_CASE("modular resultant equals CGAL's on the paper's Eq. 6 / Eq. 11 pair", "[elimination][cgal]") {
  const ScaledSlice s = ScaledSlice::make(resolve_geometry("zein2006"), parse_exact_number("14.98", "L1"));
  const PaperEquations e = paper_equations(s, derive_constraints(s));
  const ZwPoly mine = resultant_in_t(e.eq6, e.eq11, s.field, nullptr, 2);
  CHECK(mine.degree() == 96);
  CHECK(agree_up_to_sign(CGAL::resultant(to_cgal(e.eq6, s.field.D()), to_cgal(e.eq11, s.field.D())), mine));
}

TEST_CASE("modular resultant equals CGAL's on Whitney's equations (rational field)", "[elimination][cgal]") {
  const ScaledSlice s = ScaledSlice::make(resolve_geometry("zein2006b"), parse_exact_number("5", "L1"));
  const WhitneyEquations w = whitney_equations(s);
  const ZwPoly mine = resultant_in_t(w.g, w.h2, s.field);
  CHECK(agree_up_to_sign(CGAL::resultant(to_cgal(w.g, mpz_class(1)), to_cgal(w.h2, mpz_class(1))), mine));
}
#endif
