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
  // An integer polynomial, over Q.
  explicit KPolynomial(ZPoly f) : P_{std::move(f), ZPoly()}, K_(QuadraticField::rationals()) {}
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

// The kernel's one refinement of a simple real root of an integer polynomial in *x (the
// interval Newton of KRoots, exact bisection until it contracts): true when *x then has at
// least `prec` bits of relative accuracy, false when it cannot (the ends of *x are no bracket
// of the root).
bool refine_real_root(const ZPoly& f, Arb* x, slong prec);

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

// ---------------------------------------------------------------- signs at algebraic numbers
// After CGAL's Sign_at, Is_zero_at and Compare_1: decisions at a root of an integer
// polynomial. Exact where they can be: which roots of f a polynomial vanishes at (gcds over
// Q), the value at a rational root. Otherwise certified by balls at the root's enclosure,
// refined until they decide; the root's precision cap reached first is an answer, Undecided
// with the reason. Every decision is certain whatever f; a square-free f makes sure that one
// exists at some precision.

// A root of an integer polynomial, known by a box that holds it, tightened on demand. The
// kernel decides; the root's owner says how it is refined (the roots of a factor isolated
// together are re-isolated together), a step to the next precision of roots/precision.hpp,
// and where it stops.
class IsolatedRoot {
 public:
  virtual ~IsolatedRoot() = default;
  virtual const ZPoly& polynomial() const = 0;
  // The enclosure: a real root's has an imaginary part exactly 0.
  virtual Acb box() const = 0;
  // The precision of the box: evaluations at the root are done at it.
  virtual slong precision() const = 0;
  // A tighter box at the next precision; false at the cap (or if the root cannot be refined).
  virtual bool refine() = 0;
};

// A real root of f held by the kernel: an enclosure with no other real root of f in it,
// refined by refine_real_root from `prec` bits up to `cap`.
class RealRootOf final : public IsolatedRoot {
 public:
  RealRootOf(ZPoly f, const Arb& enclosure, slong prec = precision::kIsolationStart,
             slong cap = precision::kMax);
  // A rational number, as the root of den x - num (exact: never refined).
  explicit RealRootOf(const mpq_class& value);
  const ZPoly& polynomial() const override { return f_; }
  Acb box() const override;
  slong precision() const override { return prec_; }
  bool refine() override;
  const Arb& enclosure() const { return x_; }

 private:
  ZPoly f_;
  Arb x_;
  slong prec_, cap_;
};

// The real roots of a square-free integer polynomial, increasing; false (with *why) when f is
// not square-free.
bool real_roots_of(const ZPoly& f, std::vector<RealRootOf>* roots, std::string* why = nullptr,
                   slong prec = precision::kIsolationStart);

// The value of a root known to be rational: f linear, or an exact box at a root of f.
bool rational_value(const IsolatedRoot& x, mpq_class* value);

// A sign at (or comparison of) algebraic numbers; `why` says what is undecided, only then.
struct RootSign {
  Sign sign = Sign::Undecided;
  std::string why;
};
struct RootZero {
  bool decided = false;
  bool zero = false;
  std::string why;
};

// Q at the roots of one integer polynomial f (x.polynomial() may be another polynomial, x must
// be a root of f). Which roots of f are roots of Q is settled
// exactly, once for all of them: f splits (gcds over Q) into the part where Q vanishes (over
// K: Q and its conjugate both), the part where exactly one of Q and conj(Q) does, and the part
// where Q does not. A root lies in one of them; balls place it and decide the sign.
class PolynomialAtRoots {
 public:
  PolynomialAtRoots(KPolynomial Q, const ZPoly& f);
  // The same when the caller has proved f | N(Q) = Q conj(Q) (f is a factor of the norm): the
  // norm, often the largest polynomial in sight, is then not formed again.
  struct DividesNorm {};
  PolynomialAtRoots(KPolynomial Q, const ZPoly& f, DividesNorm);
  // The sign of Q at a real root of f.
  RootSign sign_at(IsolatedRoot& x) const;
  // Whether Q vanishes at a root of f, real or not.
  RootZero is_zero_at(IsolatedRoot& x) const;

 private:
  enum class Want { Sign, Zero };
  void split(const ZPoly& f, const ZPoly& on_norm);
  RootSign decide(IsolatedRoot& x, Want want) const;
  KPolynomial Q_;
  ZwPoly conjugate_;
  // f = vanishing * one_conjugate * nonzero (up to a constant).
  ZPoly vanishing_, one_conjugate_, nonzero_;
};

RootSign sign_at(const KPolynomial& Q, IsolatedRoot& x);
RootZero is_zero_at(const KPolynomial& Q, IsolatedRoot& x);
// The sign of x - y for two real roots (of any two integer polynomials): Zero is proved (both
// are roots of gcd(f, g), and its derivative does not vanish between them), never guessed.
RootSign compare(IsolatedRoot& x, IsolatedRoot& y);

}  // namespace cuspidal
