#include "apps/analyses/curves/singular_curves.hpp"
#include "algebra/stopwatch.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include <flint/fmpz.h>

#include "algebra/stop.hpp"
#include "algebra/zw_poly.hpp"
#include "elimination/factors.hpp"
#include "elimination/resultant.hpp"
#include "kinematics/constraints.hpp"
#include "kinematics/slice_equations.hpp"
#include "roots/configuration.hpp"
#include "roots/fiber.hpp"
#include "roots/precision.hpp"
#include "roots/univariate_kernel.hpp"

namespace cuspidal {

size_t SingularCurves::vertex_count() const {
  size_t n = 0;
  for (const auto& a : arcs) n += a.vertices.size();
  return n;
}

std::string SingularCurves::uncertified_reason() const {
  std::string r;
  for (const auto& u : undecided) r += (r.empty() ? "" : "; ") + u.part + ": " + u.reason;
  return r;
}

namespace {

using Clock = std::chrono::steady_clock;

constexpr double kPi = 3.14159265358979323846;

double mid(const Arb& x) { return arf_get_d(arb_midref(x.get()), ARF_RND_NEAR); }

// An angle in a part's name: enough digits to tell neighbouring events apart.
std::string angle_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// Radius below 2^-40 (about 1e-12 rad): enough for any figure, and the vertex stays certified.
bool tight(const Arb& x) {
  return arb_is_finite(x.get()) && mag_cmp_2exp_si(arb_radref(x.get()), -40) < 0;
}

Arb arb_from_double(double v) {
  Arb r;
  arb_set_d(r.get(), v);
  return r;
}

Arb pi_ball(slong prec) {
  Arb p;
  arb_const_pi(p.get(), prec);
  return p;
}

// x^deg P(-1/x) in variable 1 (t1 -> u = -1/t1) or 2 (t -> t' = -1/t).
IntPoly2 rotate(const IntPoly2& p, int var, int deg) {
  if (p.deg1() < 0) return p;
  IntPoly2 r = var == 1 ? IntPoly2(deg, p.deg2()) : IntPoly2(p.deg1(), deg);
  for (int i = 0; i <= p.deg1(); ++i)
    for (int j = 0; j <= p.deg2(); ++j) {
      const mpz_class& c = p.at(i, j);
      if (c == 0) continue;
      const int e = var == 1 ? i : j;
      mpz_class v = (e % 2) ? mpz_class(-c) : c;
      if (var == 1) r.at(deg - i, j) = v;
      else r.at(i, deg - j) = v;
    }
  return r;
}

ZwPoly2 rotate(const ZwPoly2& p, int var) {
  const int deg = var == 1 ? p.deg1() : p.deg2();
  ZwPoly2 r{rotate(p.a, var, deg), rotate(p.b, var, deg)};
  return r;
}

ZwPoly2 derivative_t(const ZwPoly2& p) {
  ZwPoly2 d{p.a.derivative(2), p.b.is_zero() ? IntPoly2::constant(0) : p.b.derivative(2)};
  d.trim();
  return d;
}

// Polynomial in the fiber variable, as Arb coefficients.
using RealPoly = std::vector<Arb>;

RealPoly coefficients_at(const SlicePolynomial& P, const Arb& x, const Arb& w, slong prec) {
  RealPoly c(P.coeff_in_t.size());
  for (size_t j = 0; j < c.size(); ++j) c[j] = evaluate(P.coeff_in_t[j], x, w, prec);
  return c;
}

Arb horner(const RealPoly& c, const Arb& y, slong prec) {
  Arb r;
  for (size_t k = c.size(); k-- > 0;) {
    arb_mul(r.get(), r.get(), y.get(), prec);
    arb_add(r.get(), r.get(), c[k].get(), prec);
  }
  return r;
}

// A chart of the alpha circle: t_phi = tan((alpha - phi)/2), phi = 2 atan(r) (r = inf: phi = pi).
struct Chart {
  double r = 0;
  bool infinite = false;
  double phi() const { return infinite ? kPi : 2 * std::atan(r); }
  // The t of the chart's point at infinity (alpha = phi + pi): t = -1/r; r = 0 gives t = inf.
};

const Chart kCharts[] = {{0, false}, {0, true}, {1, false}, {-1, false}, {0.5, false}, {-0.5, false},
                         {2, false}, {-2, false}, {0.25, false}, {-0.25, false}, {4, false}, {-4, false}};

// The fiber polynomial in the chart's variable s, from its coefficients in t:
// t = (s + r)/(1 - r s), times (1 - r s)^m; for r = inf, t = -1/s, times s^m.
void chart_poly(acb_poly_t out, const RealPoly& c, const Chart& ch, slong prec) {
  const slong m = slong(c.size()) - 1;
  acb_poly_zero(out);
  if (!ch.infinite && ch.r == 0) {
    for (slong j = 0; j <= m; ++j) {
      Acb v;
      acb_set_arb(v.get(), c[j].get());
      acb_poly_set_coeff_acb(out, j, v.get());
    }
    return;
  }
  if (ch.infinite) {
    for (slong j = 0; j <= m; ++j) {
      Acb v;
      acb_set_arb(v.get(), c[j].get());
      if (j % 2) acb_neg(v.get(), v.get());
      acb_poly_set_coeff_acb(out, m - j, v.get());
    }
    return;
  }
  ArbPoly a, b, term, pa, pb, acc;
  Arb r = arb_from_double(ch.r), mr;
  arb_neg(mr.get(), r.get());
  arb_poly_set_coeff_arb(a.get(), 0, r.get());  // s + r
  arb_poly_set_coeff_si(a.get(), 1, 1);
  arb_poly_set_coeff_si(b.get(), 0, 1);         // 1 - r s
  arb_poly_set_coeff_arb(b.get(), 1, mr.get());
  for (slong j = 0; j <= m; ++j) {
    arb_poly_pow_ui(pa.get(), a.get(), ulong(j), prec);
    arb_poly_pow_ui(pb.get(), b.get(), ulong(m - j), prec);
    arb_poly_mul(term.get(), pa.get(), pb.get(), prec);
    arb_poly_scalar_mul(term.get(), term.get(), c[j].get(), prec);
    arb_poly_add(acc.get(), acc.get(), term.get(), prec);
  }
  acb_poly_set_arb_poly(out, acc.get());
}

// alpha = phi + 2 atan(s), brought into (-pi, pi].
Arb alpha_from_chart(const Arb& s, const Chart& ch, slong prec) {
  Arb a;
  arb_atan(a.get(), s.get(), prec);
  arb_mul_2exp_si(a.get(), a.get(), 1);
  if (ch.infinite) {
    arb_add(a.get(), a.get(), pi_ball(prec).get(), prec);
  } else if (ch.r != 0) {
    Arb phi = arb_from_double(ch.r);
    arb_atan(phi.get(), phi.get(), prec);
    arb_mul_2exp_si(phi.get(), phi.get(), 1);
    arb_add(a.get(), a.get(), phi.get(), prec);
  }
  const double m = mid(a);
  if (m > kPi || m <= -kPi) {
    Arb two_pi = pi_ball(prec);
    arb_mul_2exp_si(two_pi.get(), two_pi.get(), 1);
    if (m > kPi) arb_sub(a.get(), a.get(), two_pi.get(), prec);
    else arb_add(a.get(), a.get(), two_pi.get(), prec);
  }
  return a;
}

// The value at the chart's point at infinity alpha = phi + pi (the chart's leading coefficient
// up to a nonzero factor): nonzero means no real root there.
Arb value_at_chart_infinity(const RealPoly& c, const Chart& ch, slong prec) {
  if (!ch.infinite && ch.r == 0) return c.back();
  if (ch.infinite) return c.front();
  Arb t = arb_from_double(-1.0 / ch.r);  // exact for the charts above (r = +-1, +-2, +-1/2, ...)
  return horner(c, t, prec);
}

struct FiberPoint {
  Arb alpha;
  int multiplicity = 1;
};

// All real roots of the fiber polynomial (coefficients c in t) with multiplicities 1 or 2,
// certified: either every root is isolated (all simple), or the roots of the derivative are
// isolated, those where the polynomial may vanish are the double roots (second derivative
// certified nonzero), and the deflated quotient's roots are isolated and distinct from them.
// `expect_double` tells that a common root of p and p' is known to exist (a resultant root),
// which makes a single candidate a certified double root.
bool analyze_fiber(const RealPoly& c, slong prec, bool expect_double, std::vector<FiberPoint>* out, bool* certified,
                   std::string* why) {
  out->clear();
  for (const Chart& ch : kCharts) {
    Arb lc = value_at_chart_infinity(c, ch, prec);
    if (arb_contains_zero(lc.get())) continue;
    AcbPoly p;
    chart_poly(p.get(), c, ch, prec);
    const slong m = acb_poly_degree(p.get());
    if (m <= 0) { *why = "fiber polynomial is constant"; return m == 0; }
    std::vector<Acb> simple, doubles;
    bool ok = false;
    if (isolate_boxes(p, prec, &simple)) {
      ok = true;
    } else {
      AcbPoly dp, ddp;
      acb_poly_derivative(dp.get(), p.get(), prec);
      acb_poly_derivative(ddp.get(), dp.get(), prec);
      std::vector<Acb> droots;
      if (m >= 2 && isolate_boxes(dp, prec, &droots)) {
        ok = true;
        for (slong i = 0; i < m - 1 && ok; ++i) {
          Acb v;
          acb_poly_evaluate(v.get(), p.get(), droots[i].get(), prec);
          if (!acb_contains_zero(v.get())) continue;
          acb_poly_evaluate(v.get(), ddp.get(), droots[i].get(), prec);
          if (acb_contains_zero(v.get())) { ok = false; *why = "a root of multiplicity > 2 may be present"; break; }
          doubles.push_back(droots[i]);
        }
        if (ok && doubles.empty()) { ok = false; *why = "roots not isolated, and no double root found"; }
        if (ok) {
          // Deflate by prod (s - rho)^2 (monic divisor: the ball quotient encloses the exact one).
          AcbPoly d, lin, q, rem;
          acb_poly_one(d.get());
          for (const auto& z : doubles) {
            acb_poly_zero(lin.get());
            Acb nz;
            acb_neg(nz.get(), z.get());
            acb_poly_set_coeff_acb(lin.get(), 0, nz.get());
            acb_poly_set_coeff_si(lin.get(), 1, 1);
            acb_poly_mul(d.get(), d.get(), lin.get(), prec);
            acb_poly_mul(d.get(), d.get(), lin.get(), prec);
          }
          acb_poly_divrem(q.get(), rem.get(), p.get(), d.get(), prec);
          const slong mq = acb_poly_degree(q.get());
          if (mq > 0) {
            std::vector<Acb> qr;
            if (isolate_boxes(q, prec, &qr)) {
              for (const auto& z : qr) {
                for (const auto& dz : doubles)
                  if (acb_overlaps(z.get(), dz.get())) { ok = false; *why = "a triple root may be present"; }
                simple.push_back(z);
              }
            } else {
              ok = false;
              *why = "the deflated fiber's roots could not be isolated";
            }
          }
        }
      } else {
        *why = "neither the fiber's roots nor its derivative's could be isolated";
      }
    }
    if (!ok) return false;
    if (doubles.size() > 1 || (!doubles.empty() && !expect_double)) *certified = false;
    // Realness: the conjugate box meets no other root's box of the same kind.
    auto real_of = [](const std::vector<Acb>& all, size_t i, const std::vector<Acb>& others) {
      if (!arb_contains_zero(acb_imagref(all[i].get()))) return false;
      Acb cz;
      acb_conj(cz.get(), all[i].get());
      for (size_t j = 0; j < all.size(); ++j)
        if (j != i && acb_overlaps(cz.get(), all[j].get())) return false;
      for (const auto& o : others)
        if (acb_overlaps(cz.get(), o.get())) return false;
      return true;
    };
    for (size_t i = 0; i < simple.size(); ++i)
      if (real_of(simple, i, doubles)) {
        FiberPoint f;
        Arb re;
        arb_set(re.get(), acb_realref(simple[i].get()));
        f.alpha = alpha_from_chart(re, ch, prec);
        out->push_back(f);
      }
    for (size_t i = 0; i < doubles.size(); ++i)
      if (real_of(doubles, i, simple)) {
        FiberPoint f;
        Arb re;
        arb_set(re.get(), acb_realref(doubles[i].get()));
        f.alpha = alpha_from_chart(re, ch, prec);
        f.multiplicity = 2;
        out->push_back(f);
      }
    for (const auto& f : *out)
      if (!tight(f.alpha)) { *why = "fiber roots not tight enough"; out->clear(); return false; }
    std::sort(out->begin(), out->end(), [](const FiberPoint& a, const FiberPoint& b) { return mid(a.alpha) < mid(b.alpha); });
    return true;
  }
  *why = "no chart of the alpha circle has a nonzero leading coefficient";
  return false;
}

// Position on the circle measured from the chart's point at infinity phi + pi, in (0, 2 pi).
double key_from(double alpha, double phi) {
  double k = alpha - phi - kPi;
  k = std::fmod(k, 2 * kPi);
  if (k < 0) k += 2 * kPi;
  return k;
}

double circle_distance(double a, double b) {
  double d = std::fabs(std::fmod(a - b, 2 * kPi));
  return std::min(d, 2 * kPi - d);
}

struct Sample {
  double s = 0;
  Arb theta;
  std::vector<CurveVertex> v;  // by rank
};

struct EventData {
  CurveEvent ev;
  std::vector<FiberPoint> points;
  std::vector<int> joint_of_point;
  ResultantFactor* factor = nullptr;
  size_t root_index = 0;
};

class Tracer {
 public:
  Tracer(const Geometry& g, const mpq_class& L1, const CurveOptions& opt, SingularCurves* out)
      : g_(g), opt_(opt), out_(*out) {}

