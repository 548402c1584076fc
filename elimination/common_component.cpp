#include "elimination/common_component.hpp"

#include <flint/fmpz_mpoly.h>

#include "algebra/bivariate_mpoly.hpp"

namespace cuspidal {

bool common_component(const ZwPoly2& f, const ZwPoly2& h, ZwPoly2* g, ZwPoly2* f1, ZwPoly2* h1) {
  if (!f.b.is_zero() || !h.b.is_zero()) return false;
  const FmpzMpolyCtx ctx(2, ORD_LEX);
  const FmpzMpoly F = to_mpoly(f.a, ctx), H = to_mpoly(h.a, ctx);
  FmpzMpoly G(ctx), Q(ctx);
  bool ok = fmpz_mpoly_gcd(G.get(), F.get(), H.get(), ctx.get());
  if (ok) {
    g->a = from_mpoly(G);
    g->b = IntPoly2::constant(0);
    ok = fmpz_mpoly_divides(Q.get(), F.get(), G.get(), ctx.get());
    f1->a = from_mpoly(Q);
    f1->b = IntPoly2::constant(0);
    ok = ok && fmpz_mpoly_divides(Q.get(), H.get(), G.get(), ctx.get());
    h1->a = from_mpoly(Q);
    h1->b = IntPoly2::constant(0);
  }
  return ok;
}

}  // namespace cuspidal
