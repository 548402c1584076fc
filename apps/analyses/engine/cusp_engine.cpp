#include "apps/analyses/engine/cusp_engine.hpp"
#include "algebra/stopwatch.hpp"

#include "algebra/stop.hpp"

#include <algorithm>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>

#include "algebra/parallel.hpp"
#include "elimination/cusp_points.hpp"
#include "elimination/cusp_routes.hpp"
#include "elimination/common_component.hpp"
#include "elimination/exact_fiber.hpp"
#include "elimination/factors.hpp"
#include "elimination/quotient.hpp"
#include "elimination/resultant.hpp"
#include "elimination/special_lines.hpp"
#include "roots/configuration.hpp"
#include "roots/precision.hpp"
#include "roots/univariate_kernel.hpp"

namespace cuspidal {
namespace {

using namespace elimination;
using Clock = std::chrono::steady_clock;

void fill_geometry(CuspReport* rep, const Geometry& g, const mpq_class& L1, const std::string& L1_text,
                   const ScaledSlice& s) {
  for (const auto& t : g.input().text) rep->geometry_text.push_back(t);
  rep->L1_text = L1_text;
  rep->D = exact_string(g.q_squared());
  rep->field = s.field;
  rep->flat_platform = s.flat;
}

// One run of the pipeline on one slice: the state the steps share, one method per step.
class SliceRun {
 public:
  SliceRun(const Geometry& g, const mpq_class& L1, const std::string& L1_text, const CuspOptions& options)
      : options_(options), s_(ScaledSlice::make(g, L1)), sys_(derive_constraints(s_)) {
    fill_geometry(&rep_, g, L1, L1_text, s_);
    rep_.digits = options_.digits;
  }

  CuspReport run() {
    const auto t_start = Clock::now();
    // Stop points between the steps (algebra/stop.hpp); the loops inside poll too.
    step("equations", 0);
    build_route();
    stop_point();
    step("special lines", 1);
    take_out_special_lines();
    stop_point();
    step("resultant", 2);
    if (eliminate()) {
      stop_point();
      step("factors of the resultant", 3);
      split();
      examine_theta1_pi();
      stop_point();
      step("real roots", 4);
      const auto t0 = Clock::now();
      const double isolate_ms = removed_factors_and_q();
      stop_point();
      step("back-substitution", 5);
      report_cusps_at_pi();
      add_cusps_on_removed_factors();
      add_special_line_cusps();
      // Output order only (nothing is decided by it): the midpoints, compared exactly.
      std::sort(rep_.cusps.begin(), rep_.cusps.end(), [](const CuspPointReport& a, const CuspPointReport& b) {
        return arf_cmp(arb_midref(a.theta1.get()), arb_midref(b.theta1.get())) < 0;
      });
      rep_.timings_ms.backsubstitute = ms_since(t0) - isolate_ms;
      count_joint_points();
    }
    rep_.timings_ms.total = ms_since(t_start);
    merge_repeated_reasons();
    if (options_.keep_polynomials) keep_polynomials();
    return std::move(rep_);
  }

 private:
  void step(const char* name, int k) const {
    if (options_.progress) options_.progress(name, k);
  }

  void keep_polynomials() {
    SlicePolynomials& p = rep_.polynomials;
    p.kept = true;
    p.lambda = s_.lambda;
    p.curve = eq_.curve2;
    p.condition = eq_.condition2;
    p.R = R_;
    p.Q = q_;
    for (const auto& F : factors_) {
      if (!F.removed()) continue;
      std::string reason;
      for (size_t k = 0; k < F.loci.size(); ++k) reason += (k ? "; " : "") + eq_.loci[F.loci[k]].reason;
      p.removed.push_back({F.f, F.multiplicity, reason});
    }
  }

  // One entry per distinct reason, in first-seen order, with how many roots it applies to.
  void merge_repeated_reasons() {
    std::vector<std::string> order;
    std::map<std::string, int> seen;
    for (const auto& r : rep_.uncertified_reasons)
      if (seen[r]++ == 0) order.push_back(r);
    rep_.uncertified_reasons.clear();
    for (const auto& r : order)
      rep_.uncertified_reasons.push_back(seen[r] == 1 ? r : r + " [" + std::to_string(seen[r]) + " roots]");
  }

