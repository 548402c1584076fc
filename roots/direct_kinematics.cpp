// Certified direct kinematics of a 3-RPR (see docs/direct-kinematics.md).
//
// Formulation. With B1 = L1 (c1, s1) and u = (cos alpha, sin alpha) the two remaining leg
// constraints are LINEAR in u:
//   leg 2:          P2 ca + Q2 sa + R2 = 0,   (P2, Q2) = 2 d1 (B1 - A2),
//   leg 3 (x 2d1):  P3 ca + Q3 sa + R3 = 0,   (P3, Q3) = 2 R(-beta)-image of (B1 - A3) (scaled),
// with P, Q, R affine in (c1, s1). Cramer: ca = X / Delta, sa = Y / Delta, and ca^2 + sa^2 = 1
// gives f(theta1) = X^2 + Y^2 - Delta^2 = 0, which is exactly (1/4) Res_t of the two leg
// equations in half-angle form. In t1 = tan(theta1/2) its numerator has nominal degree 8 and
// carries the (1 + t1^2) artefact: removed, the DK polynomial has degree 6.
//
// Everything up to root isolation is exact over Z[w], w = sqrt(D). The real roots of this
// platform are found from the exact factorisation of gcd(a, b) and of the norm of f / gcd; a
// root of the norm is this platform's or the mirror's, decided by a certified zero test. The
// multiplicity of a root is the exponent of its irreducible factor (exact). For each root the
// pose is read off by Cramer (no t = tan(alpha/2), so alpha = pi is no blind spot); when
// Delta = 0 there (the two leg equations are dependent) alpha is solved from one leg.
// theta1 = pi (t1 = infinity) is seen as a degree drop and solved at c1 = -1, s1 = 0 exactly.
#include "roots/direct_kinematics.hpp"

#include <arb_poly.h>
#include <flint/fmpq.h>
#include <flint/fmpz.h>
#include <flint/fmpz_poly.h>
#include <flint/fmpz_poly_factor.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "kinematics/pose_map.hpp"
#include "kinematics/scaled_slice.hpp"
#include "roots/precision.hpp"
#include "roots/univariate_kernel.hpp"

namespace cuspidal {
namespace {

// ---------------------------------------------------------------- exact Z[w] arithmetic

struct Zw {
  mpz_class a, b;  // a + b w
};

// The coefficients' ring Z[w] of K: for K = Q (w = 1) a + b w is folded into a.
struct Ring {
  QuadraticField K = QuadraticField::rationals();

