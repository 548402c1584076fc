// The sweep algorithm (see apps/analyses/sweep/sweep.hpp and docs/sweep.md):
//   1. certified counts on the requested slices (one task per slice, in parallel); a slice the
//      engine cannot certify is stepped around by a tiny exact perturbation, recorded;
//   2. between neighbouring samples with different counts, bisection on certified counts at
//      exact rational points until the bracket is <= rel_tol * L1;
//   3. every run of equal counts is proved constant by the interval box solver, subdivided
//      top-down when the solver is incomplete; a refinement point whose count differs reveals a
//      transition the samples missed, which goes back to step 2.
// The tasks run in rounds on parallel_for (TaskRounds below). Each concern owns its state behind its own mutex (the sample store, the transition locator,
// the interval proofs; State holds what they share); the engine and the prover are called
// outside every lock. Results are keyed by exact L1 values, so the output does not depend on
// the number of threads (only an exhausted wall-clock budget can make it do so, and that is
// reported).
#include "apps/analyses/sweep/sweep.hpp"
#include "algebra/stopwatch.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <mutex>
#include <set>

#include "algebra/exact_number.hpp"
#include "algebra/parallel.hpp"
#include "roots/box_cusps.hpp"
#include "roots/box_transitions.hpp"

namespace cuspidal {
namespace {

using Clock = std::chrono::steady_clock;

// Tasks that may spawn further tasks, run by parallel_for in rounds: a round runs every pending
// task, the tasks they spawn (each task's own list, kept in task order) make the next round, and
// tasks spawned `later` (the proofs' slivers) wait until nothing else is left. So the order of
// the work is the same for any thread count; a stop ends the run after the round in flight.
class TaskRounds {
 public:
  class Spawn;
  using Task = std::function<void(Spawn&)>;
  class Spawn {
   public:
    void push(Task t, bool later = false) { (later ? later_ : now_).push_back(std::move(t)); }

   private:
    friend class TaskRounds;
    std::vector<Task> now_, later_;
  };

  explicit TaskRounds(const std::atomic<bool>* stop) : stop_(stop) {}
  void push(Task t) { initial_.push(std::move(t)); }

  void run(int threads) {
    std::vector<Task> round = std::move(initial_.now_), later = std::move(initial_.later_);
    while (!stopped()) {
      if (round.empty()) {
        if (later.empty()) break;
        round.swap(later);
      }
      std::vector<Spawn> spawned(round.size());
      parallel_for(threads, round.size(), [&](size_t i) {
        if (!stopped()) round[i](spawned[i]);
      });
      round.clear();
      for (auto& sp : spawned) {
        for (auto& t : sp.now_) round.push_back(std::move(t));
        for (auto& t : sp.later_) later.push_back(std::move(t));
      }
    }
  }

 private:
  bool stopped() const { return stop_ && stop_->load(); }
  const std::atomic<bool>* stop_;
  Spawn initial_;
};

mpq_class pow10(int k) {
  mpz_class p;
  mpz_ui_pow_ui(p.get_mpz_t(), 10, unsigned(k));
  return mpq_class(p);
}

mpq_class ceil_q(const mpq_class& x) {
  mpz_class c;
  mpz_cdiv_q(c.get_mpz_t(), x.get_num_mpz_t(), x.get_den_mpz_t());
  return mpq_class(c);
}

// The shortest terminating decimal in [x, y] (x <= y): bisection points print as decimals.
mpq_class shortest_decimal(const mpq_class& x, const mpq_class& y) {
  for (int k = 0; k < 4000; ++k) {
    const mpq_class s = pow10(k);
    mpq_class n = ceil_q(x * s);
    if (n <= y * s) {
      mpq_class r = n / s;
      r.canonicalize();
      return r;
    }
  }
  return (x + y) / 2;  // not reached for x < y
}

// A point near lo + f (hi - lo): the shortest decimal within (hi - lo) / 16 of it, so the
// bracket shrinks at least to 9/16 of its width per step (1/2 when the target is exact).
mpq_class near_point(const mpq_class& lo, const mpq_class& hi, const mpq_class& f) {
  const mpq_class w = hi - lo;
  const mpq_class target = lo + w * f;
  return shortest_decimal(target - w / 16, target + w / 16);
}

// Everything the phases share: the two interfaces, the options, the call counters, the notes,
// and the progress/stop plumbing.
struct State {
  State(const SliceCounter& c, const IntervalProver& p, const SweepOptions& o) : counter(c), prover(p), opt(o) {}
  const SliceCounter& counter;
  const IntervalProver& prover;
  const SweepOptions& opt;

  std::atomic<long> engine_calls{0}, prover_calls{0};

  std::mutex progress_m;
  SweepProgress progress;

  bool stopped() const { return opt.stop && opt.stop->load(); }