  // Cusps whose (L2, L3) enclosures overlap are taken as one joint point (to the digits computed).
  void count_joint_points() {
    std::vector<const CuspPointReport*> distinct;
    for (const auto& c : rep_.cusps) {
      bool same = false;
      for (const auto* d : distinct)
        same = same || (arb_overlaps(c.L2.get(), d->L2.get()) && arb_overlaps(c.L3.get(), d->L3.get()));
      if (!same) distinct.push_back(&c);
    }
    rep_.joint_points = int(distinct.size());
    if (rep_.joint_points < rep_.count())
      rep_.notes.push_back(std::to_string(rep_.count()) + " cusp poses lie over " + std::to_string(rep_.joint_points) +
                           " joint points (L2, L3) to the digits computed: poses exchanged by a symmetry of the design "
                           "share their leg lengths");
  }

  SpecialLines special_;  // lines alpha = alpha0 inside the singular curve (similar designs)

  void uncertified(const std::string& why) {
    rep_.certified = false;
    rep_.uncertified_reasons.push_back(why);
  }

  // The paper's route unless the platform is flat (then Eq. 11 is void) or the user asks.
  void build_route() {
    route_ = route_for(options_.route, s_.flat);
    if (options_.route == RouteChoice::Auto)
      rep_.route_reason = s_.flat ? "flat platform (q = 0): dGamma/dtheta is singular everywhere and Eq. 11 carries "
                                    "no information; Whitney's condition on the pose map is used"
                                  : "the paper's Eqs. 6 and 11";
    else if (options_.route == RouteChoice::Paper && s_.flat)
      rep_.route_reason = "flat platform: the paper's route is void, switched to Whitney's condition";
    const auto t0 = Clock::now();
    eq_ = route_ == Route::Paper ? paper_route(s_, sys_, options_.threads) : whitney_route(s_);
    rep_.timings_ms.build = ms_since(t0);
  }

  // Lines alpha = alpha0 inside the singular curve (a base similar or congruent to the platform):
  // decided on their own by Whitney's conditions (elimination/special_lines.hpp) and divided out
  // of Eq. 6, so that the resultant sees only the rest of the curve.
  void take_out_special_lines() {
    if (route_ != Route::Paper) return;
    // Cheap test first: a line alpha = alpha0 is a factor of Eq. 6 free of t1 (alpha = pi: a
    // drop below Eq. 6's degree 4 in t). Only then the exact analysis.
    if (eq_.curve2.deg2() >= 4 && !has_t_content(eq_.curve2, s_.field)) return;
    special_ = special_lines(s_, options_.digits);
    const SpecialLines& lines = special_;
    if (!lines.any()) return;
    for (const auto& why : lines.unhandled) uncertified(why);
    for (const auto& line : lines.lines) {
      SpecialComponentReport r;
      r.kind = line.self_motion
                   ? "self-motion (a singular orientation on which the pose map is constant: one joint point)"
                   : "singular orientation (every position singular: the leg lines are concurrent or parallel)";
      if (line.self_motion) r.self_motion_L = rep_.L1_text;
      r.equation = line.equation;
      r.cusps_on_it = int(line.cusps.size());
      r.decided = line.decided;
      r.reason = line.reason;
      rep_.special_components.push_back(r);
      if (!line.decided) uncertified("on the special component " + line.equation + ": " + line.reason);
    }
    // The rest of the singular curve: Eq. 6 without its factors free of t1.
    ZwPoly2 rest;
    if (!divide_out_t_content(eq_.curve2, s_.field, &rest)) {
      uncertified("the special lines could not be divided out of Eq. 6");
      return;
    }
    rep_.notes.push_back("special lines divided out of Eq. 6: the resultant is that of the rest of the curve");
    eq_.curve2 = rest;
    eq_.curve = SlicePolynomial::from(rest);
  }

