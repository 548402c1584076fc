// cuspidal dk --geometry G --L L1,L2,L3 [--digits N] [--json] [--timeout S]
// The certified direct kinematics at one joint point: every real assembly mode (pose) with
// guaranteed digits, its exact isolating interval of t1 = tan(theta1/2) and its multiplicity
// (2 on a fold, 3 at a cusp). See docs/direct-kinematics.md.
#include <algorithm>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "apps/frontends/cli/args.hpp"
#include "apps/frontends/cli/commands.hpp"
#include "apps/frontends/cli/interrupt.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "roots/direct_kinematics.hpp"

namespace cuspidal {
namespace {

// The engine refines every value until it has `digits` significant digits or its absolute
// error is below 10^-(digits+2) times the design's size; a ball that still holds 0 (or whose
// leading digit is not certain) is that small and prints as 0.
std::string coord(const Arb& x, int digits) {
  if (arb_is_zero(x.get()) || arb_contains_zero(x.get())) return "0";
  const std::string s = decimal_string(x, digits);
  return s.empty() || s[0] == '[' ? "0" : s;
}

}  // namespace

int run_dk(const std::vector<std::string>& argv) {
  FlagSet flags("dk");
  std::string geometry, L_text, digits_text, timeout_text;
  bool json = false;
  flags.text("--geometry", geometry, "preset name, six numbers a2,a3x,a3y,d1,d2,d3 or a JSON file")->required();
  flags.text("--L", L_text, "the joint point L1,L2,L3, exact numbers (14.98,15.38,12)")->required();
  flags.text("--digits", digits_text, "guaranteed significant digits, 1 to 1000", "15");
  flags.boolean("--json", json, "write the poses as JSON");
  flags.text("--timeout", timeout_text, "seconds before the run stops and reports what is undecided, 0: no limit", "0");
  if (!flags.parse_args(argv)) return kExitOk;
  const Geometry g = resolve_geometry(geometry, "--geometry");
  const JointPoint point = parse_joint_point(L_text);
  const mpq_class* L = point.L;
  const int digits = int_flag(flags, "--digits", digits_text, 15, 1, 1000);
  const double timeout = timeout_flag(flags, "--timeout", timeout_text);
  // A SIGINT/SIGTERM or the time limit stops the solver at its next stop point (algebra/stop.hpp):
  // no pose is then decided, and the answer says so (never a count).
  InterruptGuard guard({SIGINT, SIGTERM});
  const StopToken token(guard.stop_flag(), timeout);
  StopScope stop_scope(&token);
  // The keys every answer starts with: the design, the joint point, the digits.
  auto write_point = [&](json::Writer& w) {
    w.key("geometry");
    write_geometry(w, g);
    w.key("L").begin_array();
    for (int i = 0; i < 3; ++i) w.value(exact_decimal_or_fraction(L[i]));
    w.end_array();
    w.key("digits").value(digits);
  };
  DkResult r;
  try {
    r = direct_kinematics(g, L[0], L[1], L[2], digits);
  } catch (const Stopped& s) {
    const std::string reason = std::string(s.what()) + ": the assembly modes are not decided";
    if (json) {
      json::Writer w;
      w.begin_object();
      write_point(w);
      w.key("count").raw("null");
      w.key("certified").value(false);
      w.key("interrupted").value(s.why == StopToken::Why::Signal);
      w.key("stopped_by_time").value(s.why == StopToken::Why::Time);
      w.key("uncertified_reason").value(reason);
      w.key("poses").begin_array().end_array();
      w.end_object();
      std::cout << w.str() << "\n";
    } else {
      std::cout << "assembly modes: NOT decided: " << reason << "\n";
    }
    return stopped_status("dk", s.why);
  }

  if (json) {
    json::Writer w;
    w.begin_object();
    write_point(w);
    w.key("count").value(r.count);
    w.key("on_singular_curve").value(r.on_singular_curve);
    w.key("self_motion").value(r.self_motion);
    if (r.self_motion) w.key("self_motion_reason").value(r.self_motion_reason);
    w.key("certified").value(r.certified);
    w.key("poses").begin_array();
    for (const auto& p : r.poses) {
      w.begin_object();
      w.key("theta1").value(coord(p.theta1, digits));
      w.key("alpha").value(coord(p.alpha, digits));
      for (int i = 0; i < 3; ++i) {
        w.key("B" + std::to_string(i + 1)).begin_array();
        w.value(coord(p.B[i][0], digits)).value(coord(p.B[i][1], digits));
        w.end_array();
      }
      w.key("t1_interval").begin_array().value(p.t1_lo).value(p.t1_hi).end_array();
      w.key("multiplicity").value(p.multiplicity);
      w.end_object();
    }
    w.end_array();
    w.key("notes").begin_array();
    for (const auto& n : r.notes) w.value(n);
    w.end_array();
    w.end_object();
    std::cout << w.str() << "\n";
    return kExitOk;
  }

  const auto& t = g.input().text;
  std::cout << "geometry  a2=" << t[0] << " a3=(" << t[1] << ", " << t[2] << ") d=(" << t[3] << ", " << t[4] << ", "
            << t[5] << ")\n";
  std::cout << "joints    L = (" << point.text[0] << ", " << point.text[1] << ", " << point.text[2] << ")\n";
  std::cout << "assembly modes: "
            << (r.self_motion ? "infinitely many (a self-motion)" : std::to_string(r.count))
            << (r.on_singular_curve ? "   (on a singular curve)" : "") << (r.certified ? "   certified" : "   NOT certified")
            << "\n";
  const int wid = std::max(14, digits + 10);  // a sign, a point and an exponent, then a space
  std::cout << std::left << std::setw(3) << "#" << std::setw(wid) << "theta1 (rad)" << std::setw(wid) << "alpha (rad)"
            << std::setw(5) << "mult"
            << "B1 | B2 | B3\n";
  int k = 0;
  for (const auto& p : r.poses) {
    std::ostringstream b;
    for (int i = 0; i < 3; ++i) {
      if (i) b << " | ";
      b << "(" << coord(p.B[i][0], digits) << ", " << coord(p.B[i][1], digits) << ")";
    }
    std::cout << std::left << std::setw(3) << ++k << std::setw(wid) << coord(p.theta1, digits) << std::setw(wid)
              << coord(p.alpha, digits) << std::setw(5) << p.multiplicity << b.str() << "\n";
  }
  for (const auto& n : r.notes) std::cout << "note: " << n << "\n";
  return kExitOk;
}

}  // namespace cuspidal
