#include "apps/analyses/family/column.hpp"

#include <algorithm>
#include <mutex>

#include "algebra/exact_number.hpp"
#include "algebra/parallel.hpp"
#include "algebra/stop.hpp"
#include "algebra/stopwatch.hpp"
#include "roots/real_roots.hpp"
#include "roots/univariate_kernel.hpp"

namespace cuspidal {
namespace family {
namespace {

std::string text(const mpq_class& x) { return exact_decimal_or_fraction(x); }

// Shrinks the isolating interval of a root of f so that it lies on one side of x (or is x).
void separate_from(CriticalValue* c, const ZPoly& f, const mpq_class& x) {
  if (!(c->lo < x && x < c->hi)) return;
  const KPolynomial F(f);
  const Sign sx = F.sign_at(x), slo = F.sign_at(c->lo);
  if (sx == Sign::Zero) c->lo = c->hi = x;
  else if (slo == Sign::Zero) c->hi = c->lo;
  else if (slo != sx) c->hi = x;
  else c->lo = x;
}

// a + b w in Z[w], w^2 = D.
struct Zw {
  mpz_class a, b;
};
Zw times(const Zw& x, const Zw& y, const mpz_class& D) { return {x.a * y.a + D * x.b * y.b, x.a * y.b + x.b * y.a}; }
bool is_zero(const Zw& x) { return x.a == 0 && x.b == 0; }

// alpha + beta u: a linear polynomial in u over Z[w].
struct Linear {
  Zw alpha, beta;
};

// The special members of a family (docs/families.md, "Columns"): each a system of equations in the
// scaled lengths, each linear in u. A condition whose equations have a common root is a critical
// polynomial (the first equation that moves with u); one that holds for every u, or never, is none.
struct Condition {
  std::string kind, meaning;
  std::vector<Linear> equations;
};

std::vector<CriticalPolynomial> special_member_polynomials(const ParameterFamily& pf, std::vector<std::string>* notes) {
  const ScaledSlice s0 = pf.slices.integer_slice(0), s1 = pf.slices.integer_slice(1);
  const mpz_class D = s0.field.is_rational() ? mpz_class(0) : s0.field.D();
  auto length = [](const mpz_class& at0, const mpz_class& at1) { return Linear{{at0, 0}, {at1 - at0, 0}}; };
  const Linear a2 = length(s0.a2, s1.a2), a3x = length(s0.a3x, s1.a3x), a3y = length(s0.a3y, s1.a3y);
  auto minus = [](const Linear& x, const Linear& y) {
    return Linear{{x.alpha.a - y.alpha.a, x.alpha.b - y.alpha.b}, {x.beta.a - y.beta.a, x.beta.b - y.beta.b}};
  };
  auto scaled = [&](const Linear& x, const Zw& k) { return Linear{times(x.alpha, k, D), times(x.beta, k, D)}; };
  // B3 - B1 = (p, s w) in the scaled frame; over K = Q (q rational) w is 1 and has no part of its own.
  const bool rational = s0.field.is_rational();
  const Zw d1{s0.d1, 0}, p{s0.p, 0}, q = rational ? Zw{s0.s, 0} : Zw{0, s0.s};
  std::vector<Condition> conditions = {
      {"special:collinear-base", "a3y = 0: the base points are collinear", {a3y}},
      {"special:coincident-A1-A2", "a2 = 0: A2 = A1, no design", {a2}},
      {"special:coincident-A1-A3", "A3 = A1, no design", {a3x, a3y}},
      {"special:coincident-A2-A3", "A3 = A2, no design", {minus(a3x, a2), a3y}},
  };
  if (!s0.flat) {
    conditions.push_back({"special:similar",
                          "the base directly similar (or congruent) to the platform: a3x d1 = a2 p, a3y d1 = a2 q",
                          {minus(scaled(a3x, d1), scaled(a2, p)), minus(scaled(a3y, d1), scaled(a2, q))}});
    const Zw minus_q = rational ? Zw{-s0.s, 0} : Zw{0, -s0.s};
    conditions.push_back({"special:mirror-similar",
                          "the base similar (or congruent) to the mirror platform: a3x d1 = a2 p, a3y d1 = -a2 q",
                          {minus(scaled(a3x, d1), scaled(a2, p)), minus(scaled(a3y, d1), scaled(a2, minus_q))}});
  }
  std::vector<CriticalPolynomial> out;
  for (const auto& c : conditions) {
    const Linear* moving = nullptr;
    bool never = false;
    for (const auto& e : c.equations) {
      if (is_zero(e.beta)) never = never || !is_zero(e.alpha);
      else if (!moving) moving = &e;
    }
    if (never) continue;
    if (!moving) {
      notes->push_back(c.kind + " holds for every member (" + c.meaning + "): the slice engine's special route counts each");
      continue;
    }
    // The other moving equations must vanish at the same u: alpha_i beta_j = alpha_j beta_i.
    bool common = true;
    for (const auto& e : c.equations) {
      if (is_zero(e.beta) || &e == moving) continue;
      const Zw l = times(e.alpha, moving->beta, D), r = times(moving->alpha, e.beta, D);
      common = common && l.a == r.a && l.b == r.b;
    }
    if (!common) continue;
    CriticalPolynomial cp;
    cp.kind = c.kind;
    cp.meaning = c.meaning;
    cp.poly.a.set_coeff(0, moving->alpha.a);
    cp.poly.a.set_coeff(1, moving->beta.a);
    cp.poly.b.set_coeff(0, moving->alpha.b);
    cp.poly.b.set_coeff(1, moving->beta.b);
    out.push_back(std::move(cp));
  }
  return out;
}

// The gap's sample values of the parameter: the shortest decimal of the gap, then of its thirds.
std::vector<mpq_class> sample_values(const mpq_class& lo, const mpq_class& hi) {
  const mpq_class w = (hi - lo) / 3;
  return {shortest_decimal_between(lo, hi), shortest_decimal_between(lo, lo + w), shortest_decimal_between(hi - w, hi)};
}

}  // namespace

std::optional<DesignVariable> column_variable(Parameter p, std::string* why_not) {
  switch (p) {
    case Parameter::A2: return DesignVariable::A2;
    case Parameter::A3x: return DesignVariable::A3x;
    case Parameter::A3y: return DesignVariable::A3y;
    case Parameter::Scale: return DesignVariable::InverseScale;
    default:
      *why_not = std::string(parameter_name(p)) +
                 " does not enter the slice equations polynomially: the platform's third vertex p = (d1^2 + d3^2 - "
                 "d2^2)/(2 d1), q = sqrt(d3^2 - p^2) moves the field K = Q(sqrt(q^2)) with it, so Q(t1, " +
                 parameter_name(p) + ") is no polynomial over one field; columns exist for a2, a3x, a3y and scale "
                 "(vary d1, d2, d3 by rows)";
      return std::nullopt;
  }
}

int Column::max_count() const {
  int m = -1;
  for (const auto& iv : intervals)
    if (iv.certified) m = std::max(m, iv.count);
  return m;
}

Column classify_column(const ColumnRequest& req) {
  const auto t_all = SteadyClock::now();
  Column col;
  col.variable = parameter_name(req.parameter);
  col.L1 = req.L1;
  col.from = req.from;
  col.to = req.to;
  Classification& out = col.c;
  auto fail = [&](const std::string& why) {
    col.failure = why;
    col.certified = false;
    col.ms = ms_since(t_all);
    return col;
  };
  std::string why_not;
  const std::optional<DesignVariable> v = column_variable(req.parameter, &why_not);
  if (!v) return fail(why_not);
  if (*v == DesignVariable::InverseScale && req.from <= 0) return fail("scale: a column needs scales > 0");
  // The offset puts the range at u >= 1 > 0, where the critical values are isolated.
  long offset = 0;
  if (*v != DesignVariable::InverseScale && req.from <= 0) {
    mpz_class f;
    mpz_fdiv_q(f.get_mpz_t(), req.from.get_num_mpz_t(), req.from.get_den_mpz_t());
    offset = f.get_si() - 1;
  }
  col.offset = offset;
  const ParameterFamily pf = parameter_family(req.base, *v, req.L1, offset);
  const bool decreasing = *v == DesignVariable::InverseScale;  // u = 1/s
  const mpq_class u_from = decreasing ? pf.u_at(req.to) : pf.u_at(req.from);
  const mpq_class u_to = decreasing ? pf.u_at(req.from) : pf.u_at(req.to);
  out.route = route_for(req.route, req.base.flat_platform());
  out.range_from = u_from;
  out.range_to = u_to;

  const StopToken token(req.stop, req.timeout_s);
  StopScope stop_scope(&token);
  CuspFamily family;
  std::vector<CriticalPolynomial> polys;
  auto t0 = SteadyClock::now();
  try {
    family = cusp_family(pf.slices, out.route, req.threads);
    out.timings_ms.family = ms_since(t0);
    t0 = SteadyClock::now();
    out.family = family.stats;
    out.proof = family.proof;
    out.field = family.equations.field.describe();
    out.q_degree_L1 = family.Q.deg1();
    out.q_degree_t1 = family.Q.deg2();
    if (!family.proof.proved) return fail("the cusp polynomial Q(t1, " + pf.slices.variable + ") is not proved: " +
                                          family.proof.reason);
    polys = critical_polynomials(family, req.threads);
  } catch (const Stopped& s) {
    return fail(std::string(s.what()) + " while building Q(t1, " + pf.slices.variable + "): no value is decided");
  } catch (const std::exception& e) {
    return fail(std::string("the cusp polynomial in ") + pf.slices.variable + " or its critical polynomials could not "
                "be built: " + e.what());
  }
  for (auto& s : special_member_polynomials(pf, &out.notes)) polys.push_back(std::move(s));
  std::vector<ZPoly> norms;
  for (const auto& p : polys) {
    if (p.poly.is_zero())
      return fail("the critical polynomial '" + p.kind + "' vanishes identically (" + p.meaning + ")");
    norms.push_back(norm(p.poly, family.equations.field));
    Classification::Poly d;
    d.kind = p.kind;
    d.meaning = p.meaning;
    d.degree = p.poly.degree();
    d.norm_degree = norms.back().degree();
    out.polynomials.push_back(d);
    if (p.kind == "discriminant") out.critical_polynomial_degree = d.degree;
  }
  out.timings_ms.polynomials = ms_since(t0);
  t0 = SteadyClock::now();
  PositiveRoots roots;
  try {
    roots = positive_real_roots(norms, req.digits, req.threads);
  } catch (const Stopped& s) {
    return fail(std::string(s.what()) + " while isolating the critical values: no value is decided");
  }
  if (!roots.ok()) return fail("the critical values could not be isolated: " + roots.why);
  const QuadraticField& K = family.equations.field;
  const std::vector<std::vector<int>> labels = platform_labels(roots, polys, K, req.threads);
  if (token.requested()) return fail("stopped while telling the mirror platform's values apart: no value is decided");

  out.timings_ms.roots = ms_since(t0);
  t0 = SteadyClock::now();
  // The range's ends are members of their own (closed ends, each counted there).
  CriticalValue low, high;
  low.lo = low.hi = u_from;
  high.lo = high.hi = u_to;
  low.kinds = high.kinds = {"range-end"};
  low.degree = high.degree = 1;
  for (size_t k = 0; k < roots.roots.size(); ++k) {
    const LabelledRoot& r = roots.roots[k];
    if (labels[k].empty()) {
      ++out.mirror_values;
      continue;
    }
    CriticalValue c;
    c.lo = r.lo;
    c.hi = r.hi;
    c.degree = r.degree;
    for (int i : labels[k]) c.kinds.push_back(polys[size_t(i)].kind);
    const ZPoly& f = roots.basis[size_t(r.basis)];
    separate_from(&c, f, u_from);
    separate_from(&c, f, u_to);
    auto merge = [&](CriticalValue* end) {
      for (const auto& kind : c.kinds) end->kinds.push_back(kind);
    };
    if (c.exact() && c.lo == u_from) {
      merge(&low);
      continue;
    }
    if (c.exact() && c.lo == u_to) {
      merge(&high);
      continue;
    }
    if (c.hi <= u_from || c.lo >= u_to) continue;
    for (int i : labels[k]) ++out.polynomials[size_t(i)].roots_in_range;
    out.critical.push_back(std::move(c));
  }
  out.low_end = low;
  out.high_end = high;
  for (size_t i = 0; i <= out.critical.size(); ++i) {
    Gap gap;
    gap.lo = i == 0 ? u_from : out.critical[i - 1].hi;
    gap.hi = i < out.critical.size() ? out.critical[i].lo : u_to;
    out.gaps.push_back(gap);
  }

  // The slice engine on the member at L1 = X.
  CuspOptions engine_options;
  engine_options.route = req.route;
  std::atomic<long> calls{0};
  auto count_at = [&](const mpq_class& u) {
    ++calls;
    const Member m = make_member(req.base, req.parameter, pf.value_at(u));
    SliceCount c;
    c.count = -1;
    if (!m.geometry) {
      c.reasons.push_back("the member " + col.variable + " = " + m.value_text + " is no design: " + m.error);
      return c;
    }
    try {
      return engine_counter(*m.geometry, engine_options)(req.L1);
    } catch (const Stopped&) {
      throw;
    } catch (const std::exception& e) {
      c.reasons.push_back("the slice engine failed at " + col.variable + " = " + m.value_text + ": " + e.what());
      return c;
    }
  };
  struct Job {
    bool gap;
    size_t index;
  };
  std::vector<Job> jobs;
  for (size_t i = 0; i < out.gaps.size(); ++i) jobs.push_back({true, i});
  for (size_t i = 0; i < out.critical.size() + 2; ++i) jobs.push_back({false, i});
  parallel_for(std::max(1, req.threads), jobs.size(), [&](size_t k) {
    if (stop_requested()) return;
    try {
      const Job& job = jobs[k];
      if (job.gap) {
        Gap& gap = out.gaps[job.index];
        // Samples chosen in the parameter's own units (short decimals of it).
        mpq_class a = pf.value_at(gap.lo), b = pf.value_at(*gap.hi);
        if (b < a) std::swap(a, b);
        std::vector<mpq_class> samples;
        for (const auto& x : sample_values(a, b)) samples.push_back(pf.u_at(x));
        count_gap(&gap, samples, count_at);
      } else {
        CriticalValue& c = job.index < out.critical.size()        ? out.critical[job.index]
                           : job.index == out.critical.size() ? *out.low_end
                                                               : *out.high_end;
        if (!c.exact()) {
          c.reason = "an irrational critical value (a root of a degree-" + std::to_string(c.degree) +
                     " polynomial): the count at this single member is not decided (the slice engine needs an "
                     "exact rational design)";
        } else {
          const SliceCount s = count_at(c.lo);
          c.count = s.count;
          c.certified = s.certified;
          if (!s.certified) c.reason = s.reasons.empty() ? "the slice engine did not certify the count" : s.reasons.front();
        }
        c.evaluated = true;
      }
    } catch (const Stopped&) {
      return;
    }
  });
  out.engine_calls = calls;
  out.timings_ms.counts = ms_since(t0);
  out.interrupted = token.why() == StopToken::Why::Signal;
  out.stopped_by_time = token.why() == StopToken::Why::Time;
  for (CriticalValue* c : {&out.low_end.value(), &out.high_end.value()})
    if (!c->evaluated) c->reason = "not evaluated: the run was stopped first";
  for (auto& c : out.critical)
    if (!c.evaluated) c.reason = "not evaluated: the run was stopped first";
  build_intervals(&out);

  // In the parameter's own units, increasing.
  auto val = [&](const mpq_class& u) { return pf.value_at(u); };
  auto bracket = [&](const CriticalValue& c) {
    mpq_class a = val(c.lo), b = val(c.hi);
    if (b < a) std::swap(a, b);
    return std::make_pair(a, b);
  };
  for (const auto& iv : out.intervals) {
    ColumnInterval ci;
    ci.lo = val(iv.lo);
    ci.hi = val(*iv.hi);
    ci.lo_included = iv.lo_included;
    ci.hi_included = iv.hi_included;
    if (decreasing) std::swap(ci.lo, ci.hi), std::swap(ci.lo_included, ci.hi_included);
    ci.count = iv.count;
    ci.certified = iv.certified;
    std::vector<const CriticalValue*> undecided;
    if (iv.low_end_inside && !out.low_end->certified) undecided.push_back(&*out.low_end);
    for (size_t k : iv.undecided) undecided.push_back(&out.critical[k]);
    if (iv.high_end_inside && !out.high_end->certified) undecided.push_back(&*out.high_end);
    for (const CriticalValue* c : undecided) {
      ci.undecided.push_back(bracket(*c));
      ci.undecided_reasons.push_back(c->reason);
    }
    for (size_t g : iv.gaps) ci.samples.push_back(val(out.gaps[g].sample));
    if (decreasing) std::reverse(ci.undecided.begin(), ci.undecided.end()),
        std::reverse(ci.undecided_reasons.begin(), ci.undecided_reasons.end()),
        std::reverse(ci.samples.begin(), ci.samples.end());
    col.intervals.push_back(std::move(ci));
  }
  for (size_t k = 0; k < out.critical.size(); ++k) {
    const CriticalValue& c = out.critical[k];
    ColumnCritical cc;
    std::tie(cc.lo, cc.hi) = bracket(c);
    cc.kinds = c.kinds;
    cc.degree = c.degree;
    cc.certified = c.evaluated && c.certified;
    cc.count = cc.certified ? c.count : -1;
    cc.reason = c.reason;
    const Gap &below = out.gaps[k], &above = out.gaps[k + 1];
    cc.count_below = below.done && below.certified ? below.count : -1;
    cc.count_above = above.done && above.certified ? above.count : -1;
    if (decreasing) std::swap(cc.count_below, cc.count_above);
    col.critical.push_back(std::move(cc));
  }
  if (decreasing) {
    std::reverse(col.intervals.begin(), col.intervals.end());
    std::reverse(col.critical.begin(), col.critical.end());
  }
  col.certified = out.certified;
  if (!out.certified) {
    for (const auto& g : out.gaps)
      if (!g.certified && col.failure.empty())
        col.failure = g.reasons.empty() ? "a gap is not certified" : "a gap is not certified: " + g.reasons.front();
    for (const CriticalValue* c : {&*out.low_end, &*out.high_end})
      if (!c->certified && col.failure.empty()) col.failure = "an end of the range is not certified: " + c->reason;
    for (const auto& c : out.critical)
      if (c.exact() && !c.certified && col.failure.empty())
        col.failure = "a rational critical value is not certified: " + c.reason;
    if (col.failure.empty()) col.failure = "not every value is decided";
  }
  col.ms = ms_since(t_all);
  out.timings_ms.total = col.ms;
  return col;
}

void write_column_json(json::Writer& w, const Column& col) {
  const std::string& v = col.variable;
  const Classification& c = col.c;
  w.begin_object();
  w.key("variable").value(v);
  w.key("L1").value(text(col.L1));
  w.key("from").value(text(col.from));
  w.key("to").value(text(col.to));
  w.key("method").value("critical-values");
  w.key("route").value(route_name(c.route));
  w.key("certified").value(col.certified);
  w.key("interrupted").value(c.interrupted);
  w.key("stopped_by_time").value(c.stopped_by_time);
  if (!col.failure.empty()) w.key("uncertified_reason").value(col.failure);
  w.key("intervals").begin_array();
  for (const auto& iv : col.intervals) {
    w.begin_object();
    w.key(v + "_low").value(text(iv.lo));
    w.key(v + "_high").value(text(iv.hi));
    w.key(v + "_low_included").value(iv.lo_included);
    w.key(v + "_high_included").value(iv.hi_included);
    w.key("count");
    if (iv.certified) w.value(iv.count);
    else w.raw("null");
    w.key("certified").value(iv.certified);
    w.key("count_holds_everywhere").value(iv.certified && iv.undecided.empty());
    w.key("undecided_at").begin_array();
    for (size_t k = 0; k < iv.undecided.size(); ++k) {
      w.begin_object();
      w.key(v + "_low").value(text(iv.undecided[k].first));
      w.key(v + "_high").value(text(iv.undecided[k].second));
      w.key("reason").value(iv.undecided_reasons[k]);
      w.end_object();
    }
    w.end_array();
    w.key("samples").begin_array();
    for (const auto& s : iv.samples) w.value(text(s));
    w.end_array();
    w.end_object();
  }
  w.end_array();
  w.key("critical_values").begin_array();
  for (const auto& cv : col.critical) {
    w.begin_object();
    w.key(v + "_low").value(text(cv.lo));
    w.key(v + "_high").value(text(cv.hi));
    w.key("degree").value(cv.degree);
    w.key("kinds").begin_array();
    for (const auto& k : cv.kinds) w.value(k);
    w.end_array();
    w.key("count_at_event");
    if (cv.certified) w.value(cv.count);
    else w.raw("null");
    w.key("certified_at_event").value(cv.certified);
    if (!cv.reason.empty()) w.key("reason_at_event").value(cv.reason);
    w.key("count_below");
    if (cv.count_below >= 0) w.value(cv.count_below);
    else w.raw("null");
    w.key("count_above");
    if (cv.count_above >= 0) w.value(cv.count_above);
    else w.raw("null");
    w.end_object();
  }
  w.end_array();
  w.key("max_count").value(col.max_count());
  w.key("cusp_polynomial").begin_object();
  w.key("field").value(c.field);
  w.key("variable").value(col.variable == "scale" ? std::string("1/scale")
                          : col.offset == 0        ? col.variable
                                                   : col.variable + " - (" + std::to_string(col.offset) + ")");
  w.key("degree_t1").value(c.q_degree_t1);
  w.key("degree_variable").value(c.q_degree_L1);
  w.key("primes").value(c.family.primes);
  w.key("exact_checks").value(c.family.checks);
  w.key("proved").value(c.proof.proved);
  w.key("proof").begin_object();
  w.key("slices").value(c.proof.slices);
  w.key("degree_bound").value(c.proof.L1_degree_bound);
  w.key("skipped_slices").value(c.proof.skipped);
  w.key("locus_factors").value(c.proof.locus_factors);
  w.key("equations_degree_bound").value(c.proof.equations_degree_bound);
  w.key("equations_slices").value(c.proof.equations_slices);
  if (!c.proof.proved) w.key("reason").value(c.proof.reason);
  w.end_object();
  w.end_object();
  w.key("critical_polynomials").begin_array();
  for (const auto& p : c.polynomials) {
    w.begin_object();
    w.key("kind").value(p.kind);
    w.key("meaning").value(p.meaning);
    w.key("degree").value(p.degree);
    w.key("norm_degree").value(p.norm_degree);
    w.key("roots_in_range").value(p.roots_in_range);
    w.end_object();
  }
  w.end_array();
  w.key("notes").begin_array();
  for (const auto& n : c.notes) w.value(n);
  if (c.mirror_values > 0)
    w.value(std::to_string(c.mirror_values) + " positive roots of the norms are the mirror platform's only");
  w.end_array();
  w.key("engine_calls").value(c.engine_calls);
  w.key("timings_ms").begin_object();
  w.key("family").number(c.timings_ms.family, 1);
  w.key("polynomials").number(c.timings_ms.polynomials, 1);
  w.key("roots").number(c.timings_ms.roots, 1);
  w.key("counts").number(c.timings_ms.counts, 1);
  w.key("total").number(col.ms, 1);
  w.end_object();
  w.end_object();
}

void write_column_text(std::string* out, const Column& col) {
  const std::string& v = col.variable;
  *out += "\nColumn at L1 = " + text(col.L1) + ", " + v + " in [" + text(col.from) + ", " + text(col.to) +
          "] (every value decided by critical values in " + v + "):\n";
  if (!col.c.proof.proved || col.intervals.empty()) {
    *out += "  not decided: " + col.failure + "\n";
    return;
  }
  for (const auto& iv : col.intervals) {
    const std::string where = iv.lo == iv.hi ? v + " = " + text(iv.lo)
                                             : v + " in " + (iv.lo_included ? "[" : "(") + text(iv.lo) + ", " +
                                                   text(iv.hi) + (iv.hi_included ? "]" : ")");
    *out += "  " + where + ": " + (iv.certified ? std::to_string(iv.count) + (iv.count == 1 ? " cusp" : " cusps")
                                                : std::string("not certified"));
    if (!iv.undecided.empty()) *out += " (" + std::to_string(iv.undecided.size()) + " single values undecided)";
    *out += "\n";
  }
  *out += "  critical values in range: " + std::to_string(col.critical.size()) +
          "; Q(t1, " + v + ") of degree " + std::to_string(col.c.q_degree_L1) + " in " + v + ", proved; " +
          (col.certified ? "certified" : "not certified: " + col.failure) + "\n";
}

}  // namespace family
}  // namespace cuspidal
