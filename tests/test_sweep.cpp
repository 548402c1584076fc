// `cuspidal sweep` (issue 4): the sweep algorithm on planted count functions (transitions,
// hidden transitions, non-generic slices, interruption, determinism across thread counts), then
// the real engine on the paper's slices of zein2006 and on zein2006b, each located transition
// re-checked by the engine itself just below and just above it.
#include <catch2/catch.hpp>
#include <flint/flint.h>

#include <atomic>
#include <mutex>
#include <thread>

#include "apps/analyses/engine/cusp_engine.hpp"
#include "apps/analyses/sweep/sweep.hpp"
#include "apps/analyses/sweep/sweep_output.hpp"
#include "roots/box_cusps.hpp"

#include "test_geometries.hpp"

using namespace cuspidal;

namespace {

using cuspidal_test::geometry;
using cuspidal_test::kZein2006;
using cuspidal_test::kZein2006b;

mpq_class Q(const std::string& s) { return parse_exact_number(s, "test"); }

SweepRequest request(const std::vector<std::string>& L1) {
  SweepRequest r;
  for (const auto& s : L1) r.L1.push_back(Q(s));
  return r;
}

// A planted count function: `steps` are (threshold, count above it); exact comparisons.
struct Planted {
  int base = 0;
  std::vector<std::pair<mpq_class, int>> steps;  // increasing thresholds
  std::vector<mpq_class> uncertified_at;         // the engine "cannot certify" exactly here
  mutable std::atomic<long> calls{0};
  int operator()(const mpq_class& L) const {
    int c = base;
    for (const auto& s : steps)
      if (L > s.first) c = s.second;
    return c;
  }
  SliceCounter counter() const {
    return [this](const mpq_class& L) {
      ++calls;
      SliceCount c;
      c.count = (*this)(L);
      c.certified = std::find(uncertified_at.begin(), uncertified_at.end(), L) == uncertified_at.end();
      if (!c.certified) c.reasons.push_back("planted: not generic");
      return c;
    };
  }
  // Proves [lo, hi] when no threshold lies in it (and the piece is not wider than max_width).
  IntervalProver prover(const mpq_class& max_width = 1000) const {
    return [this, max_width](const mpq_class& lo, const mpq_class& hi, double) {
      PieceProof p;
      for (const auto& s : steps)
        if (lo <= s.first && s.first <= hi) {
          p.status = PieceProof::kIncomplete;
          p.detail = "planted: a transition inside";
          return p;
        }
      if (hi - lo > max_width) {
        p.status = PieceProof::kIncomplete;
        p.detail = "planted: too wide";
        return p;
      }
      p.status = PieceProof::kProved;
      p.count = (*this)(lo);
      return p;
    };
  }
};

IntervalProver no_prover() {
  return [](const mpq_class&, const mpq_class&, double) {
    PieceProof p;
    p.status = PieceProof::kUnavailable;
    p.detail = "no prover";
    return p;
  };
}

std::string json_without_timings(const SweepResult& r, const Geometry& g) {
  SweepOutputInfo info;
  info.geometry = &g;
  info.rel_tol = "1e-10";
  std::string s;
  write_sweep_json(&s, r, info, false);
  return s;
}

void check_brackets(const SweepResult& r, const mpq_class& tol) {
  for (const auto& t : r.transitions) {
    CHECK(t.located);
    CHECK(t.lo < t.hi);
    CHECK(t.hi - t.lo <= tol * t.lo);
  }
}

}  // namespace

TEST_CASE("sweep grids are exact", "[sweep]") {
  const auto g = sweep_grid(Q("0.05"), Q("40"), 5);
  REQUIRE(g.size() == 5);
  CHECK(g[0] == Q("0.05"));
  CHECK(g[1] == Q("10.0375"));
  CHECK(g[4] == Q("40"));
  const auto h = sweep_grid(Q("1"), Q("2"), 4);
  CHECK(h[1] == mpq_class(4, 3));
  CHECK(sweep_number(h[1]) == "4/3");
  CHECK(sweep_number(g[1]) == "10.0375");
  const auto s = sweep_grid_step(Q("1"), Q("2"), Q("0.3"), 100);
  REQUIRE(s.size() == 5);  // 1, 1.3, 1.6, 1.9, and 2 appended
  CHECK(s[3] == Q("1.9"));
  CHECK(s[4] == Q("2"));
  CHECK(sweep_grid_step(Q("1"), Q("2"), Q("0.5"), 100).size() == 3);
  CHECK_THROWS_AS(sweep_grid_step(Q("1"), Q("2"), Q("1/1000"), 100), InputError);
}