  void report(const std::function<void(SweepProgress&)>& update) {
    std::lock_guard<std::mutex> l(progress_m);
    update(progress);
    progress.engine_calls = engine_calls.load();
    if (opt.progress) opt.progress(progress);
  }

  SliceCount count_at(const mpq_class& L1) {
    ++engine_calls;
    return counter(L1);
  }

  PieceProof prove_piece(const mpq_class& lo, const mpq_class& hi, double budget_ms) {
    ++prover_calls;
    return prover(lo, hi, budget_ms);
  }

  bool narrow(const mpq_class& lo, const mpq_class& hi) const { return hi - lo <= opt.rel_tol * lo; }

  // Notes come in completion order; the result sorts them.
  void note(const std::string& s) {
    std::lock_guard<std::mutex> l(notes_m);
    notes.push_back(s);
  }
  std::mutex notes_m;
  std::vector<std::string> notes;
};

// Every count computed, keyed by exact L1 so that no point is counted twice: `points` define
// the runs of equal count (certified points, the requested slices whatever their status, and
// bisection points accepted uncertified), `rejected` are the other uncertified points.
class SampleStore {
 public:
  // A point computed before, at `at` or requested at L1.
  bool find(const mpq_class& L1, SamplePoint* p) {
    std::lock_guard<std::mutex> l(m_);
    for (const auto* cache : {&points_, &rejected_}) {
      const auto it = cache->find(L1);
      if (it == cache->end()) continue;
      *p = it->second;
      return true;
    }
    return false;
  }

  void insert(const SamplePoint& p) {
    std::lock_guard<std::mutex> l(m_);
    if (p.certified || p.origin == "slice")
      points_.emplace(p.at, p);
    else
      rejected_.emplace(p.requested, p);
  }

  // An uncertified point kept among the samples (marked uncertified).
  void keep(const SamplePoint& p) {
    std::lock_guard<std::mutex> l(m_);
    points_.emplace(p.at, p);
  }

  std::vector<SamplePoint> sorted() {
    std::lock_guard<std::mutex> l(m_);
    std::vector<SamplePoint> v;
    for (const auto& kv : points_) v.push_back(kv.second);
    return v;
  }

  // The sample strictly inside (lo, hi) nearest its middle.
  bool nearest_inside(const mpq_class& lo, const mpq_class& hi, mpq_class* split) {
    std::lock_guard<std::mutex> l(m_);
    const mpq_class mid = (lo + hi) / 2;
    bool have = false;
    for (auto it = points_.upper_bound(lo); it != points_.end() && it->first < hi; ++it) {
      if (!have || abs(it->first - mid) < abs(*split - mid)) *split = it->first;
      have = true;
    }
    return have;
  }

  size_t rejected() {
    std::lock_guard<std::mutex> l(m_);
    return rejected_.size();
  }

 private:
  std::mutex m_;
  std::map<mpq_class, SamplePoint> points_, rejected_;
};

// The count at one L1: the engine; where it cannot certify, the prover on the one-slice
// interval [L1, L1]; then tiny exact perturbations L1 +- k delta.
class Evaluator {
 public:
  Evaluator(State& st, SampleStore& store) : st_(st), store_(store) {}

  // lo_bound < L1 < hi_bound: the neighbours, which perturbations must not reach.
  SamplePoint evaluate(const mpq_class& L1, const mpq_class& lo_bound, const mpq_class& hi_bound,
                       const std::string& origin) {
    SamplePoint p;
    if (store_.find(L1, &p)) return p;
    p.at = p.requested = L1;
    p.origin = origin;
    SliceCount c = st_.count_at(L1);
    p.count = c.count;
    p.certified = c.certified;
    p.reasons = c.reasons;
    if (c.certified) p.certified_by = "engine";
    if (c.certified || st_.stopped()) return p;
    if (st_.opt.box_fallback && st_.prover && prove_slice(L1, c.count, &p)) return p;
    step_around(L1, lo_bound, hi_bound, &p);
    return p;
  }

 private:
  // The box solver decides a slice the engine cannot certify (e.g. the flat zein2006b, where
  // the engine's half-angle degree drop is structural).
  bool prove_slice(const mpq_class& L1, int engine_count, SamplePoint* p) {
    const PieceProof pr = st_.prove_piece(L1, L1, st_.opt.box_fallback_ms);
    if (pr.status != PieceProof::kProved) return false;
    p->engine_count = engine_count;
    p->count = pr.count;
    p->certified = true;
    p->certified_by = "box-krawczyk";
    if (pr.count != engine_count)
      st_.note("at L1 = " + sweep_number(L1) + " the engine (uncertified) counts " + std::to_string(engine_count) +
               " cusps, the box solver proves " + std::to_string(pr.count));
    return true;
  }

