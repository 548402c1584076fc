#include "apps/analyses/sweep/classification.hpp"

#include "elimination/cusp_routes.hpp"
#include "algebra/stopwatch.hpp"

#include <flint/fmpz_poly.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>

#include <flint/flint.h>

#include "algebra/child_process.hpp"
#include "algebra/parallel.hpp"
#include "algebra/stop.hpp"
#include "apps/analyses/engine/cusp_limits.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "apps/edges/io/json.hpp"
#include "apps/edges/io/limits_input.hpp"
#include "kinematics/scaled_slice.hpp"
#include "roots/real_roots.hpp"
#include "roots/univariate_kernel.hpp"

namespace cuspidal {
namespace {

using Clock = SteadyClock;

// Shrinks the isolating interval of root r of f so that it lies on one side of x (or is x).
void separate_from(CriticalValue* c, const ZPoly& f, const mpq_class& x) {
  if (!(c->lo < x && x < c->hi)) return;
  const KPolynomial F(f);
  const Sign sx = F.sign_at(x), slo = F.sign_at(c->lo);
  if (sx == Sign::Zero) c->lo = c->hi = x;
  else if (slo == Sign::Zero) c->hi = c->lo;
  else if (slo != sx) c->hi = x;
  else c->lo = x;
}

// Points to try in a gap, inside the L1 the engine accepts: the shortest decimal of the gap,
// then the shortest decimals of its thirds. Empty when the gap lies outside that window.
std::vector<mpq_class> gap_points(const Gap& g, const AdmissibleL1& window) {
  std::vector<mpq_class> pts;
  const mpq_class lo = std::max(g.lo, window.lo);
  if (!g.hi) {
    for (mpq_class x = lo; pts.size() < 2;) {
      x = shortest_decimal_above(x);
      if (x > window.hi) break;
      pts.push_back(x);
    }
    if (!pts.empty()) return pts;
  }
  const mpq_class hi = g.hi ? std::min(*g.hi, window.hi) : window.hi;
  // The window is closed, the gap open: a window end inside the gap is a valid point too.
  if (!(lo < hi)) {
    if (lo == hi && g.lo < lo && (!g.hi || lo < *g.hi)) pts.push_back(lo);
    return pts;
  }
  pts.push_back(shortest_decimal_between(lo, hi));
  const mpq_class w = (hi - lo) / 3;
  pts.push_back(shortest_decimal_between(lo, lo + w));
  pts.push_back(shortest_decimal_between(hi - w, hi));
  return pts;
}

std::string number(const mpq_class& x) { return sweep_number(x); }

// True when the root x of f (a square-free factor of N(P) = P conj(P)) is certainly not a root
// of P itself: then it is one of the mirror platform's values (a root of conj(P)) only.
// Undecided: kept (a candidate too many costs one count, never a wrong one).
bool mirror_only(const PolynomialAtRoots& P, const ZPoly& f, const Arb& x0) {
  RealRootOf x(f, x0);
  const RootZero z = P.is_zero_at(x);
  return z.decided && !z.zero;
}

// The bounds of L2 and L3 where a cusp can enter or leave the joint range: a lower bound > 0, a
// finite upper bound (once when both are the same number).
std::vector<LegBound> leg_bounds(const JointLimits& limits) {
  std::vector<LegBound> out;
  for (int leg = 2; leg <= 3; ++leg) {
    const auto& r = limits.leg[size_t(leg - 1)];
    if (!r) continue;
    if (r->bounded_below()) out.push_back({leg, r->lo, r->lo_text});
    if (r->hi && !(r->bounded_below() && *r->hi == r->lo)) out.push_back({leg, *r->hi, r->hi_text});
  }
  return out;
}

// The ends of L1's joint range, as linear critical polynomials (den L1 - num): exact critical values.
std::vector<CriticalPolynomial> L1_end_polynomials(const JointLimits& limits) {
  std::vector<CriticalPolynomial> out;
  if (!limits.leg[0]) return out;
  const LegRange& r = *limits.leg[0];
  auto add = [&](const mpq_class& v, const std::string& text, const char* which) {
    CriticalPolynomial c;
    c.kind = "limit:L1=" + text;
    c.meaning = std::string("the ") + which + " end of L1's joint range";
    c.poly.a.set_coeff(0, -v.get_num());
    c.poly.a.set_coeff(1, v.get_den());
    out.push_back(std::move(c));
  };
  if (r.bounded_below()) add(r.lo, r.lo_text, "lower");
  if (r.hi && !(r.bounded_below() && *r.hi == r.lo)) add(*r.hi, r.hi_text, "upper");
  return out;
}

// Every critical value of the run: the inner ones, then the ends of L1's joint range.
std::vector<CriticalValue*> all_critical(Classification* c) {
  std::vector<CriticalValue*> out;
  for (auto& cv : c->critical) out.push_back(&cv);
  if (c->low_end) out.push_back(&*c->low_end);
  if (c->high_end) out.push_back(&*c->high_end);
  return out;
}
std::vector<const CriticalValue*> all_critical(const Classification& c) {
  std::vector<const CriticalValue*> out;
  for (auto* cv : all_critical(const_cast<Classification*>(&c))) out.push_back(cv);
  return out;
}

// The critical values inside an interval (its own count equals the interval's or is undecided),
// in order: the low end of L1's joint range, the inner ones, the high end.
std::vector<const CriticalValue*> inside_of(const Classification& c, const ClassInterval& iv, bool undecided_only) {
  std::vector<const CriticalValue*> out;
  if (iv.low_end_inside && (!undecided_only || !c.low_end->certified)) out.push_back(&*c.low_end);
  for (size_t k : undecided_only ? iv.undecided : iv.inside) out.push_back(&c.critical[k]);
  if (iv.high_end_inside && (!undecided_only || !c.high_end->certified)) out.push_back(&*c.high_end);
  return out;
}

// Where the robot has at least one cusp inside its limits: maximal runs of consecutive certified
// intervals with a count >= 1 (the intervals tile the range but for the isolating brackets of the
// transitions between them: the count on each side of the critical value holds up to it, and the
// value itself is listed as undecided), and runs of uncertified intervals (certified false).
void build_within(Classification* out) {
  out->within.clear();
  const ClassInterval* prev = nullptr;
  for (const auto& iv : out->intervals) {
    const bool positive = iv.certified && iv.count >= 1;
    if (!positive && iv.certified) {  // no cusp inside the limits here: the run ends
      prev = nullptr;
      continue;
    }
    // Consecutive gaps (a critical value between them, with no count of its own), or an interval
    // that starts where the previous one ends (a critical value counted on its own).
    const bool consecutive_gaps =
        prev && !prev->gaps.empty() && !iv.gaps.empty() && prev->gaps.back() + 1 == iv.gaps.front();
    const bool adjacent = prev && (consecutive_gaps || (prev->hi && *prev->hi == iv.lo));
    if (!adjacent || out->within.back().certified != iv.certified) {
      WithinInterval w;
      w.lo = iv.lo;
      w.lo_included = iv.lo_included;
      w.certified = iv.certified;
      out->within.push_back(w);
    } else if (consecutive_gaps) {
      const CriticalValue& between = out->critical[prev->gaps.back()];
      out->within.back().undecided.push_back({between.lo, between.hi});
    }
    WithinInterval& w = out->within.back();
    w.hi = iv.hi;
    w.hi_included = iv.hi_included;
    if (iv.certified) {
      w.min_count = w.min_count < 0 ? iv.count : std::min(w.min_count, iv.count);
      w.max_count = std::max(w.max_count, iv.count);
    }
    for (const CriticalValue* cv : inside_of(*out, iv, true)) w.undecided.push_back({cv->lo, cv->hi});
    prev = &iv;
  }
}

// Intervals: the gaps and critical values in order, runs with the same certified count joined
// (an undecided critical value between two such gaps is kept inside, listed as undecided); a
// rational critical value whose certified count differs from a side is an interval [c, c] of
// its own; transitions where the count of the gaps changes.
void build_intervals_of(Classification* out) {
  out->certified = true;
  out->events_undecided = 0;
  for (const CriticalValue* cv : all_critical(*out)) {
    if (!cv->evaluated) out->certified = false;
    if (cv->exact() && !cv->certified) out->certified = false;
    if (!cv->certified) ++out->events_undecided;
  }
  // An end of L1's joint range is an interval of its own when its certified count differs from
  // the gap beside it; else it belongs to the gap's interval (undecided there when not certified).
  const auto end_apart = [](const std::optional<CriticalValue>& end, const Gap& gap) {
    if (!end || !end->evaluated || !end->certified) return false;
    return !(gap.done && gap.certified && gap.count == end->count);
  };
  const auto point_interval = [](const CriticalValue& cv) {
    ClassInterval iv;
    iv.lo = cv.lo;
    iv.hi = cv.hi;
    iv.count = cv.count;
    iv.certified = true;
    return iv;
  };
  const bool low_apart = !out->gaps.empty() && end_apart(out->low_end, out->gaps.front());
  const bool high_apart = !out->gaps.empty() && end_apart(out->high_end, out->gaps.back());
  if (low_apart) out->intervals.push_back(point_interval(*out->low_end));
  for (size_t i = 0; i < out->gaps.size(); ++i) {
    const Gap& gap = out->gaps[i];
    if (!gap.done || !gap.certified) out->certified = false;
    // The critical value just below this gap, if any: its own interval when its certified count
    // differs from either side.
    bool point_apart = false;
    if (i > 0) {
      const CriticalValue& cv = out->critical[i - 1];
      const Gap& below = out->gaps[i - 1];
      const bool sides_equal = below.done && gap.done && below.certified && gap.certified && below.count == gap.count;
      if (cv.evaluated && cv.certified && cv.exact() && !(sides_equal && cv.count == gap.count)) {
        out->intervals.push_back(point_interval(cv));
        point_apart = true;
      }
      // Two uncertified sides say nothing about a change of count: no transition.
      if (below.done && gap.done && (below.certified || gap.certified) &&
          (below.count != gap.count || below.certified != gap.certified)) {
        ClassTransition t;
        t.critical = i - 1;
        t.count_below = below.count;
        t.count_above = gap.count;
        t.below_certified = below.certified;
        t.above_certified = gap.certified;
        t.certified = below.certified && gap.certified;
        out->transitions.push_back(t);
      }
    }
    if (!gap.done) continue;
    ClassInterval* last = out->intervals.empty() ? nullptr : &out->intervals.back();
    // A run of certified gaps with one count, or a run of uncertified gaps (one undecided stretch).
    const bool extend = !point_apart && last && !last->gaps.empty() && last->gaps.back() + 1 == i &&
                        last->certified == gap.certified && (!gap.certified || last->count == gap.count);
    if (extend) {
      const CriticalValue& cv = out->critical[i - 1];
      last->inside.push_back(i - 1);
      if (!cv.certified) last->undecided.push_back(i - 1);
      last->gaps.push_back(i);
      last->hi = gap.hi;
    } else {
      ClassInterval iv;
      iv.lo = gap.lo;
      iv.hi = gap.hi;
      iv.count = gap.count;
      iv.certified = gap.certified;
      iv.gaps.push_back(i);
      out->intervals.push_back(iv);
    }
    // An end that is itself an exact critical value (or L1 = 0) is not part of the gap.
    ClassInterval& iv = out->intervals.back();
    if (iv.gaps.size() == 1 && iv.gaps.front() == i) {
      iv.lo_included = i == 0 ? (out->low_end ? !low_apart : gap.lo > 0 && !out->from_is_critical)
                              : !out->critical[i - 1].exact();
      iv.low_end_inside = i == 0 && out->low_end && !low_apart;
    }
    iv.hi_included = !gap.hi ? false
                     : i + 1 < out->gaps.size() ? !out->critical[i].exact()
                     : out->high_end            ? !high_apart
                                                : !out->to_is_critical;
    iv.high_end_inside = i + 1 == out->gaps.size() && out->high_end && !high_apart;
  }
  if (high_apart) out->intervals.push_back(point_interval(*out->high_end));
  if (out->limits.any()) build_within(out);
}

}  // namespace

int Classification::max_count() const {
  int m = -1;
  for (const auto& g : gaps)
    if (g.certified) m = std::max(m, g.count);
  for (const CriticalValue* c : all_critical(*this))  // a single L1 can have more cusps than both sides
    if (c->certified) m = std::max(m, c->count);
  return m;
}

ClassificationRange classification_range(const ClassificationOptions& opt, const std::string& field) {
  ClassificationRange r;
  r.from = opt.from;
  r.to = opt.to;
  if (!opt.limits.leg[0]) return r;
  const LegRange& L1 = *opt.limits.leg[0];
  if (L1.bounded_below() && L1.lo >= r.from) {
    r.from = L1.lo;
    r.low_end = true;
  }
  if (L1.hi && (!r.to || *L1.hi <= *r.to)) {
    r.to = *L1.hi;
    r.high_end = true;
  }
  if (r.to && !(r.from < *r.to))
    throw InputError(field, "L1's joint range " + L1.describe() + " leaves no interval of L1 in the range [" +
                                number(opt.from) + ", " + (opt.to ? number(*opt.to) : std::string("inf")) +
                                "] (a single L1 is a slice: cusps --limits)");
  return r;
}

SliceCounter limits_counter(const Geometry& g, const CuspOptions& options, const JointLimits& limits) {
  return [g, options, limits](const mpq_class& L1) {
    const BoundedCuspReport b = compute_cusps_within_limits(g, L1, exact_string(L1), options, limits);
    SliceCount c;
    c.count = b.limits.count_within;
    c.certified = b.report.certified && b.limits.decided();
    c.reasons = b.report.uncertified_reasons;
    for (const auto& r : b.limits.reasons) c.reasons.push_back("joint limits: " + r);
    c.count_unbounded = b.report.count();
    c.unbounded_certified = b.report.certified;
    return c;
  };
}

void count_gap(Gap* gap, const std::vector<mpq_class>& samples, const SliceCounter& count_at) {
  for (const auto& x : samples) {
    const SliceCount c = count_at(x);
    gap->sample = x;
    gap->count = c.count;
    gap->certified = c.certified;
    gap->reasons = c.reasons;
    gap->count_unbounded = c.count_unbounded;
    gap->unbounded_certified = c.unbounded_certified;
    if (c.certified) break;
  }
  gap->done = true;
}

SliceCounter counter_for(const Geometry& g, const CuspOptions& options, const JointLimits& limits) {
  return limits.any() ? limits_counter(g, options, limits) : engine_counter(g, options);
}

std::vector<std::vector<int>> platform_labels(const PositiveRoots& roots, const std::vector<CriticalPolynomial>& polys,
                                              const QuadraticField& K, int threads) {
  const int thread_count = threads;
  // Which labels of each root are this platform's: P_i(root) = 0, not only conj(P_i)(root) = 0.
  // Over K != Q, P_i at the roots of each basis element it divides the norm of, split once.
  std::map<std::pair<int, int>, size_t> pair_index;  // (basis element, label) -> its split
  if (!K.is_rational())
    for (const LabelledRoot& r : roots.roots)
      for (int i : r.of) pair_index.emplace(std::make_pair(r.basis, i), pair_index.size());
  std::vector<std::unique_ptr<PolynomialAtRoots>> splits(pair_index.size());
  std::vector<std::pair<int, int>> pairs(pair_index.size());
  for (const auto& [pair, k] : pair_index) pairs[k] = pair;
  parallel_for(thread_count, pairs.size(), [&](size_t k) {
    if (stop_requested()) return;
    const auto [b, i] = pairs[k];
    // The basis element divides the norm it was found in.
    splits[k] = std::make_unique<PolynomialAtRoots>(KPolynomial(polys[size_t(i)].poly, K), roots.basis[size_t(b)],
                                                    PolynomialAtRoots::DividesNorm{});
  });
  std::vector<std::vector<int>> labels(roots.roots.size());
  parallel_for(thread_count, roots.roots.size(), [&](size_t k) {
    if (stop_requested()) return;
    const LabelledRoot& r = roots.roots[k];
    for (int i : r.of) {
      const PolynomialAtRoots* split = K.is_rational() ? nullptr : splits[pair_index.at({r.basis, i})].get();
      if (K.is_rational() || (split && !mirror_only(*split, roots.basis[size_t(r.basis)], r.ball)))
        labels[k].push_back(i);
    }
  });
  return labels;
}

void build_intervals(Classification* c) { build_intervals_of(c); }

Classification classify_over_L1(const Geometry& g, const ClassificationOptions& opt, const SliceCounter& counter) {
  const auto t_all = Clock::now();
  Classification out;
  out.route = route_for(opt.route, g.flat_platform());  // the slice engine's rule
  out.limits = opt.limits;
  const ClassificationRange range = classification_range(opt);
  out.range_from = range.from;
  out.range_to = range.to;
  const mpq_class& from = range.from;
  const std::optional<mpq_class>& to = range.to;

  // Ctrl-C and --timeout reach every step below through this thread's stop token.
  const StopToken token(opt.stop, opt.timeout_s);
  StopScope stop_scope(&token);
  const auto stopped_before_counts = [&](const Stopped& s, const char* step) {
    out.interrupted = s.why == StopToken::Why::Signal;
    out.stopped_by_time = s.why == StopToken::Why::Time;
    out.failure = std::string(s.what()) + " while " + step + ": no L1 is decided";
    out.timings_ms.total = ms_since(t_all);
    return out;
  };

  auto t0 = Clock::now();
  if (opt.progress) opt.progress("Q(t1, L1)", 0, 1);
  CuspFamily family;
  try {
    family = cusp_family(g, out.route, opt.threads, opt.progress);
  } catch (const Stopped& s) {
    return stopped_before_counts(s, "building Q(t1, L1)");
  } catch (const std::exception& e) {
    // Not decidable by this route (e.g. a design whose cusp polynomial degenerates): say so.
    out.failure = std::string("the cusp polynomial Q(t1, L1) could not be built: ") + e.what();
    out.timings_ms.total = ms_since(t_all);
    return out;
  }
  out.timings_ms.family = ms_since(t0);
  if (opt.keep_polynomials) {
    out.kept.has_family = true;
    out.kept.d = family.equations.field.D();
    out.kept.Q = family.Q;
    out.kept.loci = family.equations.loci;
  }
  out.family = family.stats;
  out.proof = family.proof;
  out.field = family.equations.field.describe();
  out.q_degree_L1 = family.Q.deg1();
  out.q_degree_t1 = family.Q.deg2();
  if (!family.proof.proved) {
    // Every interval would rest on Q: nothing is claimed (docs/sweep.md, "What is proved").
    out.failure = "the cusp polynomial Q(t1, L1) is not proved: " + family.proof.reason;
    out.timings_ms.total = ms_since(t_all);
    return out;
  }

  t0 = Clock::now();
  if (opt.progress) opt.progress("critical polynomials", 0, 1);
  std::vector<CriticalPolynomial> polys;
  const std::vector<LegBound> bounds = leg_bounds(opt.limits);
  try {
    std::vector<LimitCrossing> limit;
    std::vector<L1Crossing> crossings;
    if (!bounds.empty()) {
      if (opt.progress) opt.progress("critical polynomials: joint limits", 0, 1);
      limit = limit_crossings(g, family.equations, bounds, opt.threads, &out.crossings);
      for (const auto& x : limit) crossings.push_back(x.crossing);
    }
    polys = critical_polynomials(family, opt.threads, opt.progress, crossings);
    // Each limit polynomial's part that carries the cusps (the rest: other points of the curve).
    std::vector<size_t> at;
    for (size_t i = 0; i < polys.size(); ++i)
      for (size_t j = 0; j < limit.size(); ++j)
        if (polys[i].kind == limit[j].crossing.kind) at.push_back(i);
    std::vector<CrossingFactor> parts(limit.size());
    parallel_for(opt.threads, limit.size(),
                 [&](size_t j) { parts[j] = crossing_factor(family, limit[j], polys[at[j]].poly); });
    for (size_t j = 0; j < limit.size(); ++j) {
      out.crossing_parts.push_back(parts[j]);
      if (!parts[j].found) {
        out.notes.push_back(limit[j].crossing.kind + ": the part of its critical polynomial that carries the cusps "
                            "was not split off (" + parts[j].why + "): all its roots are critical values");
        continue;
      }
      polys[at[j]].has_part = true;
      polys[at[j]].part = parts[j].factor;
    }
  } catch (const Stopped& s) {
    return stopped_before_counts(s, "forming the critical polynomials");
  } catch (const std::exception& e) {
    // E.g. a special line contracted to one joint point (a congruent design): nothing is claimed.
    out.failure = std::string("the critical polynomials could not be formed: ") + e.what();
    out.timings_ms.total = ms_since(t_all);
    return out;
  }
  for (auto& aligned : aligned_leg_zero_polynomials(g)) polys.push_back(std::move(aligned));
  for (auto& aligned : aligned_limit_polynomials(g, bounds)) polys.push_back(std::move(aligned));
  for (auto& end : L1_end_polynomials(opt.limits)) polys.push_back(std::move(end));
  std::vector<ZPoly> norms;
  for (const auto& p : polys) {
    norms.push_back(p.has_part ? p.part : norm(p.poly, family.equations.field));
    Classification::Poly d;
    d.kind = p.kind;
    d.meaning = p.meaning;
    d.degree = p.poly.degree();
    d.norm_degree = p.has_part ? norm(p.poly, family.equations.field).degree() : norms.back().degree();
    d.part_degree = p.has_part ? p.part.degree() : -1;
    out.polynomials.push_back(d);
    if (p.kind == "discriminant") out.critical_polynomial_degree = d.degree;
  }
  out.timings_ms.polynomials = ms_since(t0);
  if (opt.keep_polynomials) out.kept.critical = polys;
  for (const auto& p : polys)
    if (p.poly.is_zero()) {
      // E.g. a repeated factor of Q (a base similar to the platform): the completeness argument
      // needs every critical polynomial nonzero, so nothing is claimed.
      out.failure = "the critical polynomial '" + p.kind + "' vanishes identically (" + p.meaning +
                    "): the critical values of L1 cannot be derived for this design";
      out.timings_ms.total = ms_since(t_all);
      return out;
    }

  t0 = Clock::now();
  if (opt.progress) opt.progress("critical values", 0, 1);
  PositiveRoots roots;
  try {
    std::function<void(int, int)> on_element;
    if (opt.progress) on_element = [&](int done, int total) { opt.progress("critical values", done, total); };
    // A run that may be stopped isolates in a child process: one FLINT gcd or Arb isolation of
    // a nearly special design's norms can take minutes, and only a process can be cut short.
    if (opt.stop || opt.timeout_s > 0)
      roots = deserialize_positive_roots(run_in_child(
          [&](const ChildReport& report) {
            std::function<void(int, int)> in_child;
            if (opt.progress)
              in_child = [&](int done, int total) { report(std::to_string(done) + " " + std::to_string(total)); };
            return serialize(positive_real_roots(norms, opt.digits, opt.threads, in_child));
          },
          [&](const std::string& text) {
            int done = 0, total = 0;
            if (opt.progress && std::sscanf(text.c_str(), "%d %d", &done, &total) == 2)
              opt.progress("critical values", done, total);
          }));
    else
      roots = positive_real_roots(norms, opt.digits, opt.threads, on_element);
  } catch (const Stopped& s) {
    return stopped_before_counts(s, "isolating the critical values");
  }
  if (!roots.ok()) {
    // Undecided (the precision cap): no gap between critical values is known.
    out.failure = "the critical values could not be isolated: " + roots.why;
    out.timings_ms.roots = ms_since(t0);
    out.timings_ms.total = ms_since(t_all);
    return out;
  }
  const QuadraticField& K = family.equations.field;
  const std::vector<std::vector<int>> labels = platform_labels(roots, polys, K, opt.threads);
  if (token.requested()) return stopped_before_counts(Stopped(token.why()), "telling the mirror platform's values apart");
  long mirror_dropped = 0;
  for (size_t k = 0; k < roots.roots.size(); ++k) {
    const LabelledRoot& r = roots.roots[k];
    if (labels[k].empty()) {
      ++mirror_dropped;
      continue;
    }
    CriticalValue c;
    c.lo = r.lo;
    c.hi = r.hi;
    c.degree = r.degree;
    for (int i : labels[k]) c.kinds.push_back(polys[size_t(i)].kind);
    const ZPoly& f = roots.basis[size_t(r.basis)];
    separate_from(&c, f, from);
    if (to) separate_from(&c, f, *to);
    // Keep the critical values inside the range (from, to); one exactly at an end is noted (the
    // end is then excluded from the first or last interval), unless the end is one of L1's joint
    // range: then it is that end's critical value, counted on its own.
    const auto at_end = [&](bool low) {
      std::optional<CriticalValue>& end = low ? out.low_end : out.high_end;
      if (!end) end = c;
      else
        for (const auto& kind : c.kinds) end->kinds.push_back(kind);
      for (int i : labels[k]) ++out.polynomials[size_t(i)].roots_in_range;
    };
    if (c.exact() && c.lo == from) {
      if (range.low_end) at_end(true);
      else out.from_is_critical = true;
      continue;
    }
    if (c.exact() && to && c.lo == *to) {
      if (range.high_end) at_end(false);
      else out.to_is_critical = true;
      continue;
    }
    if (c.hi <= from && !(c.exact() && c.lo > from)) continue;
    if (to && c.lo >= *to) continue;
    for (int i : labels[k]) ++out.polynomials[size_t(i)].roots_in_range;
    out.critical.push_back(std::move(c));
  }
  out.timings_ms.roots = ms_since(t0);
  out.mirror_values = mirror_dropped;
  if (!family.equations.field.is_rational())
    out.notes.push_back(std::to_string(mirror_dropped) +
                        " positive roots of the norms over Q are the mirror platform's only (the critical "
                        "polynomial over K is certainly nonzero there) and are not events");

  // The gaps between consecutive critical values (and the range's ends).
  for (size_t i = 0; i <= out.critical.size(); ++i) {
    Gap gap;
    gap.lo = i == 0 ? from : out.critical[i - 1].hi;
    if (i < out.critical.size()) gap.hi = out.critical[i].lo;
    else gap.hi = to;
    out.gaps.push_back(gap);
  }

  // The count in every gap and at every critical value. The engine runs at the rational ones
  // (its count there may differ from both sides); an irrational one is undecided.
  t0 = Clock::now();
  struct Job { bool gap; size_t index; };
  std::vector<Job> jobs;
  for (size_t i = 0; i < out.gaps.size(); ++i) jobs.push_back({true, i});
  for (size_t i = 0; i < out.critical.size(); ++i) jobs.push_back({false, i});
  // The ends of L1's joint range: indices past the critical values (low, then high).
  if (out.low_end) jobs.push_back({false, out.critical.size()});
  if (out.high_end) jobs.push_back({false, out.critical.size() + 1});
  const AdmissibleL1 window = admissible_L1(g);
  std::atomic<long> calls{0};
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  // The engine at one L1; a failure (an exception) is an uncertified count with its message.
  auto count_at = [&](const mpq_class& x) {
    ++calls;
    try {
      return counter(x);
    } catch (const Stopped&) {
      throw;  // the job stays undone
    } catch (const std::exception& e) {
      SliceCount failed;
      failed.count = -1;
      failed.reasons.push_back(std::string("the slice engine failed at L1 = ") + number(x) + ": " + e.what());
      return failed;
    }
  };
  auto run_job = [&](const Job& job) {
    if (job.gap) {
      Gap& gap = out.gaps[job.index];
      const std::vector<mpq_class> points = gap_points(gap, window);
      if (points.empty()) {
        gap.reasons.push_back("the gap lies outside the L1 the slice engine accepts for this design ([" +
                              number(window.lo) + ", " + number(window.hi) +
                              "], the lengths within a factor 10^12 of each other)");
      }
      count_gap(&gap, points, count_at);
    } else {
      CriticalValue& c = job.index < out.critical.size()      ? out.critical[job.index]
                         : job.index == out.critical.size() ? *out.low_end
                                                             : *out.high_end;
      if (!c.exact()) {
        c.reason = "an irrational critical value (a root of a degree-" + std::to_string(c.degree) +
                   " polynomial): the count at this single L1 is not decided (the slice engine needs an exact "
                   "rational L1)";
      } else if (c.lo < window.lo || c.lo > window.hi) {
        c.reason = "outside the L1 the slice engine accepts for this design (the lengths within a factor 10^12)";
      } else {
        const SliceCount s = count_at(c.lo);
        c.count = s.count;
        c.certified = s.certified;
        if (!s.certified && !s.reasons.empty()) c.reason = s.reasons.front();
      }
      c.evaluated = true;
    }
  };
  parallel_for(opt.threads, jobs.size(), [&](size_t k) {
    if (stop_requested()) return;
    try {
      run_job(jobs[k]);
    } catch (const Stopped&) {
      return;  // not done: reported as undecided
    }
    const int d = ++done;
    if (opt.progress) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      opt.progress("counts", d, int(jobs.size()));
    }
  });
  out.engine_calls = calls;
  out.timings_ms.counts = ms_since(t0);
  out.interrupted = token.why() == StopToken::Why::Signal;
  out.stopped_by_time = token.why() == StopToken::Why::Time;
  // Every undecided critical value says why (a stopped run leaves some unevaluated).
  for (CriticalValue* c : all_critical(&out)) {
    if (c->certified || !c->reason.empty()) continue;
    c->reason = c->evaluated ? "the slice engine did not certify the count at this L1"
                             : std::string("not evaluated: the run was stopped by ") +
                                   (out.stopped_by_time ? "the time limit" : "a signal") + " first";
  }
  build_intervals_of(&out);
  out.timings_ms.total = ms_since(t_all);
  return out;
}

