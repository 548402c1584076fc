// The certified univariate kernel of the project (after CGAL's AlgebraicKernel_d_1): a
// polynomial over K = Q(w), its roots isolated with realness decided, refined, signs at points
// and comparisons. Arb's convention throughout: a predicate holds only when it certainly
// holds, and "cannot decide" is a value (Sign::Undecided, an Isolation with its reason), never
// an exception. Precision grows by the policy of roots/precision.hpp.
#pragma once
#include <string>
#include <vector>

#include "algebra/quadratic_field.hpp"
#include "algebra/zw_poly.hpp"
#include "roots/arb_util.hpp"
#include "roots/precision.hpp"

namespace cuspidal {

enum class Sign { Negative, Zero, Positive, Undecided };

// The sign of a ball: Zero only for the exact ball 0, Undecided when it otherwise holds 0.
Sign sign_of(const Arb& x);
// The sign of x - y (Zero only when both are the same exact number).
Sign compare(const Arb& x, const Arb& y);
// Both signs decided, nonzero and opposite (an exact sign change).
bool opposite_signs(Sign a, Sign b);

// A polynomial P = a + w b over K (w = +sqrt D; w = 1 when K = Q, as in QuadraticField).
class KPolynomial {
 public:
  KPolynomial(ZwPoly P, QuadraticField K) : P_(std::move(P)), K_(std::move(K)) {}
  const ZwPoly& coefficients() const { return P_; }
  const QuadraticField& field() const { return K_; }
  long degree() const { return P_.degree(); }
  // The coefficients as (real) balls at `prec` bits.
  AcbPoly balls(slong prec) const;
  // Exact sign at a rational point: never Undecided.
  Sign sign_at(const mpq_class& x) const;
  // Certified sign at a real ball.
  Sign sign_at(const Arb& x, slong prec) const;

 private:
  ZwPoly P_;
  QuadraticField K_;
};

// All roots of a polynomial at one precision: each box holds exactly one root, and real[i]
// is decided (true: the root is real and its box's imaginary part is exactly 0; false: the
// root is certainly not real). On failure `why` says what could not be decided.
struct Isolation {
  std::string why;
  slong prec = 0;
  std::vector<Acb> roots;
  std::vector<bool> real;
  bool ok() const { return why.empty(); }
};

// One attempt at `prec` bits on a polynomial with a leading coefficient that excludes 0
// (Arb's Durand-Kerner iteration with validated inclusion): one box per root, realness not
// decided. False (with *why, when given) when not every root is isolated. `initial` (one
// point per root) seeds the iteration. Boxes::Tight iterates on until the boxes are about as
// narrow as `prec` allows (callers that read digits off them); Boxes::Isolating stops at the
// first isolation (callers that refine the roots they need themselves).
enum class Boxes { Tight, Isolating };
bool isolate_boxes(const AcbPoly& p, slong prec, std::vector<Acb>* boxes, std::string* why = nullptr,
                   const std::vector<Acb>* initial = nullptr, Boxes goal = Boxes::Tight);

// The same on a polynomial with real ball coefficients, realness decided.
Isolation isolate_once(const AcbPoly& p, slong prec, const std::vector<Acb>* initial = nullptr,
                       Boxes goal = Boxes::Tight);

// The roots of a square-free integer polynomial at `prec` bits of relative accuracy (Arb's
// solver for exact integer polynomials, which raises its working precision itself, so it
// always succeeds); fails cleanly when f is not square-free.
Isolation isolate_squarefree(const ZPoly& f, slong prec);

// The certified roots of a polynomial over K, kept and refined in place.
class KRoots {
 public:
  explicit KRoots(KPolynomial P) : P_(std::move(P)) {}
  // All roots with at least target_prec bits, doubling up to `cap` (at least one attempt at
  // target_prec); false (with why()) when they cannot be isolated there, e.g. P not square-free.
  bool isolate(slong target_prec, slong cap = precision::kIsolationCap);
  // Tighter boxes at target_prec: the same order, each new box inside the old one, the real
  // roots cut by interval Newton to about target_prec bits. False (with why()) if the roots
  // cannot be followed.
  bool refine(slong target_prec);
  // The sign of (real root i) - x, exact: Undecided only while the box holds x and P(x) != 0.
  Sign compare(size_t i, const mpq_class& x) const;

  const KPolynomial& polynomial() const { return P_; }
  const std::vector<Acb>& roots() const { return iso_.roots; }
  const std::vector<bool>& real() const { return iso_.real; }
  slong precision() const { return iso_.prec; }
  const std::string& why() const { return iso_.why; }

 private:
  void tighten_real_roots(slong target_prec);
  KPolynomial P_;
  Isolation iso_;
};

}  // namespace cuspidal