  void run(const mpq_class& L1);

 private:
  // Which t1 chart a theta belongs to: 0 (t1 = tan(theta/2)) or 1 (u = -cot(theta/2)).
  static int chart_of(double theta) { return std::fabs(theta) <= kPi / 2 ? 0 : 1; }
  Arb x_of(const Arb& theta, int chart, slong prec) const;
  const Arb& w(slong prec);
  bool sample_fiber(const Arb& theta, slong prec, std::vector<Arb>* alphas, std::string* why);
  bool make_sample(int interval, double s, Sample* out);
  Arb theta_at(int interval, double s, slong prec) const;
  CurveVertex vertex(const Arb& theta, const Arb& alpha, slong prec);
  // Records what is not decided (the curve is then not certified).
  void undecide(const std::string& part, const std::string& reason);
  std::string event_part(int e) const;
  bool interval_undecided(int k) const { return out_.intervals[k].branches < 0; }
  bool find_events();
  void separate_events(slong from_prec);
  bool refine_event(EventData* e, slong prec);
  void analyze_events();
  void match_event(int e);
  Arb event_x(const EventData& E, int chart, slong prec) const;
  Chart ordering_chart(const EventData& E) const;
  void make_joints(int e);
  const Sample& near_sample(const EventData& E, int k, int side, int chart, const Chart& best);
  std::vector<int> branches_per_point(const EventData& E, const Sample& near, int n);
  static int nearest_point(const EventData& E, double alpha);
  std::vector<int> assign_branches(int e, int k, int side, const Chart& best);
  void refine_interval(int k);
  void finish_arcs();
  bool segment_needs_refinement(const CurveVertex& a, const CurveVertex& b) const;
  bool turns(const CurveVertex& a, const CurveVertex& b, const CurveVertex& c) const;
  bool strictly_inside(int k, const Arb& theta) const;
  CurveVertex endpoint_vertex(int k, int rank, bool start) const;
  double joint_scale(const CurveVertex& a, const CurveVertex& b) const;