namespace {

std::string upper_text(const std::optional<mpq_class>& x) { return x ? number(*x) : "inf"; }

// Where the classification cannot run (a congruent design, an unproved Q), the sampled route
// still certifies the count slice by slice.
constexpr const char* kFallback =
    "cuspidal sweep --method sample --from A --to B (certified slices, located transitions, interval proofs)";
bool names_fallback(const Classification& c) { return !c.failure.empty() && !c.interrupted && !c.stopped_by_time; }

std::string proof_basis(const CuspPolynomialProof& p) {
  return "reconstructed modulo primes, then proved: P_d R = R_d P (R = Res_t of the family's equations, P = Q "
         "times the loci) checked exactly at " + std::to_string(p.slices) + " integer slices, one more than its "
         "degree in L1 allows (" + std::to_string(p.L1_degree_bound) + ")";
}

void write_critical(json::Writer& w, const CriticalValue& c) {
  w.key("L1_low").value(number(c.lo));
  w.key("L1_high").value(number(c.hi));
  w.key("degree").value(c.degree);
  w.key("kinds").begin_array();
  for (const auto& k : c.kinds) w.value(k);
  w.end_array();
  w.key("count_at_event");
  if (c.evaluated && c.certified) w.value(c.count);
  else w.raw("null");
  w.key("certified_at_event").value(c.evaluated && c.certified);
  if (!c.evaluated) w.key("reason_at_event").value("not computed (the run was stopped)");
  else if (!c.reason.empty()) w.key("reason_at_event").value(c.reason);
}

bool is_limit_kind(const std::string& k) { return k.rfind("limit:L2=", 0) == 0 || k.rfind("limit:L3=", 0) == 0; }

// The kind of a transition, from the counts and the polynomials it is a root of.
std::string transition_kind(const ClassTransition& t, const CriticalValue& c) {
  const int d = t.count_above - t.count_below;
  std::string what;
  for (const auto& k : c.kinds) {
    if (!what.empty()) what += ", ";
    if (k == "discriminant") what += d > 0 ? "two cusps are born" : "two cusps die";
    else if (is_limit_kind(k))
      what += (std::abs(d) == 1 ? std::string("a cusp ") : std::to_string(std::abs(d)) + " cusps ") +
              (d > 0 ? (std::abs(d) == 1 ? "enters" : "enter") : (std::abs(d) == 1 ? "leaves" : "leave")) +
              " the joint range (" + k.substr(6) + ")";
    else if (k == "seam-theta1-pi") what += "a cusp crosses theta1 = pi";
    else if (k.rfind("locus:", 0) == 0) what += "a cusp reaches a pose with " + elimination::locus_in_words(k.substr(6));
    else if (k == "aligned-leg-zero") what += "an aligned (rank-0) cusp point has a leg of length 0";
    else what += k;
  }
  return what;
}

// With joint limits, a transition's category (JSON transition_kind): a cusp entering or leaving
// the joint range (a limit:L2/L3 polynomial vanishes there), else cusps born or dying together
// (the discriminant), else another event (a seam, a locus).

std::string transition_category(const ClassTransition& t, const CriticalValue& c) {
  const int d = t.count_above - t.count_below;
  for (const auto& k : c.kinds)
    if (is_limit_kind(k)) return d > 0 ? "enters-joint-range" : "leaves-joint-range";
  for (const auto& k : c.kinds)
    if (k == "discriminant") return d > 0 ? "cusps-born" : "cusps-die";
  return "other";
}

std::string interval_text(const mpq_class& lo, const std::optional<mpq_class>& hi, bool lo_in, bool hi_in) {
  if (hi && lo == *hi) return "L1 = " + number(lo);
  return std::string("L1 in ") + (lo_in ? "[" : "(") + number(lo) + ", " + upper_text(hi) + (hi_in ? "]" : ")");
}

void write_within(json::Writer& w, const Classification& c) {
  w.key("cusps_within_limits").begin_array();
  for (const auto& x : c.within) {
    w.begin_object();
    w.key("L1_low").value(number(x.lo));
    w.key("L1_high").value(upper_text(x.hi));
    w.key("L1_low_included").value(x.lo_included);
    w.key("L1_high_included").value(x.hi_included);
    w.key("certified").value(x.certified);
    w.key("holds_everywhere").value(x.certified && x.undecided.empty());
    w.key("min_count");
    if (x.certified) w.value(x.min_count);
    else w.raw("null");
    w.key("max_count");
    if (x.certified) w.value(x.max_count);
    else w.raw("null");
    w.key("undecided_at").begin_array();
    for (const auto& [lo, hi] : x.undecided) {
      w.begin_object();
      w.key("L1_low").value(number(lo));
      w.key("L1_high").value(number(hi));
      w.end_object();
    }
    w.end_array();
    w.end_object();
  }
  w.end_array();
}

}  // namespace

