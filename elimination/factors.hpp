// The split R = prod P_i^a_i * Q of a resultant R in K[t1], K = Q(w), done over Q on the norm
// N(R) = R conj(R) (FLINT's factoring), then brought back to K. An irreducible factor f of
// N(R), with exponent E there and f^m the highest power dividing R exactly, is either
//  - irreducible over K: then f | R, E = 2m and f is one K-factor of multiplicity m; or
//  - f = g conj(g) (up to a constant) with g irreducible over K of degree deg f / 2, R holding
//    g^a conj(g)^b: E = a + b and m = min(a, b). With m = 0, R holds g alone (multiplicity E);
//    with m > 0 both are K-factors of R, each its own entry with its multiplicity (E > 2m says
//    so at once; E = 2m leaves "irreducible over K" or "a = b" to a test of whether f splits
//    over K: an inert prime where f has a factor of odd degree proves it does not, Trager's
//    norm factoring decides otherwise).
//  Which roots of f are roots of R (this platform) and which of conj(R) (the mirror platform)
//  is decided by certified evaluation at the roots (of R, or of the entry's own K-factor).
//  A factor is removed only when the engine proves that it divides a locus: a polynomial whose
//  roots are known not to be cusps of the equation pair (a named reason).
#pragma once
#include <string>
#include <vector>

#include "algebra/zw_poly.hpp"
#include "roots/arb_util.hpp"
#include "roots/precision.hpp"

namespace cuspidal {

struct Locus {
  std::string name;    // short key, e.g. "row1-k2-k5"
  std::string reason;  // why its roots carry no cusp
  ZwPoly poly;         // in K[t1]
  ZPoly norm;          // N(poly) in Z[t1]
  std::vector<ZPoly> norm_factors;  // the irreducible factors of norm (locus_from factors it)
};

// The distinct irreducible factors of f over Q (none when deg f <= 0).
std::vector<ZPoly> irreducible_factors(const ZPoly& f);

struct FactorRoot {
  Acb value;             // certified enclosure (real ones have exactly zero imaginary part)
  bool real = false;
  bool this_platform = false;  // a root of R (not only of the mirror's conj(R))
};

// One K-factor of R, known by its norm f. Each K-factor of R is one entry; two entries share f
// when f = g conj(g) and R holds both g and conj(g).
struct ResultantFactor {
  ZPoly f;                      // irreducible over Q, divides N(R)
  long exponent_in_norm = 0;
  bool divides_R = false;       // the K-factor is f itself (irreducible over K, f | R); else it is
                                // g of f = g conj(g)
  long degree_over_K = 0;
  long multiplicity = 0;        // of its K-factor in R
  // The K-factor g when R holds both g and conj(g) (the entry's roots are g's, not all of R's);
  // zero otherwise (f itself, or the one of g, conj(g) that divides R: gcd_K(f, R)).
  ZwPoly k_factor;
  std::vector<FactorRoot> roots;
  slong root_prec = 0;          // target precision the enclosures were computed at
  std::vector<int> loci;        // indices of the loci it is proved to divide
  std::string check;            // how the reason was checked
  // FactorOptions::lazy_kept_factors: f is the whole kept part of N(R), not factored (nor its
  // multiplicity, divides_R, degree_over_K known); factor_kept() replaces it by its factors.
  bool unfactored = false;
  bool removed() const { return !loci.empty(); }
  int real_platform_roots() const;
};

struct FactorOptions {
  slong root_prec = precision::kIsolationStart;  // target precision of the root enclosures
  bool lazy_kept_roots = false;  // leave the roots of kept factors to ensure_platform_roots
  // Leave the kept part of N(R) unfactored (one `unfactored` entry): the caller works with Q over
  // K and factors the kept part only when it needs its factors (factor_kept).
  bool lazy_kept_factors = false;
  int threads = 1;  // the factors' loci and roots shared out (the result does not depend on it)
};

struct FactorStats {
  double factor_ms = 0;   // factoring the norm over Q
  double isolate_ms = 0;  // root enclosures and the platform-versus-mirror decisions
  double loci_ms = 0;     // proving the reasons of the removed factors
};

// Factors R (over the field K) and classifies each factor against the loci.
// Returns false with *why set when a decision could not be certified.
bool split_resultant(const ZwPoly& R, const QuadraticField& K, const std::vector<Locus>& loci,
                     std::vector<ResultantFactor>* factors, std::string* why, const FactorOptions& opt = {},
                     FactorStats* stats = nullptr);
// Replaces an `unfactored` entry by the irreducible factors of its polynomial, classified as
// split_resultant would (no locus divides them: the loci's factors were divided out before).
// A no-op without one. False with *why when a decision could not be certified.
bool factor_kept(const ZwPoly& R, const QuadraticField& K, std::vector<ResultantFactor>* factors, std::string* why,
                 const FactorOptions& opt = {});

// Isolates the roots of a factor and decides which are this platform's (no-op when done).
bool ensure_platform_roots(ResultantFactor* factor, const ZwPoly& R, const QuadraticField& K, slong root_prec,
                           std::string* why);

// Recomputes the enclosures of f's roots at a higher target precision (no-op when they are
// already that precise), keeping the order and the platform decision (matched by overlap).
bool refine_factor_roots(ResultantFactor* factor, slong target_prec);

// The locus of the half-angle artefact: 1 + t1^2.
Locus half_angle_locus();

}  // namespace cuspidal