  // delta = L1 / 10^12, smaller when the neighbours are closer; the first certified count wins.
  void step_around(const mpq_class& L1, const mpq_class& lo_bound, const mpq_class& hi_bound, SamplePoint* p) {
    mpq_class delta = L1 / pow10(12);
    const mpq_class room = std::min(mpq_class(L1 - lo_bound), mpq_class(hi_bound - L1));
    const int n = st_.opt.max_perturbations;
    if (delta * (n + 1) >= room) delta = room / (2 * (n + 1));
    for (int k = 1; k <= n && !st_.stopped(); ++k) {
      const mpq_class L = L1 + (k % 2 ? 1 : -1) * ((k + 1) / 2) * delta;
      if (L <= 0) continue;
      SliceCount ck = st_.count_at(L);
      if (!ck.certified) continue;
      p->requested_reasons = p->reasons;
      p->reasons.clear();
      p->at = L;
      p->perturbed = true;
      p->count = ck.count;
      p->certified = true;
      p->certified_by = "engine";
      return;
    }
  }

  State& st_;
  SampleStore& store_;
};

// One end of a bracket around a transition.
struct End {
  mpq_class at;
  int count;
  bool certified;
};

// Phase 2: bisection on counts between neighbouring samples with different counts.
class TransitionLocator {
 public:
  TransitionLocator(State& st, SampleStore& store, Evaluator& eval) : st_(st), store_(store), eval_(eval) {}

  // Every unlocated neighbouring pair with different counts, one task each.
  void locate_all(int threads) {
    TaskRounds q(st_.opt.stop);
    const auto pts = store_.sorted();
    int n = 0;
    for (size_t i = 0; i + 1 < pts.size(); ++i) {
      const SamplePoint &a = pts[i], &b = pts[i + 1];
      if (a.count == b.count || st_.narrow(a.at, b.at) || given_up(a.at, b.at)) continue;
      ++n;
      q.push([this, a, b](TaskRounds::Spawn& sp) { locate(&sp, {a.at, a.count, a.certified}, {b.at, b.count, b.certified}); });
    }
    st_.report([n](SweepProgress& s) {
      s.phase = "transitions";
      s.transitions_total += n;
    });
    q.run(threads);
  }

 private:
  // Runs as one task; a third count in the middle (two transitions in the bracket) spawns a task
  // for the left part.
  void locate(TaskRounds::Spawn* q, End lo, End hi) {
    while (!st_.stopped() && !st_.narrow(lo.at, hi.at)) {
      if (bisect_once(q, &lo, &hi)) continue;
      if (!st_.stopped()) give_up(lo.at, hi.at);
      break;
    }
    st_.report([](SweepProgress& s) { ++s.transitions_located; });
  }

  // The first usable point near the middle (or, when uncertified, near other fractions of the
  // bracket) replaces the end with its count; false when none is usable.
  bool bisect_once(TaskRounds::Spawn* q, End* lo, End* hi) {
    static const mpq_class fractions[] = {mpq_class(1, 2), mpq_class(3, 8), mpq_class(5, 8), mpq_class(1, 4),
                                          mpq_class(3, 4), mpq_class(1, 8), mpq_class(7, 8)};
    // With an uncertified end the transition is uncertified anyway: accept uncertified points.
    const bool accept_uncertified = !(lo->certified && hi->certified);
    for (int attempt = 0; attempt <= st_.opt.max_mid_retries && attempt < 7 && !st_.stopped(); ++attempt) {
      const mpq_class m = near_point(lo->at, hi->at, fractions[attempt]);
      if (!(lo->at < m && m < hi->at)) continue;
      SamplePoint p = eval_.evaluate(m, lo->at, hi->at, "bisection");
      if (!(lo->at < p.at && p.at < hi->at)) continue;  // a cached point outside: no progress from it
      if (!p.certified && !accept_uncertified) {
        store_.insert(p);
        continue;
      }
      if (p.certified) store_.insert(p);
      else store_.keep(p);
      shrink(q, {p.at, p.count, p.certified}, lo, hi);
      return true;
    }
    return false;
  }

  void shrink(TaskRounds::Spawn* q, const End& m, End* lo, End* hi) {
    if (m.count == lo->count) {
      *lo = m;
    } else if (m.count == hi->count) {
      *hi = m;
    } else {
      const End left = *lo;
      q->push([this, left, m](TaskRounds::Spawn& sp) { locate(&sp, left, m); });
      st_.report([](SweepProgress& s) { ++s.transitions_total; });
      *lo = m;
    }
  }

  bool given_up(const mpq_class& lo, const mpq_class& hi) {
    std::lock_guard<std::mutex> l(m_);
    return given_up_.count({lo, hi}) > 0;
  }

