// Certified exclusion of cusp events (births/deaths of cusp pairs, singular points of the
// critical curve, contacts with L2 = 0 or L3 = 0) on an L1 interval; see box_transitions.hpp.
#include "roots/box_transitions.hpp"
#include "algebra/stopwatch.hpp"

#include <arb.h>

#include <chrono>
#include <map>
#include <memory>
#include <sstream>
#include <utility>
#include <vector>

#include "roots/box_jets.hpp"

namespace cuspidal {
namespace {
using namespace boxjets;

struct Box3 {
  double t_lo, t_hi, a_lo, a_hi;
  int ld;          // L1 piece: [lo + w k / 2^ld, lo + w (k + 1) / 2^ld]
  long long lk;
  int depth;
};

// J_r = g_t h_a - g_a h_t over the box: naive (box jets) intersected with the mean-value form
// J(y) + grad J(X) . (X - y).
void jet_J(Arb& out, const Values& vp, const Values& vb, int r, const Arb& d0, const Arb& d1, slong prec) {
  const Jet& gp = vp.g; const Jet& hp = vp.h[r];
  const Jet& gb = vb.g; const Jet& hb = vb.h[r];
  Arb naive, c, Jt, Ja;
  arb_mul(naive.get(), gb.at(1, 0).get(), hb.at(0, 1).get(), prec);
  arb_submul(naive.get(), gb.at(0, 1).get(), hb.at(1, 0).get(), prec);
  arb_mul(c.get(), gp.at(1, 0).get(), hp.at(0, 1).get(), prec);
  arb_submul(c.get(), gp.at(0, 1).get(), hp.at(1, 0).get(), prec);
  // dJ/dtheta = 2 g20 h01 + g10 h11 - g11 h10 - 2 g01 h20
  arb_mul(Jt.get(), gb.at(2, 0).get(), hb.at(0, 1).get(), prec);
  arb_submul(Jt.get(), gb.at(0, 1).get(), hb.at(2, 0).get(), prec);
  arb_mul_2exp_si(Jt.get(), Jt.get(), 1);
  arb_addmul(Jt.get(), gb.at(1, 0).get(), hb.at(1, 1).get(), prec);
  arb_submul(Jt.get(), gb.at(1, 1).get(), hb.at(1, 0).get(), prec);
  // dJ/dalpha = g11 h01 + 2 g10 h02 - 2 g02 h10 - g01 h11
  arb_mul(Ja.get(), gb.at(1, 0).get(), hb.at(0, 2).get(), prec);
  arb_submul(Ja.get(), gb.at(0, 2).get(), hb.at(1, 0).get(), prec);
  arb_mul_2exp_si(Ja.get(), Ja.get(), 1);
  arb_addmul(Ja.get(), gb.at(1, 1).get(), hb.at(0, 1).get(), prec);
  arb_submul(Ja.get(), gb.at(0, 1).get(), hb.at(1, 1).get(), prec);
  arb_addmul(c.get(), Jt.get(), d0.get(), prec);
  arb_addmul(c.get(), Ja.get(), d1.get(), prec);
  if (!arb_intersection(out.get(), c.get(), naive.get(), prec)) arb_set(out.get(), c.get());
}

class TransitionSolver {
 public:
  TransitionSolver(const Geometry& geo, const mpq_class& lo, const mpq_class& hi, const TransitionOptions& opt)
      : geo_(geo), lo_(lo), w_(hi - lo), opt_(opt), prec_(std::max<long>(opt.precision_bits, 53)) {}

  TransitionProof run();

 private:
  PoseMap& map_for(int ld, long long lk) {
    auto key = std::make_pair(ld, lk);
    auto it = cache_.find(key);
    if (it != cache_.end()) return *it->second;
    if (cache_.size() > 512) cache_.clear();
    mpq_class den(1);
    den <<= ld;  // 2^ld
    mpq_class a = lo_ + w_ * mpq_class(long(lk)) / den, b = lo_ + w_ * mpq_class(long(lk + 1)) / den;
    a.canonicalize();
    b.canonicalize();
    ++pieces_seen_;
    auto p = std::make_unique<PoseMap>(geo_, a, b, prec_);
    PoseMap& ref = *p;
    cache_.emplace(key, std::move(p));
    return ref;
  }
  static std::string box_text(const Box3& b, double l_lo, double l_hi) {
    std::ostringstream s;
    s.precision(17);
    s << "theta1 in [" << b.t_lo << ", " << b.t_hi << "], alpha in [" << b.a_lo << ", " << b.a_hi
      << "], L1 in [" << l_lo << ", " << l_hi << "]";
    return s.str();
  }

