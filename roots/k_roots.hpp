// Certified roots of a square-free polynomial Q over K = Q(w) (real embedding w = +sqrt D):
// Arb's Durand-Kerner iteration with validated inclusion (acb_poly_find_roots), coefficients
// as balls. Realness: the conjugate of a root's box meets no other root's box (Q has real
// coefficients, so the conjugate root lies in that box: it is the root itself).
#pragma once
#include <vector>

#include "algebra/zw_poly.hpp"
#include "roots/arb_util.hpp"

namespace cuspidal {

class KRoots {
 public:
  KRoots(ZwPoly Q, mpz_class D, bool rational) : Q_(std::move(Q)), D_(std::move(D)), rational_(rational) {}
  // All roots at the target precision; false when they cannot be isolated (e.g. Q not
  // square-free) below max_prec.
  bool isolate(slong target_prec, slong max_prec = 4096);
  // Tighter enclosures (keeps the order); no-op below the current precision.
  bool refine(slong target_prec);
  const std::vector<Acb>& roots() const { return roots_; }
  const std::vector<bool>& real() const { return real_; }
  const ZwPoly& polynomial() const { return Q_; }

 private:
  bool find(slong prec, bool use_initial);
  ZwPoly Q_;
  mpz_class D_;
  bool rational_;
  slong prec_ = 0;
  std::vector<Acb> roots_;
  std::vector<bool> real_;
};

}  // namespace cuspidal