  void give_up(const mpq_class& lo, const mpq_class& hi) {
    {
      std::lock_guard<std::mutex> l(m_);
      given_up_.insert({lo, hi});
    }
    st_.note("transition in [" + sweep_number(lo) + ", " + sweep_number(hi) +
             "] not narrowed further: no certified count at the bisection points tried");
  }

  State& st_;
  SampleStore& store_;
  Evaluator& eval_;
  std::mutex m_;
  std::set<std::pair<mpq_class, mpq_class>> given_up_;
};

struct Run {
  size_t first, last;  // indices into the sorted points
};

std::vector<Run> runs_of(const std::vector<SamplePoint>& pts) {
  std::vector<Run> runs;
  for (size_t i = 0; i < pts.size();) {
    size_t j = i;
    while (j + 1 < pts.size() && pts[j + 1].count == pts[i].count) ++j;
    runs.push_back({i, j});
    i = j + 1;
  }
  return runs;
}

// Phase 3: every run of equal counts proved constant by the prover, subdivided top-down when it
// is incomplete, within the certification budget; the proofs are cached across rounds.
class IntervalProofs {
 public:
  IntervalProofs(State& st, SampleStore& store, Evaluator& eval) : st_(st), store_(store), eval_(eval) {}

  // One round; true when a hidden transition was discovered.
  bool prove_all(int threads) {
    const auto pts = store_.sorted();
    const auto runs = runs_of(pts);
    {
      std::lock_guard<std::mutex> l(m_);
      leaves_.clear();
      discovered_ = false;
    }
    st_.report([&](SweepProgress& s) {
      s.phase = "intervals";
      s.pieces_done = 0;
      s.pieces_total = int(runs.size());
    });
    TaskRounds q(st_.opt.stop);
    for (size_t r = 0; r < runs.size(); ++r) {
      const mpq_class lo = pts[runs[r].first].at, hi = pts[runs[r].last].at;
      const int c = pts[runs[r].first].count;
      const int run = int(r);
      q.push([this, run, lo, hi, c](TaskRounds::Spawn& sp) { prove(&sp, run, lo, hi, 0, c); });
    }
    q.run(threads);
    std::lock_guard<std::mutex> l(m_);
    return discovered_;
  }

  // The last round's pieces (proved or sampled), all runs together.
  std::vector<SweepPiece> pieces() const {
    std::vector<SweepPiece> v;
    for (const auto& kv : leaves_) v.insert(v.end(), kv.second.begin(), kv.second.end());
    return v;
  }

  bool budget_exhausted() const { return budget_exhausted_; }

 private:
  struct Piece {
    int run;
    mpq_class lo, hi;
    int depth, count;
  };

  void prove(TaskRounds::Spawn* q, int run, const mpq_class& lo, const mpq_class& hi, int depth, int count) {
    const Piece pc{run, lo, hi, depth, count};
    if (st_.stopped()) return leaf(pc, false, "sampled", "interrupted");
    PieceProof pr;
    if (!proof_of(pc, &pr)) return leaf(pc, false, "sampled", "certification budget exhausted");
    if (settled(pc, pr)) return;
    mpq_class split;
    if (!split_point(pc, pr, &split)) return;
    st_.report([](SweepProgress& s) { s.pieces_total += 1; });  // one leaf becomes two
    // The next round, except for slivers (< 1e-6 relative): those are where a run ends at a
    // transition, and proving ever closer to it is left until everything wider has been tried.
    const mpq_class sliver = lo / 1000000;
    q->push([this, run, split, hi, depth, count](TaskRounds::Spawn& sp) { prove(&sp, run, split, hi, depth + 1, count); },
            hi - split < sliver);
    q->push([this, run, lo, split, depth, count](TaskRounds::Spawn& sp) { prove(&sp, run, lo, split, depth + 1, count); },
            split - lo < sliver);
  }

  // The cached proof of the piece, else a new one within the remaining budget; false when the
  // budget is exhausted.
  bool proof_of(const Piece& pc, PieceProof* pr) {
    {
      std::lock_guard<std::mutex> l(m_);
      auto it = proofs_.find({pc.lo, pc.hi});
      if (it != proofs_.end()) {
        *pr = it->second;
        return true;
      }
    }
    const double remaining = remaining_ms();
    if (remaining <= 0) {
      std::lock_guard<std::mutex> l(m_);
      budget_exhausted_ = true;
      return false;
    }
    *pr = st_.prove_piece(pc.lo, pc.hi, remaining);
    std::lock_guard<std::mutex> l(m_);
    // A result cut short by the wall-clock budget is not cached: it says nothing stable.
    if (pr->status != PieceProof::kIncomplete || !pr->stopped_by_time) proofs_[{pc.lo, pc.hi}] = *pr;
    return true;
  }