TEST_CASE("sweep locates planted transitions to the tolerance", "[sweep]") {
  const Geometry g = geometry(kZein2006);
  Planted p;
  p.base = 0;
  // sqrt(2) is irrational: take a rational just above it; 27 is hit by the bisection exactly?
  p.steps = {{Q("1.41421356237309504880"), 2}, {Q("26.7863808712"), 8}, {Q("28.25786520"), 6}};
  SweepOptions o;
  o.certify_intervals = false;
  const SweepResult r = sweep(request({"1", "2", "26", "27", "29"}), p.counter(), no_prover(), o);
  REQUIRE(r.transitions.size() == 3);
  check_brackets(r, o.rel_tol);
  for (size_t i = 0; i < r.transitions.size(); ++i) {
    const auto& t = r.transitions[i];
    CHECK(t.lo <= p.steps[i].first);
    CHECK(p.steps[i].first < t.hi);
    CHECK(t.count_below == p(t.lo));
    CHECK(t.count_above == p(t.hi));
    CHECK(t.certified);
  }
  // Samples are decimals (the bisection picks the shortest decimal near the midpoint).
  for (const auto& s : r.samples) CHECK(sweep_number(s.at).find('/') == std::string::npos);
  REQUIRE(r.intervals.size() == 4);
  for (const auto& iv : r.intervals) {
    CHECK_FALSE(iv.certified);
    CHECK(iv.method == "sampled");
  }
}

TEST_CASE("sweep: two transitions inside one bracket are both located", "[sweep]") {
  const Geometry g = geometry(kZein2006);
  Planted p;
  p.base = 2;
  p.steps = {{Q("3.3"), 4}, {Q("3.31"), 6}};  // 2 -> 4 -> 6 between the samples 3 and 4
  SweepOptions o;
  o.certify_intervals = false;
  const SweepResult r = sweep(request({"3", "4"}), p.counter(), no_prover(), o);
  REQUIRE(r.transitions.size() == 2);
  check_brackets(r, o.rel_tol);
  CHECK(r.transitions[0].count_below == 2);
  CHECK(r.transitions[0].count_above == 4);
  CHECK(r.transitions[1].count_below == 4);
  CHECK(r.transitions[1].count_above == 6);
}

TEST_CASE("sweep proves intervals and finds a transition pair the samples miss", "[sweep]") {
  const Geometry g = geometry(kZein2006);
  Planted p;
  p.base = 6;
  // 8 cusps on (a, b] only; a and b are not short decimals, so no bisection point lands on them.
  p.steps = {{Q("5.1") + mpq_class(1, 70000), 8}, {Q("5.2") + mpq_class(1, 70000), 6}};
  SweepOptions o;
  const SweepResult r = sweep(request({"4", "6"}), p.counter(), p.prover(), o);
  // The samples 4 and 6 both have 6; the prover refuses pieces with a transition inside, the
  // refinement points expose the 8.
  REQUIRE(r.transitions.size() == 2);
  check_brackets(r, o.rel_tol);
  CHECK(r.transitions[0].count_below == 6);
  CHECK(r.transitions[0].count_above == 8);
  CHECK(r.transitions[1].count_above == 6);
  REQUIRE(r.intervals.size() == 3);
  for (const auto& iv : r.intervals) {
    INFO(sweep_number(iv.lo) << " .. " << sweep_number(iv.hi));
    CHECK(iv.certified);
    CHECK(iv.method == "box-krawczyk");
  }
  CHECK(r.intervals[0].lo == 4);
  CHECK(r.intervals[2].hi == 6);
  CHECK(r.intervals[1].count == 8);
}