  Zw num(const mpz_class& x, const mpz_class& y = 0) const {
    if (K.is_rational()) return Zw{x + y, 0};
    return Zw{x, y};
  }
  ZwPoly mul(const ZwPoly& x, const ZwPoly& y) const { return cuspidal::mul(x, y, K); }
};

// An affine form A + B c1 + C s1 in (c1, s1) = (cos theta1, sin theta1), and its half-angle
// numerator: (A + B c1 + C s1) (1 + t1^2) = (A + B) + 2 C t1 + (A - B) t1^2.
struct Lin {
  Zw A, B, C;
  ZwPoly num;
};

Lin make_lin(const Zw& A, const Zw& B, const Zw& C) {
  Lin l{A, B, C, {}};
  l.num.a.set_coeff(0, A.a + B.a);
  l.num.a.set_coeff(1, 2 * C.a);
  l.num.a.set_coeff(2, A.a - B.a);
  l.num.b.set_coeff(0, A.b + B.b);
  l.num.b.set_coeff(1, 2 * C.b);
  l.num.b.set_coeff(2, A.b - B.b);
  return l;
}

// ---------------------------------------------------------------- the scaled system

struct Scaled {
  mpz_class lambda, a2, a3x, a3y, d1, d2, d3, L1;
  mpz_class pp, s;  // 2 d1 p and 2 d1 q = s w (scaled units)
  Ring R;
  bool flat = false;
};

// The kinematics' own integer scaling (lengths times lambda; the platform side B1B3). The short
// trial division (1000) is enough here: w = sqrt(core) needs only to be irrational, not
// square-free, and a costly factorisation would dominate a millisecond computation.
Scaled make_scaled(const Geometry& g, const mpq_class& L1, const mpz_class& extra) {
  const IntegerLengths n = IntegerLengths::make(g, L1, extra);
  Scaled S;
  S.lambda = n.lambda;
  S.a2 = n.a2;
  S.a3x = n.a3x;
  S.a3y = n.a3y;
  S.d1 = n.d1;
  S.d2 = n.d2;
  S.d3 = n.d3;
  S.L1 = n.L1;
  const PlatformSide side = PlatformSide::make(n.d1, n.d2, n.d3, 1000);
  S.pp = side.p;
  S.s = side.s;
  S.flat = side.flat;
  S.R.K = side.field;
  return S;
}

struct Equations {
  Lin one, P2, Q2, r2, P3, Q3, r3;  // R2 = r2 - K2, R3 = r3 - 2 d1 K3 (K = scaled L^2)
  ZwPoly Delta;                      // P2 Q3 - P3 Q2, nominal degree 4
};

Equations make_equations(const Scaled& S) {
  const Ring& R = S.R;
  const mpz_class &a2 = S.a2, &a3x = S.a3x, &a3y = S.a3y, &d1 = S.d1, &L1 = S.L1, &pp = S.pp, &s = S.s;
  const Zw z = R.num(0);
  Equations E;
  E.one = make_lin(R.num(1), z, z);
  E.P2 = make_lin(R.num(-2 * d1 * a2), R.num(2 * d1 * L1), z);
  E.Q2 = make_lin(z, z, R.num(2 * d1 * L1));
  E.r2 = make_lin(R.num(L1 * L1 + a2 * a2 + d1 * d1), R.num(-2 * a2 * L1), z);
  // P3 = 2 (pp u + qq v), Q3 = 2 (-qq u + pp v), u = L1 c1 - a3x, v = L1 s1 - a3y, qq = s w.
  E.P3 = make_lin(R.num(-2 * pp * a3x, -2 * s * a3y), R.num(2 * pp * L1), R.num(0, 2 * s * L1));
  E.Q3 = make_lin(R.num(-2 * pp * a3y, 2 * s * a3x), R.num(0, -2 * s * L1), R.num(2 * pp * L1));
  E.r3 = make_lin(R.num(2 * d1 * (L1 * L1 + a3x * a3x + a3y * a3y + S.d3 * S.d3)), R.num(-4 * d1 * L1 * a3x),
                  R.num(-4 * d1 * L1 * a3y));
  E.Delta = sub(R.mul(E.P2.num, E.Q3.num), R.mul(E.P3.num, E.Q2.num));
  return E;
}

Lin shifted(const Lin& l, const Zw& c, const Ring& R) {  // l - c
  return make_lin(R.num(l.A.a - c.a, l.A.b - c.b), l.B, l.C);
}

struct Point {
  mpz_class K2, K3;
  Lin R2, R3;
  ZwPoly X, Y, f;  // X, Y nominal degree 4; f nominal degree 8
};

Point make_point(const Scaled& S, const Equations& E, const mpz_class& K2, const mpz_class& K3) {
  const Ring& R = S.R;
  Point p;
  p.K2 = K2;
  p.K3 = K3;
  p.R2 = shifted(E.r2, R.num(K2), R);
  p.R3 = shifted(E.r3, R.num(2 * S.d1 * K3), R);
  p.X = sub(R.mul(E.Q2.num, p.R3.num), R.mul(E.Q3.num, p.R2.num));
  p.Y = sub(R.mul(E.P3.num, p.R2.num), R.mul(E.P2.num, p.R3.num));
  p.f = sub(add(R.mul(p.X, p.X), R.mul(p.Y, p.Y)), R.mul(E.Delta, E.Delta));
  return p;
}

// f in the six monomials of (K2, K3): 1, K2, K3, K2^2, K2 K3, K3^2 (for ball-valued legs).
std::vector<ZwPoly> f_in_K(const Scaled& S, const Equations& E) {
  const Ring& R = S.R;
  const ZwPoly X0 = sub(R.mul(E.Q2.num, E.r3.num), R.mul(E.Q3.num, E.r2.num));
  const ZwPoly X2 = R.mul(E.Q3.num, E.one.num);
  const ZwPoly X3 = scale(R.mul(E.Q2.num, E.one.num), -2 * S.d1);
  const ZwPoly Y0 = sub(R.mul(E.P3.num, E.r2.num), R.mul(E.P2.num, E.r3.num));
  const ZwPoly Y2 = scale(R.mul(E.P3.num, E.one.num), -1);
  const ZwPoly Y3 = scale(R.mul(E.P2.num, E.one.num), 2 * S.d1);
  auto dot = [&](const ZwPoly& a, const ZwPoly& b, const ZwPoly& c, const ZwPoly& d) {
    return add(R.mul(a, b), R.mul(c, d));
  };
  std::vector<ZwPoly> F(6);
  F[0] = sub(dot(X0, X0, Y0, Y0), R.mul(E.Delta, E.Delta));
  F[1] = scale(dot(X0, X2, Y0, Y2), 2);
  F[2] = scale(dot(X0, X3, Y0, Y3), 2);
  F[3] = dot(X2, X2, Y2, Y2);
  F[4] = scale(dot(X2, X3, Y2, Y3), 2);
  F[5] = dot(X3, X3, Y3, Y3);
  return F;
}

// Removes the content and the (1 + t1^2) artefact; returns how many such factors went.
int reduce_f(ZwPoly* f) {
  Fmpz c, cb;
  fmpz_poly_content(c.get(), f->a.get());
  fmpz_poly_content(cb.get(), f->b.get());
  fmpz_gcd(c.get(), c.get(), cb.get());
  if (!fmpz_is_zero(c.get()) && !fmpz_is_one(c.get())) {
    fmpz_poly_scalar_divexact_fmpz(f->a.get(), f->a.get(), c.get());
    fmpz_poly_scalar_divexact_fmpz(f->b.get(), f->b.get(), c.get());
  }
  ZPoly circ;
  circ.set_coeff(0, 1);
  circ.set_coeff(2, 1);
  int removed = 0;
  while (!f->is_zero()) {
    ZPoly qa, qb;
    if (!f->a.divisible_by(circ, &qa)) break;
    if (!f->b.is_zero() && !f->b.divisible_by(circ, &qb)) break;
    f->a = std::move(qa);
    f->b = std::move(qb);
    ++removed;
  }
  return removed;
}

// ---------------------------------------------------------------- certified roots

// An irreducible factor over Q of the polynomial that carries the real roots, its real
// roots isolated by the kernel (exactly real: the factor is square-free over Z).
struct Factor {
  ZPoly h;
  int eG = 0, eN = 0;  // exponents in gcd(a, b) and in N(f / gcd)
  slong prec = 0;
  std::vector<Acb> real_roots;  // sorted

  void isolate(slong p) {
    if (p <= prec) return;
    const Isolation iso = isolate_squarefree(h, p);
    if (!iso.ok()) throw std::logic_error("direct kinematics: an irreducible factor: " + iso.why);
    std::vector<Acb> re;
    for (size_t i = 0; i < iso.roots.size(); ++i)
      if (iso.real[i]) re.push_back(iso.roots[i]);
    std::sort(re.begin(), re.end(), [](const Acb& x, const Acb& y) {
      return arf_cmp(arb_midref(acb_realref(x.get())), arb_midref(acb_realref(y.get()))) < 0;
    });
    if (prec > 0 && re.size() != real_roots.size())
      throw std::logic_error("direct kinematics: real root count changed under refinement");
    real_roots = std::move(re);
    prec = p;
  }
};

// A value of theta1 where poses are sought: a real root of a factor, theta1 = pi (t1 = oo)
// or theta1 = 0 exactly (the stand-in when L1 = 0 and theta1 is undefined).
struct Site {
  enum Kind { Finite, Infinity, Zero } kind = Finite;
  Factor* F = nullptr;
  int index = 0;
  int multiplicity = 0;
  slong prec = 64;
  slong cap = precision::kMax;  // where refinement stops and the answer says "not certified"

