// Certified means never contradicted (issue 24): every claim of the classification over L1
// (`cuspidal design`) is checked against the slice engine (`cuspidal cusps`) at points the
// classification did not use: two interior points of every interval, both ends of every interval
// that includes them (the ends of every transition's bracket), and every rational critical value,
// whose count is the one of the interval that claims it. Over the whole special-design catalogue,
// on two L1 ranges, and on seeded designs 10^-9 ... 10^-3 away from it; --threads 1 and 2 give the
// same output. Nothing here compares with numbers copied from the program's output.
#include <catch2/catch.hpp>

#include <random>

#include "algebra/stop.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "apps/analyses/sweep/classification.hpp"
#include "kinematics/scaled_slice.hpp"
#include "classification_probes.hpp"
#include "special_catalogue.hpp"

using namespace cuspidal;
using namespace cuspidal_test;

namespace {

struct Tally {
  long compared = 0, engine_uncertified = 0;
};

// The engine at x against the claim there (when the classification claims x and the engine
// certifies its count).
void compare_at(const Geometry& g, const Classification& c, const mpq_class& x, Tally* tally) {
  const int claimed = claimed_count(c, x);
  if (claimed < 0) return;
  const AdmissibleL1 window = admissible_L1(g);
  if (x < window.lo || x > window.hi || x <= 0) return;
  const CuspReport r = compute_cusps(g, x, exact_string(x), CuspOptions{});
  if (!r.certified) {
    ++tally->engine_uncertified;
    return;
  }
  CAPTURE(sweep_number(x));
  CHECK(r.count() == claimed);
  ++tally->compared;
}

Tally check_consistency(const Geometry& g, const Classification& c) {
  Tally tally;
  if (!c.failure.empty()) {
    // Nothing claimed, and said why.
    CHECK_FALSE(c.certified);
    CHECK(c.intervals.empty());
    return tally;
  }
  for (const auto& iv : c.intervals) {
    // An interval certified with a count, or an uncertified one with its reasons.
    if (!iv.certified) {
      bool has_reason = false;
      for (size_t k : iv.gaps) has_reason = has_reason || !c.gaps[k].reasons.empty();
      CHECK(has_reason);
      continue;
    }
    CHECK(iv.count >= 0);
    for (const auto& x : probe_points(c, iv)) compare_at(g, c, x, &tally);
  }
  for (const auto& cv : c.critical) {
    if (cv.exact()) compare_at(g, c, cv.lo, &tally);
    // Every critical value has its own count or a reason why not.
    if (!cv.certified) CHECK_FALSE(cv.reason.empty());
  }
  // Consecutive intervals never claim the same point.
  for (size_t k = 1; k < c.intervals.size(); ++k) {
    const ClassInterval &a = c.intervals[k - 1], &b = c.intervals[k];
    REQUIRE(a.hi);
    CHECK(*a.hi <= b.lo);
    if (*a.hi == b.lo) CHECK_FALSE((a.hi_included && b.lo_included));
  }
  return tally;
}

std::string without_timings(std::string json) {
  const size_t k = json.find("\"threads\"");
  return k == std::string::npos ? json : json.substr(0, k);
}

Classification classify(const Geometry& g, const mpq_class& from, std::optional<mpq_class> to, int threads,
                        double timeout_s = 0) {
  ClassificationOptions opt;
  opt.from = from;
  opt.to = to;
  opt.threads = threads;
  opt.timeout_s = timeout_s;
  return classify_over_L1(g, opt, engine_counter(g, CuspOptions{}));
}

std::string json_of(const Classification& c, const Geometry& g, const mpq_class& from, std::optional<mpq_class> to) {
  ClassificationOptions opt;
  opt.from = from;
  opt.to = to;
  std::string s;
  write_classification_json(&s, c, g, "design", opt);
  return without_timings(s);
}

}  // namespace

TEST_CASE("design consistency: the isosceles 12,6,8,6,5,5 counts 1 cusp at L1 = 15 and 18 (a cusp reaching a zero leg), "
          "as the slice engine does, and its neighbours 2", "[design]") {
  const Geometry g = resolve_geometry("12,6,8,6,5,5");
  const Classification c = classify(g, 0, std::nullopt, 2);
  REQUIRE(c.failure.empty());
  for (int x : {15, 18}) {
    const CuspReport at = compute_cusps(g, x, std::to_string(x), CuspOptions{});
    REQUIRE(at.certified);
    CHECK(claimed_count(c, x) == at.count());
    for (const char* beside : {"-1/10", "1/10"}) {
      const mpq_class y = mpq_class(x) + mpq_class(beside);
      const CuspReport r = compute_cusps(g, y, exact_string(y), CuspOptions{});
      REQUIRE(r.certified);
      CHECK(claimed_count(c, y) == r.count());
      CHECK(r.count() != at.count());  // the event's own count differs: it must be an interval of its own
    }
  }
  const Tally t = check_consistency(g, c);
  CHECK(t.compared > 10);
}

TEST_CASE("design consistency: every class of the special-design catalogue over (0, inf), every interval and every "
          "rational critical value against the slice engine", "[design][catalogue]") {
  Tally all;
  for (const auto& d : kCatalogue) {
    CAPTURE(d.spec);
    const Geometry g = resolve_geometry(d.spec);
    const Classification c = classify(g, 0, std::nullopt, 2);
    if (d.kind == SpecialClass::Congruent) {
      // All its cusps lie on removed factors and on the line alpha = pi: nothing claimed, and why.
      CHECK_FALSE(c.failure.empty());
    }
    const Tally t = check_consistency(g, c);
    all.compared += t.compared;
    all.engine_uncertified += t.engine_uncertified;
  }
  CAPTURE(all.compared, all.engine_uncertified);
  CHECK(all.compared > 400);
}