  // The budget's clock starts with the first proof.
  double remaining_ms() {
    std::lock_guard<std::mutex> l(m_);
    if (!certify_started_) {
      certify_started_ = true;
      certify_start_ = Clock::now();
    }
    return st_.opt.certify_budget_ms - ms_since(certify_start_);
  }

  // A leaf when the proof decides the piece or it may not be subdivided further.
  bool settled(const Piece& pc, const PieceProof& pr) {
    if (pr.status == PieceProof::kProved) {
      if (pr.count == pc.count) {
        leaf(pc, true, "box-krawczyk", pr.detail);
        return true;
      }
      st_.note("disagreement on [" + sweep_number(pc.lo) + ", " + sweep_number(pc.hi) + "]: the box solver proves " +
               std::to_string(pr.count) + " cusps for every L1, the engine's samples give " + std::to_string(pc.count));
      leaf(pc, false, "sampled", "box solver proves a different count (" + std::to_string(pr.count) + ")", pr.count);
      return true;
    }
    if (pr.status == PieceProof::kUnavailable) {
      leaf(pc, false, "sampled", pr.detail);
      return true;
    }
    if (pc.depth >= st_.opt.max_piece_depth || pc.hi == pc.lo) {
      leaf(pc, false, "sampled", pr.detail + " (subdivision limit reached)");
      return true;
    }
    if (pc.hi - pc.lo <= st_.opt.rel_tol * pc.lo) {
      leaf(pc, false, "sampled", pr.detail + " (piece as narrow as a transition bracket)");
      return true;
    }
    return false;
  }

  // Where to split an incomplete piece: at the likely event the prover pointed at (evaluated by
  // the engine first: a pair of cusps may live only there), else at the sample nearest the
  // middle, or a new refinement point. False when the piece ends here instead (a hidden
  // transition, or a leaf).
  bool split_point(const Piece& pc, const PieceProof& pr, mpq_class* split) {
    bool have = false;
    if (pr.has_hint && pr.hint_lo >= pc.lo && pr.hint_hi <= pc.hi && !probe_event(pc, pr, split, &have)) return false;
    if (!have) have = store_.nearest_inside(pc.lo, pc.hi, split);
    if (have) return true;
    const mpq_class m0 = near_point(pc.lo, pc.hi, mpq_class(1, 2));
    SamplePoint p = eval_.evaluate(m0, pc.lo, pc.hi, "refinement");
    store_.insert(p);
    if (!p.certified) {
      leaf(pc, false, "sampled", pr.detail + "; the refinement point " + sweep_number(m0) + " has no certified count");
      return false;
    }
    if (p.count != pc.count) {
      hidden_transition("the refinement point " + sweep_number(p.at) + " has " + std::to_string(p.count) +
                        " cusps inside a run of " + std::to_string(pc.count));
      return false;
    }
    *split = p.at;
    return true;
  }

  // The event box usually straddles the birth or death of a pair: probe near both of its ends
  // and its middle, so that the side inside a short window is seen. False on a hidden
  // transition; *have when a certified probe can split the piece.
  bool probe_event(const Piece& pc, const PieceProof& pr, mpq_class* split, bool* have) {
    const mpq_class w = pr.hint_hi - pr.hint_lo;
    const mpq_class probes[3] = {shortest_decimal(pr.hint_hi - w / 4, pr.hint_hi),
                                 shortest_decimal(pr.hint_lo, pr.hint_lo + w / 4),
                                 shortest_decimal(pr.hint_lo + 3 * w / 8, pr.hint_lo + 5 * w / 8)};
    for (const mpq_class& h : probes) {
      if (!(h > pc.lo && h < pc.hi)) continue;
      SamplePoint p = eval_.evaluate(h, pc.lo, pc.hi, "refinement");
      store_.insert(p);
      if (p.certified && p.count != pc.count) {
        hidden_transition("the point " + sweep_number(p.at) + " where the transition proof found a likely event has " +
                          std::to_string(p.count) + " cusps inside a run of " + std::to_string(pc.count));
        return false;
      }
      if (p.certified && !*have) {
        *split = p.at;
        *have = true;
      }
    }
    return true;
  }

  // The run is not of constant count: the next round locates the new transition.
  void hidden_transition(const std::string& what) {
    {
      std::lock_guard<std::mutex> l(m_);
      discovered_ = true;
    }
    st_.note("hidden transition: " + what);
  }

  void leaf(const Piece& pc, bool certified, const std::string& method, const std::string& detail, int box_count = -1) {
    SweepPiece p;
    p.lo = pc.lo;
    p.hi = pc.hi;
    p.certified = certified;
    p.method = method;
    p.detail = detail;
    p.box_count = box_count;
    {
      std::lock_guard<std::mutex> l(m_);
      leaves_[pc.run].push_back(p);
    }
    st_.report([](SweepProgress& s) { ++s.pieces_done; });
  }