  // The rest of the curve meets a special line where its own cusp condition holds: two
  // components of the singular curve cross there, and at least three direct-kinematics
  // solutions meet (four at the crossing checked exactly, docs/method.md); on the designs tested
  // it is the limit of an ordinary cusp of the designs nearby. So it is a cusp point, counted
  // once (by the rest's pipeline); the report names it under the line. Then the line's own
  // ordinary cusps are added.
  void add_special_line_cusps() {
    if (special_.lines.empty()) return;
    const slong prec = 128;
    Arb pi;
    arb_const_pi(pi.get(), prec);
    for (size_t l = 0; l < special_.lines.size(); ++l) {
      const SpecialLine& line = special_.lines[l];
      int near = 0;
      for (const auto& c : rep_.cusps) {
        bool on = false;
        if (line.at_pi) {
          Arb a;
          arb_abs(a.get(), c.alpha.get());
          on = arb_overlaps(a.get(), pi.get());
        } else if (line.t0 == 0) {
          on = arb_contains_zero(c.alpha.get());
        } else {
          on = arb_overlaps(c.alpha.get(), two_atan(ball(line.t0, prec), prec).get());
        }
        near += on;
      }
      if (line.self_motion) {
        // Every pose of the line is in the self-motion's fiber; a listed cusp must be off it.
        if (near > 0) uncertified("a cusp of the rest of the singular curve may lie on the self-motion line " + line.equation);
        continue;
      }
      if (near > 0 && l < rep_.special_components.size()) {
        rep_.special_components[l].cusps_on_it += near;
        rep_.special_components[l].reason +=
            "; " + std::to_string(near) +
            " cusp(s) of the rest of the singular curve on it to the digits computed: crossings of the two components, "
            "where at least three direct-kinematics solutions meet";
      }
    }
    for (const auto& line : special_.lines) {
      if (!line.decided) continue;
      // The line itself vanishes at its cusps: d t - n for t0 = n/d, or t = infinity (alpha = pi:
      // the constant 1 homogenised with degree 1 in t).
      IntPoly2 l(0, 1);
      if (line.at_pi) {
        l.at(0, 0) = 1;
      } else {
        l.at(0, 0) = -line.t0.get_num();
        l.at(0, 1) = line.t0.get_den();
      }
      const auto on_line = std::make_shared<const std::vector<ZwPoly2>>(std::vector<ZwPoly2>{ZwPoly2{l, IntPoly2::constant(0)}});
      for (const auto& c : line.cusps) {
        CuspPointReport p;
        p.theta1 = c.theta1;
        p.alpha = c.alpha;
        p.L2 = c.L2;
        p.L3 = c.L3;
        p.t1_infinite = c.t1_infinite;
        p.t1_lo = c.t1_lo;
        p.t1_hi = c.t1_hi;
        if (c.t1_infinite || c.t1_poly.degree() > 0) p.exact = description(c.t1_infinite, c.t1_poly, c.t1_lo, c.t1_hi, on_line);
        rep_.cusps.push_back(std::move(p));
      }
    }
  }

  // R = Res_t(curve, condition); a shared component is divided out, or the route switched.
  // False when no finite answer exists (the resultant vanishes on both routes).
  bool eliminate() {
    const auto t0 = Clock::now();
    ResultantStats stats;
    R_ = resultant_in_t(eq_.curve2, eq_.condition2, s_.field, &stats, options_.threads);
    if (R_.is_zero() && route_ == Route::Paper) divide_common_component(&stats);
    if (R_.is_zero() && route_ == Route::Paper) {
      rep_.notes.push_back(
          "Res_t(Eq. 6, Eq. 11) is identically zero (the two share a component): switched to Whitney's route");
      rep_.route_reason = "the paper's resultant vanished identically";
      route_ = Route::Whitney;
      eq_ = whitney_route(s_);
      R_ = resultant_in_t(eq_.curve2, eq_.condition2, s_.field, &stats, options_.threads);
    }
    rep_.timings_ms.resultant = ms_since(t0);
    rep_.route = eq_.route;
    rep_.resultant_primes = stats.primes;
    rep_.resultant_degree_bound =
        long(eq_.curve2.deg2()) * eq_.condition2.deg1() + long(eq_.condition2.deg2()) * eq_.curve2.deg1();
    if (R_.is_zero()) {
      uncertified(
          "the singular curve and the cusp condition share a component (resultant identically zero on both routes), "
          "e.g. a base similar to the platform; the cusp set of this slice is not a finite set of points here");
      return false;
    }
    rep_.resultant_degree = R_.degree();
    return true;
  }

