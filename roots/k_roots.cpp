#include "roots/k_roots.hpp"

namespace cuspidal {

bool KRoots::find(slong prec, bool use_initial) {
  const long n = Q_.degree();
  if (n <= 0) {
    roots_.clear();
    real_.clear();
    return true;
  }
  const Arb w = sqrt_ball(rational_ ? mpz_class(1) : D_, prec);
  acb_poly_t poly;
  acb_poly_init(poly);
  for (long k = 0; k <= n; ++k) {
    ZwPoly c;
    c.a.set_coeff(0, Q_.a.coeff(k));
    c.b.set_coeff(0, Q_.b.coeff(k));
    Arb zero;
    Arb v = evaluate(c, zero, w, prec);
    acb_t z;
    acb_init(z);
    acb_set_arb(z, v.get());
    acb_poly_set_coeff_acb(poly, k, z);
    acb_clear(z);
  }
  acb_ptr out = _acb_vec_init(n);
  acb_ptr init = nullptr;
  if (use_initial && long(roots_.size()) == n) {
    init = _acb_vec_init(n);
    for (long k = 0; k < n; ++k) {
      acb_set(init + k, roots_[k].get());
      mag_zero(arb_radref(acb_realref(init + k)));
      mag_zero(arb_radref(acb_imagref(init + k)));
    }
  }
  const slong isolated = acb_poly_find_roots(out, poly, init, 0, prec);
  acb_poly_clear(poly);
  if (init) _acb_vec_clear(init, n);
  if (isolated != n) {
    _acb_vec_clear(out, n);
    return false;
  }
  std::vector<Acb> fresh(n);
  for (long k = 0; k < n; ++k) acb_set(fresh[k].get(), out + k);
  _acb_vec_clear(out, n);
  // Keep the previous order when refining (match by overlap).
  if (use_initial && long(roots_.size()) == n) {
    std::vector<Acb> ordered(n);
    for (long k = 0; k < n; ++k) {
      bool found = false;
      for (long j = 0; j < n && !found; ++j)
        if (acb_overlaps(roots_[k].get(), fresh[j].get())) { ordered[k] = fresh[j]; found = true; }
      if (!found) return false;
    }
    fresh = std::move(ordered);
  }
  roots_ = std::move(fresh);
  real_.assign(n, false);
  for (long i = 0; i < n; ++i) {
    Acb conj;
    acb_conj(conj.get(), roots_[i].get());
    bool alone = arb_contains_zero(acb_imagref(roots_[i].get()));
    for (long j = 0; j < n && alone; ++j)
      if (j != i && acb_overlaps(conj.get(), roots_[j].get())) alone = false;
    real_[i] = alone;
    if (alone) arb_zero(acb_imagref(roots_[i].get()));
  }
  prec_ = prec;
  return true;
}

bool KRoots::isolate(slong target_prec, slong max_prec) {
  for (slong prec = target_prec; prec <= max_prec; prec *= 2)
    if (find(prec, false)) return true;
  return false;
}

bool KRoots::refine(slong target_prec) {
  if (prec_ >= target_prec) return true;
  return find(target_prec, true);
}

}  // namespace cuspidal
