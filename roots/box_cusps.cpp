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
  Ball T[2];  // tight enclosure (for every L1)
  Ball U[2];  // uniqueness region of the zero of (g, h_row)
  int row;
};

class Solver {
 public:
  Solver(const Geometry& geo, const mpq_class& L_lo, const mpq_class& L_hi, const BoxCuspOptions& opt)
      : opt_(opt), prec_(std::max<long>(opt.precision_bits, 53)), map_(geo, L_lo, L_hi, prec_) {
    arb_const_pi(twopi_.p(), prec_);
    arb_mul_2exp_si(twopi_.p(), twopi_.p(), 1);
  }

  BoxCuspResult run();

 private:
  enum class Kraw { Success, Empty, Fail };

  // Krawczyk operator of (g, h_row) on the box (X0, X1); K receives the image.
  Kraw krawczyk(const arb_t X0, const arb_t X1, int row, Ball K[2]);
  // Validates and records the zero proved unique in X by a Krawczyk success. Returns false with
  // `reason` when the zero cannot be shown to be a cusp (then the caller subdivides).
  bool record(const arb_t X0, const arb_t X1, int row, std::string* reason);
  // Is the ball box B (shifted by 2 pi k) inside a known uniqueness region?
  bool inside_known(const arb_t B0, const arb_t B1);
  // vp_ at the midpoint and vb_ on the box (kept while the box does not change).
  void eval_box(const arb_t X0, const arb_t X1) {
    if (cache_valid_ && arb_equal(cache_[0].p(), X0) && arb_equal(cache_[1].p(), X1)) return;
    Ball y0, y1;
    arb_get_mid_arb(y0.p(), X0);
    arb_get_mid_arb(y1.p(), X1);
    map_.evaluate_tight(vp_, y0.p(), y1.p());
    map_.evaluate_tight(vb_, X0, X1);
    arb_set(cache_[0].p(), X0);
    arb_set(cache_[1].p(), X1);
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
  Ball twopi_;
  Values vp_, vb_;  // scratch: point and box evaluations
  Ball cache_[2];   // the box vp_, vb_ belong to
  bool cache_valid_ = false;
  std::vector<Solution> sols_;
  std::string why_;
  bool ambiguous_ = false;
  long kraw_ok_ = 0;
  double last_spread_ = 0;  // radius of C G(y, [L1]) in the last Krawczyk call
};

Solver::Kraw Solver::krawczyk(const arb_t X0, const arb_t X1, int row, Ball K[2]) {
  const slong prec = prec_;
  Ball y0, y1;
  arb_get_mid_arb(y0.p(), X0);
  arb_get_mid_arb(y1.p(), X1);
  eval_box(X0, X1);
  const Jet& hp = vp_.h[row - 1];
  double j11 = mid_d(vp_.g.at(1, 0)), j12 = mid_d(vp_.g.at(0, 1));
  double j21 = mid_d(hp.at(1, 0)), j22 = mid_d(hp.at(0, 1));
  double det = j11 * j22 - j12 * j21;
  if (!std::isfinite(det) || det == 0) return Kraw::Fail;
  double C[2][2] = {{j22 / det, -j12 / det}, {-j21 / det, j11 / det}};
  if (!std::isfinite(C[0][0] + C[0][1] + C[1][0] + C[1][1])) return Kraw::Fail;
  Ball G[2], CG;
  arb_set(G[0].p(), vp_.g.at(0, 0));
  arb_set(G[1].p(), hp.at(0, 0));
  const Jet& hb = vb_.h[row - 1];
  Ball dx[2], m, Cij;
  arb_sub(dx[0].p(), X0, y0.p(), prec);
  arb_sub(dx[1].p(), X1, y1.p(), prec);
  // Interval Jacobian of (g, h) on the box: naive, intersected with the centred form
  // grad(y) + Hessian(X) (X - y).
  Ball Jb[2][2];
  centred_gradient(Jb[0], vp_.g, vb_.g, dx[0].p(), dx[1].p(), prec);
  centred_gradient(Jb[1], hp, hb, dx[0].p(), dx[1].p(), prec);
  arb_srcptr J[2][2] = {{Jb[0][0].p(), Jb[0][1].p()}, {Jb[1][0].p(), Jb[1][1].p()}};
  const arb_srcptr y[2] = {y0.p(), y1.p()};
  const arb_srcptr X[2] = {X0, X1};
  bool empty = false;
  last_spread_ = 0;
  for (int i = 0; i < 2; ++i) {
    arb_zero(CG.p());
    for (int j = 0; j < 2; ++j) {
      arb_set_d(Cij.p(), C[i][j]);
      arb_addmul(CG.p(), Cij.p(), G[j].p(), prec);
    }
    last_spread_ = std::max(last_spread_, mag_get_d(arb_radref(CG.p())));
    arb_sub(K[i].p(), y[i], CG.p(), prec);
    for (int j = 0; j < 2; ++j) {
      // m = delta_ij - sum_k C_ik J_kj
      arb_set_si(m.p(), i == j ? 1 : 0);
      for (int k = 0; k < 2; ++k) {
        arb_set_d(Cij.p(), C[i][k]);
        arb_submul(m.p(), Cij.p(), J[k][j], prec);
      }
      arb_addmul(K[i].p(), m.p(), dx[j].p(), prec);
    }
    if (!arb_overlaps(K[i].p(), X[i])) empty = true;
  }
  if (empty) return Kraw::Empty;
  if (strictly_inside(K[0].p(), X0) && strictly_inside(K[1].p(), X1)) return Kraw::Success;
  return Kraw::Fail;
}

bool Solver::inside_known(const arb_t B0, const arb_t B1) {
  Ball s0, s1;
  for (const Solution& S : sols_)
    for (int k0 = -1; k0 <= 1; ++k0)
      for (int k1 = -1; k1 <= 1; ++k1) {
        arb_mul_si(s0.p(), twopi_.p(), k0, prec_);
        arb_add(s0.p(), s0.p(), B0, prec_);
        arb_mul_si(s1.p(), twopi_.p(), k1, prec_);
        arb_add(s1.p(), s1.p(), B1, prec_);
        if (arb_contains(S.U[0].p(), s0.p()) && arb_contains(S.U[1].p(), s1.p())) return true;
      }
  return false;
}

bool Solver::record(const arb_t X0, const arb_t X1, int row, std::string* reason) {
  const slong prec = prec_;
  Solution S;
  S.row = row;
  arb_set(S.T[0].p(), X0);
  arb_set(S.T[1].p(), X1);
  // Tighten: T <- K(T) ∩ T (every zero in T stays in K(T)).
  Ball K[2];
  for (int it = 0; it < 100; ++it) {
    double w_before = mag_get_d(arb_radref(S.T[0].p())) + mag_get_d(arb_radref(S.T[1].p()));
    Kraw k = krawczyk(S.T[0].p(), S.T[1].p(), row, K);
    if (k == Kraw::Empty) {  // cannot happen after a success on a superset; be safe
      *reason = "Krawczyk image left its box while tightening";
      return false;
    }
    for (int i = 0; i < 2; ++i)
      if (!arb_intersection(S.T[i].p(), S.T[i].p(), K[i].p(), prec)) {
        *reason = "empty intersection while tightening";
        return false;
      }
    double w_after = mag_get_d(arb_radref(S.T[0].p())) + mag_get_d(arb_radref(S.T[1].p()));
    if (w_after > 0.9 * w_before) break;  // converged (quadratically, once small)
  }
  // The zero is a cusp: kernel row nonzero, L2 > 0, L3 > 0 on T (for every L1).
  cache_valid_ = false;
  map_.evaluate_tight(vb_, S.T[0].p(), S.T[1].p());
  const bool row_ok = row == 1 ? !(arb_contains_zero(vb_.a.p()) && arb_contains_zero(vb_.b.p()))
                               : !(arb_contains_zero(vb_.c.p()) && arb_contains_zero(vb_.d.p()));
  if (!row_ok) {
    *reason = "a zero of (g, h) where row " + std::to_string(row) + " of dF cannot be shown nonzero";
    return false;
  }
  if (!arb_is_positive(vb_.f2.p()) || !arb_is_positive(vb_.f3.p())) {
    *reason = "a solution box cannot be separated from a point with L2 = 0 or L3 = 0";
    return false;
  }
  // Uniqueness region centred on the zero (so that a neighbour's copy falls inside it).
  double c0 = mid_d(S.T[0].p()), c1 = mid_d(S.T[1].p());
  double tr = std::max(mag_get_d(arb_radref(S.T[0].p())), mag_get_d(arb_radref(S.T[1].p())));
  double r = std::max(mag_get_d(arb_radref(X0)), mag_get_d(arb_radref(X1)));
  bool have_u = false;
  for (int tries = 0; tries < 30 && r > 4 * tr; ++tries, r *= 0.5) {
    set_interval(S.U[0].p(), c0 - r, c0 + r, prec);
    set_interval(S.U[1].p(), c1 - r, c1 + r, prec);
    if (!arb_contains(S.U[0].p(), S.T[0].p()) || !arb_contains(S.U[1].p(), S.T[1].p())) continue;
    if (krawczyk(S.U[0].p(), S.U[1].p(), row, K) == Kraw::Success) {
      have_u = true;
      break;
    }
  }
  if (!have_u) {
    arb_set(S.U[0].p(), X0);
    arb_set(S.U[1].p(), X1);
  }
  // Merge with the known cusps (torus: compare modulo 2 pi in each coordinate).
  Ball s0, s1;
  bool overlap = false;
  for (const Solution& E : sols_)
    for (int k0 = -1; k0 <= 1; ++k0)
      for (int k1 = -1; k1 <= 1; ++k1) {
        arb_mul_si(s0.p(), twopi_.p(), k0, prec);
        arb_add(s0.p(), s0.p(), S.T[0].p(), prec);
        arb_mul_si(s1.p(), twopi_.p(), k1, prec);
        arb_add(s1.p(), s1.p(), S.T[1].p(), prec);
        // Each cusp is a zero of both (g, h_1) and (g, h_2), so E's uniqueness applies.
        if (arb_contains(E.U[0].p(), s0.p()) && arb_contains(E.U[1].p(), s1.p())) return true;
        Ball f0, f1;  // E.T shifted by -2 pi k
        arb_mul_si(f0.p(), twopi_.p(), -k0, prec);
        arb_add(f0.p(), f0.p(), E.T[0].p(), prec);
        arb_mul_si(f1.p(), twopi_.p(), -k1, prec);
        arb_add(f1.p(), f1.p(), E.T[1].p(), prec);
        if (arb_contains(S.U[0].p(), f0.p()) && arb_contains(S.U[1].p(), f1.p())) return true;
        if (arb_overlaps(E.T[0].p(), s0.p()) && arb_overlaps(E.T[1].p(), s1.p())) overlap = true;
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
    Ball pi, Pb;
    arb_const_pi(pi.p(), prec);
    arb_set_d(Pb.p(), P);
    if (!arb_lt(pi.p(), Pb.p())) {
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

  Ball X0, X1, y0, y1, dx0, dx1, t;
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
    set_interval(X0.p(), bx.t_lo, bx.t_hi, prec);
    set_interval(X1.p(), bx.a_lo, bx.a_hi, prec);
    if (inside_known(X0.p(), X1.p())) continue;  // its only possible cusp is already recorded

    // Exclusion: g, h_1 or h_2 certainly nonzero on the box (for every L1).
    arb_get_mid_arb(y0.p(), X0.p());
    arb_get_mid_arb(y1.p(), X1.p());
    arb_sub(dx0.p(), X0.p(), y0.p(), prec);
    arb_sub(dx1.p(), X1.p(), y1.p(), prec);
    eval_box(X0.p(), X1.p());
    const bool excluded = excludes_cusp_system(vp_, vb_, dx0.p(), dx1.p(), prec);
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
      const bool r1 = !(arb_contains_zero(vb_.a.p()) && arb_contains_zero(vb_.b.p()));
      const bool r2 = !(arb_contains_zero(vb_.c.p()) && arb_contains_zero(vb_.d.p()));
      int rows[2] = {1, 2};
      if (r2 && !r1) std::swap(rows[0], rows[1]);
      Ball K[2], Z0, Z1;
      for (int inflate = 0; inflate < 2 && !resolved; ++inflate) {
        if (inflate == 0) {
          arb_set(Z0.p(), X0.p());
          arb_set(Z1.p(), X1.p());
        } else {  // the zero may sit on the box's edge: try a 1.5x box around it
          set_interval(Z0.p(), bx.t_lo - 0.25 * wt, bx.t_hi + 0.25 * wt, prec);
          set_interval(Z1.p(), bx.a_lo - 0.25 * wa, bx.a_hi + 0.25 * wa, prec);
        }
        for (int ri = 0; ri < 2 && !resolved; ++ri) {
          Kraw k = krawczyk(Z0.p(), Z1.p(), rows[ri], K);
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
            if (record(Z0.p(), Z1.p(), rows[ri], &reason)) resolved = true;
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
    Ball s[2];
    for (int i = 0; i < 2; ++i) {
      double m = mid_d(S.T[i].p());
      long k = 0;
      if (m > M_PI) k = -1;
      if (m < -M_PI) k = 1;
      arb_mul_si(s[i].p(), twopi_.p(), k, prec);
      arb_add(s[i].p(), s[i].p(), S.T[i].p(), prec);
    }
    c.theta1_lo = lower_d(s[0].p());
    c.theta1_hi = upper_d(s[0].p());
    c.alpha_lo = lower_d(s[1].p());
    c.alpha_hi = upper_d(s[1].p());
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