  // The curve and the condition share a component C (e.g. a base similar to the platform: the
  // family "platform parallel to the base" is singular). Divide it out of both and look for the
  // isolated cusps on the rest; C itself is reported, and no claim is made about it.
  void divide_common_component(ResultantStats* stats) {
    ZwPoly2 C, G1, H1;
    if (!common_component(eq_.curve2, eq_.condition2, &C, &G1, &H1) || G1.deg2() <= 0 || H1.deg2() <= 0) return;
    uncertified("the singular curve has a component of bidegree (" + std::to_string(C.deg1()) + ", " +
                std::to_string(C.deg2()) +
                ") in (t1, t) on which Eq. 11 holds identically (a degenerate design, e.g. a base similar to the "
                "platform); its points are not isolated cusps and no claim is made about them. The cusps listed are "
                "the isolated ones on the rest of the curve");
    rep_.notes.push_back("common component of Eq. 6 and Eq. 11 divided out (bivariate gcd over Z)");
    eq_.curve2 = G1;
    eq_.condition2 = H1;
    eq_.curve = SlicePolynomial::from(G1);
    eq_.condition = SlicePolynomial::from(H1);
    eq_.loci.push_back(locus_from("common-component",
                                  "the point lies on the common component as well (a crossing of two components)",
                                  G1, C, s_));
    R_ = resultant_in_t(eq_.curve2, eq_.condition2, s_.field, stats, options_.threads);
  }

  // R = prod P_i^a_i Q: factors, loci, reasons.
  void split() {
    std::string why;
    FactorStats fstats;
    FactorOptions fopt;
    fopt.lazy_kept_roots = true;    // Q is isolated over K instead
    fopt.lazy_kept_factors = true;  // and factored only if that fails (factor_kept_part)
    fopt.threads = options_.threads;
    if (!split_resultant(R_, s_.field, eq_.loci, &factors_, &why, fopt, &fstats)) uncertified(why);
    // "factor": factoring the norm and proving each removed factor's reason; "isolate": the
    // certified root enclosures with their platform-versus-mirror decisions.
    rep_.timings_ms.factor = fstats.factor_ms + fstats.loci_ms;
    rep_.timings_ms.isolate = fstats.isolate_ms;
    count_q_degree();
  }

  // deg Q over K, from the kept factors (unless the kept part is still unfactored: then from Q).
  void count_q_degree() {
    rep_.q_degree = 0;
    for (const auto& F : factors_)
      if (!F.removed()) rep_.q_degree += F.degree_over_K * F.multiplicity;
  }

  // The kept part of the resultant factored, when its factors are needed after all (Q over K
  // cannot be isolated, or a rational root of Q is looked for).
  bool factor_kept_part() {
    bool any = false;
    for (const auto& F : factors_) any = any || F.unfactored;
    if (!any) return true;
    std::string why;
    FactorOptions fopt;
    fopt.lazy_kept_roots = true;
    if (!factor_kept(R_, s_.field, &factors_, &why, fopt)) {
      uncertified(why);
      return false;
    }
    count_q_degree();
    return true;
  }

  // A degree drop is a root at t1 = infinity: theta1 = pi, the half-angle's blind spot. Its
  // fiber is exact: every common real point there is refuted or confirmed.
  void examine_theta1_pi() {
    if (R_.degree() >= rep_.resultant_degree_bound) return;
    std::vector<PointRef> points;
    std::string why;
    const std::string drop = "R(t1) drops degree (" + std::to_string(R_.degree()) + " < " +
                             std::to_string(rep_.resultant_degree_bound) + "): the fiber theta1 = pi was examined";
    if (!exact_fiber_points(eq_, s_, 1, 0, 256, &points, &why)) {
      uncertified(drop + " but " + why);
      return;
    }
    RemovedFactorReport r;
    r.degree = rep_.resultant_degree_bound - R_.degree();
    r.multiplicity = 1;
    r.reason = "theta1 = pi (t1 = infinity): " + std::to_string(points.size()) + " common real point(s) on the exact fiber";
    r.locus = "theta1=pi";
    r.check = "exact fiber at t1 = infinity (leading coefficients in t1), common roots decided exactly";
    for (const auto& pt : points) {
      const PointVerdict v = classify_fiber_point(eq_, s_, sys_, pt, 256);
      r.reexamined.push_back(v.line);
      if (v.kind == PointVerdict::kCusp) cusps_at_pi_.push_back(pt);
      if (v.kind == PointVerdict::kUndecided) uncertified("a point of the theta1 = pi fiber could not be classified");
    }
    rep_.notes.push_back(drop);
    rep_.removed.push_back(std::move(r));
  }