TEST_CASE("design consistency: the catalogue on the range [2, 30] (ends at a critical value and not), and --threads 1 "
          "and 2 give the same output", "[design][catalogue]") {
  for (size_t i = 0; i < std::size(kCatalogue); i += 3) {
    const auto& d = kCatalogue[i];
    CAPTURE(d.spec);
    const Geometry g = resolve_geometry(d.spec);
    const Classification one = classify(g, 2, mpq_class(30), 1), two = classify(g, 2, mpq_class(30), 2);
    CHECK(json_of(one, g, 2, mpq_class(30)) == json_of(two, g, 2, mpq_class(30)));
    check_consistency(g, two);
  }
}

TEST_CASE("design consistency: seeded designs 1e-9 to 1e-3 away from the catalogue", "[design][catalogue]") {
  std::mt19937 rng(24);
  Tally all;
  for (int n = 0; n < 5; ++n) {
    const auto& d = kCatalogue[rng() % std::size(kCatalogue)];
    const int e = 3 + int(rng() % 7);        // 10^-3 ... 10^-9
    const int coordinate = int(rng() % 6);   // which of a2, a3x, a3y, d1, d2, d3
    Geometry base = resolve_geometry(d.spec);
    GeometryInput in = base.input();
    mpz_class ten;
    mpz_ui_pow_ui(ten.get_mpz_t(), 10, e);
    const mpq_class moved = parse_exact_number(in.text[coordinate], "test") + mpq_class(1) / ten;
    in.text[coordinate] = moved.get_str();
    CAPTURE(d.spec, coordinate, e);
    std::optional<Geometry> moved_design;
    try {
      moved_design = Geometry::from_strings(in);
    } catch (const InputError&) {
      continue;  // e.g. a platform pushed past flat
    }
    const Geometry& g = *moved_design;
    // A time budget keeps the test bounded; what it stops is undecided, never claimed.
    const Classification c = classify(g, 2, mpq_class(20), 2, 25);
    if (c.stopped_by_time) CHECK_FALSE(c.certified);
    const Tally t = check_consistency(g, c);
    all.compared += t.compared;
  }
  CHECK(all.compared > 20);
}

TEST_CASE("design consistency: a slice engine that throws in a worker thread gives an uncertified gap with the reason, "
          "the same for 1 and 2 threads (no abort)", "[design]") {
  const Geometry g = resolve_geometry("12,6,8,6,5,5");
  const SliceCounter engine = engine_counter(g, CuspOptions{});
  // Refuses every L1 in (7, 14), as the engine refuses a slice outside its input limits.
  const SliceCounter refusing = [&](const mpq_class& L1) {
    if (L1 > 7 && L1 < 14) throw InputError("L1", "refused by the test");
    return engine(L1);
  };
  std::string first;
  for (int threads : {1, 2}) {
    ClassificationOptions opt;
    opt.threads = threads;
    const Classification c = classify_over_L1(g, opt, refusing);
    REQUIRE(c.failure.empty());
    CHECK_FALSE(c.certified);
    bool refused = false;
    for (const auto& gap : c.gaps)
      for (const auto& r : gap.reasons) refused = refused || r.find("refused by the test") != std::string::npos;
    CHECK(refused);
    const std::string j = json_of(c, g, 0, std::nullopt);
    if (threads == 1) first = j;
    else CHECK(j == first);
  }
}

TEST_CASE("design consistency: a time limit stops the run and says what is undecided, never a claim beyond it",
          "[design]") {
  const Geometry g = resolve_geometry("zein2006");
  const Classification c = classify(g, 0, std::nullopt, 1, 0.5);
  CHECK(c.stopped_by_time);
  CHECK_FALSE(c.certified);
  check_consistency(g, c);
}

TEST_CASE("design consistency: a gap outside the L1 the engine accepts (lengths within 10^12) is uncertified with the "
          "reason, never refused as bad input", "[design]") {
  const Geometry g = resolve_geometry("12,6,8,6,5,5");
  const AdmissibleL1 window = admissible_L1(g);
  CHECK(window.hi == mpq_class(5) * mpq_class("1000000000000"));
  CHECK(window.lo == mpq_class(12) / mpq_class("1000000000000"));
  for (int threads : {1, 2}) {
    const Classification c = classify(g, window.hi + 1, mpq_class(window.hi * 2), threads);
    REQUIRE(c.failure.empty());
    REQUIRE(c.gaps.size() == 1);
    CHECK_FALSE(c.gaps[0].certified);
    REQUIRE_FALSE(c.gaps[0].reasons.empty());
    CHECK(c.gaps[0].reasons[0].find("outside the L1 the slice engine accepts") != std::string::npos);
    // Just below the window's top the gap is counted, at a point inside the window.
    const Classification inside = classify(g, window.hi / 2, mpq_class(window.hi * 2), threads);
    REQUIRE(inside.gaps.size() == 1);
    CHECK(inside.gaps[0].certified);
    CHECK(inside.gaps[0].sample <= window.hi);
  }
}
