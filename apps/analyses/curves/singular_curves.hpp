// The singular curves of one slice L1 = const, traced from the exact curve G(t1, t) = 0
// (Eq. 6 x L1 L2 L3, or det dF of the pose map for a flat platform), with the branch
// structure fixed exactly first:
//  - events: the theta1 values over which the fiber G(t1, .) is special, i.e. the real roots of
//    R(t1) = Res_t(G, dG/dt) (vertical tangents, singular points, and - since lc_t(G) divides R -
//    the theta1 where a branch crosses alpha = pi), plus the seam theta1 = pi;
//  - between two consecutive events the number of real roots in alpha is constant and their
//    order is constant, so arc k of an interval is the k-th root on every scan line theta1 = const;
//  - over each event the fiber is analysed (simple and double roots, certified), and the arcs of
//    both neighbouring intervals are attached to its points by order (a simple root takes one arc
//    from each side, a double root 0 or 2): folds, nodes and regular points are told apart.
// Vertices are certified roots on scan lines (Arb balls), refined adaptively where the image in
// (L2, L3) or in (theta1, alpha) moves fast or turns (the cusps). Regions of the (L2, L3) plane
// are found by rasterising the curves' complement and labelled by the direct kinematics.
#pragma once
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "algebra/bivariate.hpp"
#include "kinematics/geometry.hpp"
#include "kinematics/scaled_slice.hpp"
#include "roots/arb_util.hpp"
#include "roots/precision.hpp"

