// The exact classification over L1 (issue 9), checked against independent routes: the slice
// engine just outside every transition's bracket (not at the gap samples the classification
// used), the sampled sweep at its own slices, the real roots of the interpolated Q(t1, c)
// against the engine's count at seeded random slices, and determinism in the thread count.
#include <catch2/catch.hpp>

#include <random>

#include "apps/analyses/batch/batch.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "apps/analyses/sweep/classification.hpp"
#include "elimination/exact_fiber.hpp"
#include "roots/real_roots.hpp"
#include "roots/univariate_kernel.hpp"

using namespace cuspidal;

namespace {

// The count of the classification at L1 = x (x inside a gap), or -1 when x is in a bracket.
int count_at(const Classification& c, const mpq_class& x) {
  for (const auto& gap : c.gaps)
    if (gap.lo < x && (!gap.hi || x < *gap.hi)) return gap.count;
  return -1;
}

void check_against_engine_and_samples(const Geometry& g, const Classification& c, const mpq_class& from,
                                      const mpq_class& to) {
  REQUIRE(c.certified);
  const SliceCounter engine = engine_counter(g, CuspOptions{});
  // Every critical value: the engine just outside its bracket (the bracket's own ends, points the
  // classification did not evaluate) counts what the gaps on either side say.
  // Beside an exact (rational) critical value: a point 1e-9 away inside each neighbouring gap.
  auto below_of = [&](size_t k) {
    const CriticalValue& cv = c.critical[k];
    return cv.lo < cv.hi ? cv.lo : mpq_class(cv.lo - std::min<mpq_class>(mpq_class(1, 1000000000), (cv.lo - c.gaps[k].lo) / 2));
  };
  auto above_of = [&](size_t k) {
    const CriticalValue& cv = c.critical[k];
    if (cv.lo < cv.hi) return cv.hi;
    const mpq_class room = c.gaps[k + 1].hi ? mpq_class((*c.gaps[k + 1].hi - cv.hi) / 2) : mpq_class(1);
    return mpq_class(cv.hi + std::min<mpq_class>(mpq_class(1, 1000000000), room));
  };
  for (size_t k = 0; k < c.critical.size(); ++k) {
    const CriticalValue& cv = c.critical[k];
    CAPTURE(sweep_number(cv.lo), sweep_number(cv.hi));
    if (cv.lo > from) {
      const SliceCount below = engine(below_of(k));
      REQUIRE(below.certified);
      CHECK(below.count == c.gaps[k].count);
    }
    if (cv.hi < to) {
      const SliceCount above = engine(above_of(k));
      REQUIRE(above.certified);
      CHECK(above.count == c.gaps[k + 1].count);
    }
  }
  for (const auto& t : c.transitions) {
    const CriticalValue& cv = c.critical[t.critical];
    CAPTURE(sweep_number(cv.lo), sweep_number(cv.hi));
    const SliceCount below = engine(below_of(t.critical)), above = engine(above_of(t.critical));
    REQUIRE(below.certified);
    REQUIRE(above.certified);
    CHECK(below.count == t.count_below);
    CHECK(above.count == t.count_above);
  }
  // The sampled route at its own grid (no interval proofs: only its certified slices).
  SweepOptions sopt;
  sopt.certify_intervals = false;
  sopt.threads = 2;
  SweepRequest req;
  req.L1 = sweep_grid(from, to, 13);
  const SweepResult s = sweep(req, engine, box_prover(g), sopt);
  for (const auto& slice : s.slices) {
    if (!slice.point.certified) continue;
    const int n = count_at(c, slice.point.at);
    if (n < 0) continue;
    CAPTURE(sweep_number(slice.point.at));
    CHECK(slice.point.count == n);
  }
}

std::string without_timings(std::string json) {
  const size_t k = json.find("\"threads\"");
  return k == std::string::npos ? json : json.substr(0, k);
}

}  // namespace

