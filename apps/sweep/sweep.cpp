// The sweep algorithm (see apps/sweep/sweep.hpp and docs/sweep.md):
//   1. certified counts on the requested slices (a thread pool, one task per slice); a slice the
//      engine cannot certify is stepped around by a tiny exact perturbation, recorded;
//   2. between neighbouring samples with different counts, bisection on certified counts at
//      exact rational points until the bracket is <= rel_tol * L1;
//   3. every run of equal counts is proved constant by the interval box solver, subdivided
//      top-down when the solver is incomplete; a refinement point whose count differs reveals a
//      transition the samples missed, which goes back to step 2.
// All shared state lives in one State object behind one mutex; the engine and the prover are
// called outside it. Results are keyed by exact L1 values, so the output does not depend on
// the number of threads (only an exhausted wall-clock budget can make it do so, and that is
// reported).
#include "apps/sweep/sweep.hpp"

#include <flint/flint.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <set>
#include <thread>

#include "algebra/exact_number.hpp"
#include "roots/box_cusps.hpp"
#include "roots/box_transitions.hpp"

namespace cuspidal {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// A pool that runs tasks which may push further tasks; run() returns when the queue is empty
// and no task is running, or as soon as the in-flight tasks finish after `stop` is set.
class WorkQueue {
 public:
  using Task = std::function<void()>;
  explicit WorkQueue(const std::atomic<bool>* stop) : stop_(stop) {}

  // front = true: depth first (a subdivision is finished before its siblings' parents), so an
  // exhausted budget leaves whole certified stretches rather than a uniformly shallow tree.
  void push(Task t, bool front = false) {
    std::lock_guard<std::mutex> l(m_);
    if (front)
      q_.push_front(std::move(t));
    else
      q_.push_back(std::move(t));
    cv_.notify_one();
  }

  void run(int threads) {
    std::vector<std::thread> workers;
    for (int i = 1; i < threads; ++i)
      workers.emplace_back([this] {
        loop();
        flint_cleanup();  // this thread's FLINT/Arb caches
      });
    loop();
    for (auto& w : workers) w.join();
    if (error_) std::rethrow_exception(error_);
  }

 private:
  bool stopped() const { return stop_ && stop_->load(); }

  void loop() {
    std::unique_lock<std::mutex> l(m_);
    for (;;) {
      cv_.wait_for(l, std::chrono::milliseconds(100),
                   [&] { return !q_.empty() || active_ == 0 || stopped() || error_; });
      if (stopped() || error_) {
        q_.clear();
        cv_.notify_all();
        return;
      }
      if (q_.empty()) {
        if (active_ == 0) {
          cv_.notify_all();
          return;
        }
        continue;
      }
      Task t = std::move(q_.front());
      q_.pop_front();
      ++active_;
      l.unlock();
      std::exception_ptr e;
      try {
        t();
      } catch (...) {
        e = std::current_exception();
      }
      l.lock();
      if (e && !error_) error_ = e;
      --active_;
      cv_.notify_all();
    }
  }

  const std::atomic<bool>* stop_;
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<Task> q_;
  int active_ = 0;
  std::exception_ptr error_;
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

struct State {
  State(const SliceCounter& c, const IntervalProver& p, const SweepOptions& o) : counter(c), prover(p), opt(o) {}
  const SliceCounter& counter;
  const IntervalProver& prover;
  const SweepOptions& opt;

  std::mutex m;
  std::map<mpq_class, SamplePoint> points;        // by `at`: the samples that define runs
  std::map<mpq_class, SamplePoint> rejected;      // uncertified bisection/refinement points
  std::set<std::pair<mpq_class, mpq_class>> given_up;
  std::map<std::pair<mpq_class, mpq_class>, PieceProof> proofs;
  std::map<int, std::vector<SweepPiece>> leaves;  // run index -> proved / sampled pieces
  std::vector<std::string> notes;
  bool discovered = false;
  bool budget_exhausted = false;
  std::atomic<long> engine_calls{0}, prover_calls{0};
  Clock::time_point certify_start;
  bool certify_started = false;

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