namespace cuspidal {

struct CurveVertex {
  double theta1 = 0, alpha = 0, L2 = 0, L3 = 0;  // radians; user length units
  // Certified: theta1 is exact (a dyadic scan line, radius 0) or the event's enclosure, and
  // G(tan(theta1/2), tan(alpha/2)) = 0 for some point of the two balls.
  Arb theta1_ball, alpha_ball;
};

struct CurveEvent {
  double theta1 = 0;
  Arb theta1_ball;      // enclosure of the exact value (pi for the seam)
  bool seam = false;    // theta1 = pi (= -pi), where the plot wraps
  bool critical = false;        // a root of Res_t(G, dG/dt) (the seam may be one too)
  bool leading_vanishes = false;  // a branch crosses alpha = pi here (lc_t(G) = 0)
  int degree = 0;       // of the irreducible factor of the resultant's norm
  // Why the fiber over this event was not analysed (empty: analysed). Its joints are then not
  // known: the arcs of both neighbouring intervals end at their last scan line before it.
  std::string undecided;
};

// A real point of the fiber over an event, with the arcs that end there.
struct CurveJoint {
  int event = -1;
  int multiplicity = 1;  // 1 (simple) or 2 (double root in alpha)
  int left = 0, right = 0;  // arcs arriving from the interval before / after the event
  std::string kind;      // "regular", "fold" (vertical tangent), "node", "isolated"
  CurveVertex point;
};

// An x-monotone arc over one open interval between consecutive events.
struct CurveArc {
  int id = 0;
  int interval = 0;      // the interval (events[interval], events[interval + 1]) (cyclically)
  int rank = 0;          // its place in alpha order on every scan line of the interval
  int start_joint = -1, end_joint = -1;
  std::vector<CurveVertex> vertices;  // from the start joint to the end joint, inclusive
};

struct CurveInterval {
  int start_event = 0, end_event = 0;  // indices into events
  double theta_lo = 0, theta_hi = 0;   // theta_lo = -pi for the first one
  int branches = 0;                    // real roots on every scan line inside (-1: undecided)
  int scan_lines = 0;
  std::string undecided;               // why no scan line was solved inside (empty: traced)
};

// A window of the (L2, L3) plane inside which the tolerances are relative to the window (zooms).
struct JointWindow {
  double L2_lo = 0, L2_hi = 0, L3_lo = 0, L3_hi = 0;
  bool contains(double x, double y) const { return x >= L2_lo && x <= L2_hi && y >= L3_lo && y <= L3_hi; }
};

struct CurveOptions {
  slong prec = 128;                 // starting precision (bits) of the scan lines
  // Where the scan lines and the event fibers give up (bits): reaching it leaves that interval
  // or that fiber undecided (the tests lower it to reach those answers).
  slong max_prec = precision::kIsolationCap;
  int initial_lines = 96;           // scan lines over the whole theta1 circle before refinement
  double pose_tolerance = 1.0 / 300;   // chord length / 2 pi in (theta1, alpha)
  double joint_tolerance = 1.0 / 400;  // chord length / bounding-box size in (L2, L3)
  double turn_degrees = 10;         // a vertex turning more than this is refined ...
  double min_chord = 2e-5;          // ... down to chords of this (relative) length
  int max_scan_lines = 60000;       // over all intervals
  std::vector<JointWindow> windows; // refined with tolerances relative to each window
  // Where the tracing is (a step and a rough fraction), for a progress report; called on the
  // tracing thread. A stop request (algebra/stop.hpp) ends the tracing with Stopped.
  std::function<void(const std::string& step, double fraction)> progress;
};

struct SingularCurves {
  std::string equation;             // "eq6" or "pose-map-det"
  ScaledSlice slice;
  ZwPoly2 G;
  long resultant_degree = -1, resultant_degree_bound = -1;
  std::vector<CurveEvent> events;   // sorted by theta1; the seam (pi) is last
  std::vector<CurveInterval> intervals;
  std::vector<CurveJoint> joints;
  std::vector<CurveArc> arcs;
  bool certified = true;            // branch structure decided by exact/certified steps only
  std::vector<std::string> notes;
  // What the tracing could not decide (docs/architecture.md, error policy: an answer, never an
  // exception), each with its reason; certified is then false. `part` is "curves" when nothing of
  // the branch structure is decided (no event, interval or arc is reported: a multiple
  // component, a polynomial without a term in alpha), else "fiber over theta1 = X (event k)" (its
  // joints unknown, the neighbouring arcs open there) or "interval theta1 in (a, b) (interval k)"
  // (no arc reported over it).
  struct Undecided { std::string part, reason; };
  std::vector<Undecided> undecided;
  bool complete() const { return undecided.empty(); }
  std::string uncertified_reason() const;  // "part: reason; part: reason" ("" when complete)
  int scan_lines = 0;
  double L2_min = 0, L2_max = 0, L3_min = 0, L3_max = 0;
  struct Timings { double equations = 0, events = 0, joints = 0, tracing = 0, total = 0; } timings_ms;
  size_t vertex_count() const;
};

// What cannot be decided is reported in `undecided` (certified false), never thrown; a Stopped
// request and bad input (check_length_ratio: InputError) are thrown.
SingularCurves trace_singular_curves(const Geometry& g, const mpq_class& L1, const CurveOptions& options = {});

// Chains of arcs joined at joints where exactly two arc ends meet (regular points, folds): the
// smooth branches of the curve, as polylines (closed loops repeat their first vertex).
std::vector<std::vector<const CurveVertex*>> curve_chains(const SingularCurves& c);

// G (or dG/dt) at a point, as a ball, in the chart t1 = tan(theta1/2) or u = -cot(theta1/2) (|theta1| > pi/2)
// and t = tan(alpha/2) or t' = -cot(alpha/2): alpha_chart 0 or 1 forces the alpha chart (-1: by |alpha|).
// Its zeros are the curve's; its sign is continuous in alpha within one chart.
Arb curve_value(const SingularCurves& c, const Arb& theta1, const Arb& alpha, slong prec, bool derivative = false,
                int alpha_chart = -1);

// ---- Regions of the (L2, L3) plane ----

struct RegionLabel {
  double L2 = 0, L3 = 0;   // the sample point (exactly the decimals in L2_text, L3_text)
  std::string L2_text, L3_text;
  int count = -1;          // real assembly modes there (-1: not computed)
  bool certified = false;
  int cells = 0;           // size of its raster component
  double clearance = 0;    // distance (in cells) from the sample to the nearest curve cell
  std::string note;
};

struct RegionOptions {
  int grid = 400;           // cells per side
  int min_cells = 12;       // smaller components are not labelled
  int dk_digits = 10;
  // Segments (L2a, L3a, L2b, L3b) that cut the regions like the curves (the box of joint limits:
  // apps/analyses/curves/curves_limits.hpp).
  std::vector<std::array<double, 4>> walls;
};

// Connected components of the complement of the curves (and of L2 = 0, L3 = 0) in the window,
// one labelled sample per component with L2 > 0 and L3 > 0.
std::vector<RegionLabel> label_regions(const Geometry& g, const mpq_class& L1, const SingularCurves& c,
                                       const JointWindow& window, const RegionOptions& options = {});

}  // namespace cuspidal