  Arb t1() const {
    Arb t;
    arb_set(t.get(), acb_realref(F->real_roots[index].get()));
    return t;
  }
  // False at the cap: the caller reports "not certified".
  bool refine() {
    if (prec >= cap) return false;
    prec = precision::next(prec);
    if (kind == Finite) F->isolate(prec);
    return true;
  }
};

// The trig value of a numerator V of nominal degree 2k at an exact site.
Zw exact_value(const Site& s, const ZwPoly& V, int k) {
  const long i = s.kind == Site::Infinity ? 2 * k : 0;
  return Zw{V.a.coeff(i), V.b.coeff(i)};
}

// A finite site as the kernel sees it: a real root of its factor, refined with the factor's
// other roots (Site::refine), up to the site's cap.
class SiteRoot final : public IsolatedRoot {
 public:
  explicit SiteRoot(Site& s) : s_(s) {}
  const ZPoly& polynomial() const override { return s_.F->h; }
  Acb box() const override { return s_.F->real_roots[size_t(s_.index)]; }
  slong precision() const override { return s_.prec; }
  bool refine() override { return s_.refine(); }

 private:
  Site& s_;
};

// Signs of trig values at sites: exact at the exact sites (theta1 = pi, theta1 = 0), the
// kernel's at a root.
class Certifier {
 public:
  explicit Certifier(const Ring& R) : R_(R) {}

  // Exactly whether V (nominal degree 2k) vanishes at the site; nullopt at the precision cap.
  std::optional<bool> is_zero(Site& s, const ZwPoly& V, int k) {
    if (V.is_zero()) return true;
    if (s.kind != Site::Finite) {
      const Zw v = exact_value(s, V, k);
      return v.a == 0 && v.b == 0;
    }
    SiteRoot root(s);
    const RootZero z = cuspidal::is_zero_at(KPolynomial(V, R_.K), root);
    if (!z.decided) return std::nullopt;
    return z.zero;
  }

  // Exact sign of the trig value of V at the site (refines the site as needed); Undecided
  // only at the precision cap.
  Sign sign(Site& s, const ZwPoly& V, int k) {
    if (s.kind != Site::Finite) {
      const Zw v = exact_value(s, V, k);
      ZwPoly c;
      c.a.set_coeff(0, v.a);
      c.b.set_coeff(0, v.b);
      return KPolynomial(c, R_.K).sign_at(mpq_class(0));
    }
    SiteRoot root(s);
    return cuspidal::sign_at(KPolynomial(V, R_.K), root).sign;
  }

 private:
  const Ring& R_;
};

// ---------------------------------------------------------------- balls

// a + b w with a, b exact.
Arb ball_of(const Zw& z, const Arb& w, slong prec) {
  Arb r = ball(z.a, ARF_PREC_EXACT);
  if (z.b != 0) arb_addmul(r.get(), ball(z.b, ARF_PREC_EXACT).get(), w.get(), prec);
  return r;
}

Arb lin_ball(const Lin& l, const Arb& c1, const Arb& s1, const Arb& w, slong prec) {
  Arb r = ball_of(l.A, w, prec), t = ball_of(l.B, w, prec), u = ball_of(l.C, w, prec);
  arb_addmul(r.get(), t.get(), c1.get(), prec);
  arb_addmul(r.get(), u.get(), s1.get(), prec);
  return r;
}

void trig_at(const Site& s, slong prec, Arb* c1, Arb* s1) {
  if (s.kind == Site::Infinity) {
    arb_set_si(c1->get(), -1);
    arb_zero(s1->get());
    return;
  }
  if (s.kind == Site::Zero) {
    arb_one(c1->get());
    arb_zero(s1->get());
    return;
  }
  const Arb t = s.t1();
  Arb t2, den;
  arb_sqr(t2.get(), t.get(), prec);
  arb_add_ui(den.get(), t2.get(), 1, prec);
  arb_sub_ui(c1->get(), t2.get(), 1, prec);
  arb_neg(c1->get(), c1->get());
  arb_div(c1->get(), c1->get(), den.get(), prec);
  arb_mul_2exp_si(s1->get(), t.get(), 1);
  arb_div(s1->get(), s1->get(), den.get(), prec);
}

Arb theta1_of(const Site& s, slong prec) {
  Arb th;
  if (s.kind == Site::Infinity) {
    arb_const_pi(th.get(), prec);
  } else if (s.kind == Site::Zero) {
    arb_zero(th.get());
  } else {
    arb_atan(th.get(), s.t1().get(), prec);
    arb_mul_2exp_si(th.get(), th.get(), 1);
  }
  return th;
}

bool accurate(const Arb& x, int digits, double scale) {
  if (arb_is_exact(x.get())) return true;
  if (!arb_is_finite(x.get())) return false;
  if (accurate_digits(x) >= digits + 1) return true;
  return mag_cmp_2exp_si(arb_radref(x.get()), 0) < 0 &&
         mag_get_d(arb_radref(x.get())) <= std::pow(10.0, -(digits + 2)) * scale;
}

std::string fraction_string(const mpq_class& q) { return q.get_num().get_str() + "/" + q.get_den().get_str(); }

std::string short_decimal(const Arb& x) { return decimal_string(x, 8); }

// ---------------------------------------------------------------- the solver

struct Context {
  const Geometry& g;
  mpq_class L1, L2sq, L3sq;
  int digits;
  Scaled S;
  Equations E;
  Point P;
  Certifier cert;
  double scale = 1;
  Arb p_user, q_user;  // p, q in user units, at working precision (recomputed per call)
  DkResult res;