TEST_CASE("classification: zein2006b over [2, 40] agrees with the engine beside every transition and with the "
          "sampled route, for 1 and 2 threads") {
  const Geometry g = resolve_geometry("zein2006b");
  ClassificationOptions opt;
  opt.from = 2;
  opt.to = mpq_class(40);
  opt.threads = 1;
  const Classification one = classify_over_L1(g, opt, engine_counter(g, CuspOptions{}));
  CHECK(one.route == Route::Whitney);
  CHECK(!one.transitions.empty());
  check_against_engine_and_samples(g, one, 2, 40);
  opt.threads = 2;
  const Classification two = classify_over_L1(g, opt, engine_counter(g, CuspOptions{}));
  std::string a, b;
  write_classification_json(&a, one, g, "sweep", opt);
  write_classification_json(&b, two, g, "sweep", opt);
  CHECK(without_timings(a) == without_timings(b));
}

TEST_CASE("classification: zein2006 over [2, 3.5] finds the paper's 2 -> 4 -> 6 transitions inside the brackets "
          "the sampled bisection located") {
  const Geometry g = resolve_geometry("zein2006");
  ClassificationOptions opt;
  opt.from = 2;
  opt.to = mpq_class(7, 2);
  opt.threads = 2;
  const Classification c = classify_over_L1(g, opt, engine_counter(g, CuspOptions{}));
  check_against_engine_and_samples(g, c, 2, mpq_class(7, 2));
  REQUIRE(c.transitions.size() == 2);
  // docs/sweep.md, from the sampled route: [2.26168254235, 2.2616825425] and [2.9751107988, 2.97511079894].
  const CriticalValue& a = c.critical[c.transitions[0].critical];
  const CriticalValue& b = c.critical[c.transitions[1].critical];
  CHECK(a.lo > mpq_class(226168254235, 100000000000));
  CHECK(a.hi < mpq_class(22616825425, 10000000000));
  CHECK(b.lo > mpq_class(29751107988, 10000000000));
  CHECK(b.hi < mpq_class(297511079894, 100000000000));
  CHECK(c.transitions[0].count_below == 2);
  CHECK(c.transitions[0].count_above == 4);
  CHECK(c.transitions[1].count_above == 6);
}

TEST_CASE("classification: the real roots of the interpolated Q(t1, c) are the engine's cusps at seeded random "
          "slices") {
  for (const char* name : {"zein2006", "zein2006b"}) {
    const Geometry g = resolve_geometry(name);
    const Route route = g.flat_platform() ? Route::Whitney : Route::Paper;
    const CuspFamily fam = cusp_family(g, route, 2);
    std::mt19937 rng(20261216);
    for (int k = 0; k < 4; ++k) {
      const mpq_class c(long(rng() % 3900) + 100, long(rng() % 90) + 11);  // about (0.1, 36), odd denominators
      CAPTURE(name, sweep_number(c));
      KRoots roots(KPolynomial(homogeneous_fiber(fam.Q, c.get_num(), c.get_den()), fam.equations.field));
      REQUIRE(roots.isolate(128));
      int real = 0;
      for (bool r : roots.real()) real += r;
      const CuspReport rep = compute_cusps(g, c, sweep_number(c), CuspOptions{});
      REQUIRE(rep.certified);
      CHECK(real == rep.count());
      CHECK(rep.q_degree == fam.Q.deg2());
    }
  }
}