  // The count at L1, stepping around a slice the engine cannot certify by L1 +- k delta,
  // delta = L1 / 10^12 (smaller when the neighbours lo_bound < L1 < hi_bound are closer).
  SamplePoint evaluate(const mpq_class& L1, const mpq_class& lo_bound, const mpq_class& hi_bound,
                       const std::string& origin) {
    {
      std::lock_guard<std::mutex> l(m);
      auto it = points.find(L1);
      if (it != points.end()) return it->second;
      it = rejected.find(L1);
      if (it != rejected.end()) return it->second;
    }
    SamplePoint p;
    p.at = p.requested = L1;
    p.origin = origin;
    SliceCount c = count_at(L1);
    p.count = c.count;
    p.certified = c.certified;
    p.reasons = c.reasons;
    if (c.certified) p.certified_by = "engine";
    if (c.certified || stopped()) return p;
    if (opt.box_fallback && prover) {
      ++prover_calls;
      const PieceProof pr = prover(L1, L1, opt.box_fallback_ms);
      if (pr.status == PieceProof::kProved) {
        p.engine_count = c.count;
        p.count = pr.count;
        p.certified = true;
        p.certified_by = "box-krawczyk";
        if (pr.count != c.count) {
          std::lock_guard<std::mutex> l(m);
          notes.push_back("at L1 = " + sweep_number(L1) + " the engine (uncertified) counts " +
                          std::to_string(c.count) + " cusps, the box solver proves " + std::to_string(pr.count));
        }
        return p;
      }
    }
    mpq_class delta = L1 / pow10(12);
    const mpq_class room = std::min(mpq_class(L1 - lo_bound), mpq_class(hi_bound - L1));
    const int n = opt.max_perturbations;
    if (delta * (n + 1) >= room) delta = room / (2 * (n + 1));
    for (int k = 1; k <= n && !stopped(); ++k) {
      const mpq_class L = L1 + (k % 2 ? 1 : -1) * ((k + 1) / 2) * delta;
      if (L <= 0) continue;
      SliceCount ck = count_at(L);
      if (!ck.certified) continue;
      p.requested_reasons = p.reasons;
      p.reasons.clear();
      p.at = L;
      p.perturbed = true;
      p.count = ck.count;
      p.certified = true;
      p.certified_by = "engine";
      return p;
    }
    return p;
  }

  void insert(const SamplePoint& p) {
    std::lock_guard<std::mutex> l(m);
    if (p.certified || p.origin == "slice")
      points.emplace(p.at, p);
    else
      rejected.emplace(p.requested, p);
  }

  bool narrow(const mpq_class& lo, const mpq_class& hi) const { return hi - lo <= opt.rel_tol * lo; }