TEST_CASE("sweep: a prover that disagrees leaves the interval uncertified", "[sweep]") {
  const Geometry g = geometry(kZein2006);
  Planted p;
  p.base = 6;
  IntervalProver liar = [](const mpq_class&, const mpq_class&, double) {
    PieceProof q;
    q.status = PieceProof::kProved;
    q.count = 4;
    return q;
  };
  const SweepResult r = sweep(request({"10", "11"}), p.counter(), liar, SweepOptions{});
  REQUIRE(r.intervals.size() == 1);
  CHECK_FALSE(r.intervals[0].certified);
  REQUIRE(r.intervals[0].pieces.size() == 1);
  CHECK(r.intervals[0].pieces[0].box_count == 4);
  CHECK_FALSE(r.notes.empty());
}

TEST_CASE("sweep steps around a slice the engine cannot certify", "[sweep]") {
  const Geometry g = geometry(kZein2006);
  Planted p;
  p.base = 4;
  p.steps = {{Q("3"), 6}};  // the slice 3 itself is "on the transition"
  p.uncertified_at = {Q("3")};
  SweepOptions o;
  o.certify_intervals = false;
  o.box_fallback = false;
  const SweepResult r = sweep(request({"2", "3", "4"}), p.counter(), no_prover(), o);
  REQUIRE(r.slices.size() == 3);
  const SweepSlice& s = r.slices[1];
  CHECK(s.L1 == 3);
  CHECK(s.point.perturbed);
  CHECK(s.point.certified);
  CHECK(s.point.at == Q("3.000000000003"));  // 3 + 3/10^12
  CHECK(s.point.count == 6);
  CHECK(s.point.requested_reasons.size() == 1);
  // The transition is between 2 and the perturbed point, never at an uncertified count.
  REQUIRE(r.transitions.size() == 1);
  CHECK(r.transitions[0].certified);
  CHECK(r.transitions[0].hi <= s.point.at);
  std::string js = json_without_timings(r, g);
  CHECK(js.find("\"evaluated_L1\": \"3.000000000003\"") != std::string::npos);

  // With a prover, the exact slice is decided by the box solver instead.
  o.box_fallback = true;
  const SweepResult rb = sweep(request({"2", "3", "4"}), p.counter(), p.prover(), o);
  CHECK(rb.slices[1].point.perturbed);  // the planted prover refuses [3, 3] (a threshold in it)
  CHECK(rb.slices[1].point.certified_by == "engine");
  Planted q;
  q.base = 6;
  q.uncertified_at = {Q("3")};
  const SweepResult rq = sweep(request({"2", "3", "4"}), q.counter(), q.prover(), o);
  CHECK(rq.slices[1].point.certified_by == "box-krawczyk");
  CHECK(rq.slices[1].point.at == 3);
  CHECK(rq.slices[1].point.certified);
}

TEST_CASE("sweep output does not depend on the number of threads", "[sweep]") {
  const Geometry g = geometry(kZein2006);
  Planted p;
  p.base = 0;
  p.steps = {{Q("0.14842984774"), 2}, {Q("2.2616825424"), 4}, {Q("2.975110799"), 6}, {Q("26.78638087"), 8},
             {Q("28.257865208"), 6}, {Q("30.946914034"), 4}};
  SweepRequest req;
  req.L1 = sweep_grid(Q("0.05"), Q("40"), 37);
  SweepOptions o;
  o.threads = 1;
  const std::string one = json_without_timings(sweep(req, p.counter(), p.prover(Q("3")), o), g);
  o.threads = 4;
  const std::string four = json_without_timings(sweep(req, p.counter(), p.prover(Q("3")), o), g);
  CHECK(one == four);
  CHECK(one.find("\"interrupted\": false") != std::string::npos);
}