  State& st_;
  SampleStore& store_;
  Evaluator& eval_;
  std::mutex m_;
  std::map<std::pair<mpq_class, mpq_class>, PieceProof> proofs_;
  std::map<int, std::vector<SweepPiece>> leaves_;  // run index -> proved / sampled pieces
  bool discovered_ = false;
  bool budget_exhausted_ = false;
  Clock::time_point certify_start_;
  bool certify_started_ = false;
};

// Adjacent pieces of the same kind become one (the union of proved pieces is proved); the
// number of proofs and the distinct reasons are kept in the detail.
std::vector<SweepPiece> merge_pieces(const std::vector<SweepPiece>& in) {
  std::vector<SweepPiece> out;
  std::vector<int> merged;
  for (const auto& p : in) {
    if (!out.empty() && out.back().certified == p.certified && out.back().hi == p.lo && out.back().box_count < 0 &&
        p.box_count < 0) {
      SweepPiece& b = out.back();
      b.hi = p.hi;
      ++merged.back();
      if (!p.certified && b.detail.find(p.detail) == std::string::npos) b.detail += "; " + p.detail;
      continue;
    }
    out.push_back(p);
    merged.push_back(1);
  }
  for (size_t i = 0; i < out.size(); ++i)
    if (out[i].certified && merged[i] > 1) out[i].detail = std::to_string(merged[i]) + " box proofs";
  return out;
}


// The unique requested slices, increasing, each with its sources ("grid", "at", "grid+at").
std::vector<SweepSlice> unique_slices(const SweepRequest& request) {
  std::map<mpq_class, std::string> wanted;
  for (size_t i = 0; i < request.L1.size(); ++i) {
    const std::string src = i < request.source.size() ? request.source[i] : "grid";
    auto it = wanted.find(request.L1[i]);
    if (it == wanted.end())
      wanted.emplace(request.L1[i], src);
    else if (it->second.find(src) == std::string::npos)
      it->second += "+" + src;
  }
  std::vector<SweepSlice> slices;
  for (const auto& kv : wanted) {
    SweepSlice s;
    s.L1 = kv.first;
    s.source = kv.second;
    slices.push_back(s);
  }
  return slices;
}

// Phase 1: the requested slices, one task each; perturbations stay between the neighbours. A
// slice still uncertified when a stop cut its perturbations short is left not done.
void count_slices(State& st, SampleStore& store, Evaluator& eval, int threads, std::vector<SweepSlice>* slices) {
  const int n = int(slices->size());
  std::vector<mpq_class> L;
  for (const auto& s : *slices) L.push_back(s.L1);
  st.report([n](SweepProgress& s) {
    s.phase = "slices";
    s.slices_total = n;
  });
  TaskRounds q(st.opt.stop);
  std::vector<SamplePoint> got(n);
  std::vector<char> done(n, 0);
  for (int i = 0; i < n; ++i)
    q.push([&, i](TaskRounds::Spawn&) {
      if (st.stopped()) return;
      const mpq_class lo = i > 0 ? L[i - 1] : mpq_class(0);
      const mpq_class hi = i + 1 < n ? L[i + 1] : mpq_class(L[i] * 2);
      SamplePoint p = eval.evaluate(L[i], lo, hi, "slice");
      if (st.stopped() && !p.certified) return;  // perturbation cut short: not done
      got[i] = p;
      done[i] = 1;
      store.insert(p);
      st.report([](SweepProgress& s) { ++s.slices_done; });
    });
  q.run(threads);
  for (int i = 0; i < n; ++i) {
    (*slices)[i].done = done[i];
    if (done[i]) (*slices)[i].point = got[i];
  }
}

// Every pair of neighbouring samples with different counts.
std::vector<SweepTransition> transitions_of(const std::vector<SamplePoint>& pts, const State& st) {
  std::vector<SweepTransition> out;
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    if (pts[i].count == pts[i + 1].count) continue;
    SweepTransition t;
    t.lo = pts[i].at;
    t.hi = pts[i + 1].at;
    t.count_below = pts[i].count;
    t.count_above = pts[i + 1].count;
    t.certified = pts[i].certified && pts[i + 1].certified;
    t.located = st.narrow(t.lo, t.hi);
    t.method = t.located ? (t.certified ? "bisection on certified counts" : "bisection on uncertified counts")
                         : "not located (interrupted or no certified count inside)";
    out.push_back(t);
  }
  return out;
}

// The pieces covering [lo, hi]: the last round's pieces that lie inside it (a run is unchanged
// when its pieces cover it), the gaps as sampled, adjacent pieces of the same kind merged.
std::vector<SweepPiece> pieces_covering(const mpq_class& lo, const mpq_class& hi, const std::vector<SweepPiece>& all,
                                        bool certify_intervals) {
  std::vector<SweepPiece> inside;
  for (const auto& p : all)
    if (lo <= p.lo && p.hi <= hi) inside.push_back(p);
  std::sort(inside.begin(), inside.end(),
            [](const SweepPiece& a, const SweepPiece& b) { return a.lo < b.lo || (a.lo == b.lo && a.hi < b.hi); });
  const std::string gap = certify_intervals ? "not examined" : "interval proofs off";
  std::vector<SweepPiece> pieces;
  mpq_class at = lo;
  for (const auto& p : inside) {
    if (p.lo < at) continue;  // overlap: an older piece (cannot happen within one round)
    if (p.lo > at) pieces.push_back({at, p.lo, false, "sampled", gap});
    pieces.push_back(p);
    at = p.hi;
  }
  if (at < hi || pieces.empty()) pieces.push_back({at, hi, false, "sampled", gap});
  return merge_pieces(pieces);
}

// One interval per run of equal counts.
std::vector<SweepInterval> intervals_of(const std::vector<SamplePoint>& pts, const std::vector<SweepPiece>& pieces,
                                        bool certify_intervals) {
  std::vector<SweepInterval> out;
  for (const Run& run : runs_of(pts)) {
    SweepInterval iv;
    iv.lo = pts[run.first].at;
    iv.hi = pts[run.last].at;
    iv.count = pts[run.first].count;
    iv.samples = int(run.last - run.first + 1);
    iv.samples_certified = true;
    for (size_t i = run.first; i <= run.last; ++i) iv.samples_certified &= pts[i].certified;
    iv.pieces = pieces_covering(iv.lo, iv.hi, pieces, certify_intervals);
    iv.certified = true;
    int proved = 0;
    for (const auto& p : iv.pieces) {
      iv.certified &= p.certified;
      proved += p.certified;
    }
    iv.method = iv.certified ? "box-krawczyk" : proved ? "box-krawczyk+sampled" : "sampled";
    out.push_back(iv);
  }
  return out;
}

// The notes, sorted so that the output does not depend on the threads, then the summaries.
std::vector<std::string> result_notes(const State& st, SampleStore& store, bool budget_exhausted) {
  std::vector<std::string> notes = st.notes;
  std::sort(notes.begin(), notes.end());
  notes.erase(std::unique(notes.begin(), notes.end()), notes.end());
  if (const size_t rejected = store.rejected())
    notes.push_back(std::to_string(rejected) + " bisection/refinement point(s) had no certified count and were not used");
  if (budget_exhausted) notes.push_back("the interval-proof budget was exhausted: some pieces are only sampled");
  return notes;
}

}  // namespace

