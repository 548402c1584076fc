// cuspidal path --geometry G --L L1,L2,L3 --from-mode I [--to-mode J] [--free-L1] [--limits SPEC] [--json]
//               [--plot FILE.svg|.png] [--animate FILE.svg] [--timeout S] [--max-steps N]
// Non-singular assembly-mode changing motions: which modes of the joint point can be joined
// without meeting the singular set, each with a certified path (a polyline in joint space along
// which the tracked pose stays isolated and det J keeps its sign), and a reason for the others.
// See docs/paths.md.
#include <cmath>
#include <iostream>
#include <sstream>

#include "apps/frontends/cli/args.hpp"
#include "apps/frontends/cli/commands.hpp"
#include "apps/frontends/cli/interrupt.hpp"
#include "apps/frontends/cli/progress.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "apps/edges/io/json.hpp"
#include "apps/analyses/path/path_figures.hpp"
#include "apps/analyses/path/path_planner.hpp"
#include "apps/edges/plot/plot.hpp"

namespace cuspidal {
namespace {

int mode_flag(const std::string& flag, const std::string& text) {
  if (!all_digits(text) || text.empty() || text.size() > 6)
    throw InputError(flag, "'" + text + "' is not a mode number (1, 2, ... in the order of dk's poses)");
  return std::stoi(text);
}

}  // namespace

int run_path(const std::vector<std::string>& argv) {
  FlagSet flags("path");
  std::string geometry, L_text, from_text, to_text, plot_file, animate_file, grid_text, timeout_text, steps_text;
  std::string progress_flag, limits_text;
  bool json = false, free_L1 = false, no_progress = false;
  flags.text("--geometry", geometry, "preset name, six numbers a2,a3x,a3y,d1,d2,d3 or a JSON file")->required();
  flags.text("--L", L_text, "the joint point L1,L2,L3, exact numbers (14.98,15.38,12)")->required();
  flags.text("--from-mode", from_text, "the starting assembly mode, numbered as dk's poses (1, 2, ...)")->required();
  flags.text("--to-mode", to_text, "the mode to reach (default: every mode)");
  flags.boolean("--free-L1", free_L1, "the path may also change L1 (3-D joint space)");
  flags.text("--limits", limits_text, std::string(kLimitsHelp) + "; the path keeps every leg inside them");
  flags.boolean("--json", json, "write the paths as JSON");
  flags.text("--plot", plot_file, "figure FILE.svg or FILE.png: the path over the singular curves, the platform's motion");
  flags.text("--animate", animate_file, "animated SVG of the platform's motion along the (first) path");
  flags.text("--grid", grid_text, "cells per side of the pose-space planning grid, 32 to 1024", "192");
  flags.text("--max-steps", steps_text, "certified steps allowed to one tracked path, 1000 to 100000000", "200000");
  flags.text("--timeout", timeout_text, "seconds before the run stops and reports what is undecided, 0: no limit", "0");
  flags.boolean("--no-progress", no_progress, "no progress report (as --progress none)");
  flags.text("--progress", progress_flag, "auto (a bar on a terminal, else a line every 5 s), bar, lines or none", "auto");
  if (!flags.parse_args(argv)) return kExitOk;
  const Geometry g = resolve_geometry(geometry, "--geometry");
  const JointPoint point = parse_joint_point(L_text);
  PathRequest req;
  req.L1 = point.L[0], req.L2 = point.L[1], req.L3 = point.L[2];
  req.L1_text = point.text[0];
  req.from_mode = mode_flag("--from-mode", from_text);
  if (flags.given("--to-mode")) req.to_mode = mode_flag("--to-mode", to_text);
  req.free_L1 = free_L1;
  if (flags.given("--limits") && limits_text.empty()) throw InputError("--limits", "empty (expected A..B or L1=A..B,L2=C..D,L3=E..F)");
  req.limits = limits_flag(limits_text, geometry);
  for (int i = 0; i < 3; ++i) require_within(req.limits, i, point.L[i], point.text[i], "--L");
  req.grid = int_flag(flags, "--grid", grid_text, 192, 32, 1024);
  req.max_steps = int_flag(flags, "--max-steps", steps_text, 200000, 1000, 100000000);
  const double timeout = timeout_flag(flags, "--timeout", timeout_text);
  ProgressBar bar(progress_mode(progress_flag, no_progress));
  bar.keep_alive();
  if (flags.given("--plot")) check_figure_path(plot_file, "--plot");
  if (flags.given("--animate")) {
    if (plot::format_of(animate_file) != "svg")
      throw InputError("--animate", "expected a file name ending in .svg, got '" + shown(animate_file) + "'");
    check_figure_path(animate_file, "--animate");
  }

  // From here on a SIGINT/SIGTERM or the time limit stops the run at its next stop point
  // (algebra/stop.hpp): what was answered is written, the rest is listed as undecided.
  InterruptGuard guard({SIGINT, SIGTERM});
  const StopToken token(guard.stop_flag(), timeout);
  StopScope stop_scope(&token);
  auto finish = [&](const PathResult& r) {
    bar.clear();
    return stopped_status("path", r.stopped);
  };

  // The modes first: the flags are checked against them before anything else is computed.
  if (bar.enabled()) bar.update(0, "direct kinematics");
  DkResult dk;
  try {
    dk = direct_kinematics(g, req.L1, req.L2, req.L3, 20);
    stop_point();
  } catch (const Stopped& s) {
    PathResult r;
    r.stopped = s.why;
    r.stopped_while = "computing the direct kinematics";
    if (json) {
      json::Writer w;
      write_path_json(w, g, req, r);
      std::cout << w.str() << "\n";
    } else {
      std::cout << (s.why == StopToken::Why::Time ? "STOPPED by the time limit" : "INTERRUPTED")
                << " while computing the direct kinematics: no mode decided\n";
    }
    return finish(r);
  }
  if (dk.self_motion)
    throw InputError("--L", "a self-motion point: the direct kinematics there has infinitely many assembly modes (a "
                            "curve of poses over this one joint point, every one singular), so its modes cannot be "
                            "numbered or joined");
  if (dk.on_singular_curve)
    throw InputError("--L", "the joint point lies on the singular curve (a multiple direct-kinematics solution): "
                            "its assembly modes are not well defined");
  if (!dk.certified || dk.count < 0) {
    std::cerr << "cuspidal path: the direct kinematics at this point is not certified\n";
    return kExitInternal;
  }
  const int modes = int(dk.poses.size());
  auto in_range = [&](const std::string& flag, int m) {
    if (m < 1 || m > modes)
      throw InputError(flag, "mode " + std::to_string(m) + " out of range: the joint point has " +
                                 std::to_string(modes) + " assembly mode(s)" +
                                 (modes ? " (1 to " + std::to_string(modes) + ")" : ""));
  };
  in_range("--from-mode", req.from_mode);
  if (req.to_mode) {
    in_range("--to-mode", *req.to_mode);
    if (*req.to_mode == req.from_mode) throw InputError("--to-mode", "equals --from-mode: there is nothing to join");
  }

  double done = 0;
  if (bar.enabled())
    req.progress = [&](const std::string& text, double fraction) {
      if (fraction >= 0) done = fraction;
      bar.update(done, text);
    };
  PathResult r = plan_paths(g, req, &dk);

  // The figures of a stopped run are not written (their singular curves would take the time
  // the stop asked back); a stop while they are drawn leaves the ones not finished unwritten
  // (apps/edges/files writes each file whole or not at all).
  bool plot_written = false, animation_written = false;
  if (flags.given("--plot") || flags.given("--animate")) {
    if (r.stopped != StopToken::Why::None) {
      std::cerr << "cuspidal path: the run was stopped: --plot and --animate not written\n";
    } else {
      if (bar.enabled()) bar.update(1, "figures");
      std::string error;
      try {
        if (flags.given("--plot")) {
          if (!write_path_figure(g, req, r, plot_file, &error)) {
            std::cerr << "cuspidal path: " << error << "\n";
            return kExitInternal;
          }
          plot_written = true;
        }
        if (flags.given("--animate")) {
          stop_point();
          if (!write_path_animation(g, req, r, animate_file, &error)) {
            std::cerr << "cuspidal path: " << error << "\n";
            return kExitInternal;
          }
          animation_written = true;
        }
      } catch (const Stopped& s) {
        r.stopped = s.why;
        r.stopped_while = "writing the figures";
        std::cerr << "cuspidal path: stopped while writing the figures:" << (plot_written ? "" : " --plot")
                  << (animation_written || !flags.given("--animate") ? "" : " --animate") << " not written\n";
      }
    }
  }
  bar.clear();

  if (json) {
    json::Writer w;
    write_path_json(w, g, req, r);
    std::cout << w.str() << "\n";
    return finish(r);
  }
  std::cout << "joint point L = (" << point.text[0] << ", " << point.text[1] << ", " << point.text[2] << "): " << modes
            << " assembly modes, det J signs:";
  for (int s : r.det_sign) std::cout << " " << (s > 0 ? "+" : s < 0 ? "-" : "?");
  std::cout << "; slice L1 = " << point.text[0] << ": " << r.cusps.count() << " cusps"
            << (r.cusps.certified ? "" : " (uncertified)");
  if (req.limits.any()) std::cout << "; limits: " << req.limits.describe();
  std::cout << "\n";
  for (const auto& p : r.paths) {
    std::cout << "mode " << req.from_mode << " -> " << p.to_mode << ": certified path, " << p.vertices.size()
              << " vertices, " << p.steps << " certified steps, min |det J| (normalised) >= "
              << format_lower_bound(p.min_abs_det_normalized) << ", cusps encircled:";
    if (p.cusps_encircled.empty()) std::cout << " none";
    for (const auto& c : p.cusps_encircled)
      std::cout << " #" << c.cusp << " (winding " << c.winding << ")";
    if (!p.winding_certified) std::cout << " (winding numbers not certified)";
    if (!p.via_L1.empty())
      std::cout << " of the slice L1' = " << p.via_L1 << " (changes L1: out to L1', mode " << p.via_from_mode
                << " -> " << p.via_to_mode << " there, back)";
    if (req.limits.any()) {
      std::cout << "; legs along it:";
      for (int i = 0; i < 3; ++i)
        std::cout << (i ? "," : "") << " " << JointLimits::kLegs[i] << " in [" << exact_decimal_or_fraction(p.leg_min[i])
                  << ", " << exact_decimal_or_fraction(p.leg_max[i]) << "]";
      std::cout << (p.within_limits ? " (within the limits)" : " (OUTSIDE the limits)");
    }
    std::cout << "\n";
  }
  for (const auto& u : r.unreachable)
    std::cout << "mode " << req.from_mode << " -> " << u.mode << ": unreachable"
              << (u.certified ? " (certified)" : " (NOT certified)") << ": " << u.reason << "\n";
  for (const auto& u : r.undecided)
    std::cout << "mode " << req.from_mode << " -> " << u.mode << ": UNDECIDED: " << u.reason << "\n";
  if (r.stopped != StopToken::Why::None)
    std::cout << (r.stopped == StopToken::Why::Time ? "STOPPED by the time limit" : "INTERRUPTED") << " while "
              << r.stopped_while << "\n";
  if (plot_written) std::cout << "wrote " << plot_file << "\n";
  if (animation_written) std::cout << "wrote " << animate_file << "\n";
  return finish(r);
}

}  // namespace cuspidal