TEST_CASE("classification: zein2006b stretches proved by the interval box solver have the classification's count") {
  const Geometry g = resolve_geometry("zein2006b");
  ClassificationOptions opt;
  opt.from = 2;
  opt.to = mpq_class(40);
  opt.threads = 2;
  const Classification c = classify_over_L1(g, opt, engine_counter(g, CuspOptions{}));
  REQUIRE(c.certified);
  // The prover's box limit decides, not the clock (its time caps are only a safety net).
  BoxProverOptions bopt;
  bopt.max_boxes = 100000;
  bopt.max_call_ms = 600000;
  const IntervalProver prover = box_prover(g, bopt);
  int proved = 0;
  for (const auto& iv : c.intervals) {
    if (!iv.hi || *iv.hi - iv.lo < mpq_class(1, 2)) continue;
    const mpq_class mid = shortest_decimal_between(iv.lo, *iv.hi);
    const mpq_class lo = mid, hi = mid + mpq_class(1, 8);
    if (hi >= *iv.hi) continue;
    const PieceProof p = prover(lo, hi, 600000);
    CAPTURE(sweep_number(lo), sweep_number(hi), p.detail);
    if (p.status != PieceProof::kProved) continue;
    ++proved;
    CHECK(p.count == iv.count);
  }
  CHECK(proved >= 2);
}

TEST_CASE("classification: a seeded random design agrees with the engine beside every critical value") {
  const auto gen = batch::generate_geometries(1, 11);
  std::string spec;
  for (const auto& t : gen[0].text) spec += (spec.empty() ? "" : ",") + t;
  CAPTURE(spec);
  const Geometry g = resolve_geometry(spec);
  ClassificationOptions opt;
  opt.from = 8;
  opt.to = mpq_class(14);
  opt.threads = 2;
  const Classification c = classify_over_L1(g, opt, engine_counter(g, CuspOptions{}));
  check_against_engine_and_samples(g, c, 8, 14);
}

TEST_CASE("classification: a base similar to the platform (special lines divided out, square-free Q) agrees with the "
          "engine beside every critical value and with the sampled route") {
  for (const char* spec : {"20,64/5,48/5,5,3,4", "12,6,8,6,5,5"}) {
    CAPTURE(spec);
    const Geometry g = resolve_geometry(spec);
    ClassificationOptions opt;
    opt.from = 2;
    opt.to = mpq_class(30);
    opt.threads = 2;
    const Classification c = classify_over_L1(g, opt, engine_counter(g, CuspOptions{}));
    CHECK(c.failure.empty());
    CHECK(c.family.squarefree_reduced);
    check_against_engine_and_samples(g, c, 2, 30);
  }
}

TEST_CASE("classification: a congruent design (a special line contracted to a point) claims nothing and says why") {
  const Geometry g = resolve_geometry("5,16/5,12/5,5,3,4");
  ClassificationOptions opt;
  const Classification c = classify_over_L1(g, opt, engine_counter(g, CuspOptions{}));
  CHECK_FALSE(c.certified);
  CHECK_FALSE(c.failure.empty());
  CHECK(c.intervals.empty());
}

TEST_CASE("classification: a collinear base with a flat platform has its exact events where an aligned (rank-0) cusp "
          "point loses a leg, and agrees with the engine beside every critical value") {
  const Geometry g = resolve_geometry("12,5,0,6,4,2");
  ClassificationOptions opt;
  opt.from = 2;
  opt.to = mpq_class(30);
  opt.at_events = true;
  const Classification c = classify_over_L1(g, opt, engine_counter(g, CuspOptions{}));
  REQUIRE(c.failure.empty());
  // L2 = |+-L1 +- d1 - a2| = 0 or L3 = |+-L1 +- p - a3x| = 0 with d1 = 6, p = 2: L1 = 3, 6, 7, 18.
  std::vector<mpq_class> expected = {3, 6, 7, 18}, found;
  for (const auto& cv : c.critical) {
    if (std::find(cv.kinds.begin(), cv.kinds.end(), "aligned-leg-zero") == cv.kinds.end()) continue;
    REQUIRE(cv.lo == cv.hi);
    found.push_back(cv.lo);
    // There one aligned configuration has a zero leg and is not a cusp: one less than around it.
    CHECK(cv.certified);
    CHECK(cv.count == count_at(c, cv.lo - mpq_class(1, 1000)) - 1);
  }
  CHECK(found == expected);
  check_against_engine_and_samples(g, c, 2, 30);
}