  // The last step has independent parts, shared out when the slice has threads: Q's isolation
  // with the back-substitution over its real roots (they read R and the removed factors'
  // polynomials), and each removed factor's fibers (they refine that factor's roots, nothing
  // else). Q is taken first, then the factors one by one, so that a slower second thread only
  // takes what it has time for. Each part writes only its own outcome; the outcomes are applied
  // in the order of the one-thread run, so the report does not depend on the thread count.
  double removed_factors_and_q() {
    std::vector<size_t> removed_index;
    for (size_t i = 0; i < factors_.size(); ++i)
      if (factors_[i].removed()) removed_index.push_back(i);
    std::vector<RemovedOutcome> removed(removed_index.size());
    QOutcome q;
    parallel_for(options_.threads, 1 + removed_index.size(), [&](size_t part) {
      if (part == 0) q = isolate_q();
      else removed[part - 1] = examine_removed_factor(&factors_[removed_index[part - 1]]);
    });
    for (auto& r : removed) {
      rep_.removed.push_back(std::move(r.report));
      for (auto& c : r.cusps) cusps_on_removed_.push_back(std::move(c));
      for (const auto& why : r.uncertified) uncertified(why);
    }
    rep_.timings_ms.isolate += q.isolate_ms;
    backsubstitute_q(&q);
    return q.isolate_ms;
  }

  struct RemovedCusp { PointRef pt; mpq_class lo, hi; ZPoly f; };
  struct RemovedOutcome {
    RemovedFactorReport report;
    std::vector<RemovedCusp> cusps;
    std::vector<std::string> uncertified;
  };

  // A removed factor with its reasons, and the fibers over its real roots re-examined so that
  // no genuine cusp is lost there.
  RemovedOutcome examine_removed_factor(ResultantFactor* factor) {
    ResultantFactor& F = *factor;
    RemovedOutcome out;
    RemovedFactorReport& r = out.report;
    r.degree = F.degree_over_K;
    r.multiplicity = F.multiplicity;
    r.real_roots = F.real_platform_roots();
    for (size_t k = 0; k < F.loci.size(); ++k) {
      const Locus& L = eq_.loci[F.loci[k]];
      r.reason += (k ? "; " : "") + L.reason;
      r.locus += (k ? "," : "") + L.name;
    }
    r.check = F.check;
    for (size_t i = 0; i < F.roots.size(); ++i) {
      if (!(F.roots[i].real && F.roots[i].this_platform)) continue;
      bool ok = true;
      std::vector<PointRef> found;
      auto lines = reexamine(eq_, s_, sys_, &F, i, &ok, &found);
      for (const auto& pt : found) {
        mpq_class lo, hi;
        if (F.f.degree() == 1) {
          lo = hi = mpq_class(-F.f.coeff(0), F.f.coeff(1));
          lo.canonicalize();
          hi = lo;
        } else {
          ball_endpoints(real_part(F.roots[i].value), &lo, &hi);
        }
        out.cusps.push_back({pt, lo, hi, F.f});
      }
      r.reexamined.insert(r.reexamined.end(), lines.begin(), lines.end());
      if (!ok)
        out.uncertified.push_back("a real root of a removed factor (" + r.locus +
                                  ") carries a fiber point that could not be shown not to be a cusp");
    }
    return out;
  }

  // The polynomials every cusp of the route vanishes on: the curve and the condition (shared by
  // the cusps' descriptions).
  std::shared_ptr<const std::vector<ZwPoly2>> route_polynomials() {
    if (!route_polynomials_)
      route_polynomials_ = std::make_shared<const std::vector<ZwPoly2>>(std::vector<ZwPoly2>{eq_.curve2, eq_.condition2});
    return route_polynomials_;
  }
  std::shared_ptr<const CuspDescription> description(bool t1_infinite, const ZwPoly& t1_poly, const mpq_class& lo,
                                                     const mpq_class& hi,
                                                     std::shared_ptr<const std::vector<ZwPoly2>> vanishing = nullptr) {
    auto d = std::make_shared<CuspDescription>();
    d->t1_infinite = t1_infinite;
    d->t1_poly = t1_poly;
    d->t1_lo = lo;
    d->t1_hi = hi;
    d->vanishing = vanishing ? std::move(vanishing) : route_polynomials();
    return d;
  }

