// Every L1 decided (issue 9, `cuspidal design`, `cuspidal sweep --method critical-values`):
// the critical values of L1 (the positive real roots of the critical polynomials of
// elimination/l1_family.hpp, isolated by roots/real_roots.hpp) cut (0, inf) into open gaps on
// which the number of valid cusps is constant; the slice engine certifies the count at one exact
// rational point of each gap (the shortest decimal in it). Nothing here depends on wall-clock
// time or the number of threads. See docs/sweep.md, "Critical values of L1".
#pragma once
#include <gmpxx.h>

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "apps/analyses/engine/cusp_engine.hpp"
#include "apps/edges/io/json.hpp"
#include "apps/analyses/sweep/sweep.hpp"
#include "elimination/l1_family.hpp"
#include "elimination/limit_crossings.hpp"
#include "kinematics/joint_limits.hpp"
#include "roots/real_roots.hpp"

namespace cuspidal {

struct ClassificationOptions {
  mpq_class from = 0;             // the range: (from, to), from >= 0
  std::optional<mpq_class> to;    // none: infinity
  int digits = 12;                // relative width of the critical values' isolating intervals
  int threads = 1;
  bool at_events = false;         // kept for the command line: every critical value is now counted
                                  // (the rational ones by the engine; the irrational ones undecided)
  RouteChoice route = RouteChoice::Auto;
  // Joint limits (docs/limits.md, "Over L1"): L1 restricted to its range (its ends are critical
  // values of kind limit:L1=A / limit:L1=B), the count is of the cusps with L2 and L3 inside
  // theirs (the counter must count those: limits_counter), and a cusp's L2 or L3 reaching a bound
  // b is a critical value of kind limit:L2=b / limit:L3=b. None: every leg free (the output is
  // then exactly that of a run without limits).
  JointLimits limits;
  // Keep Q(t1, L1), the loci and the critical polynomials in Classification::kept (design --export).
  bool keep_polynomials = false;
  const std::atomic<bool>* stop = nullptr;  // a signal's flag
  double timeout_s = 0;                     // > 0: stop after this many seconds (what is left is undecided)
  std::function<void(const std::string& phase, int done, int total)> progress;
};

struct CriticalValue {
  mpq_class lo, hi;                 // the isolating interval (lo == hi: exactly this rational)
  std::vector<std::string> kinds;   // the critical polynomials it is a root of
  long degree = 0;                  // of the square-free polynomial over Q it is a root of (1: rational)
  bool exact() const { return lo == hi; }
  // The count at this single L1: computed by the engine at a rational one; an irrational one is
  // undecided (certified false, with the reason). The count there may differ from both sides
  // (a cusp reaching L2 = 0 exists on both sides but not at the event).
  bool evaluated = false;           // false when stopped before it was computed
  int count = -1;
  bool certified = false;
  std::string reason;
};

struct Gap {
  mpq_class lo;                     // open gap (lo, hi) between critical values (or the range's ends)
  std::optional<mpq_class> hi;      // none: infinity
  mpq_class sample;                 // where the count was computed
  int count = -1;
  bool certified = false;
  bool done = false;                // false when stopped before it was computed
  std::vector<std::string> reasons;
  // With joint limits: the count at `sample` with every leg free (SliceCount::count_unbounded;
  // -1 when unknown), constant on the gap too (its critical values include the unbounded run's).
  // Only the chart draws it; the outputs do not carry it.
  int count_unbounded = -1;
  bool unbounded_certified = false;
};

// A run of gaps with the same certified count, joined across the critical values between them;
// or one rational critical value whose certified count differs from a side (gaps empty). The
// count is proved at every L1 of the interval except at the critical values inside whose own
// count is undecided (`undecided`: irrational ones, or the engine could not certify there).
struct ClassInterval {
  mpq_class lo;
  std::optional<mpq_class> hi;
  bool lo_included = true, hi_included = true;  // false where the end is itself a critical value
  int count = -1;
  bool certified = false;
  std::vector<size_t> gaps;         // indices into Classification::gaps
  std::vector<size_t> inside;       // critical values inside it (their count equals `count` or is undecided)
  std::vector<size_t> undecided;    // of them, those whose own count is not decided
  // With joint limits on L1: the range's end (Classification::low_end / high_end) belongs to the
  // interval and its count equals `count` or is undecided.
  bool low_end_inside = false, high_end_inside = false;
};

// With joint limits: a maximal run of intervals in which the robot has at least one cusp inside
// its limits (certified), or a run of intervals whose count is not certified (certified false:
// there may be one). The claim holds at every L1 of it but the single critical values listed in
// `undecided` (whose own count is not decided).
struct WithinInterval {
  mpq_class lo;
  std::optional<mpq_class> hi;
  bool lo_included = true, hi_included = true;
  bool certified = false;
  int min_count = -1, max_count = -1;
  std::vector<std::pair<mpq_class, mpq_class>> undecided;  // isolating brackets
};

struct ClassTransition {
  size_t critical = 0;              // index into Classification::critical
  int count_below = 0, count_above = 0;
  bool below_certified = false, above_certified = false;
  bool certified = false;  // both sides
};

// The exact polynomials of a classification, kept on request (ClassificationOptions::keep_polynomials)
// for `design --export` (apps/analyses/sweep/design_export): as far as the run formed them.
struct KeptPolynomials {
  bool has_family = false;         // Q and the loci formed
  mpz_class d = 1;                 // the field K = Q(w), w^2 = d (1: Q)
  ZwPoly2 Q;                       // (L1, t1)
  std::vector<L1Locus> loci;       // (L1, t1)
  std::vector<CriticalPolynomial> critical;  // in L1 over Z[w], in the order of Classification::polynomials
};

struct Classification {
  Route route = Route::Paper;
  std::string field;
  long q_degree_t1 = 0, q_degree_L1 = 0;
  struct Poly {
    std::string kind, meaning;
    long degree = 0, norm_degree = 0;
    long part_degree = -1;  // with a proved part of the norm isolated instead (CriticalPolynomial::part)
    int roots_in_range = 0;
  };
  std::vector<Poly> polynomials;
  long critical_polynomial_degree = 0;  // the discriminant's degree in L1
  std::vector<CriticalValue> critical;  // increasing, inside the open range (range_from, range_to)
  std::vector<Gap> gaps;                // increasing; gaps[i] lies below critical[i]
  // The range classified: (from, to) of the options, within L1's joint range when it has one.
  mpq_class range_from = 0;
  std::optional<mpq_class> range_to;
  JointLimits limits;                   // the options' (none: no limits)
  // The ends of L1's joint range that close the range (exact; kinds limit:L1=A and any other
  // critical polynomial with a root there), each counted at that L1.
  std::optional<CriticalValue> low_end, high_end;
  std::vector<WithinInterval> within;   // with limits: where at least one cusp is inside them
  LimitCrossingStats crossings;         // with limits on L2 or L3: the polynomials R_b
  std::vector<CrossingFactor> crossing_parts;  // per bound: the part of its critical polynomial isolated
  std::vector<ClassInterval> intervals;
  std::vector<ClassTransition> transitions;
  CuspFamilyStats family;
  CuspPolynomialProof proof;            // what Q(t1, L1) rests on
  long engine_calls = 0;
  long mirror_values = 0;               // roots of the norms that are the mirror platform's only
  bool interrupted = false;             // stopped by a signal
  bool stopped_by_time = false;         // stopped by timeout_s
  bool certified = false;               // every gap and every rational critical value certified
  long events_undecided = 0;            // critical values whose own count is not decided (irrational ones)
  bool from_is_critical = false, to_is_critical = false;
  std::string failure;                  // when the family route could not be completed: why
  std::vector<std::string> notes;
  KeptPolynomials kept;                 // with keep_polynomials
  struct { double family = 0, polynomials = 0, roots = 0, counts = 0, total = 0; } timings_ms;
  int max_count() const;
};

Classification classify_over_L1(const Geometry& g, const ClassificationOptions& options, const SliceCounter& counter);

// A gap's count: the counter at its samples in turn, kept at the first it certifies (else the last
// tried, uncertified with its reasons); the gap is then done. Shared by the classification over L1
// and the family's columns (whose samples are values of their own variable).
void count_gap(Gap* gap, const std::vector<mpq_class>& samples, const SliceCounter& count_at);

// The pieces of the classification that do not need the variable to be L1 (a family's column,
// apps/analyses/family/column.hpp, runs them with a design parameter in its place):
//  - for each root of the critical polynomials' norms, the polynomials it is a root of for this
//    platform (P_i(root) = 0, decided by a certified sign; empty: the mirror platform's only);
//  - the intervals and transitions from the gaps and critical values (and the closed ends
//    low_end / high_end) with their counts.
std::vector<std::vector<int>> platform_labels(const PositiveRoots& roots, const std::vector<CriticalPolynomial>& polys,
                                              const QuadraticField& K, int threads);
void build_intervals(Classification* c);

// The range of L1 a classification covers: (from, to) of the options, restricted to L1's joint
// range [A, B] when there is one (low_end / high_end: the end is A or B, a closed end). Throws
// InputError(field) when the two meet in one L1 or none.
struct ClassificationRange {
  mpq_class from;
  std::optional<mpq_class> to;
  bool low_end = false, high_end = false;
};
ClassificationRange classification_range(const ClassificationOptions& options, const std::string& field = "limits");

// The slice counter of a bounded robot: the engine's cusps with L2 and L3 inside the limits
// (apps/analyses/engine/cusp_limits: compute_cusps_within_limits); a cusp whose side is not
// decided makes the count uncertified, with the reason.
SliceCounter limits_counter(const Geometry& g, const CuspOptions& options, const JointLimits& limits);
// The counter a classification with these limits must use: limits_counter with limits, the
// engine's count of every cusp without. Every caller of classify_over_L1 picks it here, so that a
// run with limits can never count the unbounded cusps.
SliceCounter counter_for(const Geometry& g, const CuspOptions& options, const JointLimits& limits);

// JSON of `cuspidal design` (command = "design") and of `cuspidal sweep --method critical-values`.
// `extra`, when given, writes further keys at the end of the object (the front end's additions).
// pretty = false: the same object on one line (a batch design record's payload), no newline.
void write_classification_json(std::string* out, const Classification& c, const Geometry& g, const std::string& command,
                               const ClassificationOptions& options,
                               const std::function<void(json::Writer&)>& extra = {}, bool pretty = true);
// The slices (gap samples, widest gap first) where the count within the limits is certified and >= 1;
// and whether the whole range is certified to have no cusp inside them.
std::vector<mpq_class> slices_with_cusps_inside(const Classification& c);
bool certified_no_cusp_inside(const Classification& c);
void write_classification_text(std::string* out, const Classification& c, const Geometry& g);
// `design --csv`: one row per interval of L1: L1_low,L1_high (decimals, 17 significant digits at
// most, "inf" for an infinite end), L1_low_exact,L1_high_exact (the exact ends: a decimal or p/q),
// L1_low_included,L1_high_included,count (empty when not certified),certified,
// undecided_critical_values (inside it, whose own count is not decided). The transitions and the
// reasons are in the JSON.
void write_classification_csv(std::string* out, const Classification& c);

}  // namespace cuspidal