std::string sweep_number(const mpq_class& x) { return exact_decimal_or_fraction(x); }

std::string csv_decimal(const mpq_class& x) {
  const std::string exact = sweep_number(x);
  if (exact.find('/') == std::string::npos) return exact;
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x.get_d());
  return buf;
}

SliceCounter engine_counter(const Geometry& g, const CuspOptions& options) {
  return [g, options](const mpq_class& L1) {
    const CuspReport r = compute_cusps(g, L1, exact_string(L1), options);
    SliceCount c;
    c.count = r.count();
    c.certified = r.certified;
    c.reasons = r.uncertified_reasons;
    return c;
  };
}

IntervalProver box_prover(const Geometry& g, const BoxProverOptions& options) {
  return [g, options](const mpq_class& lo, const mpq_class& hi, double budget_ms) {
    const auto t0 = Clock::now();
    const double call_ms = std::max(1.0, std::min(budget_ms, options.max_call_ms));
    long spent_boxes = 0;
    std::string tx_detail;
    bool tx_stopped_by_time = false;
    bool has_hint = false;
    mpq_class hint_lo, hint_hi;
    if (lo < hi) {
      // First: no cusp event on [lo, hi] (roots/box_transitions), then the count at lo alone.
      TransitionOptions to;
      to.max_boxes = options.max_boxes;
      to.time_budget_ms = call_ms;
      const TransitionProof t = prove_no_cusp_events(g, lo, hi, to);
      spent_boxes += t.boxes;
      tx_stopped_by_time = t.stopped_by_time;
      if (t.proved) {
        BoxCuspOptions bo;
        bo.max_boxes = options.max_boxes;
        bo.time_budget_ms = std::max(1.0, call_ms - ms_since(t0));
        const BoxCuspResult b = box_cusps(g, lo, lo, bo);
        spent_boxes += b.boxes;
        if (b.complete) {
          PieceProof p;
          p.status = PieceProof::kProved;
          p.count = int(b.cusps.size());
          p.boxes = spent_boxes;
          p.ms = ms_since(t0);
          p.detail = "no cusp events (transition-free proof), " + std::to_string(b.cusps.size()) + " cusps at " +
                     sweep_number(lo) + ", " + std::to_string(spent_boxes) + " boxes";
          return p;
        }
        tx_detail = "no cusp events, but the slice at lo is incomplete: " + b.why + "; ";
      } else {
        tx_detail = "transition proof failed: " + t.why + "; ";
        if (t.has_event) {
          // The event's L1 box (outward-rounded doubles) is a guide, clipped to [lo, hi].
          hint_lo = std::max(lo, mpq_class(t.event_L1_lo));
          hint_hi = std::min(hi, mpq_class(t.event_L1_hi));
          has_hint = hint_lo < hint_hi;
        }
      }
    }
    BoxCuspOptions bo;
    bo.max_boxes = options.max_boxes;
    bo.time_budget_ms = std::max(1.0, call_ms - ms_since(t0));
    const BoxCuspResult b = box_cusps(g, lo, hi, bo);
    PieceProof p;
    p.boxes = spent_boxes + b.boxes;
    p.ms = ms_since(t0);
    if (b.complete) {
      p.status = PieceProof::kProved;
      p.count = int(b.cusps.size());
      p.detail = std::to_string(b.cusps.size()) + " cusps, each alone in a Krawczyk box, " + std::to_string(b.boxes) +
                 " boxes";
    } else {
      p.status = PieceProof::kIncomplete;
      p.has_hint = has_hint;
      p.hint_lo = hint_lo;
      p.hint_hi = hint_hi;
      p.detail = tx_detail + "box solver incomplete: " + b.why;
      p.stopped_by_time =
          tx_stopped_by_time || b.stopped_by_time || b.elapsed_ms >= bo.time_budget_ms || ms_since(t0) >= call_ms;
      if (p.stopped_by_time) p.detail += " (time budget)";
    }
    return p;
  };
}