  void add_cusp(const FiberVerdict& v, long multiplicity, const mpq_class& lo, const mpq_class& hi,
                bool interval_checked, const ZwPoly& t1_poly) {
    CuspPointReport c;
    c.exact = description(false, t1_poly, lo, hi);
    c.theta1 = v.theta1;
    c.alpha = v.alpha;
    c.L2 = v.L2;
    c.L3 = v.L3;
    c.multiplicity = multiplicity;
    if (!interval_checked) uncertified("an isolating interval failed its exact sign-change check");
    c.t1_lo = lo;
    c.t1_hi = hi;
    rep_.cusps.push_back(std::move(c));
  }

  // True when the verdict is a cusp; otherwise records why not.
  bool accept(const FiberVerdict& v) {
    if (v.kind == FiberVerdict::kNoRealCusp) {
      rep_.notes.push_back("a real root of Q has a non-real common root in t: no cusp there");
      return false;
    }
    if (v.kind == FiberVerdict::kUndecided) {
      uncertified("back-substitution undecided at a real root of Q: " + v.why);
      return false;
    }
    return true;
  }

  // Q over K: its real roots are this platform's by construction, and it has half the degree
  // of its norm. isolate_q isolates them and back-substitutes over each real one (reading only
  // R, the removed factors' polynomials and the route's equations); backsubstitute_q then
  // decides and records. If Q cannot be isolated (not square-free), the roots of the
  // irreducible factors of the norm are used, with their platform decisions.
  struct QOutcome {
    ZwPoly Q;
    std::string why;                // why Q was not formed, if it was not
    std::unique_ptr<KRoots> roots;  // null: Q not formed or not isolated
    // Per root of Q (the real ones filled): the verdict, and the isolating interval as it stood
    // right after that root's back-substitution (later roots refine the same isolation).
    std::vector<FiberVerdict> verdicts;
    std::vector<std::pair<mpq_class, mpq_class>> intervals;
    double isolate_ms = 0;
  };

  QOutcome isolate_q() {
    QOutcome q;
    const auto t_isolate = Clock::now();
    std::vector<const ZwPoly*> locus_polys;
    for (const auto& L : eq_.loci) locus_polys.push_back(&L.poly);
    if (quotient_by_removed(R_, factors_, s_.field, &q.Q, &q.why, locus_polys)) {
      if (options_.keep_polynomials) q_ = q.Q;
      q.roots.reset(new KRoots(KPolynomial(q.Q, s_.field)));
      // A quick attempt first; a failure there is usually a repeated factor (a design with a
      // symmetry), which the exact gcd with Q' shows at once instead of raising the precision.
      const slong quick = 2 * precision::kIsolationStart;
      if (!q.roots->isolate(precision::kIsolationStart, quick) &&
          (gcd_over_K(q.Q, derivative(q.Q), s_.field).degree() > 0 || !q.roots->isolate(precision::next(quick))))
        q.roots.reset();
    }
    q.isolate_ms = ms_since(t_isolate);
    if (!q.roots) return q;
    KRoots& roots = *q.roots;
    q.verdicts.resize(roots.roots().size());
    q.intervals.resize(roots.roots().size());
    for (size_t i = 0; i < roots.roots().size(); ++i) {
      if (!roots.real()[i]) continue;
      const RootAt at = [&, i](slong prec, Arb* t1) {
        if (!roots.refine(prec)) return false;
        *t1 = real_part(roots.roots()[i]);
        return true;
      };
      q.verdicts[i] = back_substitute(eq_, s_, at, options_.digits);
      ball_endpoints(real_part(roots.roots()[i]), &q.intervals[i].first, &q.intervals[i].second);
    }
    return q;
  }