TEST_CASE("sweep stops cleanly when asked to and reports what was done", "[sweep]") {
  const Geometry g = geometry(kZein2006);
  Planted p;
  p.base = 2;
  p.steps = {{Q("5.5"), 4}};
  std::atomic<bool> stop{false};
  std::atomic<int> calls{0};
  SliceCounter c = [&](const mpq_class& L) {
    if (++calls >= 6) stop = true;
    SliceCount s;
    s.count = p(L);
    s.certified = true;
    return s;
  };
  SweepRequest req;
  req.L1 = sweep_grid(Q("1"), Q("10"), 10);
  SweepOptions o;
  o.stop = &stop;
  o.threads = 2;
  const SweepResult r = sweep(req, c, no_prover(), o);
  CHECK(r.interrupted);
  int done = 0;
  for (const auto& s : r.slices) done += s.done;
  CHECK(done >= 5);
  CHECK(done < 10);
  const std::string js = json_without_timings(r, g);
  CHECK(js.find("\"interrupted\": true") != std::string::npos);
}

TEST_CASE("the engine is thread-safe: concurrent slices give the sequential reports", "[sweep]") {
  const Geometry g = geometry(kZein2006);
  const std::vector<std::string> L = {"2.8", "14.98", "27", "31"};
  auto text = [&](const std::string& s) {
    const CuspReport r = compute_cusps(g, Q(s), s, CuspOptions{});
    std::string out = std::to_string(r.certified) + ":" + std::to_string(r.count());
    auto f = [&](const Arb& x) { return format_value(x, r.digits); };
    for (const auto& c : r.cusps) out += "|" + f(c.theta1) + "," + f(c.alpha) + "," + f(c.L2) + "," + f(c.L3);
    return out;
  };
  std::vector<std::string> seq;
  for (const auto& s : L) seq.push_back(text(s));
  std::vector<std::string> par(L.size());
  std::vector<std::thread> th;
  for (size_t i = 0; i < L.size(); ++i)
    th.emplace_back([&, i] {
      par[i] = text(L[i]);
      flint_cleanup();  // this thread's FLINT/Arb caches
    });
  for (auto& t : th) t.join();
  CHECK(seq == par);
}

// The paper (Sec. V, Fig. 4): 0 cusps at 0.05, 2 at 2, 4 at 2.8, 6 at 6..26, 8 near 27, 6 at 29,
// 4 at 31 and beyond. The engine agrees at every one of these slices; the transitions between them
// are located and each bracket is re-checked by direct engine calls at its two ends.
TEST_CASE("zein2006 over L1 in 0.05..40: the paper's slices and the located transitions", "[sweep][engine]") {
  const Geometry g = geometry(kZein2006);
  const std::vector<std::pair<std::string, int>> paper = {
      {"0.05", 0}, {"2", 2},   {"2.8", 4}, {"6", 6},  {"8", 6},  {"10", 6}, {"12", 6}, {"14", 6}, {"16", 6},
      {"18", 6},   {"20", 6},  {"24", 6},  {"26", 6}, {"27", 8}, {"29", 6}, {"31", 4}, {"40", 4}};
  // Not in the paper: a short window of 8 cusps inside (29, 31), found by the 1000-slice sweep
  // and confirmed by Whitney's route and by the box solver (docs/sweep.md).
  std::vector<std::pair<std::string, int>> slices = paper;
  slices.insert(slices.begin() + 15, {"30.76", 8});
  SweepRequest req;
  for (const auto& p : slices) req.L1.push_back(Q(p.first));
  SweepOptions o;
  o.threads = 2;
  o.certify_intervals = false;  // interval proofs: see the box test below and docs/sweep.md
  const SweepResult r = sweep(req, engine_counter(g, CuspOptions{}), no_prover(), o);
  REQUIRE(r.slices.size() == slices.size());
  for (size_t i = 0; i < slices.size(); ++i) {
    INFO("L1 = " << slices[i].first);
    CHECK(sweep_number(r.slices[i].L1) == slices[i].first);
    CHECK(r.slices[i].point.certified);
    CHECK_FALSE(r.slices[i].point.perturbed);
    CHECK(r.slices[i].point.count == slices[i].second);
  }
  // 0 -> 2 -> 4 -> 6 -> 8 -> 6 -> 8 -> 6 -> 4, at these L1 (found by this engine; docs/sweep.md).
  const std::vector<std::tuple<std::string, int, int>> expected = {
      {"0.1484298477", 0, 2}, {"2.261682542", 2, 4},  {"2.975110799", 4, 6},  {"26.78638087", 6, 8},
      {"28.25786521", 8, 6},  {"30.74037502", 6, 8},  {"30.77926171", 8, 6},  {"30.94691403", 6, 4}};
  REQUIRE(r.transitions.size() == expected.size());
  check_brackets(r, o.rel_tol);
  for (size_t i = 0; i < expected.size(); ++i) {
    const auto& t = r.transitions[i];
    INFO("transition " << sweep_number(t.lo) << " .. " << sweep_number(t.hi));
    CHECK(t.certified);
    CHECK(t.count_below == std::get<1>(expected[i]));
    CHECK(t.count_above == std::get<2>(expected[i]));
    const double at = Q(std::get<0>(expected[i])).get_d();
    CHECK(std::abs(t.lo.get_d() - at) < 1e-8 * at);
    // The engine's own counts at the two ends of the bracket.
    const CuspReport below = compute_cusps(g, t.lo, sweep_number(t.lo), CuspOptions{});
    const CuspReport above = compute_cusps(g, t.hi, sweep_number(t.hi), CuspOptions{});
    CHECK(below.certified);
    CHECK(above.certified);
    CHECK(below.count() == t.count_below);
    CHECK(above.count() == t.count_above);
  }
}

