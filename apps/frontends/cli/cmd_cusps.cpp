#include <cstdlib>
#include <iostream>

#include "algebra/parallel.hpp"
#include "apps/frontends/cli/args.hpp"
#include "apps/frontends/cli/commands.hpp"
#include "apps/frontends/cli/interrupt.hpp"
#include "apps/frontends/cli/progress.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "apps/analyses/engine/cusp_export.hpp"
#include "apps/edges/io/limits_input.hpp"
#include "apps/analyses/engine/cusp_limits.hpp"
#include "apps/analyses/engine/cusp_report.hpp"
#include "apps/edges/files/files.hpp"

namespace cuspidal {
namespace {

// The --threads value as typed, before the flags are parsed (a bad one is refused by the parser
// right after), else the default.
int threads_asked(const std::vector<std::string>& argv, int fallback) {
  for (size_t i = 0; i < argv.size(); ++i) {
    std::string v;
    if (argv[i] == "--threads" && i + 1 < argv.size()) v = argv[i + 1];
    else if (argv[i].rfind("--threads=", 0) == 0) v = argv[i].substr(10);
    else continue;
    char* end = nullptr;
    const long n = std::strtol(v.c_str(), &end, 10);
    return !v.empty() && *end == '\0' && n >= 1 && n <= 64 ? int(n) : fallback;
  }
  return fallback;
}

}  // namespace

int run_cusps(const std::vector<std::string>& argv) {
  // The engine's threads start first of all: a CPU that was idle takes 1-4 ms to run a new
  // thread here, and that time then overlaps the parsing of the flags and the input.
  WorkerPool workers(threads_asked(argv, default_threads()));
  FlagSet flags("cusps");
  std::string geometry, L1_text, digits, route, threads, timeout_text, progress_flag, export_path, limits_text;
  bool json = false, explain = false, no_progress = false;
  flags.text("--geometry", geometry, "preset name, six numbers a2,a3x,a3y,d1,d2,d3 or a JSON file")->required();
  flags.text("--L1", L1_text, "the slice's leg length L1, an exact number (14.98, 1498/100)")->required();
  flags.text("--digits", digits, "significant digits of the cusp coordinates, 1 to 1000", "15");
  flags.text("--route", route, "elimination route: auto, paper or whitney", "auto");
  flags.text("--limits", limits_text, kLimitsHelp);
  flags.text("--threads", threads, "threads of the engine, 1 to 64", std::to_string(default_threads()));
  flags.boolean("--json", json, "write the report as JSON");
  flags.boolean("--explain", explain, "explain the certification in the table");
  flags.text("--timeout", timeout_text, "seconds before the run stops and reports what is undecided, 0: no limit", "0");
  flags.boolean("--no-progress", no_progress, "no progress report (as --progress none)");
  flags.text("--progress", progress_flag, "auto (a bar on a terminal, else a line every 5 s), bar, lines or none", "auto");
  flags.text("--export", export_path,
             "write the slice's exact polynomials (Q, Eq. 6, Eq. 11, R, the removed factors) to FILE: .json, .py "
             "(sympy), .mpl (Maple) or .m (Mathematica)");
  if (!flags.parse_args(argv)) return kExitOk;
  CuspOptions opt;
  ExportFormat export_as = ExportFormat::Json;
  if (!export_path.empty()) {
    export_as = export_format(export_path, "--export");
    files::check_output(export_path, "--export");
    opt.keep_polynomials = true;
  }
  opt.threads = int_flag(flags, "--threads", threads, default_threads(), 1, 64);
  const Geometry g = resolve_geometry(geometry, "--geometry");
  const mpq_class L1 = parse_leg_length(L1_text, "--L1");
  // The joint limits (the flag's, else the geometry file's): a slice outside L1's range is refused.
  // (--limits "" is an empty range, not the absence of the flag.)
  const JointLimits limits =
      flags.given("--limits") && limits_text.empty() ? parse_limits("", "--limits") : limits_flag(limits_text, geometry);
  require_within(limits, 0, L1, L1_text, "--L1");
  opt.digits = int_flag(flags, "--digits", digits, 15, 1, 1000);
  opt.route = route_flag(route);
  const double timeout = timeout_flag(flags, "--timeout", timeout_text);
  ProgressBar bar(progress_mode(progress_flag, no_progress));
  bar.keep_alive();
  if (bar.enabled())
    opt.progress = [&](const std::string& step, int k) { bar.update(double(k) / CuspOptions::kSteps, step); };
  // A SIGINT/SIGTERM or the time limit stops the engine at its next stop point (algebra/stop.hpp):
  // nothing of the slice is then decided, and the answer says so (never a count).
  InterruptGuard guard({SIGINT, SIGTERM});
  const StopToken token(guard.stop_flag(), timeout);
  StopScope stop_scope(&token);
  CuspReport r;
  LimitsJudgement judgement;
  try {
    if (limits.any()) {
      BoundedCuspReport b = compute_cusps_within_limits(g, L1, L1_text, opt, limits);
      r = std::move(b.report);
      judgement = std::move(b.limits);
    } else {
      r = compute_cusps(g, L1, L1_text, opt);
    }
  } catch (const Stopped& s) {
    bar.clear();
    const std::string reason = std::string(s.what()) + ": the cusps of the slice are not decided";
    if (json) {
      json::Writer w;
      w.begin_object();
      w.key("geometry");
      write_geometry(w, g);
      w.key("L1").value(L1_text);
      if (limits.any()) {
        w.key("limits");
        write_limits(w, limits);
      }
      w.key("count").raw("null");
      if (limits.any()) w.key("count_within_limits").raw("null");
      w.key("certified").value(false);
      w.key("interrupted").value(s.why == StopToken::Why::Signal);
      w.key("stopped_by_time").value(s.why == StopToken::Why::Time);
      w.key("uncertified_reason").value(reason);
      w.key("uncertified_reasons").begin_array().value(reason).end_array();
      w.key("cusps").begin_array().end_array();
      w.end_object();
      std::cout << w.str() << "\n";
    } else {
      std::cout << "cusps     NOT decided: " << reason << "\n";
    }
    return stopped_status("cusps", s.why);
  }
  bar.clear();
  if (!export_path.empty()) {
    std::string command = "cuspidal cusps";
    for (const auto& a : argv) command += " " + a;
    files::write_output_file(export_path, "--export", export_text(cusp_export_document(r, command), export_as));
  }
  const LimitsView within{limits.any() ? &limits : nullptr, limits.any() ? &judgement : nullptr};
  if (json) {
    json::Writer w;
    write_cusp_report_json(w, r, g, true, within);
    std::cout << w.str() << "\n";
  } else {
    print_cusp_table(std::cout, r, explain, within);
  }
  return kExitOk;
}

}  // namespace cuspidal