std::vector<mpq_class> sweep_grid(const mpq_class& from, const mpq_class& to, int slices) {
  std::vector<mpq_class> v;
  if (slices == 1) return {from};
  for (int k = 0; k < slices; ++k) {
    mpq_class x = from + (to - from) * k / (slices - 1);
    x.canonicalize();
    v.push_back(x);
  }
  return v;
}

std::vector<mpq_class> sweep_grid_step(const mpq_class& from, const mpq_class& to, const mpq_class& step,
                                       long max_slices, const std::string& field) {
  std::vector<mpq_class> v;
  for (long k = 0;; ++k) {
    mpq_class x = from + step * k;
    x.canonicalize();
    if (x > to) break;
    if (long(v.size()) >= max_slices)
      throw InputError(field, "gives more than " + std::to_string(max_slices) + " slices");
    v.push_back(x);
  }
  if (v.back() != to) v.push_back(to);
  return v;
}

SweepResult sweep(const SweepRequest& request, const SliceCounter& counter, const IntervalProver& prover,
                  const SweepOptions& options) {
  const auto t_start = Clock::now();
  SweepResult res;
  State st(counter, prover, options);
  SampleStore store;
  Evaluator eval(st, store);
  TransitionLocator locator(st, store, eval);
  IntervalProofs proofs(st, store, eval);
  const int threads = std::max(1, options.threads);

  // 1. Slices.
  res.slices = unique_slices(request);
  auto t0 = Clock::now();
  count_slices(st, store, eval, threads, &res.slices);
  res.timings_ms.slices = ms_since(t0);

  // 2 and 3, in rounds: a transition the proofs discover is located in the next round.
  for (int round = 0; round < options.max_rounds && !st.stopped(); ++round) {
    t0 = Clock::now();
    locator.locate_all(threads);
    res.timings_ms.transitions += ms_since(t0);
    if (!options.certify_intervals || st.stopped()) break;
    t0 = Clock::now();
    const bool discovered = proofs.prove_all(threads);
    res.timings_ms.intervals += ms_since(t0);
    if (!discovered) break;
    if (round + 1 == options.max_rounds) {
      locator.locate_all(threads);
      st.note("round limit reached: intervals changed by the last discoveries are reported as sampled");
    }
  }
  res.interrupted = st.stopped();

  // Assemble: samples, transitions, intervals, notes.
  res.samples = store.sorted();
  res.transitions = transitions_of(res.samples, st);
  res.intervals = intervals_of(res.samples, proofs.pieces(), options.certify_intervals);
  res.certify_budget_exhausted = proofs.budget_exhausted();
  res.notes = result_notes(st, store, res.certify_budget_exhausted);
  res.engine_calls = st.engine_calls.load();
  res.prover_calls = st.prover_calls.load();
  res.timings_ms.total = ms_since(t_start);
  return res;
}

}  // namespace cuspidal