  // Bisection on counts between two samples with different counts. Runs as one task; a
  // third count in the middle (two transitions in the bracket) spawns a task for the left part.
  void locate(WorkQueue* q, mpq_class lo, int clo, bool lo_cert, mpq_class hi, int chi, bool hi_cert) {
    static const mpq_class fractions[] = {mpq_class(1, 2), mpq_class(3, 8), mpq_class(5, 8), mpq_class(1, 4),
                                          mpq_class(3, 4), mpq_class(1, 8), mpq_class(7, 8)};
    while (!stopped() && !narrow(lo, hi)) {
      // With an uncertified end the transition is uncertified anyway: accept uncertified points.
      const bool accept_uncertified = !(lo_cert && hi_cert);
      bool moved = false;
      for (int attempt = 0; attempt <= opt.max_mid_retries && attempt < 7 && !stopped(); ++attempt) {
        const mpq_class m = near_point(lo, hi, fractions[attempt]);
        if (!(lo < m && m < hi)) continue;
        SamplePoint p = evaluate(m, lo, hi, "bisection");
        if (!(lo < p.at && p.at < hi)) continue;  // a cached point outside: no progress from it
        if (!p.certified && !accept_uncertified) {
          insert(p);
          continue;
        }
        if (!p.certified) {
          std::lock_guard<std::mutex> l(this->m);
          points.emplace(p.at, p);  // kept among the samples, marked uncertified
        } else {
          insert(p);
        }
        if (p.count == clo) {
          lo = p.at;
          lo_cert = p.certified;
        } else if (p.count == chi) {
          hi = p.at;
          hi_cert = p.certified;
        } else {
          const mpq_class l0 = lo, m0 = p.at;
          const int c0 = clo, cm = p.count;
          const bool l0c = lo_cert, mc = p.certified;
          q->push([this, q, l0, c0, l0c, m0, cm, mc] { locate(q, l0, c0, l0c, m0, cm, mc); });
          report([](SweepProgress& s) { ++s.transitions_total; });
          lo = p.at;
          clo = p.count;
          lo_cert = p.certified;
        }
        moved = true;
        break;
      }
      if (!moved) {
        if (!stopped()) {
          std::lock_guard<std::mutex> l(m);
          given_up.insert({lo, hi});
          notes.push_back("transition in [" + sweep_number(lo) + ", " + sweep_number(hi) +
                          "] not narrowed further: no certified count at the bisection points tried");
        }
        break;
      }
    }
    report([](SweepProgress& s) { ++s.transitions_located; });
  }

  std::vector<SamplePoint> sorted_points() {
    std::lock_guard<std::mutex> l(m);
    std::vector<SamplePoint> v;
    for (const auto& kv : points) v.push_back(kv.second);
    return v;
  }

  // Unlocated neighbouring pairs with different counts.
  void locate_all(int threads) {
    WorkQueue q(opt.stop);
    const auto pts = sorted_points();
    int n = 0;
    for (size_t i = 0; i + 1 < pts.size(); ++i) {
      const SamplePoint &a = pts[i], &b = pts[i + 1];
      if (a.count == b.count || narrow(a.at, b.at)) continue;
      {
        std::lock_guard<std::mutex> l(m);
        if (given_up.count({a.at, b.at})) continue;
      }
      ++n;
      q.push([this, &q, a, b] { locate(&q, a.at, a.count, a.certified, b.at, b.count, b.certified); });
    }
    report([n](SweepProgress& s) {
      s.phase = "transitions";
      s.transitions_total += n;
    });
    q.run(threads);
  }

  double certify_remaining_ms() {
    std::lock_guard<std::mutex> l(m);
    if (!certify_started) {
      certify_started = true;
      certify_start = Clock::now();
    }
    return opt.certify_budget_ms - ms_since(certify_start);
  }

  void leaf(int run, const mpq_class& lo, const mpq_class& hi, bool certified, const std::string& method,
            const std::string& detail, int box_count = -1) {
    SweepPiece p;
    p.lo = lo;
    p.hi = hi;
    p.certified = certified;
    p.method = method;
    p.detail = detail;
    p.box_count = box_count;
    {
      std::lock_guard<std::mutex> l(m);
      leaves[run].push_back(p);
    }
    report([](SweepProgress& s) { ++s.pieces_done; });
  }

