#include "elimination/common_component.hpp"

#include <flint/fmpz_mpoly.h>

#include "algebra/owners.hpp"

namespace cuspidal {
namespace {

void to_mpoly(FmpzMpoly* out, const IntPoly2& p, const FmpzMpolyCtx& ctx) {
  fmpz_mpoly_zero(out->get(), ctx.get());
  Fmpz c;
  for (int i = 0; i <= p.deg1(); ++i)
    for (int j = 0; j <= p.deg2(); ++j) {
      if (p.at(i, j) == 0) continue;
      fmpz_set_mpz(c.get(), p.at(i, j).get_mpz_t());
      ulong e[2] = {ulong(i), ulong(j)};
      fmpz_mpoly_set_coeff_fmpz_ui(out->get(), c.get(), e, ctx.get());
    }
}

IntPoly2 from_mpoly(const FmpzMpoly& p, const FmpzMpolyCtx& ctx) {
  if (fmpz_mpoly_is_zero(p.get(), ctx.get())) return IntPoly2::constant(0);
  const slong d1 = fmpz_mpoly_degree_si(p.get(), 0, ctx.get()), d2 = fmpz_mpoly_degree_si(p.get(), 1, ctx.get());
  IntPoly2 r(static_cast<int>(d1), static_cast<int>(d2));
  Fmpz c;
  for (slong i = 0; i <= d1; ++i)
    for (slong j = 0; j <= d2; ++j) {
      ulong e[2] = {ulong(i), ulong(j)};
      fmpz_mpoly_get_coeff_fmpz_ui(c.get(), p.get(), e, ctx.get());
      fmpz_get_mpz(r.at(int(i), int(j)).get_mpz_t(), c.get());
    }
  return r;
}

}  // namespace

bool common_component(const ZwPoly2& f, const ZwPoly2& h, ZwPoly2* g, ZwPoly2* f1, ZwPoly2* h1) {
  if (!f.b.is_zero() || !h.b.is_zero()) return false;
  const FmpzMpolyCtx ctx(2, ORD_LEX);
  FmpzMpoly F(ctx), H(ctx), G(ctx), Q(ctx);
  to_mpoly(&F, f.a, ctx);
  to_mpoly(&H, h.a, ctx);
  bool ok = fmpz_mpoly_gcd(G.get(), F.get(), H.get(), ctx.get());
  if (ok) {
    g->a = from_mpoly(G, ctx);
    g->b = IntPoly2::constant(0);
    ok = fmpz_mpoly_divides(Q.get(), F.get(), G.get(), ctx.get());
    f1->a = from_mpoly(Q, ctx);
    f1->b = IntPoly2::constant(0);
    ok = ok && fmpz_mpoly_divides(Q.get(), H.get(), G.get(), ctx.get());
    h1->a = from_mpoly(Q, ctx);
    h1->b = IntPoly2::constant(0);
  }
  return ok;
}

}  // namespace cuspidal
