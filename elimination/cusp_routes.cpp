#include "elimination/cusp_routes.hpp"

#include "elimination/resultant.hpp"

namespace cuspidal {
namespace elimination {

Locus locus_from(const std::string& name, const std::string& reason, const ZwPoly2& f1, const ZwPoly2& f2,
                 const ScaledSlice& s) {
  Locus l;
  l.name = name;
  l.reason = reason;
  l.poly = resultant_in_t(f1, f2, s.field);
  l.norm = norm(l.poly, s.field);
  l.norm_factors = irreducible_factors(l.norm);
  return l;
}

const std::vector<KPairLocus>& paper_locus_pairs() {
  // u = row 1 of adj(J) = (k1 k2, -k2 k5, k3 k5) vanishes iff (k2, k5), (k2, k3) or (k1, k5) vanish;
  // v = column 1 = (k1 k2, k3 k4, -k1 k4) iff (k1, k3), (k1, k4) or (k2, k4). Either makes
  // Eq. 11 hold identically. Each k_i = 0 is a collinearity (algebra-facts: k1 (A2,B2,B3), ...).
  static const std::vector<KPairLocus> pairs = {
      {1, 4, "row1:k2=k5=0", "k2 = k5 = 0: legs 2 and 3 both pass through B1; row 1 of adj(J) vanishes, Eq. 11 holds identically"},
      {1, 2, "row1:k2=k3=0", "k2 = k3 = 0: A3, B3, B1, B2 aligned or L3 = 0; row 1 of adj(J) vanishes, Eq. 11 holds identically"},
      {0, 4, "row1:k1=k5=0", "k1 = k5 = 0: A2, B2, B3, B1 aligned or L2 = 0; row 1 of adj(J) vanishes, Eq. 11 holds identically"},
      {0, 2, "col1:k1=k3=0", "k1 = k3 = 0: legs 2 and 3 both along the line B2B3; column 1 of adj(J) vanishes, Eq. 11 holds identically"},
      {0, 3, "col1:k1=k4=0", "k1 = k4 = 0: legs 1 and 2 both pass through B3; column 1 of adj(J) vanishes, Eq. 11 holds identically"},
      {1, 3, "col1:k2=k4=0", "k2 = k4 = 0: legs 1 and 3 both along the line B1B3; column 1 of adj(J) vanishes, Eq. 11 holds identically"},
  };
  return pairs;
}

const char* const kWhitneyLocusName = "grad-L2=0";
const char* const kWhitneyLocusReason =
    "dL2^2/dtheta1 = dL2^2/dalpha = 0 (L2 stationary, e.g. L2 = 0): the kernel vector taken from the first row "
    "of dF vanishes, so grad g . k = 0 holds identically";

const char* const kWhitneyL3LocusName = "grad-L3=0";
const char* const kWhitneyL3LocusReason =
    "dL3^2/dtheta1 = dL3^2/dalpha = 0 (L3 stationary, e.g. L3 = 0): there a point with L3 = 0 is not a cusp (the leg "
    "is not differentiable, paper Sec. IV) and one with L3 > 0 is decided by the condition of the first row";

std::string locus_in_words(const std::string& name) {
  // A reason reads "<the vanishing pair>: <the poses in words>; <why Eq. 11 holds there>".
  const auto words = [](const std::string& reason) {
    const size_t colon = reason.find(": "), semicolon = reason.find(';');
    if (colon == std::string::npos) return reason;
    return reason.substr(colon + 2, semicolon == std::string::npos ? std::string::npos : semicolon - colon - 2);
  };
  for (const auto& p : paper_locus_pairs())
    if (name == p.name) return words(p.reason);
  if (name == kWhitneyLocusName) return "L2 stationary in the pose (e.g. L2 = 0)";
  if (name == kWhitneyL3LocusName) return "L3 stationary in the pose (e.g. L3 = 0)";
  return name;
}

RouteEquations paper_route(const ScaledSlice& s, const ConstraintSystem& sys, int threads) {
  RouteEquations r;
  r.route = Route::Paper;
  r.loci.push_back(half_angle_locus());
  // The loci need only the k_i: each is built beside Eq. 11, the largest part of the build.
  const auto& pairs = paper_locus_pairs();
  std::vector<Locus> loci(pairs.size());
  std::vector<AlongsideTask> tasks;
  for (size_t n = 0; n < pairs.size(); ++n)
    tasks.push_back([&, n](const PaperEquations& early) {
      const KPairLocus& p = pairs[n];
      loci[n] = locus_from(p.name, p.reason, early.k[p.a], early.k[p.b], s);
    });
  const PaperEquations e = paper_equations(s, sys, Content::Primitive, threads, tasks);
  for (auto& l : loci) r.loci.push_back(std::move(l));
  r.curve2 = e.eq6;
  r.condition2 = e.eq11;
  r.curve = SlicePolynomial::from(r.curve2);
  r.condition = SlicePolynomial::from(r.condition2);
  return r;
}

RouteEquations whitney_route(const ScaledSlice& s) {
  RouteEquations r;
  r.route = Route::Whitney;
  WhitneyEquations w = whitney_equations(s);
  r.curve2 = w.g;
  r.condition2 = w.h2;
  r.loci.push_back(half_angle_locus());
  r.loci.push_back(locus_from(kWhitneyLocusName, kWhitneyLocusReason, w.dL2_dtheta1, w.dL2_dalpha, s));
  r.loci.push_back(locus_from(kWhitneyL3LocusName, kWhitneyL3LocusReason, w.dL3_dtheta1, w.dL3_dalpha, s));
  r.whitney_h3 = w.h3;
  r.whitney_row1 = {w.dL2_dtheta1, w.dL2_dalpha};
  r.curve = SlicePolynomial::from(r.curve2);
  r.condition = SlicePolynomial::from(r.condition2);
  return r;
}

}  // namespace elimination
}  // namespace cuspidal
