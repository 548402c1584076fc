// Non-singular assembly-mode changing motions (Zein, Wenger, Chablat, MMT 2008): which assembly
// modes of a joint point (L1, L2, L3) can be joined without meeting the singular set, and a
// certified path in joint space that does it. See docs/paths.md.
//
// Planning (doubles, a guide only): the pose space of the slice L1 = const is the torus
// (theta1, alpha); its non-singular part splits into aspects (connected components of det J != 0).
// A path from mode I to mode J avoiding det J = 0 is searched on a pose grid (Dijkstra, pushed
// away from the singular curve); its image under the pose map (theta1, alpha) -> (L2, L3) is a
// loop in joint space around a cusp; the loop is simplified to a polyline with exact rational
// vertices.
//
// Certification (roots/path_tracker): the joint polyline is tracked from mode I, every step a
// parametric Krawczyk proof with det J kept away from 0 with mode I's sign, and must end at mode
// J. Unreachability is certified when det J has opposite signs at the two modes (every path in
// the whole joint space crosses det J = 0); otherwise a failure to join is reported uncertified.
//
// Joint limits (docs/limits.md): the planning grid is masked to the poses whose legs lie inside
// the limits, and a path is reported only when the exact joint values of its vertices lie in
// the closed ranges: along a segment each leg is the affine interpolation of its ends (the
// tracked pose solves the leg equations at every s), and the box of the limits is convex.
#pragma once
#include <gmpxx.h>

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "algebra/stop.hpp"
#include "apps/analyses/engine/cusp_engine.hpp"
#include "kinematics/geometry.hpp"
#include "kinematics/joint_limits.hpp"
#include "roots/arb_util.hpp"
#include "roots/direct_kinematics.hpp"
#include "roots/path_tracker.hpp"

namespace cuspidal {

struct PathRequest {
  mpq_class L1, L2, L3;
  std::string L1_text;
  int from_mode = 1;              // 1-based, the order of dk's poses
  std::optional<int> to_mode;     // 1-based; none: every mode
  bool free_L1 = false;           // the polyline may also change L1
  int grid = 192;                 // pose grid (cells per side of the torus)
  // Certified steps allowed to one tracked polyline: past them it is reported uncertified (a
  // bound on the time of an ill-conditioned path; the memory does not grow with the steps).
  long max_steps = 200000;
  // The legs' ranges a path must keep (none: every leg free). The joint point must lie inside
  // them (plan_paths throws InputError("L") otherwise).
  JointLimits limits;
  // Where the run is, for a progress report (called on the planning thread, often): a phase's
  // text and the fraction of the run done (negative: as before).
  std::function<void(const std::string& text, double fraction)> progress;
};

using PathVertex = TrackedVertex;  // exact joint values, certified enclosure of the pose

struct EncircledCusp {
  int cusp = 0;                   // 1-based index into the slice's cusps (cusps --json order)
  int winding = 0;                // winding number of the closed joint loop around it
  double L2 = 0, L3 = 0;
};

// A tracked path (roots/path_tracker: certified, why, vertices, min |det J| normalised, steps,
// changes_L1, samples for the figures) and what the planner adds to it.
struct ModePath : TrackedPath {
  ModePath() = default;
  ModePath(TrackedPath tracked) : TrackedPath(std::move(tracked)) {}
  int to_mode = 0;                // 1-based
  bool winding_certified = false;
  std::vector<EncircledCusp> cusps_encircled;  // nonzero winding numbers only
  // --free-L1 paths: the slice L1' where the two modes are joined (exact text; empty when the path
  // stays in its slice) and the modes I', J' of (L1', L2, L3) at which modes I and J arrive.
  std::string via_L1;
  int via_from_mode = 0, via_to_mode = 0;
  // The exact range of each leg along the path (L1, L2, L3): the least and the greatest joint
  // value of its vertices, since along a segment every leg is the affine interpolation of the
  // segment's ends; and whether every leg's range lies in the request's limits.
  std::array<mpq_class, 3> leg_min, leg_max;
  bool within_limits = true;
};

struct Unreachable {
  int mode = 0;                   // 1-based
  bool certified = false;
  std::string reason;
  // With limits: a certified path of the slice joins the two modes when the limits are ignored
  // (it leaves them; the reason says where).
  bool joined_without_limits = false;
};

// A mode the run did not answer because a stop request (algebra/stop.hpp: a signal, --timeout)
// cut it short: neither joined nor unreachable, nothing claimed.
struct UndecidedMode {
  int mode = 0;                   // 1-based
  std::string reason;
};

struct PathResult {
  DkResult dk;
  std::vector<int> det_sign;      // per mode: +1 / -1 (certified)
  CuspReport cusps;               // of the slice L1 (for the winding numbers and figures)
  std::vector<ModePath> paths;
  std::vector<Unreachable> unreachable;
  int aspects_on_grid = 0;        // connected components of det J != 0 on the planning grid
  double elapsed_ms = 0;
  // A stop request ended the run (None: it ran to the end): the modes it had not answered yet
  // are `undecided`, and stopped_while says which step it interrupted.
  StopToken::Why stopped = StopToken::Why::None;
  std::string stopped_while;
  std::vector<UndecidedMode> undecided;
  // Every requested mode decided: joined by a certified path or certified unreachable (a run
  // stopped after its last answer, while writing its figures say, is still certified).
  bool certified() const;
};

// The exact least and greatest value of each leg over the path's vertices (leg_min, leg_max)
// and whether they lie within `limits` (within_limits); *why (when not within): the legs that
// leave them, e.g. "L2 up to 40.014529 > 30".
void set_leg_ranges(ModePath* p, const JointLimits& limits, std::string* why = nullptr);

// Throws std::invalid_argument-free: bad input is the caller's business (modes in range, point
// not singular); see check_path_request. A joint point outside req.limits throws InputError("L"). `dk`: the direct kinematics at the joint point when the
// caller has it already (else computed). A stop request of the calling thread
// (algebra/stop.hpp) ends the run with what was decided and the rest `undecided`; it does not
// throw.
PathResult plan_paths(const Geometry& g, const PathRequest& req, const DkResult* dk = nullptr);

}  // namespace cuspidal