void write_classification_json(std::string* out, const Classification& c, const Geometry& g, const std::string& command,
                               const ClassificationOptions& opt, const std::function<void(json::Writer&)>& extra,
                               bool pretty) {
  json::Writer w(pretty);
  w.begin_object();
  w.key("command").value(command);
  w.key("geometry");
  write_geometry(w, g);
  const bool limited = c.limits.any();
  w.key("from").value(number(limited ? c.range_from : opt.from));
  w.key("to").value(upper_text(limited ? c.range_to : opt.to));
  w.key("route").value(route_name(c.route));
  w.key("method").value("critical-values");
  if (limited) {
    w.key("limits");
    write_limits(w, c.limits);
  }
  w.key("certified").value(c.certified);
  w.key("interrupted").value(c.interrupted);
  w.key("stopped_by_time").value(c.stopped_by_time);
  w.key("events_undecided").value(c.events_undecided);
  if (!c.failure.empty()) w.key("uncertified_reason").value(c.failure);
  if (names_fallback(c)) w.key("fallback").value(kFallback);
  // Gaps not computed (a run stopped by SIGINT): exactly what is undecided.
  // (Stopped before the gaps were known: the whole range.) Critical values whose own count was
  // not computed are listed with `what: "critical value"`.
  w.key("undecided").begin_array();
  if (c.gaps.empty() && !c.failure.empty()) {
    w.begin_object();
    w.key("L1_low").value(number(limited ? c.range_from : opt.from));
    w.key("L1_high").value(upper_text(limited ? c.range_to : opt.to));
    w.key("what").value("range");
    w.end_object();
  }
  for (const auto& gap : c.gaps)
    if (!gap.done) {
      w.begin_object();
      w.key("L1_low").value(number(gap.lo));
      w.key("L1_high").value(upper_text(gap.hi));
      w.key("what").value("gap");
      w.end_object();
    }
  for (const CriticalValue* cv : all_critical(c))
    if (!cv->evaluated) {
      w.begin_object();
      w.key("L1_low").value(number(cv->lo));
      w.key("L1_high").value(number(cv->hi));
      w.key("what").value("critical value");
      w.end_object();
    }
  w.end_array();
  w.key("intervals").begin_array();
  for (const auto& iv : c.intervals) {
    w.begin_object();
    w.key("L1_low").value(number(iv.lo));
    w.key("L1_high").value(upper_text(iv.hi));
    w.key("L1_low_included").value(iv.lo_included);
    w.key("L1_high_included").value(iv.hi_included);
    w.key("count").value(iv.count);
    w.key("certified").value(iv.certified);
    // The count holds at every L1 of the interval but the critical values listed here.
    const std::vector<const CriticalValue*> undecided = inside_of(c, iv, true);
    w.key("count_holds_everywhere").value(iv.certified && undecided.empty());
    w.key("undecided_at").begin_array();
    for (const CriticalValue* cv : undecided) {
      w.begin_object();
      w.key("L1_low").value(number(cv->lo));
      w.key("L1_high").value(number(cv->hi));
      w.key("reason").value(cv->reason.empty() ? "not computed" : cv->reason);
      w.end_object();
    }
    w.end_array();
    w.key("method").value("critical-values");
    w.key("samples").begin_array();
    for (size_t k : iv.gaps) w.value(number(c.gaps[k].sample));
    if (iv.gaps.empty()) w.value(number(iv.lo));  // a critical value counted on its own (--at-events)
    w.end_array();
    if (!iv.certified) {
      w.key("uncertified_reasons").begin_array();
      for (size_t k : iv.gaps)
        for (const auto& r : c.gaps[k].reasons) w.value(r);
      w.end_array();
    }
    // Critical values inside the interval: the count is the same on both sides of each.
    w.key("critical_values_inside").begin_array();
    for (const CriticalValue* cv : inside_of(c, iv, false)) {
      w.begin_object();
      write_critical(w, *cv);
      w.end_object();
    }
    w.end_array();
    w.end_object();
  }
  w.end_array();
  w.key("transitions").begin_array();
  for (const auto& t : c.transitions) {
    const CriticalValue& cv = c.critical[t.critical];
    w.begin_object();
    write_critical(w, cv);
    w.key("count_below").value(t.count_below);
    w.key("count_above").value(t.count_above);
    w.key("certified").value(t.certified);
    w.key("located").value(true);
    w.key("kind").value(transition_kind(t, cv));
    if (limited) w.key("transition_kind").value(transition_category(t, cv));
    w.key("method").value("critical-values");
    w.end_object();
  }
  w.end_array();
  w.key("max_count").value(c.max_count());
  w.key("max_count_intervals").begin_array();
  for (const auto& iv : c.intervals)
    if (iv.certified && iv.count == c.max_count()) {
      w.begin_object();
      w.key("L1_low").value(number(iv.lo));
      w.key("L1_high").value(upper_text(iv.hi));
      w.end_object();
    }
  w.end_array();
  if (limited) write_within(w, c);
  w.key("critical_polynomial_degree").value(c.critical_polynomial_degree);
  w.key("cusp_polynomial").begin_object();
  w.key("field").value(c.field);
  w.key("degree_t1").value(c.q_degree_t1);
  w.key("degree_L1").value(c.q_degree_L1);
  w.key("primes").value(c.family.primes);
  w.key("exact_checks").value(c.family.checks);
  // What the certificate rests on (docs/sweep.md, "What is proved").
  w.key("proved").value(c.proof.proved);
  w.key("basis").value(c.proof.proved ? proof_basis(c.proof) : "not proved: " + c.proof.reason);
  w.key("proof").begin_object();
  w.key("slices").value(c.proof.slices);
  w.key("L1_degree_bound").value(c.proof.L1_degree_bound);
  w.key("skipped_slices").value(c.proof.skipped);
  w.key("locus_factors").value(c.proof.locus_factors);
  w.key("equations_degree_bound_L1").value(c.proof.equations_degree_bound);
  w.key("equations_slices").value(c.proof.equations_slices);
  w.end_object();
  w.end_object();
  w.key("critical_polynomials").begin_array();
  for (const auto& p : c.polynomials) {
    w.begin_object();
    w.key("kind").value(p.kind);
    w.key("meaning").value(p.meaning);
    w.key("degree").value(p.degree);
    w.key("norm_degree").value(p.norm_degree);
    // With joint limits: the factor of the norm whose roots were isolated (the rest proved to
    // hold no crossing of a cusp).
    if (p.part_degree >= 0) w.key("crossing_part_degree").value(p.part_degree);
    w.key("roots_in_range").value(p.roots_in_range);
    w.end_object();
  }
  w.end_array();
  w.key("critical_values").value(long(all_critical(c).size()));
  w.key("gaps").value(long(c.gaps.size()));
  w.key("engine_calls").value(c.engine_calls);
  w.key("threads").value(opt.threads);
  w.key("notes").begin_array();
  for (const auto& n : c.notes) w.value(n);
  w.end_array();
  w.key("timings_ms").begin_object();
  w.key("family").number(c.timings_ms.family, 0);
  w.key("family_proof").number(c.proof.ms, 0);
  w.key("critical_polynomials").number(c.timings_ms.polynomials, 0);
  w.key("critical_values").number(c.timings_ms.roots, 0);
  w.key("counts").number(c.timings_ms.counts, 0);
  w.key("total").number(c.timings_ms.total, 0);
  w.end_object();
  if (extra) extra(w);
  w.end_object();
  *out += w.str();
  if (pretty) *out += "\n";
}