  Context(const Geometry& geo, const mpq_class& l1, const mpq_class& k2, const mpq_class& k3, const mpz_class& extra,
          int dig)
      : g(geo), L1(l1), L2sq(k2), L3sq(k3), digits(dig), S(make_scaled(geo, l1, extra)), E(make_equations(S)),
        cert(S.R) {
    const mpz_class lam2 = S.lambda * S.lambda;
    P = make_point(S, E, scaled_sq(k2, lam2), scaled_sq(k3, lam2));
    const mpq_class vals[6] = {g.a2(), g.a3x(), g.a3y(), g.d1(), g.d2(), g.d3()};
    for (const auto& v : vals) scale = std::max(scale, std::fabs(v.get_d()));
    scale = std::max({scale, L1.get_d(), std::sqrt(k2.get_d()), std::sqrt(k3.get_d())});
  }

  static mpz_class scaled_sq(const mpq_class& k, const mpz_class& lam2) {
    const mpq_class x = k * lam2;
    if (x.get_den() != 1) throw std::logic_error("direct kinematics: squared leg length not scaled to an integer");
    return x.get_num();
  }

  void add_pose(const Site& s, const Arb& ca, const Arb& sa, const Arb& alpha, int multiplicity, slong prec,
                std::vector<DkPose>* out, bool* ok) {
    DkPose pose;
    pose.theta1 = theta1_of(s, prec);
    pose.alpha = alpha;
    pose.multiplicity = multiplicity;
    Arb c1, s1;
    trig_at(s, prec, &c1, &s1);
    // the platform's vertices in user units (kinematics/pose_map)
    const Pose<RealBall> x = pose_of_trig(pose_shape(g, prec), RealBall(c1, prec), RealBall(s1, prec),
                                          RealBall(ca, prec), RealBall(sa, prec), RealBall::of(L1, prec));
    const RealBall* B[3][2] = {{&x.B1x, &x.B1y}, {&x.B2x, &x.B2y}, {&x.B3x, &x.B3y}};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 2; ++j) pose.B[i][j] = B[i][j]->arb();
    *ok = accurate(pose.theta1, digits, 1) && accurate(pose.alpha, digits, 1);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 2; ++j) *ok = *ok && accurate(pose.B[i][j], digits, scale);
    if (s.kind == Site::Infinity) {
      pose.t1_lo = pose.t1_hi = "infinity";
    } else if (s.kind == Site::Zero) {
      pose.t1_lo = pose.t1_hi = "0/1";
    } else {
      mpq_class lo, hi;
      ball_endpoints(s.t1(), &lo, &hi);
      pose.t1_lo = fraction_string(lo);
      pose.t1_hi = fraction_string(hi);
    }
    out->push_back(pose);
  }

  // alpha from (ca, sa) with the sign of sa known exactly (sa_sign 0: sa = 0 exactly).
  static Arb alpha_of(const Arb& ca, const Arb& sa, int sa_sign, int ca_sign, slong prec) {
    Arb a;
    if (sa_sign == 0) {
      if (ca_sign > 0)
        arb_zero(a.get());
      else
        arb_const_pi(a.get(), prec);
      return a;
    }
    arb_atan2(a.get(), sa.get(), ca.get(), prec);
    return a;
  }