  const Geometry& g_;
  const CurveOptions& opt_;
  SingularCurves& out_;
  ScaledSlice s_;
  SlicePolynomial P_[2];   // G in the t1 chart and the u chart, as coefficients in t
  std::vector<ResultantFactor> factors_;
  std::vector<EventData> events_;
  std::vector<std::vector<Sample>> samples_;  // per interval, sorted by s
  std::map<slong, Arb> w_;
  std::vector<std::vector<int>> start_joint_, end_joint_;  // per interval, per rank
  double box_ = 1;  // joint-space scale
  int lines_ = 0;
  std::string last_why_;  // why the last make_sample failed
};

void Tracer::undecide(const std::string& part, const std::string& reason) {
  out_.certified = false;
  out_.undecided.push_back({part, reason});
}

std::string Tracer::event_part(int e) const {
  const CurveEvent& ev = events_[e].ev;
  return ev.seam ? "fiber over theta1 = pi (event " + std::to_string(e) + ", the seam)"
                 : "fiber over theta1 = " + angle_text(ev.theta1) + " (event " + std::to_string(e) + ")";
}

const Arb& Tracer::w(slong prec) {
  auto it = w_.find(prec);
  if (it != w_.end()) return it->second;
  return w_[prec] = s_.field.generator(prec);
}

Arb Tracer::x_of(const Arb& theta, int chart, slong prec) const {
  Arb h, x;
  arb_mul_2exp_si(h.get(), theta.get(), -1);
  if (chart == 0) {
    arb_tan(x.get(), h.get(), prec);
  } else {
    arb_cot(x.get(), h.get(), prec);
    arb_neg(x.get(), x.get());
  }
  return x;
}

bool Tracer::sample_fiber(const Arb& theta, slong prec, std::vector<Arb>* alphas, std::string* why) {
  const int chart = chart_of(mid(theta));
  const Arb x = x_of(theta, chart, prec);
  Fiber f = solve_fiber(P_[chart], x, w(prec), prec);
  if (!f.ok) { *why = f.why; return false; }
  alphas->clear();
  for (const auto& r : f.roots)
    if (r.real) alphas->push_back(alpha_of(f, r.t, prec));
  std::sort(alphas->begin(), alphas->end(), [](const Arb& a, const Arb& b) { return mid(a) < mid(b); });
  for (size_t i = 1; i < alphas->size(); ++i)
    if (arb_overlaps((*alphas)[i - 1].get(), (*alphas)[i].get())) { *why = "alpha order undecided"; return false; }
  // The root finder certifies isolation, not tightness: require vertices good to ~1e-12.
  for (const auto& a : *alphas)
    if (!tight(a)) { *why = "fiber roots not tight enough"; return false; }
  return true;
}

CurveVertex Tracer::vertex(const Arb& theta, const Arb& alpha, slong prec) {
  CurveVertex v;
  v.theta1_ball = theta;
  v.alpha_ball = alpha;
  v.theta1 = mid(theta);
  v.alpha = mid(alpha);
  Configuration c = configuration_at(s_, theta, alpha, w(prec), prec);
  // |A_i B_i| = sqrt(X^2 + Y^2) / lambda; sqrtpos keeps a leg of length 0 finite (the ball of
  // X^2 + Y^2 then straddles 0).
  auto length = [&](int leg) {
    const Arb& X = c.legs[2 * (leg - 1)];
    const Arb& Y = c.legs[2 * (leg - 1) + 1];
    Arb r, t, lam;
    arb_mul(r.get(), X.get(), X.get(), prec);
    arb_mul(t.get(), Y.get(), Y.get(), prec);
    arb_add(r.get(), r.get(), t.get(), prec);
    arb_sqrtpos(r.get(), r.get(), prec);
    Fmpz f;
    fmpz_set_mpz(f.get(), s_.lambda.get_mpz_t());
    arb_set_fmpz(lam.get(), f.get());
    arb_div(r.get(), r.get(), lam.get(), prec);
    return mid(r);
  };
  v.L2 = length(2);
  v.L3 = length(3);
  return v;
}

Arb Tracer::theta_at(int k, double s, slong prec) const {
  const CurveInterval& I = out_.intervals[k];
  Arb lo, hi;
  if (I.theta_lo == -kPi) { lo = pi_ball(prec); arb_neg(lo.get(), lo.get()); }
  else lo = events_[I.start_event].ev.theta1_ball;
  if (I.theta_hi == kPi) hi = pi_ball(prec);
  else hi = events_[I.end_event].ev.theta1_ball;
  // theta = lo + (hi - lo) h(s), h(s) = s^2 (3 - 2 s): quadratic clustering at both ends, so that
  // alpha is evenly spaced near a vertical tangent.
  const double h = s * s * (3 - 2 * s);
  Arb t, hh;
  arb_sub(t.get(), hi.get(), lo.get(), prec);
  arb_set_d(hh.get(), h);
  arb_mul(t.get(), t.get(), hh.get(), prec);
  arb_add(t.get(), t.get(), lo.get(), prec);
  Arb exact;
  arb_set_arf(exact.get(), arb_midref(t.get()));  // a dyadic scan line, radius 0
  arb_set_round(exact.get(), exact.get(), 160);
  arb_get_mid_arb(exact.get(), exact.get());
  return exact;
}

bool Tracer::make_sample(int k, double s, Sample* out) {
  stop_point();  // every scan line (algebra/stop.hpp)
  if (opt_.progress && (lines_ & 63) == 0)
    opt_.progress("scan lines: " + std::to_string(lines_), std::min(0.95, 0.3 + 0.65 * lines_ / 3000.0));
  const CurveInterval& I = out_.intervals[k];
  std::string why;
  for (slong prec = std::min(opt_.prec, opt_.max_prec); prec <= opt_.max_prec; prec = precision::next(prec)) {
    Arb theta = theta_at(k, s, 256);
    if (!strictly_inside(k, theta)) { why = "scan line not strictly inside its interval"; break; }
    std::vector<Arb> alphas;
    if (!sample_fiber(theta, prec, &alphas, &why)) continue;
    if (I.branches >= 0 && int(alphas.size()) != I.branches) { why = "branch count differs"; continue; }
    out->s = s;
    out->theta = theta;
    out->v.clear();
    for (const auto& a : alphas) out->v.push_back(vertex(theta, a, prec));
    ++lines_;
    return true;
  }
  last_why_ = why;
  out_.notes.push_back("scan line theta1 = " + std::to_string(mid(theta_at(k, s, 64))) + " skipped: " + why);
  return false;
}

// The event's theta1 enclosure from its factor's root, refined to `prec` bits; false when the
// root cannot be refined (the enclosure is then left as it was).
bool Tracer::refine_event(EventData* e, slong prec) {
  if (!e->factor) return false;
  if (!refine_factor_roots(e->factor, prec)) return false;
  Arb t1, theta;
  arb_set(t1.get(), acb_realref(e->factor->roots[e->root_index].value.get()));
  arb_atan(theta.get(), t1.get(), prec);
  arb_mul_2exp_si(theta.get(), theta.get(), 1);
  e->ev.theta1_ball = theta;
  e->ev.theta1 = mid(theta);
  return true;
}

// Consecutive critical values whose enclosures overlap are refined (their factors' roots, up to
// the precision cap); two that still cannot be told apart become one event whose fiber is not
// analysed, and the stretch between them is undecided. The intervals beside it are traced.
void Tracer::separate_events(slong from_prec) {
  for (size_t i = 1; i < events_.size(); ++i) {
    EventData& a = events_[i - 1];
    EventData& b = events_[i];
    slong prec = from_prec;
    while (arb_overlaps(a.ev.theta1_ball.get(), b.ev.theta1_ball.get()) && prec < opt_.max_prec) {
      prec = std::min(opt_.max_prec, precision::next(prec));
      stop_point();
      const bool ra = refine_event(&a, prec), rb = refine_event(&b, prec);
      if (!ra && !rb) break;
    }
    if (!arb_overlaps(a.ev.theta1_ball.get(), b.ev.theta1_ball.get())) {
      if (a.ev.theta1 > b.ev.theta1) std::swap(a, b);  // told apart: in their true order
      continue;
    }
    const std::string lo = angle_text(std::min(a.ev.theta1, b.ev.theta1)),
                      hi = angle_text(std::max(a.ev.theta1, b.ev.theta1));
    undecide("interval theta1 in (" + lo + ", " + hi + ")",
             "between two critical values of theta1 that could not be separated at " + std::to_string(prec) +
                 " bits: how many branches it has, and where they join, is not decided");
    Arb hull;
    arb_union(hull.get(), a.ev.theta1_ball.get(), b.ev.theta1_ball.get(), std::max<slong>(prec, 256));
    a.ev.theta1_ball = hull;
    a.ev.theta1 = mid(hull);
    a.ev.leading_vanishes = a.ev.leading_vanishes || b.ev.leading_vanishes;
    a.ev.undecided = "two critical values of theta1 (" + lo + " and " + hi + ") could not be separated at " +
                     std::to_string(prec) + " bits";
    a.factor = nullptr;  // no single root: its fiber is not analysed
    events_.erase(events_.begin() + long(i));
    --i;  // compare the merged event with the next one
  }
}

bool Tracer::find_events() {
  const ZwPoly2& G = out_.G;
  const ZwPoly2 Gt = derivative_t(G);
  ResultantStats stats;
  ZwPoly R = resultant_in_t(G, Gt, s_.field, &stats);
  out_.resultant_degree_bound = long(G.deg1()) * (Gt.deg2() + G.deg2());
  if (R.is_zero()) {
    undecide("curves",
             "Res_t(G, dG/dt) vanishes identically: the singular curve has a multiple component (a degenerate "
             "design, e.g. a collinear base congruent to a flat platform); its events, branches and joints are not "
             "decided by scan lines, and no branch is reported");
    return false;
  }
  out_.resultant_degree = R.degree();
  std::string why;
  if (!split_resultant(R, s_.field, {}, &factors_, &why)) {
    out_.certified = false;
    out_.notes.push_back("resultant split: " + why);
  }
  const ZwPoly lc = coefficient_in_t(G, G.deg2());
  for (auto& F : factors_) {
    refine_factor_roots(&F, 256);
    for (size_t i = 0; i < F.roots.size(); ++i) {
      if (!(F.roots[i].real && F.roots[i].this_platform)) continue;
      EventData e;
      e.factor = &F;
      e.root_index = i;
      Arb t1;
      arb_set(t1.get(), acb_realref(F.roots[i].value.get()));
      arb_atan(e.ev.theta1_ball.get(), t1.get(), 256);
      arb_mul_2exp_si(e.ev.theta1_ball.get(), e.ev.theta1_ball.get(), 1);
      e.ev.theta1 = mid(e.ev.theta1_ball);
      e.ev.critical = true;
      e.ev.degree = int(F.f.degree());
      Arb v = evaluate(lc, t1, w(256), 256);
      e.ev.leading_vanishes = arb_contains_zero(v.get());
      events_.push_back(std::move(e));
    }
  }
  std::sort(events_.begin(), events_.end(),
            [](const EventData& a, const EventData& b) { return a.ev.theta1 < b.ev.theta1; });
  separate_events(256);
  EventData seam;
  seam.ev.seam = true;
  seam.ev.theta1 = kPi;
  seam.ev.theta1_ball = pi_ball(256);
  seam.ev.critical = R.degree() < out_.resultant_degree_bound;
  {
    const ZwPoly lcu = coefficient_in_t(rotate(G, 1), G.deg2());
    Arb zero;
    Arb v = evaluate(lcu, zero, w(256), 256);
    seam.ev.leading_vanishes = arb_contains_zero(v.get());
  }
  events_.push_back(std::move(seam));
  return true;
}

void Tracer::analyze_events() {
  for (size_t index = 0; index < events_.size(); ++index) {
    EventData& e = events_[index];
    stop_point();
    if (!e.ev.undecided.empty()) {  // a cluster of critical values (separate_events)
      undecide(event_part(int(index)), e.ev.undecided + ": the fiber over them is not analysed, its joints are not "
                                                       "decided, and the arcs beside it end at their last scan line");
      continue;
    }
    bool done = false;
    std::string why;
    slong tried = 0;
    for (slong prec = std::min(precision::kIsolationStart, opt_.max_prec); prec <= opt_.max_prec && !done;
         prec = precision::next(prec)) {
      tried = prec;
      Arb theta = e.ev.theta1_ball, x;
      int chart;
      if (e.ev.seam) {
        chart = 1;  // u = 0
      } else {
        if (prec > 256 && e.factor) {
          if (!refine_factor_roots(e.factor, prec)) break;
          Arb t1;
          arb_set(t1.get(), acb_realref(e.factor->roots[e.root_index].value.get()));
          arb_atan(theta.get(), t1.get(), prec);
          arb_mul_2exp_si(theta.get(), theta.get(), 1);
          e.ev.theta1_ball = theta;
        }
        chart = chart_of(e.ev.theta1);
        x = event_x(e, chart, prec);
      }
      RealPoly c = coefficients_at(P_[chart], x, w(prec), prec);
      bool cert = true;
      if (analyze_fiber(c, prec, e.ev.critical, &e.points, &cert, &why)) {
        done = true;
        if (!cert) {
          out_.certified = false;
          out_.notes.push_back("event theta1 = " + std::to_string(e.ev.theta1) +
                               ": double roots taken from the candidates of a single fiber (several candidates, or "
                               "no resultant root known)");
        }
      }
    }
    if (!done) {
      // Over an event the fiber's real points and their multiplicities decide the joints; without
      // them the arcs beside it are reported open (their last scan lines), never joined by guess.
      if (why.empty()) why = "its factor's root could not be refined";
      e.points.clear();
      e.ev.undecided = "its fiber could not be analysed up to " + std::to_string(tried) +
                       " bits (" + why + ")";
      undecide(event_part(int(index)), e.ev.undecided + ": its joints (folds, crossings, regular points) are not "
                                                        "decided, and the arcs beside it end at their last scan line");
    }
  }
}

// The event's coordinate in the t1 chart (t1 = tan(theta/2)) or the u chart (u = -1/t1): its
// resultant root; 0 for the seam (u = 0) and for an event without a known root.
Arb Tracer::event_x(const EventData& E, int chart, slong prec) const {
  Arb x;
  if (E.ev.seam || !E.factor) return x;
  Arb t1;
  arb_set(t1.get(), acb_realref(E.factor->roots[E.root_index].value.get()));
  if (chart == 0) return t1;
  arb_inv(x.get(), t1.get(), prec);
  arb_neg(x.get(), x.get());
  return x;
}

// The alpha chart that orders the fiber: its point at infinity far from every real fiber point.
Chart Tracer::ordering_chart(const EventData& E) const {
  Chart best = kCharts[0];
  double best_margin = -1;
  for (const Chart& ch : kCharts) {
    double margin = 10;
    for (const auto& p : E.points) margin = std::min(margin, circle_distance(mid(p.alpha), ch.phi() + kPi));
    if (margin > best_margin) { best_margin = margin; best = ch; }
  }
  return best;
}

// One joint per real point of event e's fiber (made once: both sides attach to them).
void Tracer::make_joints(int e) {
  EventData& E = events_[e];
  if (!E.joint_of_point.empty()) return;
  for (const auto& p : E.points) {
    CurveJoint j;
    j.event = e;
    j.multiplicity = p.multiplicity;
    j.point = vertex(E.ev.theta1_ball, p.alpha, 256);
    E.joint_of_point.push_back(int(out_.joints.size()));
    out_.joints.push_back(std::move(j));
  }
}

// The scan line of interval k nearest the event on `side` (0: the interval ends at the event),
// moved closer until no root can cross the ordering chart's point at infinity between it and the
// event (certified by a nonzero value of G there); a note when that cannot be certified.
const Sample& Tracer::near_sample(const EventData& E, int k, int side, int chart, const Chart& best) {
  bool ok = false;
  for (int attempt = 0; attempt < 12 && !ok; ++attempt) {
    auto& S = samples_[k];
    const Sample& near = side == 0 ? S.back() : S.front();
    Arb x_near = x_of(near.theta, chart, 256), x_event = event_x(E, chart, 256);
    Arb hull;
    arb_union(hull.get(), x_near.get(), x_event.get(), 256);
    RealPoly c = coefficients_at(P_[chart], hull, w(256), 256);
    Arb v = value_at_chart_infinity(c, best, 256);
    if (!arb_contains_zero(v.get())) { ok = true; break; }
    const double s_new = side == 0 ? 1 - (1 - near.s) / 8 : near.s / 8;
    Sample smp;
    if (!make_sample(k, s_new, &smp)) break;
    if (side == 0) S.push_back(std::move(smp));
    else S.insert(S.begin(), std::move(smp));
  }
  if (!ok) {
    out_.certified = false;
    out_.notes.push_back("event theta1 = " + std::to_string(E.ev.theta1) +
                         ": could not certify that no branch crosses the ordering chart's seam near the event");
  }
  return side == 0 ? samples_[k].back() : samples_[k].front();
}

// How many of the n branches on one side end at each fiber point: a simple point takes 1, a
// double point 0 or 2. Decided by the counts alone when they allow one pattern; else (several
// double roots share the fiber) by proximity on the nearest scan line, uncertified.
std::vector<int> Tracer::branches_per_point(const EventData& E, const Sample& near, int n) {
  int simple = 0, doubles = 0;
  for (const auto& p : E.points) (p.multiplicity == 1 ? simple : doubles)++;
  std::vector<int> count(E.points.size(), 0);
  const int extra = n - simple;
  if (extra >= 0 && extra % 2 == 0 && extra <= 2 * doubles && (doubles <= 1 || extra == 0 || extra == 2 * doubles)) {
    for (size_t i = 0; i < E.points.size(); ++i) count[i] = E.points[i].multiplicity == 1 ? 1 : (extra > 0 ? 2 : 0);
    return count;
  }
  for (int a = 0; a < n; ++a)
    if (const int i = nearest_point(E, near.v[a].alpha); i >= 0) count[i]++;
  bool consistent = true;
  for (size_t i = 0; i < E.points.size(); ++i)
    if ((E.points[i].multiplicity == 1 && count[i] != 1) || (E.points[i].multiplicity == 2 && count[i] % 2))
      consistent = false;
  out_.certified = false;
  out_.notes.push_back("event theta1 = " + std::to_string(E.ev.theta1) + ": arcs attached by proximity (" +
                       (consistent ? "consistent" : "inconsistent") + ")");
  return count;
}

// The fiber point nearest alpha on the circle; -1 when the fiber has none.
int Tracer::nearest_point(const EventData& E, double alpha) {
  int best = -1;
  double bd = 1e9;
  for (size_t i = 0; i < E.points.size(); ++i) {
    const double d = circle_distance(alpha, mid(E.points[i].alpha));
    if (d < bd) { bd = d; best = int(i); }
  }
  return best;
}

// The fiber point of each of the n branches on one side: branches and points both in the
// ordering chart's order, each point taking its count of branches in turn.
std::vector<int> Tracer::assign_branches(int e, int k, int side, const Chart& best) {
  const EventData& E = events_[e];
  const int n = out_.intervals[k].branches;
  std::vector<int> assign(n, -1);
  if (n == 0) return assign;
  const double phi = best.phi();
  const int chart = E.ev.seam ? 1 : chart_of(E.ev.theta1);
  const Sample& near = near_sample(E, k, side, chart, best);
  std::vector<int> order(E.points.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = int(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return key_from(mid(E.points[a].alpha), phi) < key_from(mid(E.points[b].alpha), phi);
  });
  std::vector<int> arc_order(n);
  for (int i = 0; i < n; ++i) arc_order[i] = i;
  std::sort(arc_order.begin(), arc_order.end(),
            [&](int a, int b) { return key_from(near.v[a].alpha, phi) < key_from(near.v[b].alpha, phi); });
  const std::vector<int> count = branches_per_point(E, near, n);
  int pos = 0;
  for (int oi : order)
    for (int c = 0; c < count[oi] && pos < n; ++c) assign[arc_order[pos++]] = oi;
  for (int a = 0; a < n; ++a)
    if (assign[a] < 0) {
      // Left over (inconsistent counts): the nearest point, uncertified.
      assign[a] = nearest_point(E, near.v[a].alpha);
      out_.certified = false;
    }
  return assign;
}

// Attaches the arcs of both neighbouring intervals to the points of event e's fiber.
void Tracer::match_event(int e) {
  const int n_events = int(events_.size());
  // Interval ending at e: k = e + 1 for the seam (the last), else e; starting at e: e + 1, or 0 for the seam.
  const int left_k = e == n_events - 1 ? n_events - 1 : e;
  const int right_k = e == n_events - 1 ? 0 : e + 1;
  // A fiber not analysed has no joints: the arcs beside it stay open (joint -1).
  if (!events_[e].ev.undecided.empty()) return;
  const Chart best = ordering_chart(events_[e]);
  make_joints(e);
  for (int side = 0; side < 2; ++side) {
    const int k = side == 0 ? left_k : right_k;
    if (interval_undecided(k)) continue;  // no arc known there: its joints' kinds are undecided
    const std::vector<int> assign = assign_branches(e, k, side, best);
    for (size_t a = 0; a < assign.size(); ++a) {
      const int j = assign[a] >= 0 ? events_[e].joint_of_point[assign[a]] : -1;
      if (j >= 0) (side == 0 ? out_.joints[j].left : out_.joints[j].right)++;
      (side == 0 ? end_joint_[k][a] : start_joint_[k][a]) = j;
    }
  }
}

bool Tracer::strictly_inside(int k, const Arb& theta) const {
  const CurveInterval& I = out_.intervals[k];
  Arb lo, hi;
  if (I.theta_lo == -kPi) { lo = pi_ball(256); arb_neg(lo.get(), lo.get()); }
  else lo = events_[I.start_event].ev.theta1_ball;
  if (I.theta_hi == kPi) hi = pi_ball(256);
  else hi = events_[I.end_event].ev.theta1_ball;
  return arb_lt(lo.get(), theta.get()) && arb_lt(theta.get(), hi.get());
}

// The joint at an arc's end, with theta1 and alpha taken in the representative (mod 2 pi)
// nearest the arc's adjacent scan line (theta1 = -pi at the start of the first interval).
CurveVertex Tracer::endpoint_vertex(int k, int rank, bool start) const {
  const int j = (start ? start_joint_ : end_joint_)[k][rank];
  const auto& S = samples_[k];
  const CurveVertex& adj = start ? S.front().v[rank] : S.back().v[rank];
  CurveVertex v = j >= 0 ? out_.joints[j].point : adj;
  if (j < 0) return v;
  auto shift = [&](double* d, Arb* ball, double target) {
    double best = *d;
    int bk = 0;
    for (int m = -1; m <= 1; ++m)
      if (std::fabs(*d + m * 2 * kPi - target) < std::fabs(best - target)) { best = *d + m * 2 * kPi; bk = m; }
    if (bk) {
      Arb tp = pi_ball(256);
      arb_mul_si(tp.get(), tp.get(), 2 * bk, 256);
      arb_add(ball->get(), ball->get(), tp.get(), 256);
      *d = best;
    }
  };
  shift(&v.theta1, &v.theta1_ball, adj.theta1);
  shift(&v.alpha, &v.alpha_ball, adj.alpha);
  return v;
}

double Tracer::joint_scale(const CurveVertex& a, const CurveVertex& b) const {
  double scale = box_;
  for (const auto& W : opt_.windows)
    if (W.contains(a.L2, a.L3) || W.contains(b.L2, b.L3))
      scale = std::min(scale, std::max(W.L2_hi - W.L2_lo, W.L3_hi - W.L3_lo));
  return scale;
}

bool Tracer::segment_needs_refinement(const CurveVertex& a, const CurveVertex& b) const {
  const double pose = std::hypot(b.theta1 - a.theta1, b.alpha - a.alpha) / (2 * kPi);
  if (pose > opt_.pose_tolerance) return true;
  const double joint = std::hypot(b.L2 - a.L2, b.L3 - a.L3);
  return joint > opt_.joint_tolerance * joint_scale(a, b);
}

bool Tracer::turns(const CurveVertex& a, const CurveVertex& b, const CurveVertex& c) const {
  const double limit = std::cos(opt_.turn_degrees * kPi / 180);
  auto check = [&](double ux, double uy, double wx, double wy, double scale) {
    const double lu = std::hypot(ux, uy), lw = std::hypot(wx, wy);
    if (lu == 0 || lw == 0) return false;
    if (std::max(lu, lw) < opt_.min_chord * scale) return false;
    return (ux * wx + uy * wy) / (lu * lw) < limit;
  };
  if (check(b.L2 - a.L2, b.L3 - a.L3, c.L2 - b.L2, c.L3 - b.L3, std::min(joint_scale(a, b), joint_scale(b, c))))
    return true;
  return check(b.theta1 - a.theta1, b.alpha - a.alpha, c.theta1 - b.theta1, c.alpha - b.alpha, 2 * kPi);
}

void Tracer::refine_interval(int k) {
  auto& S = samples_[k];
  const int n = out_.intervals[k].branches;
  if (n == 0 || S.empty()) return;
  for (int pass = 0; pass < 80; ++pass) {
    stop_point();
    const int m = int(S.size());
    std::vector<CurveVertex> first(n), last(n);
    for (int a = 0; a < n; ++a) {
      first[a] = endpoint_vertex(k, a, true);
      last[a] = endpoint_vertex(k, a, false);
    }
    auto vert = [&](int a, int pos) -> const CurveVertex& {
      return pos == 0 ? first[a] : pos == m + 1 ? last[a] : S[pos - 1].v[a];
    };
    std::vector<char> flag(m + 1, 0);
    for (int a = 0; a < n; ++a) {
      for (int pos = 0; pos <= m; ++pos)
        if (!flag[pos] && segment_needs_refinement(vert(a, pos), vert(a, pos + 1))) flag[pos] = 1;
      for (int pos = 1; pos <= m; ++pos)
        if (turns(vert(a, pos - 1), vert(a, pos), vert(a, pos + 1))) flag[pos - 1] = flag[pos] = 1;
    }
    std::vector<double> fresh;
    for (int pos = 0; pos <= m; ++pos) {
      if (!flag[pos]) continue;
      const double lo = pos == 0 ? 0 : S[pos - 1].s, hi = pos == m ? 1 : S[pos].s;
      if (hi - lo < 1e-13) continue;
      fresh.push_back(0.5 * (lo + hi));
    }
    if (fresh.empty()) return;
    if (lines_ + int(fresh.size()) > opt_.max_scan_lines) {
      out_.notes.push_back("scan-line budget reached: refinement stopped early");
      return;
    }
    std::vector<Sample> added;
    for (double sv : fresh) {
      Sample smp;
      if (make_sample(k, sv, &smp)) added.push_back(std::move(smp));
    }
    if (added.empty()) return;
    std::vector<Sample> merged;
    merged.reserve(S.size() + added.size());
    std::merge(std::make_move_iterator(S.begin()), std::make_move_iterator(S.end()),
               std::make_move_iterator(added.begin()), std::make_move_iterator(added.end()), std::back_inserter(merged),
               [](const Sample& x, const Sample& y) { return x.s < y.s; });
    S = std::move(merged);
  }
}

void Tracer::finish_arcs() {
  for (size_t k = 0; k < out_.intervals.size(); ++k) {
    const int n = out_.intervals[k].branches;
    out_.intervals[k].scan_lines = int(samples_[k].size());
    for (int a = 0; a < n; ++a) {
      CurveArc arc;
      arc.id = int(out_.arcs.size());
      arc.interval = int(k);
      arc.rank = a;
      arc.start_joint = start_joint_[k][a];
      arc.end_joint = end_joint_[k][a];
      // An open end (a fiber not analysed, or no joint found) is the arc's last scan line.
      if (arc.start_joint >= 0) arc.vertices.push_back(endpoint_vertex(int(k), a, true));
      for (const auto& smp : samples_[k]) arc.vertices.push_back(smp.v[a]);
      if (arc.end_joint >= 0) arc.vertices.push_back(endpoint_vertex(int(k), a, false));
      out_.arcs.push_back(std::move(arc));
    }
  }
  bool first = true;
  for (const auto& arc : out_.arcs)
    for (const auto& v : arc.vertices) {
      if (first) { out_.L2_min = out_.L2_max = v.L2; out_.L3_min = out_.L3_max = v.L3; first = false; }
      out_.L2_min = std::min(out_.L2_min, v.L2); out_.L2_max = std::max(out_.L2_max, v.L2);
      out_.L3_min = std::min(out_.L3_min, v.L3); out_.L3_max = std::max(out_.L3_max, v.L3);
    }
  const int n_events = int(events_.size());
  for (auto& j : out_.joints) {
    // Beside an interval without arcs (no scan line solved) the joint's arcs on that side are
    // not known, so neither is its kind.
    const int left_k = j.event == n_events - 1 ? n_events - 1 : j.event;
    const int right_k = j.event == n_events - 1 ? 0 : j.event + 1;
    if (interval_undecided(left_k) || interval_undecided(right_k)) {
      j.kind = "undecided";
      continue;
    }
    if (j.multiplicity == 1) j.kind = (j.left == 1 && j.right == 1) ? "regular" : "inconsistent";
    else if ((j.left == 2 && j.right == 0) || (j.left == 0 && j.right == 2)) j.kind = "fold";
    else if (j.left == 2 && j.right == 2) j.kind = "node";
    else if (j.left == 0 && j.right == 0) j.kind = "isolated";
    else j.kind = "inconsistent";
    if (j.kind == "inconsistent") {
      out_.certified = false;
      out_.notes.push_back("joint at theta1 = " + std::to_string(j.point.theta1) + ", alpha = " +
                           std::to_string(j.point.alpha) + " has an inconsistent number of arcs");
    }
  }
}

void Tracer::run(const mpq_class& L1) {
  const auto t_start = Clock::now();
  auto t0 = Clock::now();
  check_length_ratio(g_, L1);
  s_ = ScaledSlice::make(g_, L1);
  out_.slice = s_;
  if (s_.flat) {
    out_.G = whitney_equations(s_).g;
    out_.equation = "pose-map-det";
  } else {
    const ConstraintSystem sys = derive_constraints(s_);
    out_.G = paper_equations(s_, sys).eq6;
    out_.equation = "eq6";
  }
  out_.G.trim();
  if (opt_.progress) opt_.progress("events (the resultant)", 0.05);
  if (out_.G.is_zero() || out_.G.deg2() < 1) {
    // Not bad input (the geometry is valid: Geometry::from_strings refuses impossible ones): the
    // formulation degenerates, and the curve is not traced by scan lines in alpha.
    const std::string what = out_.equation == "eq6" ? "L1 L2 L3 x Eq. 6" : "det dF of the pose map";
    undecide("curves", "the singular-curve polynomial G (" + what + ") " +
                           (out_.G.is_zero() ? "vanishes identically" : "has no term in alpha") +
                           " (a degenerate design): its events, branches and joints are not decided, and no branch is "
                           "reported");
    out_.timings_ms.equations = out_.timings_ms.total = ms_since(t_start);
    return;
  }
  P_[0] = SlicePolynomial::from(out_.G);
  P_[1] = SlicePolynomial::from(rotate(out_.G, 1));
  out_.timings_ms.equations = ms_since(t0);

  t0 = Clock::now();
  const bool has_events = find_events();
  out_.timings_ms.events = ms_since(t0);
  if (!has_events) {  // nothing of the structure is decided (a multiple component)
    out_.timings_ms.total = ms_since(t_start);
    return;
  }
  t0 = Clock::now();
  if (opt_.progress) opt_.progress("fibers over the events", 0.25);
  analyze_events();
  out_.timings_ms.joints = ms_since(t0);

  t0 = Clock::now();
  const int n_events = int(events_.size());
  for (auto& e : events_) out_.events.push_back(e.ev);
  out_.intervals.resize(n_events);
  samples_.assign(n_events, {});
  start_joint_.assign(n_events, {});
  end_joint_.assign(n_events, {});
  for (int k = 0; k < n_events; ++k) {
    CurveInterval& I = out_.intervals[k];
    I.start_event = k == 0 ? n_events - 1 : k - 1;
    I.end_event = k;
    I.theta_lo = k == 0 ? -kPi : events_[k - 1].ev.theta1;
    I.theta_hi = events_[k].ev.theta1;
    I.branches = -1;
    Sample mid_sample;
    if (!make_sample(k, 0.5, &mid_sample)) {
      // Try other places before giving up.
      bool ok = false;
      for (double sv : {0.3, 0.7, 0.1, 0.9})
        if ((ok = make_sample(k, sv, &mid_sample))) break;
      if (!ok) {
        // Its number of branches is not known: no arc over it, and the joints at its ends have
        // an undecided kind. The other intervals are still traced.
        I.undecided = "no scan line could be solved inside up to " + std::to_string(opt_.max_prec) + " bits (" +
                      last_why_ + ")";
        undecide("interval theta1 in (" + angle_text(I.theta_lo) + ", " + angle_text(I.theta_hi) + ") (interval " +
                     std::to_string(k) + ")",
                 I.undecided + ": its number of branches is not decided, and no arc is reported over it");
        continue;
      }
    }
    I.branches = int(mid_sample.v.size());
    start_joint_[k].assign(I.branches, -1);
    end_joint_[k].assign(I.branches, -1);
    auto& S = samples_[k];
    S.push_back(std::move(mid_sample));
    const double width = I.theta_hi - I.theta_lo;
    const int count = std::max(3, int(std::ceil(opt_.initial_lines * width / (2 * kPi))));
    std::vector<double> svals = {2e-3, 1 - 2e-3};
    for (int i = 1; i <= count; ++i) svals.push_back(double(i) / (count + 1));
    for (double sv : svals) {
      if (std::fabs(sv - S.front().s) < 1e-12) continue;
      Sample smp;
      if (make_sample(k, sv, &smp)) S.push_back(std::move(smp));
    }
    std::sort(S.begin(), S.end(), [](const Sample& a, const Sample& b) { return a.s < b.s; });
  }
  // Joint-space scale for the tolerances.
  double lo2 = 1e300, hi2 = -1e300, lo3 = 1e300, hi3 = -1e300;
  for (const auto& S : samples_)
    for (const auto& smp : S)
      for (const auto& v : smp.v) {
        lo2 = std::min(lo2, v.L2); hi2 = std::max(hi2, v.L2);
        lo3 = std::min(lo3, v.L3); hi3 = std::max(hi3, v.L3);
      }
  box_ = hi2 >= lo2 ? std::max({hi2 - lo2, hi3 - lo3, 1e-9}) : 1;
  for (int e = 0; e < n_events; ++e) match_event(e);
  for (int k = 0; k < n_events; ++k) refine_interval(k);
  finish_arcs();
  out_.scan_lines = lines_;
  out_.timings_ms.tracing = ms_since(t0);
  out_.timings_ms.total = ms_since(t_start);
}

}  // namespace

SingularCurves trace_singular_curves(const Geometry& g, const mpq_class& L1, const CurveOptions& options) {
  SingularCurves out;
  Tracer t(g, L1, options, &out);
  t.run(L1);
  return out;
}

std::vector<std::vector<const CurveVertex*>> curve_chains(const SingularCurves& c) {
  const size_t n = c.arcs.size();
  // Arc ends at each joint.
  std::vector<std::vector<std::pair<int, bool>>> at(c.joints.size());  // (arc, is_start)
  for (const auto& a : c.arcs) {
    if (a.start_joint >= 0) at[a.start_joint].push_back({a.id, true});
    if (a.end_joint >= 0) at[a.end_joint].push_back({a.id, false});
  }
  std::vector<char> used(n, 0);
  std::vector<std::vector<const CurveVertex*>> chains;
  auto other_end = [&](int joint, int arc, bool is_start) -> std::pair<int, bool> {
    if (joint < 0 || at[joint].size() != 2) return {-1, false};
    for (const auto& e : at[joint])
      if (!(e.first == arc && e.second == is_start)) return e;
    return {-1, false};
  };
  auto walk = [&](int arc, bool forward) {
    std::vector<const CurveVertex*> chain;
    int cur = arc;
    bool fwd = forward;
    while (cur >= 0 && !used[cur]) {
      used[cur] = 1;
      const auto& vs = c.arcs[cur].vertices;
      if (fwd) for (const auto& v : vs) chain.push_back(&v);
      else for (size_t i = vs.size(); i-- > 0;) chain.push_back(&vs[i]);
      const int joint = fwd ? c.arcs[cur].end_joint : c.arcs[cur].start_joint;
      auto nx = other_end(joint, cur, !fwd);
      cur = nx.first;
      fwd = nx.second;  // entering at its start: walk forward
    }
    return chain;
  };
  // Open chains start at arcs with an end not of valence 2.
  for (const auto& a : c.arcs) {
    if (used[a.id]) continue;
    const bool start_free = a.start_joint < 0 || at[a.start_joint].size() != 2;
    const bool end_free = a.end_joint < 0 || at[a.end_joint].size() != 2;
    if (start_free) chains.push_back(walk(a.id, true));
    else if (end_free) chains.push_back(walk(a.id, false));
  }
  for (const auto& a : c.arcs)
    if (!used[a.id]) chains.push_back(walk(a.id, true));
  return chains;
}

Arb curve_value(const SingularCurves& c, const Arb& theta1, const Arb& alpha, slong prec, bool derivative,
                int alpha_chart) {
  const double th = mid(theta1), al = mid(alpha);
  const int c1 = std::fabs(th) <= kPi / 2 ? 0 : 1;
  const int c2 = alpha_chart >= 0 ? alpha_chart : (std::fabs(al) <= kPi / 2 ? 0 : 1);
  ZwPoly2 P = c.G;
  if (c1) P = rotate(P, 1);
  if (c2) P = rotate(P, 2);
  if (derivative) P = derivative_t(P);
  auto chart_value = [&](const Arb& angle, int chart) {
    Arb h, x;
    arb_mul_2exp_si(h.get(), angle.get(), -1);
    if (chart == 0) arb_tan(x.get(), h.get(), prec);
    else { arb_cot(x.get(), h.get(), prec); arb_neg(x.get(), x.get()); }
    return x;
  };
  const Arb x = chart_value(theta1, c1), y = chart_value(alpha, c2);
  const Arb w = c.slice.field.generator(prec);
  SlicePolynomial S = SlicePolynomial::from(P);
  RealPoly coeffs = coefficients_at(S, x, w, prec);
  return horner(coeffs, y, prec);
}

}  // namespace cuspidal