  const Geometry& geo_;
  mpq_class lo_, w_;
  const TransitionOptions& opt_;
  slong prec_;
  std::map<std::pair<int, long long>, std::unique_ptr<PoseMap>> cache_;
  long pieces_seen_ = 0;
  Values vp_, vb_;
};

TransitionProof TransitionSolver::run() {
  using clock = SteadyClock;
  const auto t0 = clock::now();
  TransitionProof res;
  const slong prec = prec_;
  const double P = std::nextafter(M_PI, 4.0);  // [-P, P]^2 covers the torus (see box_cusps.cpp)
  const double wL = w_.get_d();
  const int N = std::max(1, opt_.initial_grid);
  std::vector<double> e(N + 1);
  for (int i = 0; i <= N; ++i) e[i] = -P + (2 * P) * i / N;
  e[0] = -P;
  e[N] = P;
  std::vector<Box3> stack;  // depth first: memory stays proportional to the depth
  for (int i = N - 1; i >= 0; --i)
    for (int j = N - 1; j >= 0; --j) stack.push_back(Box3{e[i], e[i + 1], e[j], e[j + 1], 0, 0, 0});
  std::map<int, bool> depths_used;

  Arb X0, X1, y0, y1, dx0, dx1, t;
  auto fail = [&](const std::string& why) {
    if (res.why.empty()) res.why = why;
  };
  bool failed = false;
  while (!stack.empty()) {
    Box3 bx = stack.back();
    stack.pop_back();
    ++res.boxes;
    res.max_depth = std::max(res.max_depth, bx.depth);
    if (res.boxes > opt_.max_boxes) {
      fail("box budget exhausted (" + std::to_string(opt_.max_boxes) + " boxes)");
      failed = true;
      break;
    }
    if ((res.boxes & 63) == 0) {
      double ms = ms_since(t0);
      if (ms > opt_.time_budget_ms) {
        fail("time budget exhausted (" + std::to_string(opt_.time_budget_ms) + " ms)");
        res.stopped_by_time = true;
        failed = true;
        break;
      }
    }
    depths_used[bx.ld] = true;
    PoseMap& map = map_for(bx.ld, bx.lk);
    set_interval(X0, bx.t_lo, bx.t_hi, prec);
    set_interval(X1, bx.a_lo, bx.a_hi, prec);
    arb_get_mid_arb(y0.get(), X0.get());
    arb_get_mid_arb(y1.get(), X1.get());
    arb_sub(dx0.get(), X0.get(), y0.get(), prec);
    arb_sub(dx1.get(), X1.get(), y1.get(), prec);
    map.evaluate_tight(vp_, y0, y1);
    map.evaluate_tight(vb_, X0, X1);

    // 1. No zero of (g, h_1, h_2) on the box (for every L1 of its piece): no point of C.
    bool excluded = excludes_cusp_system(vp_, vb_, dx0, dx1, prec);
    if (excluded) {
      ++res.excluded_gh;
      continue;
    }
    // 2. Away from L2 = 0 and L3 = 0, with row r of dF certainly nonzero: J_r != 0 on the box
    // means C (= {g = h_r = 0} there) has no turning point in L1 and no singular point in it.
    // f2, f3 > 0 on the box: naive, or by the mean-value form f(y) + grad f(X) . (X - y).
    auto positive = [&](const Arb& fb, const Arb& fp, const Arb& ft, const Arb& fa) {
      if (arb_is_positive(fb.get())) return true;
      arb_set(t.get(), fp.get());
      arb_addmul(t.get(), ft.get(), dx0.get(), prec);
      arb_addmul(t.get(), fa.get(), dx1.get(), prec);
      return bool(arb_is_positive(t.get()));
    };
    const bool legs_ok = positive(vb_.f2, vp_.f2, vb_.a, vb_.b) && positive(vb_.f3, vp_.f3, vb_.c, vb_.d);
    if (!legs_ok) ++res.near_leg_zero;
    if (legs_ok) {
      const bool row_ok[2] = {!(arb_contains_zero(vb_.a.get()) && arb_contains_zero(vb_.b.get())),
                              !(arb_contains_zero(vb_.c.get()) && arb_contains_zero(vb_.d.get()))};
      for (int r = 0; r < 2 && !excluded; ++r) {
        if (!row_ok[r]) continue;
        jet_J(t, vp_, vb_, r, dx0, dx1, prec);
        if (!arb_contains_zero(t.get())) excluded = true;
      }
    }
    if (excluded) {
      ++res.excluded_J;
      continue;
    }
    // 3. Bisect the widest side (L1 weighted).
    const double wt = bx.t_hi - bx.t_lo, wa = bx.a_hi - bx.a_lo;
    const double wl = std::ldexp(wL, -bx.ld) * opt_.l1_weight;
    const double wmax = std::max(wt, std::max(wa, wl));
    if (wmax < opt_.min_width || bx.ld >= 60) {
      const double llo = mpq_class(lo_ + w_ * mpq_class(long(bx.lk)) / mpq_class(mpz_class(1) << bx.ld)).get_d();
      const double lhi = llo + std::ldexp(wL, -bx.ld);
      res.has_event = true;
      res.event_theta1_lo = bx.t_lo;
      res.event_theta1_hi = bx.t_hi;
      res.event_alpha_lo = bx.a_lo;
      res.event_alpha_hi = bx.a_hi;
      res.event_L1_lo = std::nextafter(llo, -1e300);
      res.event_L1_hi = std::nextafter(lhi, 1e300);
      fail(std::string(legs_ok ? "a possible cusp event (g = h = J = 0, or a zero of dF) in "
                               : "a possible zero of (g, h1, h2) near L2 = 0 or L3 = 0 in ") +
           box_text(bx, llo, lhi) + " at the minimum width");
      failed = true;
      break;
    }
    if (wl >= wt && wl >= wa) {
      stack.push_back(Box3{bx.t_lo, bx.t_hi, bx.a_lo, bx.a_hi, bx.ld + 1, 2 * bx.lk + 1, bx.depth + 1});
      stack.push_back(Box3{bx.t_lo, bx.t_hi, bx.a_lo, bx.a_hi, bx.ld + 1, 2 * bx.lk, bx.depth + 1});
    } else if (wt >= wa) {
      double m = 0.5 * (bx.t_lo + bx.t_hi);
      stack.push_back(Box3{m, bx.t_hi, bx.a_lo, bx.a_hi, bx.ld, bx.lk, bx.depth + 1});
      stack.push_back(Box3{bx.t_lo, m, bx.a_lo, bx.a_hi, bx.ld, bx.lk, bx.depth + 1});
    } else {
      double m = 0.5 * (bx.a_lo + bx.a_hi);
      stack.push_back(Box3{bx.t_lo, bx.t_hi, m, bx.a_hi, bx.ld, bx.lk, bx.depth + 1});
      stack.push_back(Box3{bx.t_lo, bx.t_hi, bx.a_lo, m, bx.ld, bx.lk, bx.depth + 1});
    }
  }
  res.proved = !failed && stack.empty();
  if (res.proved) res.why.clear();
  res.l1_pieces = pieces_seen_;
  res.min_l1_width = depths_used.empty() ? wL : std::ldexp(wL, -depths_used.rbegin()->first);
  res.elapsed_ms = ms_since(t0);
  return res;
}

}  // namespace

TransitionProof prove_no_cusp_events(const Geometry& g, const mpq_class& L1_lo, const mpq_class& L1_hi,
                                     const TransitionOptions& opt) {
  TransitionProof r;
  if (L1_lo > L1_hi) {
    r.why = "empty L1 interval (L1_lo > L1_hi)";
    return r;
  }
  if (L1_lo <= 0) {
    r.why = "L1 must be positive on the whole interval";
    return r;
  }
  TransitionSolver s(g, L1_lo, L1_hi, opt);
  return s.run();
}

}  // namespace cuspidal