std::vector<mpq_class> slices_with_cusps_inside(const Classification& c) {
  // The widest gaps first: their cusps lie farthest from the events, where paths are easiest.
  std::vector<const Gap*> gaps;
  for (const auto& gap : c.gaps)
    if (gap.done && gap.certified && gap.count >= 1) gaps.push_back(&gap);
  auto width = [](const Gap* g) { return g->hi ? mpq_class(*g->hi - g->lo) : mpq_class(g->lo + 1000000); };
  std::stable_sort(gaps.begin(), gaps.end(), [&](const Gap* a, const Gap* b) { return width(a) > width(b); });
  std::vector<mpq_class> v;
  for (const Gap* g : gaps) v.push_back(g->sample);
  return v;
}

bool certified_no_cusp_inside(const Classification& c) { return c.certified && c.failure.empty() && c.within.empty(); }

void write_classification_csv(std::string* out, const Classification& c) {
  std::string s =
      "L1_low,L1_high,L1_low_exact,L1_high_exact,L1_low_included,L1_high_included,count,certified,"
      "undecided_critical_values\n";
  const auto decimal = [](const std::optional<mpq_class>& x) { return x ? csv_decimal(*x) : std::string("inf"); };
  for (const auto& iv : c.intervals) {
    s += decimal(iv.lo) + "," + decimal(iv.hi) + "," + number(iv.lo) + "," + upper_text(iv.hi) + "," +
         (iv.lo_included ? "true" : "false") + "," +
         (iv.hi_included ? "true" : "false") + "," + (iv.certified ? std::to_string(iv.count) : std::string()) + "," +
         (iv.certified ? "true" : "false") + "," + std::to_string(iv.undecided.size()) + "\n";
  }
  *out = s;
}

