#include "algebra/bivariate_mpoly.hpp"

namespace cuspidal {

FmpzMpoly to_mpoly(const IntPoly2& p, const FmpzMpolyCtx& ctx) {
  FmpzMpoly out(ctx);
  Fmpz c;
  for (int i = 0; i <= p.deg1(); ++i)
    for (int j = 0; j <= p.deg2(); ++j) {
      if (p.at(i, j) == 0) continue;
      fmpz_set_mpz(c.get(), p.at(i, j).get_mpz_t());
      ulong e[2] = {ulong(i), ulong(j)};
      fmpz_mpoly_set_coeff_fmpz_ui(out.get(), c.get(), e, ctx.get());
    }
  return out;
}

IntPoly2 from_mpoly(const FmpzMpoly& p) {
  const fmpz_mpoly_ctx_struct* ctx = p.context().get();
  if (fmpz_mpoly_is_zero(p.get(), ctx)) return IntPoly2::constant(0);
  const slong d1 = fmpz_mpoly_degree_si(p.get(), 0, ctx), d2 = fmpz_mpoly_degree_si(p.get(), 1, ctx);
  IntPoly2 r(static_cast<int>(d1), static_cast<int>(d2));
  Fmpz c;
  for (slong i = 0; i <= d1; ++i)
    for (slong j = 0; j <= d2; ++j) {
      ulong e[2] = {ulong(i), ulong(j)};
      fmpz_mpoly_get_coeff_fmpz_ui(c.get(), p.get(), e, ctx);
      fmpz_get_mpz(r.at(int(i), int(j)).get_mpz_t(), c.get());
    }
  return r;
}

}  // namespace cuspidal
