// Certified interval branch-and-bound for the cusps of a 3-RPR slice; see box_cusps.hpp and
// docs/box-solver.md. Everything is evaluated on Arb balls; doubles only name box corners
// (exactly representable) and the preconditioner of the Krawczyk operator (any matrix works).
#include "roots/box_cusps.hpp"
#include "algebra/stopwatch.hpp"
#include "roots/box_jets.hpp"

#include <arb.h>
#include <flint/fmpq.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <sstream>

namespace cuspidal {
namespace {
using namespace boxjets;


// ---------------------------------------------------------------------------------------------
struct Box {
  double t_lo, t_hi, a_lo, a_hi;
  int depth;
};

struct Solution {
  Arb T[2];  // tight enclosure (for every L1)
  Arb U[2];  // uniqueness region of the zero of (g, h_row)
  int row;
};

class Solver {
 public:
  Solver(const Geometry& geo, const mpq_class& L_lo, const mpq_class& L_hi, const BoxCuspOptions& opt)
      : opt_(opt), prec_(std::max<long>(opt.precision_bits, 53)), map_(geo, L_lo, L_hi, prec_) {
    arb_const_pi(twopi_.get(), prec_);
    arb_mul_2exp_si(twopi_.get(), twopi_.get(), 1);
  }

  BoxCuspResult run();

 private:
  enum class Kraw { Success, Empty, Fail };

  // Krawczyk operator of (g, h_row) on the box (X0, X1); K receives the image.
  Kraw krawczyk(const Arb& X0, const Arb& X1, int row, Arb K[2]);
  // Validates and records the zero proved unique in X by a Krawczyk success. Returns false with
  // `reason` when the zero cannot be shown to be a cusp (then the caller subdivides).
  bool record(const Arb& X0, const Arb& X1, int row, std::string* reason);
  // Is the ball box B (shifted by 2 pi k) inside a known uniqueness region?
  bool inside_known(const Arb& B0, const Arb& B1);
  // vp_ at the midpoint and vb_ on the box (kept while the box does not change).
  void eval_box(const Arb& X0, const Arb& X1) {
    if (cache_valid_ && arb_equal(cache_[0].get(), X0.get()) && arb_equal(cache_[1].get(), X1.get())) return;
    Arb y0, y1;
    arb_get_mid_arb(y0.get(), X0.get());
    arb_get_mid_arb(y1.get(), X1.get());
    map_.evaluate_tight(vp_, y0, y1);
    map_.evaluate_tight(vb_, X0, X1);
    arb_set(cache_[0].get(), X0.get());
    arb_set(cache_[1].get(), X1.get());
    cache_valid_ = true;
  }
  void fail(const std::string& why) {
    if (why_.empty()) why_ = why;
  }
  static std::string box_text(const Box& b) {
    std::ostringstream s;
    s.precision(17);
    s << "theta1 in [" << b.t_lo << ", " << b.t_hi << "], alpha in [" << b.a_lo << ", " << b.a_hi << "]";
    return s.str();
  }

