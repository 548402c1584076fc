// The cusp count as a function of L1 (issue 4, `cuspidal sweep`): certified counts on exact
// slices, transitions located by bisection on certified counts, and intervals of constant count
// proved for EVERY L1 in them by the interval box solver (or marked as only sampled).
//
// The algorithm is written against two small interfaces so that tests can plant behaviour:
//   SliceCounter   L1 -> (count, certified), normally the exact engine compute_cusps;
//   IntervalProver [lo, hi] -> "exactly n cusps for every L1 in [lo, hi]" or incomplete,
//                  normally roots/box_cusps.hpp (parametric Krawczyk).
// See docs/sweep.md for the method and what each field of the output claims.
#pragma once
#include <gmpxx.h>

#include <atomic>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "apps/analyses/engine/cusp_engine.hpp"
#include "kinematics/geometry.hpp"

namespace cuspidal {

// ---- the two interfaces -------------------------------------------------------------------

struct SliceCount {
  int count = 0;
  bool certified = false;
  std::vector<std::string> reasons;  // when not certified: why (the engine's reasons)
  // A counter of the cusps inside joint limits also knows the slice's whole count (every leg
  // free) at no extra cost: -1 when it does not say.
  int count_unbounded = -1;
  bool unbounded_certified = false;
};
using SliceCounter = std::function<SliceCount(const mpq_class& L1)>;

// The exact engine, one slice per call (compute_cusps is thread-safe: no shared state).
SliceCounter engine_counter(const Geometry& g, const CuspOptions& options);

struct PieceProof {
  enum Status { kProved, kIncomplete, kUnavailable } status = kUnavailable;
  int count = -1;      // when proved: the number of cusps of every slice of the piece
  std::string detail;  // why incomplete, or what proved it
  // Incomplete because the wall-clock budget ran out (not a property of the piece: such a
  // result is not cached and may be retried).
  bool stopped_by_time = false;
  long boxes = 0;
  double ms = 0;
  // When incomplete because of a likely cusp event: the event box's L1 range, where the sweep
  // evaluates the engine next (a pair of cusps may live only there).
  bool has_hint = false;
  mpq_class hint_lo, hint_hi;
};
// budget_ms: the wall time this call may use (the sweep's remaining certification budget).
using IntervalProver = std::function<PieceProof(const mpq_class& lo, const mpq_class& hi, double budget_ms)>;

struct BoxProverOptions {
  long max_boxes = 400000;        // per call (deterministic limit)
  double max_call_ms = 20000;     // per call wall-clock cap (safety net)
};
// roots/box_cusps.hpp over [lo, hi]; kProved when its result is complete.
IntervalProver box_prover(const Geometry& g, const BoxProverOptions& options = {});

// ---- the sweep ----------------------------------------------------------------------------

struct SweepRequest {
  std::vector<mpq_class> L1;       // the slices (any order, duplicates merged)
  std::vector<std::string> source; // per slice: "grid", "at" (same length as L1, or empty)
};

// A + k (B - A) / (N - 1), k = 0..N-1 (exact).
std::vector<mpq_class> sweep_grid(const mpq_class& from, const mpq_class& to, int slices);
// A, A + S, A + 2S, ... while <= B; B is appended when the step does not land on it.
std::vector<mpq_class> sweep_grid_step(const mpq_class& from, const mpq_class& to, const mpq_class& step,
                                       long max_slices, const std::string& field = "step");

struct SweepProgress {
  int slices_done = 0, slices_total = 0;
  int transitions_located = 0, transitions_total = 0;
  int pieces_done = 0, pieces_total = 0;
  long engine_calls = 0;
  std::string phase;  // "slices", "transitions", "intervals"
};

struct SweepOptions {
  int threads = 1;
  mpq_class rel_tol = mpq_class(1, 10000000000);  // transition brackets: (hi - lo) <= rel_tol * lo
  int max_perturbations = 4;   // attempts to step around a slice the engine cannot certify
  int max_mid_retries = 4;     // other bisection points tried when a midpoint stays uncertified
  bool certify_intervals = true;
  double certify_budget_ms = 30000;   // total wall time for interval proofs (then: sampled)
  int max_piece_depth = 40;    // subdivisions of a run of constant count
  int max_rounds = 6;          // prove / discover hidden transitions / locate rounds
  // A slice the engine cannot certify is first given to the prover as the one-slice interval
  // [L1, L1] (e.g. the flat zein2006b, where the engine's half-angle degree drop is structural),
  // and only then stepped around.
  bool box_fallback = true;
  double box_fallback_ms = 20000;  // per slice
  const std::atomic<bool>* stop = nullptr;  // set (e.g. by SIGINT): finish in-flight work, return
  std::function<void(const SweepProgress&)> progress;  // called from worker threads, serialised
};

// Every L1 at which a count was computed (slices, bisection points, refinement points).
struct SamplePoint {
  mpq_class at;         // where the count was computed (== requested unless perturbed)
  mpq_class requested;
  bool perturbed = false;
  int count = 0;
  bool certified = false;
  std::vector<std::string> reasons;            // engine's reasons at `at` when not certified
  std::vector<std::string> requested_reasons;  // engine's reasons at `requested` when perturbed
  std::string certified_by;  // "engine", "box-krawczyk" (engine uncertified, box proof), "" (none)
  int engine_count = -1;     // the engine's (uncertified) count when the box solver decided
  std::string origin;   // "slice", "bisection", "refinement"
};

struct SweepSlice {
  mpq_class L1;        // requested
  std::string source;  // "grid", "at", "grid+at"
  bool done = false;   // false only when interrupted before it was computed
  SamplePoint point;
};

struct SweepTransition {
  mpq_class lo, hi;    // certified counts at both ends (when certified)
  int count_below = 0, count_above = 0;
  bool certified = false;  // both ends certified by the engine
  bool located = false;    // (hi - lo) <= rel_tol * lo
  std::string method;
};

struct SweepPiece {
  mpq_class lo, hi;
  bool certified = false;  // box solver: exactly `count` cusps for every L1 in [lo, hi]
  std::string method;      // "box-krawczyk" or "sampled"
  std::string detail;
  int box_count = -1;      // the box solver's proved count when it disagrees (contradiction)
};

struct SweepInterval {
  mpq_class lo, hi;
  int count = 0;
  bool certified = false;  // every piece certified
  bool samples_certified = false;  // every engine sample in it certified
  int samples = 0;
  std::string method;
  std::vector<SweepPiece> pieces;
};

struct SweepResult {
  std::vector<SweepSlice> slices;          // increasing requested L1
  std::vector<SweepTransition> transitions;
  std::vector<SweepInterval> intervals;
  std::vector<SamplePoint> samples;        // all points, increasing `at`
  bool interrupted = false;
  bool stopped_by_time = false;  // set by the caller when its time limit (not a signal) stopped the run
  bool certify_budget_exhausted = false;
  std::vector<std::string> notes;
  long engine_calls = 0, prover_calls = 0;
  struct { double slices = 0, transitions = 0, intervals = 0, total = 0; } timings_ms;
};

SweepResult sweep(const SweepRequest& request, const SliceCounter& counter, const IntervalProver& prover,
                  const SweepOptions& options);

// Exact string of an L1 value: terminating decimal when possible, else p/q.
std::string sweep_number(const mpq_class& x);
// A CSV cell for a plotting tool: the exact decimal when x has one (sweep_number), else x rounded
// to 17 significant digits (the exact text goes in a column of its own).
std::string csv_decimal(const mpq_class& x);

}  // namespace cuspidal