  void backsubstitute_q(QOutcome* q) {
    if (q->roots) {
      KRoots& roots = *q->roots;
      rep_.q_degree = q->Q.degree();
      rep_.notes.push_back("real roots isolated on Q over K (degree " + std::to_string(q->Q.degree()) + ")");
      for (size_t i = 0; i < roots.roots().size(); ++i) {
        if (!roots.real()[i]) continue;
        const FiberVerdict& v = q->verdicts[i];
        mpq_class r;
        if (v.kind == FiberVerdict::kUndecided &&
            rational_root([&](const mpq_class& x) { return roots.compare(i, x); }, &r) && exact_rational_fiber(r))
          continue;
        if (!accept(v)) continue;
        const mpq_class& lo = q->intervals[i].first;
        const mpq_class& hi = q->intervals[i].second;
        // A root found exactly (a point interval, e.g. t1 = 0) is checked by Q(lo) = 0.
        const KPolynomial& P = roots.polynomial();
        add_cusp(v, 1, lo, hi,
                 lo == hi ? P.sign_at(lo) == Sign::Zero : opposite_signs(P.sign_at(lo), P.sign_at(hi)), q->Q);
      }
      return;
    }
    const std::string& qwhy = q->why;
    rep_.notes.push_back(qwhy.empty() ? "Q over K has multiple roots (not square-free); roots taken from the norm's factors"
                                      : "Q over K not formed (" + qwhy + "); roots taken from the norm's factors");
    if (!factor_kept_part()) return;
    for (auto& F : factors_) {
      if (F.removed()) continue;
      std::string why;
      if (!ensure_platform_roots(&F, R_, s_.field, precision::kIsolationStart, &why)) {
        uncertified(why);
        continue;
      }
      for (size_t i = 0; i < F.roots.size(); ++i) {
        if (!(F.roots[i].real && F.roots[i].this_platform)) continue;
        ResultantFactor* Fp = &F;
        const RootAt at = [Fp, i](slong prec, Arb* t1) {
          if (!refine_factor_roots(Fp, prec)) return false;
          *t1 = real_part(Fp->roots[i].value);
          return true;
        };
        const FiberVerdict v = back_substitute(eq_, s_, at, options_.digits);
        if (v.kind == FiberVerdict::kUndecided && F.f.degree() == 1) {
          mpq_class r(-F.f.coeff(0), F.f.coeff(1));
          r.canonicalize();
          if (exact_rational_fiber(r)) continue;
        }
        if (!accept(v)) continue;
        mpq_class lo, hi;
        ball_endpoints(real_part(F.roots[i].value), &lo, &hi);
        // An exact (rational) root has a point interval: f(lo) = 0 is the check.
        const bool exact_root = lo == hi && F.f.degree() == 1 && F.f.coeff(1) * lo + F.f.coeff(0) == 0;
        ZwPoly f;
        f.a = F.f;
        add_cusp(v, F.multiplicity, lo, hi, exact_root || exact_sign_change(F.f, lo, hi), f);
      }
    }
  }

  // Cusps on the theta1 = pi fiber: theta1 = pi exactly; alpha and the lengths to the digits.
  // Genuine cusps found on the fibers of removed factors, unless a cusp of Q is the same point.
  void add_cusps_on_removed_factors() {
    for (const auto& c : cusps_on_removed_) {
      const size_t before = rep_.cusps.size();
      ZwPoly f;
      f.a = c.f;
      add_exact_cusp(c.pt, false, c.lo, description(false, f, c.lo, c.hi));
      CuspPointReport& added = rep_.cusps.back();
      added.t1_lo = c.lo;
      added.t1_hi = c.hi;
      bool same = false;
      for (size_t k = 0; k < before; ++k)
        same = same || (arb_overlaps(rep_.cusps[k].theta1.get(), added.theta1.get()) &&
                        arb_overlaps(rep_.cusps[k].alpha.get(), added.alpha.get()));
      if (same) {
        rep_.cusps.pop_back();
        rep_.notes.push_back("a cusp on a removed factor's fiber is also a cusp of Q (counted once)");
      } else {
        rep_.notes.push_back("a genuine cusp lies on the fiber of a removed factor: kept");
      }
    }
  }

  void report_cusps_at_pi() {
    for (const auto& pt : cusps_at_pi_) add_exact_cusp(pt, true, 0, description(true, ZwPoly(), 0, 0));
  }

