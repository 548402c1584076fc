// The fiber of a slice polynomial over a real t1 (a certified ball): the roots in t of
// G(t1, t), certified isolated, with realness decided. When the leading coefficient in t
// cannot be shown nonzero, the fiber is taken in the rotated variable t' = -1/t
// (alpha = alpha' + pi), so that alpha = pi (t = infinity, the half-angle's blind spot) is an
// ordinary root t' = 0 instead of a degree drop.
#pragma once
#include <string>
#include <vector>

#include "algebra/zw_poly.hpp"
#include "roots/arb_util.hpp"

namespace cuspidal {

// G(t1, t) as its coefficients in t (polynomials in t1), and the same for H.
struct SlicePolynomial {
  std::vector<ZwPoly> coeff_in_t;  // G = sum_j coeff_in_t[j](t1) t^j
  static SlicePolynomial from(const ZwPoly2& f);
  int degree_in_t() const { return int(coeff_in_t.size()) - 1; }
};

struct FiberRoot {
  Acb t;       // the root (of t, or of t' = -1/t when the fiber is rotated)
  bool real = false;
};

struct Fiber {
  bool ok = false;
  std::string why;      // when !ok
  bool rotated = false; // roots are t' = -1/t, alpha = 2 atan(t') + pi
  std::vector<FiberRoot> roots;
};

// Coefficients in t (or t') of P at the ball t1.
std::vector<Acb> fiber_coefficients(const SlicePolynomial& P, const Arb& t1, const Arb& w, bool rotated,
                                    slong prec);

Fiber solve_fiber(const SlicePolynomial& G, const Arb& t1, const Arb& w, slong prec);

// P(t1, t) restricted to the fiber over the ball t1, in the fiber's variable (t, or t' when
// `rotated`): evaluated once per fiber, then at each of its roots.
class FiberRestriction {
 public:
  FiberRestriction(const SlicePolynomial& P, const Arb& t1, const Arb& w, bool rotated, slong prec);
  Acb at(const Acb& root) const;

 private:
  AcbPoly poly_;
  slong prec_;
};


// A double fiber (the curve's fiber has a multiple root, so its roots cannot be isolated): the
// common root of G and H over the ball t1, when they have exactly one, from the first
// subresultant S1 = s1 t + s0 in t (a rational univariate representation, t = -s0 / s1). With
// t1 a root of Res_t(G, H), one leading coefficient nonzero at t1 and s1 nonzero there, gcd(G,
// H) has degree exactly 1 over t1: the common root is unique, real for a real t1, and needs no
// isolation of the fiber. Tries t, then t' = -1/t (*rotated). False when not certified.
bool unique_common_root(const SlicePolynomial& G, const SlicePolynomial& H, const Arb& t1, const Arb& w, slong prec,
                        Arb* root, bool* rotated);

// alpha in (-pi, pi] from a real fiber root (in t, or in t' = -1/t when rotated).
Arb alpha_of(const Fiber& fiber, const Acb& root, slong prec);
Arb alpha_of(const Acb& root, bool rotated, slong prec);

}  // namespace cuspidal