  // The poses over one site (multiplicity m of its root in the DK polynomial).
  void solve_site(Site& s) {
    const Ring& R = S.R;
    const int m = s.multiplicity;
    const Sign SD = cert.sign(s, E.Delta, 2);
    if (SD == Sign::Undecided) return undecided_site(s, "Delta");
    if (SD != Sign::Zero) {
      // Unique pose: (ca, sa) = (X, Y) / Delta.
      const Sign SX = cert.sign(s, P.X, 2), SY = cert.sign(s, P.Y, 2);
      if (SX == Sign::Undecided || SY == Sign::Undecided) return undecided_site(s, "X or Y");
      const int sD = as_int(SD), sX = as_int(SX) * sD, sY = as_int(SY) * sD;
      for (;;) {
        const slong prec = s.prec + 32;
        const Arb w = R.K.generator(prec);
        Arb c1, s1;
        trig_at(s, prec, &c1, &s1);
        const Arb P2 = lin_ball(E.P2, c1, s1, w, prec), Q2 = lin_ball(E.Q2, c1, s1, w, prec),
                  R2 = lin_ball(P.R2, c1, s1, w, prec), P3 = lin_ball(E.P3, c1, s1, w, prec),
                  Q3 = lin_ball(E.Q3, c1, s1, w, prec), R3 = lin_ball(P.R3, c1, s1, w, prec);
        Arb X, Y, D, t, ca, sa;
        arb_mul(X.get(), Q2.get(), R3.get(), prec);
        arb_submul(X.get(), Q3.get(), R2.get(), prec);
        arb_mul(Y.get(), P3.get(), R2.get(), prec);
        arb_submul(Y.get(), P2.get(), R3.get(), prec);
        arb_mul(D.get(), P2.get(), Q3.get(), prec);
        arb_submul(D.get(), P3.get(), Q2.get(), prec);
        arb_div(ca.get(), X.get(), D.get(), prec);
        arb_div(sa.get(), Y.get(), D.get(), prec);
        if (sY == 0) arb_zero(sa.get());
        if (sX == 0) arb_zero(ca.get());
        const Arb alpha = alpha_of(ca, sa, sY, sX, prec);
        std::vector<DkPose> one;
        bool ok = false;
        add_pose(s, ca, sa, alpha, m, prec, &one, &ok);
        if (ok || s.prec >= s.cap) {
          if (!ok) uncertified("digits not reached at theta1 = " + short_decimal(one[0].theta1));
          res.poses.push_back(one[0]);
          return;
        }
        s.refine();
      }
    }
    // Delta = 0: legs 2 and 3 give dependent equations at this theta1 (rank <= 1).
    const ZwPoly n2 = add(R.mul(E.P2.num, E.P2.num), R.mul(E.Q2.num, E.Q2.num));
    const ZwPoly n3 = add(R.mul(E.P3.num, E.P3.num), R.mul(E.Q3.num, E.Q3.num));
    int row = 0;
    const Sign S2 = cert.sign(s, n2, 2);
    const Sign S3 = S2 == Sign::Positive ? Sign::Positive : cert.sign(s, n3, 2);
    if (S2 == Sign::Undecided || S3 == Sign::Undecided) return undecided_site(s, "P^2 + Q^2");
    if (S2 == Sign::Positive)
      row = 2;
    else if (S3 == Sign::Positive)
      row = 3;
    if (row == 0) {
      res.notes.push_back("at t1 = " + site_text(s) +
                          " both leg equations are void (B1 = A2 = A3 is impossible unless a design is degenerate): "
                          "alpha is free, a continuum of poses");
      uncertified("a continuum of poses at one theta1");
      return;
    }
    const Lin& Pl = row == 2 ? E.P2 : E.P3;
    const Lin& Ql = row == 2 ? E.Q2 : E.Q3;
    const Lin& Rl = row == 2 ? P.R2 : P.R3;
    const ZwPoly& nn = row == 2 ? n2 : n3;
    const ZwPoly disc = sub(nn, R.mul(Rl.num, Rl.num));
    const Sign SDisc = cert.sign(s, disc, 2);
    if (SDisc == Sign::Undecided) return undecided_site(s, "the discriminant in alpha");
    const int sd = as_int(SDisc);
    std::ostringstream msg;
    msg << "at t1 = " << site_text(s) << " the equations of legs 2 and 3 are dependent (Delta = 0): alpha solved from leg "
        << row << ", ";
    if (sd < 0) {
      msg << "no real alpha (a complex pair of poses over a real theta1, root multiplicity " << m << ")";
      res.notes.push_back(msg.str());
      return;
    }
    const int npose = sd == 0 ? 1 : 2;
    msg << npose << " pose(s)";
    res.notes.push_back(msg.str());
    for (;;) {
      const slong prec = s.prec + 32;
      const Arb w = R.K.generator(prec);
      Arb c1, s1;
      trig_at(s, prec, &c1, &s1);
      const Arb Pb = lin_ball(Pl, c1, s1, w, prec), Qb = lin_ball(Ql, c1, s1, w, prec),
                Rb = lin_ball(Rl, c1, s1, w, prec);
      Arb n, d, sq;
      arb_sqr(n.get(), Pb.get(), prec);
      arb_addmul(n.get(), Qb.get(), Qb.get(), prec);
      arb_set(d.get(), n.get());
      arb_submul(d.get(), Rb.get(), Rb.get(), prec);
      if (sd == 0)
        arb_zero(sq.get());
      else
        arb_sqrt(sq.get(), d.get(), prec);
      std::vector<DkPose> got;
      std::vector<int> simple;  // 1: Jacobian certified nonsingular (a simple solution)
      bool all_ok = true;
      for (int sgn_branch = -1; sgn_branch <= (npose == 2 ? 1 : -1); sgn_branch += 2) {
        // (ca, sa) = (-R P - e Q sqrt(disc), -R Q + e P sqrt(disc)) / (P^2 + Q^2), e = +-1.
        Arb ca, sa;
        arb_mul(ca.get(), Rb.get(), Pb.get(), prec);
        arb_neg(ca.get(), ca.get());
        arb_mul(sa.get(), Rb.get(), Qb.get(), prec);
        arb_neg(sa.get(), sa.get());
        Arb eq, ep;
        arb_mul(eq.get(), Qb.get(), sq.get(), prec);
        arb_mul(ep.get(), Pb.get(), sq.get(), prec);
        if (sgn_branch > 0) {
          arb_sub(ca.get(), ca.get(), eq.get(), prec);
          arb_add(sa.get(), sa.get(), ep.get(), prec);
        } else {
          arb_add(ca.get(), ca.get(), eq.get(), prec);
          arb_sub(sa.get(), sa.get(), ep.get(), prec);
        }
        arb_div(ca.get(), ca.get(), n.get(), prec);
        arb_div(sa.get(), sa.get(), n.get(), prec);
        Arb alpha;
        arb_atan2(alpha.get(), sa.get(), ca.get(), prec);
        bool ok = false;
        add_pose(s, ca, sa, alpha, m, prec, &got, &ok);
        all_ok = all_ok && ok;
        simple.push_back(!arb_contains_zero(jacobian(c1, s1, ca, sa, w, prec).get()));
      }
      // Split m between the poses: the multiplicities are >= 1 and sum to m, and a pose with a
      // nonsingular Jacobian has multiplicity 1.
      bool decided = true;
      if (npose == 2) {
        const int k = simple[0] + simple[1];
        if (m == 2 || k == 2) {
          got[0].multiplicity = got[1].multiplicity = 1;
          if (m != 2) throw std::logic_error("direct kinematics: two simple poses on a root of multiplicity != 2");
        } else if (k == 1) {
          got[0].multiplicity = simple[0] ? 1 : m - 1;
          got[1].multiplicity = simple[1] ? 1 : m - 1;
        } else {
          decided = false;
        }
      }
      if ((all_ok && decided) || s.prec >= s.cap) {
        if (!all_ok) uncertified("digits not reached on a rank-deficient fiber");
        if (!decided) {
          for (auto& p : got) p.multiplicity = std::max(1, m / 2);
          uncertified("two poses share theta1 and the root multiplicity " + std::to_string(m) +
                      " cannot be split between them");
        }
        for (auto& p : got) res.poses.push_back(p);
        return;
      }
      s.refine();
    }
  }