  // A cusp at an exact fiber point (theta1 = pi, a rational t1, or a root of a removed factor):
  // the angles and lengths to the digits asked, the point recomputed at each precision from its
  // exact description (refine_point; its old balls only if that fails).
  void add_exact_cusp(const PointRef& pt, bool t1_infinite, const mpq_class& t1,
                      std::shared_ptr<const CuspDescription> exact) {
    for (slong prec = std::max(2 * precision::kIsolationStart, precision::bits_for_digits(options_.digits, 64));;
         prec = precision::next(prec)) {
      PointRef refined;
      const PointRef& at = refine_point(eq_, s_, pt, prec, &refined) ? refined : pt;
      Arb theta1, alpha;
      angles_of(at, prec, &theta1, &alpha);
      const Configuration c = configuration_at(s_, theta1, alpha, s_.field.generator(prec), prec);
      const Arb L2 = leg_length(s_, c, 2, prec), L3 = leg_length(s_, c, 3, prec);
      const bool enough = enough_digits(alpha, options_.digits) && enough_digits(L2, options_.digits) &&
                          enough_digits(L3, options_.digits) && (t1_infinite || enough_digits(theta1, options_.digits));
      if (!enough && prec < precision::kMax) continue;
      if (!enough) uncertified("a cusp on an exact fiber did not reach the requested digits");
      CuspPointReport cp;
      cp.theta1 = theta1;
      cp.alpha = alpha;
      cp.L2 = L2;
      cp.L3 = L3;
      cp.t1_infinite = t1_infinite;
      cp.t1_lo = cp.t1_hi = t1;
      cp.rank_zero = rank_zero_at(s_, pt);
      cp.exact = std::move(exact);
      rep_.cusps.push_back(std::move(cp));
      break;
    }
  }

  // The kept factor of degree 1 whose root is the real root of Q compared by `is_root`, if any:
  // its t1 is rational, and the fiber over it is exact.
  bool rational_root(const std::function<Sign(const mpq_class&)>& compare_root, mpq_class* r) {
    if (!factor_kept_part()) return false;
    for (const auto& F : factors_) {
      if (F.removed() || F.f.degree() != 1) continue;
      const mpq_class x(-F.f.coeff(0), F.f.coeff(1));
      if (compare_root(x) == Sign::Zero) {
        *r = x;
        r->canonicalize();
        return true;
      }
    }
    return false;
  }

  // The exact fiber over a rational root t1 of Q (e.g. where the fiber holds both alpha = 0 and
  // alpha = pi, which balls cannot tell apart): each common point refuted or confirmed exactly.
  // False when a point stays undecided.
  bool exact_rational_fiber(const mpq_class& t1) {
    std::vector<PointRef> points;
    std::string why;
    if (!exact_fiber_points(eq_, s_, t1.get_num(), t1.get_den(), 256, &points, &why)) return false;
    std::vector<const PointRef*> cusps;
    for (const auto& pt : points) {
      const PointVerdict v = classify_fiber_point(eq_, s_, sys_, pt, 256);
      if (v.kind == PointVerdict::kUndecided) return false;
      if (v.kind == PointVerdict::kCusp) cusps.push_back(&pt);
    }
    rep_.notes.push_back("the fiber over the rational root t1 = " + t1.get_str() + " of Q was decided exactly");
    ZwPoly f;  // den t1 - num
    f.a.set_coeff(1, t1.get_den());
    f.a.set_coeff(0, -t1.get_num());
    for (const auto* pt : cusps) add_exact_cusp(*pt, false, t1, description(false, f, t1, t1));
    return true;
  }

  const CuspOptions options_;
  const ScaledSlice s_;
  const ConstraintSystem sys_;
  CuspReport rep_;
  Route route_ = Route::Paper;
  RouteEquations eq_;
  ZwPoly R_;
  ZwPoly q_;  // Q, kept only for keep_polynomials
  std::vector<ResultantFactor> factors_;
  std::vector<PointRef> cusps_at_pi_;
  std::vector<RemovedCusp> cusps_on_removed_;
  std::shared_ptr<const std::vector<ZwPoly2>> route_polynomials_;
};

}  // namespace

CuspReport compute_cusps(const Geometry& g, const mpq_class& L1, const std::string& L1_text,
                         const CuspOptions& options) {
  check_length_ratio(g, L1);
  // Threads for the slice's parallel steps, unless the caller keeps some (the cusps command
  // starts them before reading its input).
  std::optional<WorkerPool> workers;
  if (options.threads > 1 && !WorkerPool::of_this_thread()) workers.emplace(options.threads);
  return SliceRun(g, L1, L1_text, options).run();
}

}  // namespace cuspidal