  // Prove that every L1 in [lo, hi] has `count` cusps; subdivide when the prover is incomplete.
  void prove(WorkQueue* q, int run, mpq_class lo, mpq_class hi, int depth, int count) {
    if (stopped()) return leaf(run, lo, hi, false, "sampled", "interrupted");
    PieceProof pr;
    bool cached = false;
    {
      std::lock_guard<std::mutex> l(m);
      auto it = proofs.find({lo, hi});
      if (it != proofs.end()) {
        pr = it->second;
        cached = true;
      }
    }
    if (!cached) {
      const double remaining = certify_remaining_ms();
      if (remaining <= 0) {
        {
          std::lock_guard<std::mutex> l(m);
          budget_exhausted = true;
        }
        return leaf(run, lo, hi, false, "sampled", "certification budget exhausted");
      }
      ++prover_calls;
      pr = prover(lo, hi, remaining);
      std::lock_guard<std::mutex> l(m);
      // A result cut short by the wall-clock budget is not cached: it says nothing stable.
      if (pr.status != PieceProof::kIncomplete || !pr.stopped_by_time)
        proofs[{lo, hi}] = pr;
    }
    if (pr.status == PieceProof::kProved) {
      if (pr.count == count) return leaf(run, lo, hi, true, "box-krawczyk", pr.detail);
      {
        std::lock_guard<std::mutex> l(m);
        notes.push_back("disagreement on [" + sweep_number(lo) + ", " + sweep_number(hi) + "]: the box solver proves " +
                        std::to_string(pr.count) + " cusps for every L1, the engine's samples give " +
                        std::to_string(count));
      }
      return leaf(run, lo, hi, false, "sampled", "box solver proves a different count (" + std::to_string(pr.count) + ")",
                  pr.count);
    }
    if (pr.status == PieceProof::kUnavailable) return leaf(run, lo, hi, false, "sampled", pr.detail);
    if (depth >= opt.max_piece_depth || hi == lo)
      return leaf(run, lo, hi, false, "sampled", pr.detail + " (subdivision limit reached)");
    if (hi - lo <= opt.rel_tol * lo)
      return leaf(run, lo, hi, false, "sampled", pr.detail + " (piece as narrow as a transition bracket)");
    // Split at the likely event the prover pointed at (evaluated by the engine first: a pair of
    // cusps may live only there), else at the sample nearest the middle, or a new refinement point.
    mpq_class split;
    bool have = false;
    if (pr.has_hint && pr.hint_lo >= lo && pr.hint_hi <= hi) {
      // The event box usually straddles the birth or death of a pair: probe near both of its
      // ends and its middle, so that the side inside a short window is seen.
      const mpq_class w = pr.hint_hi - pr.hint_lo;
      const mpq_class probes[3] = {shortest_decimal(pr.hint_hi - w / 4, pr.hint_hi),
                                   shortest_decimal(pr.hint_lo, pr.hint_lo + w / 4),
                                   shortest_decimal(pr.hint_lo + 3 * w / 8, pr.hint_lo + 5 * w / 8)};
      for (const mpq_class& h : probes) {
        if (!(h > lo && h < hi)) continue;
        SamplePoint p = evaluate(h, lo, hi, "refinement");
        insert(p);
        if (p.certified && p.count != count) {
          std::lock_guard<std::mutex> l(m);
          discovered = true;
          notes.push_back("hidden transition: the point " + sweep_number(p.at) + " where the transition proof found a "
                          "likely event has " + std::to_string(p.count) + " cusps inside a run of " +
                          std::to_string(count));
          return;
        }
        if (p.certified && !have) {
          split = p.at;
          have = true;
        }
      }
    }
    if (!have) {
      std::lock_guard<std::mutex> l(m);
      const mpq_class mid = (lo + hi) / 2;
      for (auto it = points.upper_bound(lo); it != points.end() && it->first < hi; ++it) {
        if (!have || abs(it->first - mid) < abs(split - mid)) split = it->first;
        have = true;
      }
    }
    if (!have) {
      const mpq_class m0 = near_point(lo, hi, mpq_class(1, 2));
      SamplePoint p = evaluate(m0, lo, hi, "refinement");
      if (!p.certified) {
        insert(p);
        return leaf(run, lo, hi, false, "sampled", pr.detail + "; the refinement point " + sweep_number(m0) +
                                                       " has no certified count");
      }
      insert(p);
      if (p.count != count) {
        std::lock_guard<std::mutex> l(m);
        discovered = true;
        notes.push_back("hidden transition: the refinement point " + sweep_number(p.at) + " has " +
                        std::to_string(p.count) + " cusps inside a run of " + std::to_string(count));
        return;
      }
      split = p.at;
    }
    report([](SweepProgress& s) { s.pieces_total += 1; });  // one leaf becomes two
    // Depth first, except for slivers (< 1e-6 relative): those are where a run ends at a
    // transition, and proving ever closer to it is left until everything wider has been tried.
    const mpq_class sliver = lo / 1000000;
    q->push([this, q, run, split, hi, depth, count] { prove(q, run, split, hi, depth + 1, count); },
            hi - split >= sliver);
    q->push([this, q, run, lo, split, depth, count] { prove(q, run, lo, split, depth + 1, count); },
            split - lo >= sliver);
  }