TEST_CASE("zein2006b over L1 in 5..40: a constant count", "[sweep][engine]") {
  const Geometry g = geometry(kZein2006b);
  SweepRequest req;
  req.L1 = sweep_grid(Q("5"), Q("40"), 8);
  req.L1.push_back(Q("20.5"));
  SweepOptions o;
  o.threads = 2;
  o.certify_intervals = false;
  const SweepResult r = sweep(req, engine_counter(g, CuspOptions{}), box_prover(g), o);
  REQUIRE(r.slices.size() == 9);
  for (const auto& s : r.slices) {
    INFO("L1 = " << sweep_number(s.L1));
    CHECK(s.point.certified);
    CHECK(s.point.count == 4);
  }
  CHECK(r.transitions.empty());
  REQUIRE(r.intervals.size() == 1);
  CHECK(r.intervals[0].count == 4);
}

// The interval proof with the real box solver on a short stretch (the solver proves pieces of
// width about 1e-3 at this L1; docs/sweep.md has the figures).
TEST_CASE("zein2006: the box solver proves a stretch of constant count", "[sweep][box]") {
  const Geometry g = geometry(kZein2006);
  SweepOptions o;
  o.threads = 2;
  o.certify_budget_ms = 60000;
  const SweepResult r = sweep(request({"10", "10.002"}), engine_counter(g, CuspOptions{}), box_prover(g), o);
  REQUIRE(r.intervals.size() == 1);
  CHECK(r.intervals[0].count == 6);
  CHECK(r.intervals[0].certified);
  CHECK(r.intervals[0].method == "box-krawczyk");
  CHECK(r.transitions.empty());
}

// A blind spot of sampling: between L1 = 10.9056632 and 10.9056666 zein2006 has 8 cusps (a pair
// born and dying within 3.4e-6), with 6 on both sides. Two samples 0.2 apart both say 6; the
// transition-free proof fails on the piece, points at the event, and the engine's count there
// exposes the hidden window, which bisection then locates.
TEST_CASE("zein2006: a hidden 8-cusp window narrower than the samples is found", "[sweep][box]") {
  const Geometry g = geometry(kZein2006);
  SweepOptions o;
  o.threads = 2;
  // The discovery comes from the first proof attempt; the budget is wall-clock time, so it is
  // generous enough for a loaded 2-core machine: a pass needs about 13 s of CPU (issue 9
  // replaces these proofs by exact critical values).
  o.certify_budget_ms = 30000;
  const SweepResult r = sweep(request({"10.8", "11"}), engine_counter(g, CuspOptions{}), box_prover(g), o);
  REQUIRE(r.transitions.size() == 2);
  CHECK(r.transitions[0].count_below == 6);
  CHECK(r.transitions[0].count_above == 8);
  CHECK(r.transitions[1].count_below == 8);
  CHECK(r.transitions[1].count_above == 6);
  CHECK(r.transitions[0].hi < mpq_class("109056633/10000000"));
  CHECK(r.transitions[1].lo > mpq_class("109056665/10000000"));
}