  const BoxCuspOptions& opt_;
  slong prec_;
  PoseMap map_;
  Arb twopi_;
  Values vp_, vb_;  // scratch: point and box evaluations
  Arb cache_[2];   // the box vp_, vb_ belong to
  bool cache_valid_ = false;
  std::vector<Solution> sols_;
  std::string why_;
  bool ambiguous_ = false;
  long kraw_ok_ = 0;
  double last_spread_ = 0;  // radius of C G(y, [L1]) in the last Krawczyk call
};

Solver::Kraw Solver::krawczyk(const Arb& X0, const Arb& X1, int row, Arb K[2]) {
  const slong prec = prec_;
  Arb y0, y1;
  arb_get_mid_arb(y0.get(), X0.get());
  arb_get_mid_arb(y1.get(), X1.get());
  eval_box(X0, X1);
  const Jet& hp = vp_.h[row - 1];
  double j11 = mid_d(vp_.g.at(1, 0)), j12 = mid_d(vp_.g.at(0, 1));
  double j21 = mid_d(hp.at(1, 0)), j22 = mid_d(hp.at(0, 1));
  double det = j11 * j22 - j12 * j21;
  if (!std::isfinite(det) || det == 0) return Kraw::Fail;
  double C[2][2] = {{j22 / det, -j12 / det}, {-j21 / det, j11 / det}};
  if (!std::isfinite(C[0][0] + C[0][1] + C[1][0] + C[1][1])) return Kraw::Fail;
  Arb G[2], CG;
  arb_set(G[0].get(), vp_.g.at(0, 0).get());
  arb_set(G[1].get(), hp.at(0, 0).get());
  const Jet& hb = vb_.h[row - 1];
  Arb dx[2], m, Cij;
  arb_sub(dx[0].get(), X0.get(), y0.get(), prec);
  arb_sub(dx[1].get(), X1.get(), y1.get(), prec);
  // Interval Jacobian of (g, h) on the box: naive, intersected with the centred form
  // grad(y) + Hessian(X) (X - y).
  Arb Jb[2][2];
  centred_gradient(Jb[0], vp_.g, vb_.g, dx[0], dx[1], prec);
  centred_gradient(Jb[1], hp, hb, dx[0], dx[1], prec);
  arb_srcptr J[2][2] = {{Jb[0][0].get(), Jb[0][1].get()}, {Jb[1][0].get(), Jb[1][1].get()}};
  const arb_srcptr y[2] = {y0.get(), y1.get()};
  const arb_srcptr X[2] = {X0.get(), X1.get()};
  bool empty = false;
  last_spread_ = 0;
  for (int i = 0; i < 2; ++i) {
    arb_zero(CG.get());
    for (int j = 0; j < 2; ++j) {
      arb_set_d(Cij.get(), C[i][j]);
      arb_addmul(CG.get(), Cij.get(), G[j].get(), prec);
    }
    last_spread_ = std::max(last_spread_, mag_get_d(arb_radref(CG.get())));
    arb_sub(K[i].get(), y[i], CG.get(), prec);
    for (int j = 0; j < 2; ++j) {
      // m = delta_ij - sum_k C_ik J_kj
      arb_set_si(m.get(), i == j ? 1 : 0);
      for (int k = 0; k < 2; ++k) {
        arb_set_d(Cij.get(), C[i][k]);
        arb_submul(m.get(), Cij.get(), J[k][j], prec);
      }
      arb_addmul(K[i].get(), m.get(), dx[j].get(), prec);
    }
    if (!arb_overlaps(K[i].get(), X[i])) empty = true;
  }
  if (empty) return Kraw::Empty;
  if (strictly_inside(K[0], X0) && strictly_inside(K[1], X1)) return Kraw::Success;
  return Kraw::Fail;
}

bool Solver::inside_known(const Arb& B0, const Arb& B1) {
  Arb s0, s1;
  for (const Solution& S : sols_)
    for (int k0 = -1; k0 <= 1; ++k0)
      for (int k1 = -1; k1 <= 1; ++k1) {
        arb_mul_si(s0.get(), twopi_.get(), k0, prec_);
        arb_add(s0.get(), s0.get(), B0.get(), prec_);
        arb_mul_si(s1.get(), twopi_.get(), k1, prec_);
        arb_add(s1.get(), s1.get(), B1.get(), prec_);
        if (arb_contains(S.U[0].get(), s0.get()) && arb_contains(S.U[1].get(), s1.get())) return true;
      }
  return false;
}

bool Solver::record(const Arb& X0, const Arb& X1, int row, std::string* reason) {
  const slong prec = prec_;
  Solution S;
  S.row = row;
  arb_set(S.T[0].get(), X0.get());
  arb_set(S.T[1].get(), X1.get());
  // Tighten: T <- K(T) ∩ T (every zero in T stays in K(T)).
  Arb K[2];
  for (int it = 0; it < 100; ++it) {
    double w_before = mag_get_d(arb_radref(S.T[0].get())) + mag_get_d(arb_radref(S.T[1].get()));
    Kraw k = krawczyk(S.T[0], S.T[1], row, K);
    if (k == Kraw::Empty) {  // cannot happen after a success on a superset; be safe
      *reason = "Krawczyk image left its box while tightening";
      return false;
    }
    for (int i = 0; i < 2; ++i)
      if (!arb_intersection(S.T[i].get(), S.T[i].get(), K[i].get(), prec)) {
        *reason = "empty intersection while tightening";
        return false;
      }
    double w_after = mag_get_d(arb_radref(S.T[0].get())) + mag_get_d(arb_radref(S.T[1].get()));
    if (w_after > 0.9 * w_before) break;  // converged (quadratically, once small)
  }
  // The zero is a cusp: kernel row nonzero, L2 > 0, L3 > 0 on T (for every L1).
  cache_valid_ = false;
  map_.evaluate_tight(vb_, S.T[0], S.T[1]);
  const bool row_ok = row == 1 ? !(arb_contains_zero(vb_.a.get()) && arb_contains_zero(vb_.b.get()))
                               : !(arb_contains_zero(vb_.c.get()) && arb_contains_zero(vb_.d.get()));
  if (!row_ok) {
    *reason = "a zero of (g, h) where row " + std::to_string(row) + " of dF cannot be shown nonzero";
    return false;
  }
  if (!arb_is_positive(vb_.f2.get()) || !arb_is_positive(vb_.f3.get())) {
    *reason = "a solution box cannot be separated from a point with L2 = 0 or L3 = 0";
    return false;
  }
  // Uniqueness region centred on the zero (so that a neighbour's copy falls inside it).
  double c0 = mid_d(S.T[0]), c1 = mid_d(S.T[1]);
  double tr = std::max(mag_get_d(arb_radref(S.T[0].get())), mag_get_d(arb_radref(S.T[1].get())));
  double r = std::max(mag_get_d(arb_radref(X0.get())), mag_get_d(arb_radref(X1.get())));
  bool have_u = false;
  for (int tries = 0; tries < 30 && r > 4 * tr; ++tries, r *= 0.5) {
    set_interval(S.U[0], c0 - r, c0 + r, prec);
    set_interval(S.U[1], c1 - r, c1 + r, prec);
    if (!arb_contains(S.U[0].get(), S.T[0].get()) || !arb_contains(S.U[1].get(), S.T[1].get())) continue;
    if (krawczyk(S.U[0], S.U[1], row, K) == Kraw::Success) {
      have_u = true;
      break;
    }
  }
  if (!have_u) {
    arb_set(S.U[0].get(), X0.get());
    arb_set(S.U[1].get(), X1.get());
  }
  // Merge with the known cusps (torus: compare modulo 2 pi in each coordinate).
  Arb s0, s1;
  bool overlap = false;
  for (const Solution& E : sols_)
    for (int k0 = -1; k0 <= 1; ++k0)
      for (int k1 = -1; k1 <= 1; ++k1) {
        arb_mul_si(s0.get(), twopi_.get(), k0, prec);
        arb_add(s0.get(), s0.get(), S.T[0].get(), prec);
        arb_mul_si(s1.get(), twopi_.get(), k1, prec);
        arb_add(s1.get(), s1.get(), S.T[1].get(), prec);
        // Each cusp is a zero of both (g, h_1) and (g, h_2), so E's uniqueness applies.
        if (arb_contains(E.U[0].get(), s0.get()) && arb_contains(E.U[1].get(), s1.get())) return true;
        Arb f0, f1;  // E.T shifted by -2 pi k
        arb_mul_si(f0.get(), twopi_.get(), -k0, prec);
        arb_add(f0.get(), f0.get(), E.T[0].get(), prec);
        arb_mul_si(f1.get(), twopi_.get(), -k1, prec);
        arb_add(f1.get(), f1.get(), E.T[1].get(), prec);
        if (arb_contains(S.U[0].get(), f0.get()) && arb_contains(S.U[1].get(), f1.get())) return true;
        if (arb_overlaps(E.T[0].get(), s0.get()) && arb_overlaps(E.T[1].get(), s1.get())) overlap = true;
      }
  if (overlap) {
    ambiguous_ = true;
    fail("two certified cusp enclosures overlap but neither lies in the other's uniqueness region");
  }
  sols_.push_back(S);
  return true;
}

BoxCuspResult Solver::run() {
  using clock = SteadyClock;
  const auto t0 = clock::now();
  BoxCuspResult res;
  const slong prec = prec_;

  // The domain [-P, P]^2 with P the double just above pi: it covers a full period, and the
  // duplicates this overlap can create are merged modulo 2 pi.
  const double P = std::nextafter(M_PI, 4.0);
  {
    Arb pi, Pb;
    arb_const_pi(pi.get(), prec);
    arb_set_d(Pb.get(), P);
    if (!arb_lt(pi.get(), Pb.get())) {
      res.why = "internal: the domain bound is not above pi";
      return res;
    }
  }
  const int N = std::max(1, opt_.initial_grid);
  std::vector<double> e(N + 1);
  for (int i = 0; i <= N; ++i) e[i] = -P + (2 * P) * i / N;
  e[0] = -P;
  e[N] = P;
  std::deque<Box> queue;  // breadth first: large boxes (and their proofs) come first
  for (int i = N - 1; i >= 0; --i)
    for (int j = N - 1; j >= 0; --j) queue.push_back(Box{e[i], e[i + 1], e[j], e[j + 1], 0});

  Arb X0, X1, y0, y1, dx0, dx1, t;
  bool budget_hit = false;
  while (!queue.empty()) {
    Box bx = queue.front();
    queue.pop_front();
    ++res.boxes;
    res.max_depth = std::max(res.max_depth, bx.depth);
    if (res.boxes > opt_.max_boxes) {
      budget_hit = true;
      fail("box budget exhausted (" + std::to_string(opt_.max_boxes) + " boxes)");
      break;
    }
    if ((res.boxes & 63) == 0) {
      double ms = ms_since(t0);
      if (ms > opt_.time_budget_ms) {
        budget_hit = true;
        res.stopped_by_time = true;
        fail("time budget exhausted (" + std::to_string(opt_.time_budget_ms) + " ms)");
        break;
      }
    }
    set_interval(X0, bx.t_lo, bx.t_hi, prec);
    set_interval(X1, bx.a_lo, bx.a_hi, prec);
    if (inside_known(X0, X1)) continue;  // its only possible cusp is already recorded

    // Exclusion: g, h_1 or h_2 certainly nonzero on the box (for every L1).
    arb_get_mid_arb(y0.get(), X0.get());
    arb_get_mid_arb(y1.get(), X1.get());
    arb_sub(dx0.get(), X0.get(), y0.get(), prec);
    arb_sub(dx1.get(), X1.get(), y1.get(), prec);
    eval_box(X0, X1);
    const bool excluded = excludes_cusp_system(vp_, vb_, dx0, dx1, prec);
    if (excluded) {
      ++res.excluded;
      continue;
    }

    const double wt = bx.t_hi - bx.t_lo, wa = bx.a_hi - bx.a_lo;
    bool resolved = false;
    std::string reason;
    // How far a zero of (g, h_r) can move across the L1 interval, as seen by the Krawczyk calls
    // on the box (the smaller over both rows: the box is hopeless only if it is for both).
    double spread = 0;
    bool spread_set = false;
    if (std::max(wt, wa) <= opt_.krawczyk_width) {
      // Row order: a row certainly nonzero on the box first.
      const bool r1 = !(arb_contains_zero(vb_.a.get()) && arb_contains_zero(vb_.b.get()));
      const bool r2 = !(arb_contains_zero(vb_.c.get()) && arb_contains_zero(vb_.d.get()));
      int rows[2] = {1, 2};
      if (r2 && !r1) std::swap(rows[0], rows[1]);
      Arb K[2], Z0, Z1;
      for (int inflate = 0; inflate < 2 && !resolved; ++inflate) {
        if (inflate == 0) {
          arb_set(Z0.get(), X0.get());
          arb_set(Z1.get(), X1.get());
        } else {  // the zero may sit on the box's edge: try a 1.5x box around it
          set_interval(Z0, bx.t_lo - 0.25 * wt, bx.t_hi + 0.25 * wt, prec);
          set_interval(Z1, bx.a_lo - 0.25 * wa, bx.a_hi + 0.25 * wa, prec);
        }
        for (int ri = 0; ri < 2 && !resolved; ++ri) {
          Kraw k = krawczyk(Z0, Z1, rows[ri], K);
          if (inflate == 0) {
            spread = spread_set ? std::min(spread, last_spread_) : last_spread_;
            spread_set = true;
          }
          if (k == Kraw::Empty) {  // no zero in Z, which contains the box
            ++res.excluded;
            resolved = true;
          } else if (k == Kraw::Success) {
            ++kraw_ok_;
            // Z contains the box, so the box's only possible cusp is Z's zero.
            if (record(Z0, Z1, rows[ri], &reason)) resolved = true;
          }
        }
      }
    }
    if (resolved) continue;
    if (map_.interval() && spread > std::max(wt, wa) && std::max(wt, wa) < opt_.krawczyk_width / 16) {
      // The image C G(y, [L1]) alone is wider than the box: neither this box nor its parts can
      // pass Krawczyk for the whole L1 interval (the zero moves by more than the box).
      ++res.unresolved;
      res.interval_too_wide = true;
      fail("the L1 interval is too wide: a solution of the cusp equations moves by more than the box " +
           box_text(bx) + " across it");
      if (!opt_.keep_going) break;
      continue;
    }
    if (std::max(wt, wa) < opt_.min_width) {
      ++res.unresolved;
      fail("undecided box at the minimum width: " + box_text(bx) + (reason.empty() ? "" : " (" + reason + ")"));
      if (!opt_.keep_going) break;
      continue;
    }
    if (wt >= wa) {
      double m = 0.5 * (bx.t_lo + bx.t_hi);
      queue.push_back(Box{m, bx.t_hi, bx.a_lo, bx.a_hi, bx.depth + 1});
      queue.push_back(Box{bx.t_lo, m, bx.a_lo, bx.a_hi, bx.depth + 1});
    } else {
      double m = 0.5 * (bx.a_lo + bx.a_hi);
      queue.push_back(Box{bx.t_lo, bx.t_hi, m, bx.a_hi, bx.depth + 1});
      queue.push_back(Box{bx.t_lo, bx.t_hi, bx.a_lo, m, bx.depth + 1});
    }
  }
  res.unresolved += long(queue.size());  // left when a budget ran out or on an early stop

  // Report: tight boxes shifted so that their midpoints lie in [-pi, pi].
  for (const Solution& S : sols_) {
    BoxCusp c;
    c.kernel_row = S.row;
    Arb s[2];
    for (int i = 0; i < 2; ++i) {
      double m = mid_d(S.T[i]);
      long k = 0;
      if (m > M_PI) k = -1;
      if (m < -M_PI) k = 1;
      arb_mul_si(s[i].get(), twopi_.get(), k, prec);
      arb_add(s[i].get(), s[i].get(), S.T[i].get(), prec);
    }
    c.theta1_lo = lower_d(s[0]);
    c.theta1_hi = upper_d(s[0]);
    c.alpha_lo = lower_d(s[1]);
    c.alpha_hi = upper_d(s[1]);
    res.cusps.push_back(c);
  }
  std::sort(res.cusps.begin(), res.cusps.end(),
            [](const BoxCusp& a, const BoxCusp& b) { return a.theta1_mid() < b.theta1_mid(); });
  res.krawczyk_proofs = kraw_ok_;
  res.complete = !budget_hit && res.unresolved == 0 && !ambiguous_;
  res.why = res.complete ? "" : why_;
  res.elapsed_ms = ms_since(t0);
  return res;
}

}  // namespace

BoxCuspResult box_cusps(const Geometry& g, const mpq_class& L1_lo, const mpq_class& L1_hi,
                        const BoxCuspOptions& opt) {
  if (L1_lo > L1_hi) {
    BoxCuspResult r;
    r.why = "empty L1 interval (L1_lo > L1_hi)";
    return r;
  }
  if (L1_lo <= 0) {
    BoxCuspResult r;
    r.why = "L1 must be positive on the whole interval (at L1 = 0 theta1 is not a coordinate)";
    return r;
  }
  Solver s(g, L1_lo, L1_hi, opt);
  return s.run();
}

}  // namespace cuspidal
