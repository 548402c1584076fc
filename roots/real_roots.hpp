// The positive real roots of a set of integer polynomials, each root once: a square-free,
// pairwise coprime basis of the polynomials (gcds), every real root of every basis element
// isolated by Arb's certified complex root finder (all roots in disjoint balls, the real ones
// exactly real), then widened to short decimal endpoints that still exclude every other real
// root. Roots of distinct basis elements are distinct numbers, so their intervals are made
// disjoint by raising the precision. The rational roots are found by algebra (Hensel's lifting
// modulo a prime, rational reconstruction, an exact check) and come back exact, however close
// they lie to other roots. Each root carries the input polynomials that vanish there.
#pragma once
#include <gmpxx.h>

#include <functional>
#include <string>
#include <vector>

#include "algebra/zw_poly.hpp"
#include "roots/arb_util.hpp"

namespace cuspidal {

struct LabelledRoot {
  mpq_class lo, hi;      // lo == hi: the exact (rational) root; else the root lies in [lo, hi]
  std::vector<int> of;   // indices of the input polynomials it is a root of
  long degree = 0;       // degree of the basis polynomial (square-free, over Q) it is a root of
  int basis = -1;
  Arb ball;              // the root's certified enclosure, with no other root of its basis element in it
                         // (for a rational root: the value, rounded inside the isolation's enclosure)
};

struct PositiveRoots {
  std::vector<ZPoly> basis;
  std::vector<std::vector<int>> basis_of;  // per basis element: the inputs it divides
  std::vector<LabelledRoot> roots;         // increasing, pairwise disjoint (none when !ok())
  long max_prec = 0;                       // the highest precision the isolation needed
  // The polynomials isolated one by one (the pieces of the basis elements, see RootRoute), for
  // benchmarks and tests; not serialized.
  std::vector<ZPoly> isolated;
  // Non-empty when the roots are undecided: the precision cap (roots/precision.hpp) was
  // reached before a root was told from 0 or two roots of different basis elements were told
  // apart. An answer, not an error: the caller reports it as uncertified with this reason.
  std::string why;
  bool ok() const { return why.empty(); }
};

// How the basis elements' roots are isolated: Pieces (the default) isolates each element as the
// pairwise coprime pieces that the inputs' square-free decompositions and the basis's gcds give
// for free (a discriminant's norm: its squared factors apart from its simple ones), Whole
// isolates each element in one piece (the route before issue 28, kept to check the other).
// Both give the same basis and the same roots, in the same order.
enum class RootRoute { Pieces, Whole };

// Relative width of each interval about 10^-digits (wider only to reach short decimals).
// Undecided (why set, no roots) at the precision cap.
// threads > 1 isolates pieces in parallel (the result does not depend on it).
// progress(done, total), when given, after each piece is isolated (from any thread, serialised).
PositiveRoots positive_real_roots(const std::vector<ZPoly>& polys, int digits, int threads = 1,
                                  const std::function<void(int done, int total)>& progress = {},
                                  RootRoute route = RootRoute::Pieces);

// A text form of PositiveRoots and back, exact (base-32 integers, Arb's own dump of the balls):
// lets positive_real_roots run in a child process that a stop request can kill
// (algebra/child_process.hpp).
std::string serialize(const PositiveRoots& r);
PositiveRoots deserialize_positive_roots(const std::string& text);

// The shortest terminating decimal in the open interval (lo, hi), lo < hi.
mpq_class shortest_decimal_between(const mpq_class& lo, const mpq_class& hi);
// The shortest terminating decimal greater than x (x >= 0).
mpq_class shortest_decimal_above(const mpq_class& x);

}  // namespace cuspidal