void write_classification_text(std::string* out, const Classification& c, const Geometry& g) {
  (void)g;
  std::string& s = *out;
  s += "Cusp count over L1 (critical values, route " + std::string(route_name(c.route)) + ")\n";
  s += "Q(t1, L1): degree " + std::to_string(c.q_degree_t1) + " in t1, " + std::to_string(c.q_degree_L1) +
       " in L1 over " + c.field + "; discriminant degree " + std::to_string(c.critical_polynomial_degree) +
       (c.proof.proved ? "; proved at " + std::to_string(c.proof.slices) + " integer slices" : "") + "\n";
  if (c.limits.any())
    s += "Joint limits: " + c.limits.describe() + "; the counts are of the cusps with L2 and L3 inside theirs, for " +
         interval_text(c.range_from, c.range_to, c.low_end || (c.range_from > 0 && !c.from_is_critical),
                       c.high_end || (c.range_to && !c.to_is_critical)) +
         "\n";
  if (!c.failure.empty()) s += "NOT certified: " + c.failure + "\n";
  if (names_fallback(c)) s += "Fallback: " + std::string(kFallback) + "\n";
  if ((c.interrupted || c.stopped_by_time) && c.failure.empty()) {
    long gaps = 0, events = 0;
    for (const auto& gap : c.gaps) gaps += !gap.done;
    for (const CriticalValue* cv : all_critical(c)) events += !cv->evaluated;
    s += std::string(c.stopped_by_time ? "STOPPED by the time limit" : "INTERRUPTED") + ": " + std::to_string(gaps) +
         " gaps and " + std::to_string(events) + " critical values undecided (not listed below)\n";
  }
  long gaps_uncertified = 0, irrational = 0, rational_uncertified = 0;
  for (const auto& gap : c.gaps) gaps_uncertified += gap.done && !gap.certified;
  for (const CriticalValue* cv : all_critical(c)) {
    if (!cv->evaluated) continue;
    if (!cv->exact()) ++irrational;
    else if (!cv->certified) ++rational_uncertified;
  }
  s += std::to_string(all_critical(c).size()) + " critical values, " + std::to_string(c.transitions.size()) +
       " transitions; " +
       (c.gaps.empty() ? std::string("no gap decided")
        : gaps_uncertified ? "NOT every gap certified (" + std::to_string(gaps_uncertified) + " not)"
                           : std::string("every gap certified")) +
       (rational_uncertified ? ", " + std::to_string(rational_uncertified) + " rational critical values NOT certified"
                             : std::string(c.gaps.empty() ? "" : ", every rational critical value counted")) +
       "\n";
  if (irrational > 0)
    s += std::to_string(irrational) +
         " critical values are irrational: the count at each such single L1 is undecided (listed in the JSON)\n";
  s += "\n";
  for (const auto& iv : c.intervals) {
    const bool point = iv.gaps.empty();
    if (point) s += "  L1 = " + number(iv.lo) + ": ";
    else
      s += std::string("  L1 in ") + (iv.lo_included ? "[" : "(") + number(iv.lo) + ", " + upper_text(iv.hi) +
           (iv.hi_included ? "]" : ")") + ": ";
    if (iv.certified) s += std::to_string(iv.count) + (iv.count == 1 ? " cusp" : " cusps");
    else {
      std::string why;
      for (size_t k : iv.gaps)
        if (!c.gaps[k].reasons.empty()) {
          why = c.gaps[k].reasons.front();
          break;
        }
      s += "count not certified" + (why.empty() ? std::string() : " (" + why + ")");
    }
    const size_t undecided = inside_of(c, iv, true).size();
    if (undecided > 0)
      s += " (undecided at " + std::to_string(undecided) + " single critical value" + (undecided == 1 ? "" : "s") +
           " inside)";
    s += "\n";
  }
  s += "\ntransitions:\n";
  for (const auto& t : c.transitions) {
    const CriticalValue& cv = c.critical[t.critical];
    const auto side = [](int n, bool certified) { return certified ? std::to_string(n) : std::string("?"); };
    s += "  " + side(t.count_below, t.below_certified) + " -> " + side(t.count_above, t.above_certified) + 
         (cv.exact() ? " at L1 = " + number(cv.lo) : " in [" + number(cv.lo) + ", " + number(cv.hi) + "]") + ": " +
         transition_kind(t, cv) + "\n";
  }
  if (c.limits.any()) {
    s += "\ncusps within the limits:\n";
    if (c.within.empty() && !c.intervals.empty()) s += "  none: no L1 of the range has a cusp inside the limits\n";
    for (const auto& x : c.within) {
      s += "  " + interval_text(x.lo, x.hi, x.lo_included, x.hi_included) + ": ";
      if (!x.certified) s += "not decided (the count is not certified)";
      else
        s += "at least one cusp (" +
             (x.min_count == x.max_count ? std::to_string(x.min_count) : std::to_string(x.min_count) + " to " +
                                                                             std::to_string(x.max_count)) +
             ")";
      if (!x.undecided.empty())
        s += " (undecided at " + std::to_string(x.undecided.size()) + " single critical value" +
             (x.undecided.size() == 1 ? "" : "s") + " inside)";
      s += "\n";
    }
  }
}

}  // namespace cuspidal
