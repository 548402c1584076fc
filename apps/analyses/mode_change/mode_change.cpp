#include "apps/analyses/mode_change/mode_change.hpp"

#include <algorithm>
#include <cmath>

#include "algebra/exact_number.hpp"
#include "apps/analyses/engine/cusp_limits.hpp"
#include "roots/arb_util.hpp"

namespace cuspidal {
namespace {

// Joint points tried around one cusp: the path planner is a search, these are its starts.
constexpr int kDirections = 8;
constexpr double kRadii[] = {0.01, 0.03, 0.1};  // relative to the cusp's mean leg length
constexpr int kSlicesTried = 4;
constexpr int kPlansPerCusp = 24;
// When those fail: the cusp's wedge (the side of its two fold branches where three assembly modes
// meet at the cusp) can be thinner than the gaps between 8 directions (zein2006's cusp #2 at
// L1 = 14.98 is seen from one direction in 36 at radius 0.1). Then 36 directions are probed by
// direct kinematics, and the plans start from the points that have at least two poses near the
// cusp's pose, from those poses: the modes a loop around the cusp joins.
constexpr int kProbeDirections = 36;
constexpr double kNearPose = 0.5;  // radians in theta1 and in alpha
constexpr int kWedgePlansPerCusp = 12;

double mid(const Arb& x) { return arf_get_d(arb_midref(x.get()), ARF_RND_NEAR); }

mpq_class six_decimals(double x) {
  mpq_class q(mpz_class(long(std::llround(x * 1e6))), mpz_class(1000000));
  q.canonicalize();
  return q;
}

// How far (L2, L3) may move and stay inside the limits of legs 2 and 3 (doubles: a guide).
double room(const JointLimits& l, double L2, double L3) {
  double r = std::min(L2, L3);
  const double v[3] = {0, L2, L3};
  for (int i = 1; i <= 2; ++i) {
    if (!l.leg[i]) continue;
    r = std::min(r, v[i] - l.leg[i]->lo.get_d());
    if (l.leg[i]->hi) r = std::min(r, l.leg[i]->hi->get_d() - v[i]);
  }
  return r;
}

// An angle difference wrapped into [-pi, pi].
double angle_gap(double a, double b) { return std::remainder(a - b, 2 * M_PI); }

// The poses (1-based modes) of dk near the pose (theta1, alpha).
std::vector<int> poses_near(const DkResult& dk, double theta1, double alpha) {
  std::vector<int> out;
  for (size_t i = 0; i < dk.poses.size(); ++i)
    if (std::abs(angle_gap(mid(dk.poses[i].theta1), theta1)) < kNearPose &&
        std::abs(angle_gap(mid(dk.poses[i].alpha), alpha)) < kNearPose)
      out.push_back(int(i) + 1);
  return out;
}

bool encircles_inside(const ModePath& p, const LimitsJudgement& j, int* cusp) {
  for (const auto& e : p.cusps_encircled)
    if (e.winding != 0 && e.cusp >= 1 && e.cusp <= int(j.cusps.size()) && j.cusps[e.cusp - 1].within == Within::Yes) {
      *cusp = e.cusp;
      return true;
    }
  return false;
}

// One slice: a certified path around a cusp inside the limits, or the reasons it was not found.
std::optional<ModeChangeExample> try_slice(const Geometry& g, const JointLimits& limits, const mpq_class& L1,
                                           std::vector<std::string>* tried) {
  CuspOptions opt;
  const BoundedCuspReport b = compute_cusps_within_limits(g, L1, exact_string(L1), opt, limits);
  const std::string at = "L1 = " + exact_string(L1);
  if (!b.report.certified) {
    tried->push_back(at + ": the slice's cusps are not certified");
    return std::nullopt;
  }
  if (b.limits.count_within == 0) tried->push_back(at + ": no cusp of the slice is decided inside the limits");
  // The cusps inside, those with the most room to the bounds first.
  std::vector<std::pair<double, size_t>> order;
  for (size_t k = 0; k < b.report.cusps.size(); ++k)
    if (b.limits.cusps[k].within == Within::Yes)
      order.push_back({-room(limits, mid(b.report.cusps[k].L2), mid(b.report.cusps[k].L3)), k});
  std::sort(order.begin(), order.end());
  for (const auto& [neg_room, k] : order) {
    const CuspPointReport& c = b.report.cusps[k];
    const double L2c = mid(c.L2), L3c = mid(c.L3);
    const double free_room = -neg_room;
    int plans = 0;
    // The plans from one joint point and one mode: an example when a path encircles a cusp inside.
    const auto plan_from = [&](PathRequest req, const DkResult& dk, int from) -> std::optional<ModeChangeExample> {
      ++plans;
      req.from_mode = from;
      const PathResult res = plan_paths(g, req, &dk);
      for (const auto& p : res.paths) {
        int cusp = 0;
        if (!p.certified || !p.within_limits || !encircles_inside(p, b.limits, &cusp)) continue;
        ModeChangeExample ex;
        ex.L1 = L1;
        ex.cusp = cusp;
        ex.cusp_L2 = format_value(b.report.cusps[cusp - 1].L2, b.report.digits);
        ex.cusp_L3 = format_value(b.report.cusps[cusp - 1].L3, b.report.digits);
        ex.L2 = req.L2;
        ex.L3 = req.L3;
        ex.from_mode = from;
        ex.to_mode = p.to_mode;
        ex.path = p;
        ex.limits_spec = limits.spec();
        for (const auto& t : g.input().text) ex.geometry_spec += (ex.geometry_spec.empty() ? "" : ",") + t;
        return ex;
      }
      return std::nullopt;
    };
    // The joint point at distance r in direction phi from the cusp, when inside the limits.
    const auto point_at = [&](double r, double phi) -> std::optional<PathRequest> {
      PathRequest req;
      req.L1 = L1;
      req.L1_text = exact_string(L1);
      req.L2 = six_decimals(L2c + r * std::cos(phi));
      req.L3 = six_decimals(L3c + r * std::sin(phi));
      req.limits = limits;
      if (!limits.contains(1, req.L2) || !limits.contains(2, req.L3) || !limits.contains(0, L1)) return std::nullopt;
      return req;
    };
    for (double rel : kRadii) {
      const double r = std::min(rel * 0.5 * (L2c + L3c), 0.5 * free_room);
      if (!(r > 1e-9)) break;
      for (int d = 0; d < kDirections && plans < kPlansPerCusp; ++d) {
        const auto req = point_at(r, 2 * M_PI * (d + 0.5) / kDirections);
        if (!req) continue;
        const DkResult dk = direct_kinematics(g, req->L1, req->L2, req->L3);
        if (!dk.certified || dk.on_singular_curve || dk.count < 2) continue;
        for (int from = 1; from < dk.count && plans < kPlansPerCusp; ++from)
          if (auto ex = plan_from(*req, dk, from)) return ex;
      }
    }
    // The wedge probe (kProbeDirections above), when the cusp's pose is known.
    int wedge_plans = 0;
    if (!c.t1_infinite) {
      const double theta1 = mid(c.theta1), alpha = mid(c.alpha);
      for (double rel : kRadii) {
        const double r = std::min(rel * 0.5 * (L2c + L3c), 0.5 * free_room);
        if (!(r > 1e-9)) break;
        for (int d = 0; d < kProbeDirections && wedge_plans < kWedgePlansPerCusp; ++d) {
          const auto req = point_at(r, 2 * M_PI * (d + 0.5) / kProbeDirections);
          if (!req) continue;
          const DkResult dk = direct_kinematics(g, req->L1, req->L2, req->L3);
          if (!dk.certified || dk.on_singular_curve || dk.count < 2) continue;
          const std::vector<int> near = poses_near(dk, theta1, alpha);
          if (near.size() < 2) continue;
          for (int from : near) {
            if (wedge_plans >= kWedgePlansPerCusp) break;
            ++wedge_plans;
            if (auto ex = plan_from(*req, dk, from)) return ex;
          }
        }
      }
    }
    tried->push_back(at + ", cusp " + std::to_string(k + 1) + " (L2 = " + format_value(c.L2, 8) + ", L3 = " +
                     format_value(c.L3, 8) + "): no certified path around a cusp inside the limits from " +
                     std::to_string(plans) + " starts near it (a joint point and a mode each; " +
                     std::to_string(wedge_plans) + " of them where several poses are near the cusp's)");
  }
  return std::nullopt;
}

}  // namespace

ModeChangeVerdict mode_change_within_limits(const Geometry& g, const JointLimits& limits,
                                            const std::vector<mpq_class>& slices, bool no_cusp_anywhere,
                                            const std::string& range) {
  ModeChangeVerdict v;
  if (no_cusp_anywhere) {
    v.answer = ModeChangeAnswer::NoCuspInside;
    v.statement = "certified: no cusp point lies inside the joint limits (" + limits.describe() + ") for any L1 in " +
                  range + ", so no assembly-mode change around a cusp is possible within them; this does not rule "
                  "out every conceivable non-singular change of assembly mode";
    return v;
  }
  int n = 0;
  for (const auto& L1 : slices) {
    if (n++ >= kSlicesTried) break;
    if (auto ex = try_slice(g, limits, L1, &v.tried)) {
      v.answer = ModeChangeAnswer::Yes;
      v.statement = "yes: at L1 = " + exact_string(ex->L1) + " cusp " + std::to_string(ex->cusp) +
                    " lies inside the joint limits, and a certified non-singular path around it joins assembly modes " +
                    std::to_string(ex->from_mode) + " and " + std::to_string(ex->to_mode) +
                    " of the joint point (" + exact_string(ex->L1) + ", " + exact_string(ex->L2) + ", " +
                    exact_string(ex->L3) + ") with every leg inside the limits";
      v.example = std::move(ex);
      v.tried.clear();
      return v;
    }
  }
  v.answer = ModeChangeAnswer::Undecided;
  v.statement = slices.empty() ? "undecided: no certified interval of L1 with a cusp inside the limits to try"
                               : "undecided: cusps lie inside the limits, but no certified path around one was found "
                                 "(the planner is a search: this proves nothing either way)";
  return v;
}

void write_mode_change_json(json::Writer& w, const ModeChangeVerdict& v) {
  w.begin_object();
  w.key("answer").value(v.answer == ModeChangeAnswer::Yes            ? "yes"
                        : v.answer == ModeChangeAnswer::NoCuspInside ? "no cusp inside the limits"
                                                                     : "undecided");
  w.key("certified").value(v.answer != ModeChangeAnswer::Undecided);
  w.key("statement").value(v.statement);
  if (v.example) {
    const ModeChangeExample& e = *v.example;
    w.key("example").begin_object();
    w.key("L1").value(exact_string(e.L1));
    w.key("cusp").begin_object().key("index").value(e.cusp).key("L2").value(e.cusp_L2).key("L3").value(e.cusp_L3).end_object();
    w.key("L").begin_array().value(exact_string(e.L1)).value(exact_string(e.L2)).value(exact_string(e.L3)).end_array();
    w.key("from_mode").value(e.from_mode);
    w.key("to_mode").value(e.to_mode);
    w.key("steps").value(e.path.steps);
    w.key("leg_ranges").begin_object();
    for (int i = 0; i < 3; ++i)
      w.key(JointLimits::kLegs[i]).begin_array().value(exact_string(e.path.leg_min[i])).value(exact_string(e.path.leg_max[i])).end_array();
    w.end_object();
    w.key("vertices").begin_array();
    for (const auto& x : e.path.vertices)
      w.begin_array().value(exact_string(x.L1)).value(exact_string(x.L2)).value(exact_string(x.L3)).end_array();
    w.end_array();
    w.key("command").value("cuspidal path --geometry " + e.geometry_spec + " --L " + exact_string(e.L1) + "," +
                           exact_string(e.L2) + "," + exact_string(e.L3) + " --from-mode " +
                           std::to_string(e.from_mode) + " --to-mode " + std::to_string(e.to_mode) + " --limits " +
                           e.limits_spec);
    w.end_object();
  }
  w.key("tried").begin_array();
  for (const auto& t : v.tried) w.value(t);
  w.end_array();
  w.end_object();
}

std::string mode_change_text(const ModeChangeVerdict& v) {
  std::string s = "mode change within the limits: " + v.statement + "\n";
  for (const auto& t : v.tried) s += "  tried: " + t + "\n";
  return s;
}

}  // namespace cuspidal
