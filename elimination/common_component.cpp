#include "elimination/common_component.hpp"

#include <flint/fmpz_mpoly.h>

namespace cuspidal {
namespace {

void to_mpoly(fmpz_mpoly_t out, const IntPoly2& p, const fmpz_mpoly_ctx_t ctx) {
  fmpz_mpoly_zero(out, ctx);
  fmpz_t c;
  fmpz_init(c);
  for (int i = 0; i <= p.deg1(); ++i)
    for (int j = 0; j <= p.deg2(); ++j) {
      if (p.at(i, j) == 0) continue;
      fmpz_set_mpz(c, p.at(i, j).get_mpz_t());
      ulong e[2] = {ulong(i), ulong(j)};
      fmpz_mpoly_set_coeff_fmpz_ui(out, c, e, ctx);
    }
  fmpz_clear(c);
}

IntPoly2 from_mpoly(const fmpz_mpoly_t p, const fmpz_mpoly_ctx_t ctx) {
  if (fmpz_mpoly_is_zero(p, ctx)) return IntPoly2::constant(0);
  const slong d1 = fmpz_mpoly_degree_si(p, 0, ctx), d2 = fmpz_mpoly_degree_si(p, 1, ctx);
  IntPoly2 r(static_cast<int>(d1), static_cast<int>(d2));
  fmpz_t c;
  fmpz_init(c);
  for (slong i = 0; i <= d1; ++i)
    for (slong j = 0; j <= d2; ++j) {
      ulong e[2] = {ulong(i), ulong(j)};
      fmpz_mpoly_get_coeff_fmpz_ui(c, p, e, ctx);
      fmpz_get_mpz(r.at(int(i), int(j)).get_mpz_t(), c);
    }
  fmpz_clear(c);
  return r;
}

}  // namespace

bool common_component(const ZwPoly2& f, const ZwPoly2& h, ZwPoly2* g, ZwPoly2* f1, ZwPoly2* h1) {
  if (!f.b.is_zero() || !h.b.is_zero()) return false;
  fmpz_mpoly_ctx_t ctx;
  fmpz_mpoly_ctx_init(ctx, 2, ORD_LEX);
  fmpz_mpoly_t F, H, G, Q;
  fmpz_mpoly_init(F, ctx); fmpz_mpoly_init(H, ctx); fmpz_mpoly_init(G, ctx); fmpz_mpoly_init(Q, ctx);
  to_mpoly(F, f.a, ctx);
  to_mpoly(H, h.a, ctx);
  bool ok = fmpz_mpoly_gcd(G, F, H, ctx);
  if (ok) {
    g->a = from_mpoly(G, ctx);
    g->b = IntPoly2::constant(0);
    ok = fmpz_mpoly_divides(Q, F, G, ctx);
    f1->a = from_mpoly(Q, ctx);
    f1->b = IntPoly2::constant(0);
    ok = ok && fmpz_mpoly_divides(Q, H, G, ctx);
    h1->a = from_mpoly(Q, ctx);
    h1->b = IntPoly2::constant(0);
  }
  fmpz_mpoly_clear(F, ctx); fmpz_mpoly_clear(H, ctx); fmpz_mpoly_clear(G, ctx); fmpz_mpoly_clear(Q, ctx);
  fmpz_mpoly_ctx_clear(ctx);
  return ok;
}

}  // namespace cuspidal