  struct Run {
    size_t first, last;  // indices into the sorted points
  };

  static std::vector<Run> runs_of(const std::vector<SamplePoint>& pts) {
    std::vector<Run> runs;
    for (size_t i = 0; i < pts.size();) {
      size_t j = i;
      while (j + 1 < pts.size() && pts[j + 1].count == pts[i].count) ++j;
      runs.push_back({i, j});
      i = j + 1;
    }
    return runs;
  }

  // One round of interval proofs; returns true when a hidden transition was discovered.
  bool prove_all(int threads) {
    const auto pts = sorted_points();
    const auto runs = runs_of(pts);
    {
      std::lock_guard<std::mutex> l(m);
      leaves.clear();
      discovered = false;
    }
    report([&](SweepProgress& s) {
      s.phase = "intervals";
      s.pieces_done = 0;
      s.pieces_total = int(runs.size());
    });
    WorkQueue q(opt.stop);
    for (size_t r = 0; r < runs.size(); ++r) {
      const mpq_class lo = pts[runs[r].first].at, hi = pts[runs[r].last].at;
      const int c = pts[runs[r].first].count;
      const int run = int(r);
      q.push([this, &q, run, lo, hi, c] { prove(&q, run, lo, hi, 0, c); });
    }
    q.run(threads);
    std::lock_guard<std::mutex> l(m);
    return discovered;
  }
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

}  // namespace

std::string sweep_number(const mpq_class& x) { return exact_decimal_or_fraction(x); }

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
                                       long max_slices) {
  std::vector<mpq_class> v;
  for (long k = 0;; ++k) {
    mpq_class x = from + step * k;
    x.canonicalize();
    if (x > to) break;
    if (long(v.size()) >= max_slices)
      throw InputError("--step", "gives more than " + std::to_string(max_slices) + " slices");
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
  const int threads = std::max(1, options.threads);

  // The unique slices, increasing.
  std::map<mpq_class, std::string> wanted;
  for (size_t i = 0; i < request.L1.size(); ++i) {
    const std::string src = i < request.source.size() ? request.source[i] : "grid";
    auto it = wanted.find(request.L1[i]);
    if (it == wanted.end())
      wanted.emplace(request.L1[i], src);
    else if (it->second.find(src) == std::string::npos)
      it->second += "+" + src;
  }
  std::vector<mpq_class> L;
  for (const auto& kv : wanted) {
    SweepSlice s;
    s.L1 = kv.first;
    s.source = kv.second;
    res.slices.push_back(s);
    L.push_back(kv.first);
  }
  const int n = int(L.size());

  // 1. Slices.
  st.report([n](SweepProgress& s) {
    s.phase = "slices";
    s.slices_total = n;
  });
  {
    auto t0 = Clock::now();
    WorkQueue q(options.stop);
    std::vector<SamplePoint> got(n);
    std::vector<char> done(n, 0);
    for (int i = 0; i < n; ++i)
      q.push([&, i] {
        if (st.stopped()) return;
        const mpq_class lo = i > 0 ? L[i - 1] : mpq_class(0);
        const mpq_class hi = i + 1 < n ? L[i + 1] : mpq_class(L[i] * 2);
        SamplePoint p = st.evaluate(L[i], lo, hi, "slice");
        if (st.stopped() && !p.certified) return;  // perturbation cut short: not done
        got[i] = p;
        done[i] = 1;
        st.insert(p);
        st.report([](SweepProgress& s) { ++s.slices_done; });
      });
    q.run(threads);
    for (int i = 0; i < n; ++i) {
      res.slices[i].done = done[i];
      if (done[i]) res.slices[i].point = got[i];
    }
    res.timings_ms.slices = ms_since(t0);
  }

  // 2 and 3, in rounds.
  for (int round = 0; round < options.max_rounds && !st.stopped(); ++round) {
    auto t0 = Clock::now();
    st.locate_all(threads);
    res.timings_ms.transitions += ms_since(t0);
    if (!options.certify_intervals || st.stopped()) break;
    t0 = Clock::now();
    const bool discovered = st.prove_all(threads);
    res.timings_ms.intervals += ms_since(t0);
    if (!discovered) break;
    if (round + 1 == options.max_rounds) {
      st.locate_all(threads);
      st.notes.push_back("round limit reached: intervals changed by the last discoveries are reported as sampled");
    }
  }
  res.interrupted = st.stopped();

  // Assemble: samples, transitions, intervals.
  res.samples = st.sorted_points();
  const auto& pts = res.samples;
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
    res.transitions.push_back(t);
  }
  const auto runs = State::runs_of(pts);
  for (size_t r = 0; r < runs.size(); ++r) {
    SweepInterval iv;
    iv.lo = pts[runs[r].first].at;
    iv.hi = pts[runs[r].last].at;
    iv.count = pts[runs[r].first].count;
    iv.samples = int(runs[r].last - runs[r].first + 1);
    iv.samples_certified = true;
    for (size_t i = runs[r].first; i <= runs[r].last; ++i) iv.samples_certified &= pts[i].certified;
    // The last round's pieces that lie inside this run (a run is unchanged when its pieces
    // cover it); gaps are reported as sampled.
    std::vector<SweepPiece> inside;
    for (const auto& kv : st.leaves)
      for (const auto& p : kv.second)
        if (iv.lo <= p.lo && p.hi <= iv.hi) inside.push_back(p);
    std::sort(inside.begin(), inside.end(), [](const SweepPiece& a, const SweepPiece& b) {
      return a.lo < b.lo || (a.lo == b.lo && a.hi < b.hi);
    });
    mpq_class at = iv.lo;
    for (const auto& p : inside) {
      if (p.lo < at) continue;  // overlap: an older piece (cannot happen within one round)
      if (p.lo > at) iv.pieces.push_back({at, p.lo, false, "sampled", options.certify_intervals ? "not examined" : "interval proofs off"});
      iv.pieces.push_back(p);
      at = p.hi;
    }
    if (at < iv.hi || iv.pieces.empty())
      iv.pieces.push_back({at, iv.hi, false, "sampled", options.certify_intervals ? "not examined" : "interval proofs off"});
    iv.pieces = merge_pieces(iv.pieces);
    iv.certified = true;
    int proved = 0;
    for (const auto& p : iv.pieces) {
      iv.certified &= p.certified;
      proved += p.certified;
    }
    iv.method = iv.certified ? "box-krawczyk" : proved ? "box-krawczyk+sampled" : "sampled";
    res.intervals.push_back(iv);
  }
  // Notes are collected in completion order: sorted, so that the output does not depend on threads.
  res.notes = st.notes;
  std::sort(res.notes.begin(), res.notes.end());
  res.notes.erase(std::unique(res.notes.begin(), res.notes.end()), res.notes.end());
  if (!st.rejected.empty())
    res.notes.push_back(std::to_string(st.rejected.size()) +
                        " bisection/refinement point(s) had no certified count and were not used");
  res.certify_budget_exhausted = st.budget_exhausted;
  if (st.budget_exhausted) res.notes.push_back("the interval-proof budget was exhausted: some pieces are only sampled");
  res.engine_calls = st.engine_calls.load();
  res.prover_calls = st.prover_calls.load();
  res.timings_ms.total = ms_since(t_start);
  return res;
}

}  // namespace cuspidal