  // det of d(E2, E3)/d(theta1, alpha) at a pose (nonzero: a simple solution).
  Arb jacobian(const Arb& c1, const Arb& s1, const Arb& ca, const Arb& sa, const Arb& w, slong prec) const {
    auto val = [&](const Lin& l) { return lin_ball(l, c1, s1, w, prec); };
    auto der = [&](const Lin& l) {  // d/dtheta1 (A + B c1 + C s1) = -B s1 + C c1
      Arb r, b = ball_of(l.B, w, prec), c = ball_of(l.C, w, prec);
      arb_mul(r.get(), c.get(), c1.get(), prec);
      arb_submul(r.get(), b.get(), s1.get(), prec);
      return r;
    };
    auto row = [&](const Lin& Pl, const Lin& Ql, const Lin& Rl, Arb* dth, Arb* dal) {
      const Arb P = val(Pl), Qv = val(Ql), dP = der(Pl), dQ = der(Ql), dR = der(Rl);
      arb_mul(dth->get(), dP.get(), ca.get(), prec);
      arb_addmul(dth->get(), dQ.get(), sa.get(), prec);
      arb_add(dth->get(), dth->get(), dR.get(), prec);
      arb_mul(dal->get(), Qv.get(), ca.get(), prec);
      arb_submul(dal->get(), P.get(), sa.get(), prec);
    };
    Arb a, b, c, d, det;
    row(E.P2, E.Q2, P.R2, &a, &b);
    row(E.P3, E.Q3, P.R3, &c, &d);
    arb_mul(det.get(), a.get(), d.get(), prec);
    arb_submul(det.get(), b.get(), c.get(), prec);
    return det;
  }

  std::string site_text(const Site& s) const {
    if (s.kind == Site::Infinity) return "infinity (theta1 = pi)";
    if (s.kind == Site::Zero) return "0";
    return short_decimal(s.t1());
  }

  // A sign the site's precision cap could not decide: no pose is claimed there.
  void undecided_site(const Site& s, const char* what) {
    uncertified(std::string("the sign of ") + what + " at t1 = " + site_text(s) + " is undecided at " +
                std::to_string(s.cap) + " bits (the precision cap)");
  }

  static int as_int(Sign s) { return s == Sign::Positive ? 1 : s == Sign::Negative ? -1 : 0; }

  void uncertified(const std::string& why) {
    res.certified = false;
    res.notes.push_back("not certified: " + why);
  }
};

slong start_prec(int digits) { return std::max<slong>(64, precision::bits_for_digits(digits, 40)); }

void factor_into(const ZPoly& p, bool of_gcd, std::vector<std::unique_ptr<Factor>>* out) {
  if (p.degree() < 1) return;
  FmpzPolyFactor fac;
  fmpz_poly_factor(fac.get(), p.get());
  for (slong i = 0; i < fac.get()->num; ++i) {
    ZPoly h;
    fmpz_poly_set(h.get(), fac.get()->p + i);
    if (fmpz_sgn(fmpz_poly_lead(h.get())) < 0) fmpz_poly_neg(h.get(), h.get());
    Factor* found = nullptr;
    for (auto& f : *out)
      if (f->h == h) found = f.get();
    if (!found) {
      out->push_back(std::make_unique<Factor>());
      found = out->back().get();
      found->h = h;
    }
    (of_gcd ? found->eG : found->eN) += int(fac.get()->exp[i]);
  }
}

// f = X^2 + Y^2 - Delta^2 vanishes identically and Delta does not: at every theta1 but the
// finitely many roots of Delta, (ca, sa) = (X, Y) / Delta is a real point of the unit circle, a
// pose. The poses form a curve on which the joint values are constant, so its tangent lies in
// the kernel of the pose-to-joint map: every one of them is singular. Decided on the exact
// polynomials, no ball involved.
void self_motion(const Geometry& g, const mpq_class& L1, const mpq_class& L2sq, const mpq_class& L3sq,
                 DkResult* res) {
  res->self_motion = true;
  res->on_singular_curve = true;
  res->certified = true;
  res->self_motion_reason =
      "a self-motion point: the DK polynomial vanishes identically and Delta does not, so every theta1 but finitely "
      "many carries a real pose; the assembly modes are infinitely many (a curve of poses over this one joint "
      "point), and every one of them is singular (the joint values are constant along the curve)";
  // The known case, named: a base congruent to the platform (A2 - A1 = B2 - B1 and A3 - A1 =
  // B3 - B1 at alpha = 0) with L1 = L2 = L3, where B_i = A_i + v for every |v| = L1.
  const mpq_class p = g.p();
  const bool congruent = g.a2() == g.d1() && g.a3x() == p && g.a3y() > 0 && g.a3y() * g.a3y() == g.q_squared();
  if (congruent && L2sq == L1 * L1 && L3sq == L1 * L1)
    res->self_motion_reason += "; here the base is congruent to the platform and L1 = L2 = L3: at alpha = 0 the "
                               "platform translates on a circle of radius L1, B_i = A_i + v with |v| = L1";
  res->notes.push_back(res->self_motion_reason);
}

DkResult solve(const Geometry& g, const mpq_class& L1, const mpq_class& L2sq, const mpq_class& L3sq,
               const mpz_class& extra, int digits) {
  if (L1 < 0) throw InputError("L1", "leg length must be nonnegative");
  if (L2sq < 0) throw InputError("L2", "squared leg length must be nonnegative");
  if (L3sq < 0) throw InputError("L3", "squared leg length must be nonnegative");
  Context C(g, L1, L2sq, L3sq, extra, digits);
  DkResult& res = C.res;
  const Ring& R = C.S.R;
  if (C.S.flat)
    res.notes.push_back("flat platform (q = 0): B3 lies on the segment B1B2; the DK polynomial is over Q");
  else if (!R.K.is_rational())
    res.notes.push_back("coefficient field Q(sqrt(" + R.K.D().get_str() +
                        ")) in scaled units: the norm's real roots that belong to the mirror platform are discarded "
                        "by a certified zero test");
  bool zero_leg = false;
  if (L2sq == 0) {
    zero_leg = true;
    res.notes.push_back("leg 2 has length 0: B2 = A2 at every pose; a pose there is a multiple root in L2^2 (the "
                        "joint-space boundary L2 = 0, where the constraint is not differentiable), not a fold");
  }
  if (L3sq == 0) {
    zero_leg = true;
    res.notes.push_back("leg 3 has length 0: B3 = A3 at every pose; a pose there is a multiple root in L3^2 (the "
                        "joint-space boundary L3 = 0, where the constraint is not differentiable), not a fold");
  }
  std::vector<std::unique_ptr<Factor>> factors;
  std::vector<Site> sites;
  // Values that are exactly zero go to the exact path (exact_value), so refinement here only
  // has to decide genuinely nonzero numbers and to reach the digits: the absolute cap applies,
  // not the digits-tied one (which bounds the search for a value that may be exactly zero).
  const slong p0 = start_prec(digits), cap = precision::kMax;
  if (L1 == 0) {
    zero_leg = true;
    res.notes.push_back("leg 1 has length 0: B1 = A1 at every pose and theta1 is undefined (reported as 0); the poses "
                        "are the common solutions in alpha of legs 2 and 3");
    Site s;
    s.kind = Site::Zero;
    s.multiplicity = 1;
    s.prec = p0;
    s.cap = cap;
    const std::optional<bool> on = C.cert.is_zero(s, C.P.f, 4);
    if (!on) C.uncertified("whether theta1 = 0 carries a pose is undecided at the precision cap");
    if (on.value_or(false)) sites.push_back(s);
  } else {
    ZwPoly f = C.P.f;
    const int removed = reduce_f(&f);
    if (f.is_zero()) {
      res.count = -1;  // not a finite set
      if (C.E.Delta.is_zero()) {
        // Both leg equations dependent at every theta1: whether any theta1 carries a pose, and
        // how many, is not decided here.
        res.notes.push_back("the DK polynomial and Delta vanish identically (a degenerate design): the poses are not "
                            "decided");
        res.certified = false;
        return res;
      }
      self_motion(g, L1, L2sq, L3sq, &res);
      return res;
    }
    const int nominal = 8 - 2 * removed;
    const int deg = int(f.degree());
    const int m_inf = nominal - deg;
    // gcd(a, b) carries the roots shared with the mirror; the norm of the rest the others.
    ZPoly G;
    ZwPoly fr;  // f / G
    if (f.b.is_zero()) {
      G = f.a;
    } else {
      fmpz_poly_gcd(G.get(), f.a.get(), f.b.get());
      if (!f.a.divisible_by(G, &fr.a) || !f.b.divisible_by(G, &fr.b))
        throw std::logic_error("direct kinematics: gcd does not divide");
    }
    factor_into(G, true, &factors);
    if (!f.b.is_zero()) factor_into(norm(fr, R.K), false, &factors);
    int mirror = 0;
    for (auto& F : factors) {
      F->isolate(p0);
      for (int k = 0; k < int(F->real_roots.size()); ++k) {
        Site s;
        s.F = F.get();
        s.index = k;
        s.prec = p0;
        s.cap = cap;
        int mult = F->eG;
        if (F->eN > 0) {
          const std::optional<bool> ours = C.cert.is_zero(s, fr, 3);
          if (!ours)
            C.uncertified("a real root of the norm is neither certified this platform's nor the mirror's at the "
                          "precision cap");
          else if (*ours)
            mult += F->eN;
          else
            ++mirror;
        }
        s.multiplicity = mult;
        if (mult > 0) sites.push_back(s);
      }
    }
    if (mirror > 0)
      res.notes.push_back(std::to_string(mirror) + " real root(s) of the norm belong to the mirror platform (q -> -q)");
    if (removed != 1)
      res.notes.push_back("the (1 + t1^2) artefact appears " + std::to_string(removed) + " times");
    if (m_inf > 0) {
      Site s;
      s.kind = Site::Infinity;
      s.multiplicity = m_inf;
      s.prec = p0;
      s.cap = cap;
      sites.push_back(s);
      res.notes.push_back("degree drop: the DK polynomial has degree " + std::to_string(deg) + " < " +
                          std::to_string(nominal) + "; theta1 = pi (t1 = infinity, the half-angle blind spot) is a "
                          "root of multiplicity " + std::to_string(m_inf) + ", solved at c1 = -1, s1 = 0 exactly");
    }
    // Disjoint isolating intervals (roots of different factors are distinct).
    bool separated = true;
    for (bool changed = true; changed && separated;) {
      changed = false;
      std::vector<Site*> fin;
      for (auto& s : sites)
        if (s.kind == Site::Finite) fin.push_back(&s);
      std::sort(fin.begin(), fin.end(), [](const Site* x, const Site* y) {
        return arf_cmp(arb_midref(x->t1().get()), arb_midref(y->t1().get())) < 0;
      });
      for (size_t i = 1; i < fin.size(); ++i)
        if (arb_overlaps(fin[i - 1]->t1().get(), fin[i]->t1().get())) {
          const bool a = fin[i - 1]->refine(), b = fin[i]->refine();
          separated = separated && (a || b);
          changed = true;
        }
    }
    if (!separated)
      C.uncertified("two roots of the DK polynomial could not be separated at the precision cap (" +
                    std::to_string(cap) + " bits)");
  }
  for (auto& s : sites) C.solve_site(s);
  std::sort(res.poses.begin(), res.poses.end(), [](const DkPose& x, const DkPose& y) {
    const int c = arf_cmp(arb_midref(x.theta1.get()), arb_midref(y.theta1.get()));
    if (c != 0) return c < 0;
    return arf_cmp(arb_midref(x.alpha.get()), arb_midref(y.alpha.get())) < 0;
  });
  res.count = int(res.poses.size());
  bool multiple = false;
  for (const auto& p : res.poses) multiple = multiple || p.multiplicity > 1;
  res.on_singular_curve = multiple && !zero_leg;
  if (multiple && zero_leg)
    res.notes.push_back("multiple roots at a zero-length leg are not reported as a singular curve");
  return res;
}

}  // namespace

DkResult direct_kinematics(const Geometry& g, const mpq_class& L1, const mpq_class& L2, const mpq_class& L3,
                           int digits) {
  if (L1 < 0) throw InputError("L1", "leg length must be nonnegative");
  if (L2 < 0) throw InputError("L2", "leg length must be nonnegative");
  if (L3 < 0) throw InputError("L3", "leg length must be nonnegative");
  check_length_ratio(g, L1, "L1");
  check_length_ratio(g, L2, "L2");
  check_length_ratio(g, L3, "L3");
  mpz_class extra;
  mpz_lcm(extra.get_mpz_t(), L2.get_den().get_mpz_t(), L3.get_den().get_mpz_t());
  return solve(g, L1, L2 * L2, L3 * L3, extra, digits);
}

DkResult direct_kinematics_squared(const Geometry& g, const mpq_class& L1, const mpq_class& L2_squared,
                                   const mpq_class& L3_squared, int digits) {
  mpz_class extra;
  mpz_lcm(extra.get_mpz_t(), L2_squared.get_den().get_mpz_t(), L3_squared.get_den().get_mpz_t());
  return solve(g, L1, L2_squared, L3_squared, extra, digits);
}

DkPolynomial dk_polynomial(const Geometry& g, const mpq_class& L1, const mpq_class& L2_squared,
                           const mpq_class& L3_squared) {
  mpz_class extra;
  mpz_lcm(extra.get_mpz_t(), L2_squared.get_den().get_mpz_t(), L3_squared.get_den().get_mpz_t());
  const Scaled S = make_scaled(g, L1, extra);
  const Equations E = make_equations(S);
  const mpz_class lam2 = S.lambda * S.lambda;
  const Point P = make_point(S, E, Context::scaled_sq(L2_squared, lam2), Context::scaled_sq(L3_squared, lam2));
  DkPolynomial out;
  out.f = P.f;
  out.artefact_power = reduce_f(&out.f);
  out.nominal_degree = 8 - 2 * out.artefact_power;
  out.D = S.R.K.D();
  out.lambda = S.lambda;
  return out;
}

int dk_solutions_near(const Geometry& g, const mpq_class& L1, const Arb& L2, const Arb& L3, const Arb& theta1,
                      const Arb& radius, slong prec) {
  const Scaled S = make_scaled(g, L1, mpz_class(1));
  const Equations E = make_equations(S);
  const std::vector<ZwPoly> F = f_in_K(S, E);
  const Arb w = S.R.K.generator(prec), lam = ball(S.lambda, ARF_PREC_EXACT);
  Arb K2, K3;
  arb_mul(K2.get(), L2.get(), lam.get(), prec);
  arb_sqr(K2.get(), K2.get(), prec);
  arb_mul(K3.get(), L3.get(), lam.get(), prec);
  arb_sqr(K3.get(), K3.get(), prec);
  Arb mono[6];
  arb_one(mono[0].get());
  arb_set(mono[1].get(), K2.get());
  arb_set(mono[2].get(), K3.get());
  arb_sqr(mono[3].get(), K2.get(), prec);
  arb_mul(mono[4].get(), K2.get(), K3.get(), prec);
  arb_sqr(mono[5].get(), K3.get(), prec);
  const slong len = 9;  // nominal degree 8
  std::vector<Arb> coef(len);
  for (int m = 0; m < 6; ++m)
    for (slong i = 0; i < len; ++i) {
      Arb c = ball_of(Zw{F[m].a.coeff(i), F[m].b.coeff(i)}, w, prec);
      arb_addmul(coef[i].get(), c.get(), mono[m].get(), prec);
    }
  // Near theta1 = pi use u = -1/t1 = tan((theta1 - pi)/2): u^8 f(-1/u) = sum (-1)^i f_i u^(8-i).
  Arb abs_th, two;
  arb_abs(abs_th.get(), theta1.get());
  arb_set_ui(two.get(), 2);
  const bool reversed = !arb_lt(abs_th.get(), two.get());
  ArbPoly f, gsh;
  for (slong i = 0; i < len; ++i) {
    if (!reversed) {
      arb_poly_set_coeff_arb(f.get(), i, coef[i].get());
    } else {
      Arb c = coef[i];
      if (i % 2) arb_neg(c.get(), c.get());
      arb_poly_set_coeff_arb(f.get(), len - 1 - i, c.get());
    }
  }
  Arb center, half;
  if (!reversed) {
    arb_mul_2exp_si(half.get(), theta1.get(), -1);
  } else {
    Arb pi;
    arb_const_pi(pi.get(), prec);
    arb_sub(half.get(), theta1.get(), pi.get(), prec);
    arb_mul_2exp_si(half.get(), half.get(), -1);
  }
  arb_tan(center.get(), half.get(), prec);
  arb_poly_taylor_shift(gsh.get(), f.get(), center.get(), prec);
  Arb r;
  Arf ub;
  arb_get_ubound_arf(ub.get(), radius.get(), prec);
  arb_set_arf(r.get(), ub.get());
  const slong n = arb_poly_length(gsh.get());
  std::vector<Arb> term(n);
  for (slong j = 0; j < n; ++j) {
    Arb a, rp;
    arb_abs(a.get(), arb_poly_get_coeff_ptr(gsh.get(), j));
    arb_pow_ui(rp.get(), r.get(), ulong(j), prec);
    arb_mul(term[j].get(), a.get(), rp.get(), prec);
  }
  int answer = -1;
  for (slong k = 0; k < n && answer < 0; ++k) {
    Arb rest;
    for (slong j = 0; j < n; ++j)
      if (j != k) arb_add(rest.get(), rest.get(), term[j].get(), prec);
    if (arb_gt(term[k].get(), rest.get())) answer = int(k);
  }
  return answer;
}

}  // namespace cuspidal
