// cuspidal sweep: the certified cusp count as a function of L1 over [from, to], with located
// transitions and intervals of constant count proved for every L1 (docs/sweep.md).
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <atomic>
#include <chrono>
#include <iostream>
#include <optional>
#include <thread>
#include <sstream>

#include "algebra/stop.hpp"
#include "apps/frontends/cli/args.hpp"
#include "apps/frontends/cli/classification_run.hpp"
#include "apps/edges/files/files.hpp"
#include "apps/frontends/cli/commands.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "apps/frontends/cli/interrupt.hpp"
#include "apps/frontends/cli/progress.hpp"
#include "apps/analyses/sweep/classification.hpp"
#include "apps/analyses/sweep/sweep.hpp"
#include "apps/analyses/sweep/sweep_figures.hpp"
#include "apps/analyses/sweep/sweep_output.hpp"

namespace cuspidal {
namespace {

mpq_class parse_L1(const std::string& text, const std::string& field) {
  const mpq_class x = parse_exact_number(text, field);
  if (x <= 0) throw InputError(field, "L1 must be positive, got " + text);
  return x;
}

std::vector<std::string> split_list(const std::string& s, const std::string& field) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  if (out.empty() || s.back() == ',') throw InputError(field, "expected a comma-separated list of numbers, got '" + s + "'");
  return out;
}

std::string progress_text(const SweepProgress& p) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "slices %d/%d  transitions %d/%d  intervals %d/%d  (%ld engine calls) %s",
                p.slices_done, p.slices_total, p.transitions_located, p.transitions_total, p.pieces_done,
                p.pieces_total, p.engine_calls, p.phase.c_str());
  return buf;
}

}  // namespace

int run_sweep(const std::vector<std::string>& argv) {
  FlagSet flags("sweep");
  std::string timeout_s;
  std::string spec, from_s, to_s, slices_s, step_s, plot_path, threads_s, at_s, grid_path, route_s, tol_s, budget_s,
      boxes_s, method_s, digits_s, limits_s;
  bool json = false, csv = false, no_certify = false, no_progress = false, at_events = false;
  std::string csv_prefix;
  std::string progress_flag;
  flags.text("--geometry", spec, "preset name, six numbers a2,a3x,a3y,d1,d2,d3 or a JSON file")->required();
  flags.text("--from", from_s, "the range's low end of L1 (with --to); 0 with critical-values");
  flags.text("--to", to_s, "the range's high end of L1 (with --from); inf with critical-values");
  flags.text("--method", method_s,
             "critical-values (every L1 decided exactly) or sample (certified slices, bisection, interval proofs); "
             "the sampling flags imply sample",
             "critical-values");
  flags.text("--digits", digits_s, "critical-values: relative width 10^-digits of the critical values, 1 to 1000", "12");
  flags.boolean("--at-events", at_events, "critical-values: also the count at each critical value");
  flags.text("--slices", slices_s, "slices of the grid over [from, to], 2 to 1000000", "100");
  flags.text("--step", step_s, "grid step over [from, to] instead of --slices");
  flags.text("--at", at_s, "extra slices L1,L1,... (also the slices of --grid)");
  flags.text("--threads", threads_s, "threads, 1 to 256", std::to_string(default_threads()));
  flags.text("--timeout", timeout_s,
             "seconds before the run stops and reports what is undecided, 0: no limit", "0");
  flags.text("--route", route_s, "elimination route: auto, paper or whitney", "auto");
  flags.text("--limits", limits_s, std::string(kLimitsHelp) + "; critical-values only");
  flags.text("--tolerance", tol_s, "transition brackets: (hi - lo) <= tolerance * lo, in (0, 1)", "1e-10");
  flags.text("--certify-budget", budget_s, "seconds for the interval proofs, 0: none", "30");
  flags.text("--box-max-boxes", boxes_s, "boxes per call of the box solver, 1 to 1000000000", "400000");
  flags.text("--plot", plot_path, "the count chart, a .svg or .png file (default: none)");
  flags.text("--grid", grid_path, "a figure of the --at slices, a .svg or .png file (default: none)");
  flags.boolean("--json", json, "write the result as JSON");
  flags.boolean("--csv", csv, "write the slices as CSV");
  flags.text("--csv-files", csv_prefix,
             "also PREFIX-slices.csv, PREFIX-transitions.csv and PREFIX-intervals.csv (the sampled method)");
  flags.boolean("--no-certify", no_certify, "no interval proofs (the counts between slices are sampled)");
  flags.boolean("--no-progress", no_progress, "no progress report (as --progress none)");
  flags.text("--progress", progress_flag, "auto (a bar on a terminal, else a line every 5 s), bar, lines or none", "auto");
  if (!flags.parse_args(argv)) return kExitOk;
  const Geometry g = resolve_geometry(spec, "--geometry");

  if (json && csv) throw InputError("--csv", "give either --json or --csv, not both");
  if (flags.given("--csv-files")) {
    // Checked before the computation: a run must not end on an unwritable folder.
    if (csv_prefix.empty() || csv_prefix.back() == '/')
      throw InputError("--csv-files", "'" + shown(csv_prefix) + "': expected a file prefix such as out/sweep");
    for (const char* suffix : {"-slices.csv", "-transitions.csv", "-intervals.csv"})
      files::check_output(csv_prefix + suffix, "--csv-files");
  }
  if (flags.given("--plot")) check_figure_path(plot_path, "--plot");
  if (flags.given("--grid")) check_figure_path(grid_path, "--grid");
  if (flags.given("--slices") && flags.given("--step")) throw InputError("--step", "give either --slices or --step, not both");
  if (flags.given("--from") != flags.given("--to"))
    throw InputError(flags.given("--from") ? "--to" : "--from", "is required with " + std::string(flags.given("--from") ? "--from" : "--to"));

  // The sampled route is asked for by name or by one of its own flags.
  const char* sample_flags[] = {"--slices", "--step", "--at", "--tolerance", "--certify-budget", "--box-max-boxes",
                                "--csv", "--csv-files", "--grid", "--no-certify"};
  std::string implied_by;
  for (const char* f : sample_flags)
    if (implied_by.empty() && flags.given(f)) implied_by = f;
  std::string method = flags.given("--method") ? method_s : (implied_by.empty() ? "critical-values" : "sample");
  if (method != "critical-values" && method != "sample")
    throw InputError("--method", "expected critical-values or sample, got '" + method_s + "'");
  if (method == "critical-values") {
    if (!implied_by.empty()) throw InputError(implied_by, "belongs to --method sample");
    if (!flags.given("--from")) throw InputError("--from", "is required (0 for the whole half-line)");
    const mpq_class from = parse_exact_number(from_s, "--from");
    if (from < 0) throw InputError("--from", "L1 must be >= 0, got " + from_s);
    std::optional<mpq_class> to;
    if (to_s != "inf") {
      to = parse_exact_number(to_s, "--to");
      if (*to <= from) throw InputError("--to", "must be greater than --from (" + from_s + " >= " + to_s + ")");
    }
    ClassificationOptions copt2 =
        classification_options(flags, {digits_s, threads_s, route_s, timeout_s, at_events, limits_s, spec});
    copt2.from = from;
    copt2.to = to;
    ClassificationRun run;
    run.command = "sweep";
    run.spec = spec;
    run.json = json;
    run.csv = csv;
    run.plot_path = plot_path;
    run.progress_flag = progress_flag;
    run.no_progress = no_progress;
    return run_classification(g, copt2, run);
  }
  // The sampled route's interval prover counts every cusp: it cannot answer for a bounded robot.
  if (limits_flag(limits_s, spec).any())
    throw InputError("--limits", std::string(flags.given("--limits") ? "" : "(the geometry file's limits) ") +
                                     "needs --method critical-values: the sampled route counts every cusp, inside "
                                     "the joint limits or not");
  if (at_events) throw InputError("--at-events", "needs --method critical-values");
  if (flags.given("--digits")) throw InputError("--digits", "needs --method critical-values");

  SweepRequest req;
  std::string from_text, to_text;
  if (flags.given("--from")) {
    const mpq_class from = parse_L1(from_s, "--from");
    const mpq_class to = parse_L1(to_s, "--to");
    if (from >= to) throw InputError("--to", "must be greater than --from (" + from_s + " >= " + to_s + ")");
    from_text = sweep_number(from);
    to_text = sweep_number(to);
    std::vector<mpq_class> grid;
    if (flags.given("--step")) {
      const mpq_class step = parse_exact_number(step_s, "--step");
      if (step <= 0) throw InputError("--step", "must be positive, got " + step_s);
      grid = sweep_grid_step(from, to, step, 1000000, "--step");
    } else {
      if (flags.given("--slices") && slices_s == "0") throw InputError("--slices", "zero slices: need at least 2");
      grid = sweep_grid(from, to, int_flag(flags, "--slices", slices_s, 100, 2, 1000000));
    }
    for (const auto& x : grid) {
      req.L1.push_back(x);
      req.source.push_back("grid");
    }
  } else if (!flags.given("--at")) {
    throw InputError("--from", "is required (or give the slices with --at)");
  } else if (flags.given("--slices") || flags.given("--step")) {
    throw InputError(flags.given("--slices") ? "--slices" : "--step", "needs --from and --to");
  }
  if (flags.given("--at"))
    for (const auto& item : split_list(at_s, "--at")) {
      req.L1.push_back(parse_L1(item, "--at"));
      req.source.push_back("at");
    }

  SweepOptions opt;
  opt.threads = int_flag(flags, "--threads", threads_s, default_threads(), 1, 256);
  if (flags.given("--tolerance")) {
    opt.rel_tol = parse_exact_number(tol_s, "--tolerance");
    if (opt.rel_tol <= 0 || opt.rel_tol >= 1) throw InputError("--tolerance", "must be in (0, 1), got " + tol_s);
  }
  opt.certify_intervals = !no_certify;
  if (flags.given("--certify-budget")) {
    const mpq_class b = parse_exact_number(budget_s, "--certify-budget");
    if (b < 0) throw InputError("--certify-budget", "must be a number of seconds >= 0, got " + budget_s);
    opt.certify_budget_ms = b.get_d() * 1000;
    if (b == 0) opt.certify_intervals = false;  // 0: interval proofs off
  }
  BoxProverOptions bopt;
  if (flags.given("--box-max-boxes")) bopt.max_boxes = int_flag(flags, "--box-max-boxes", boxes_s, 400000, 1, 1000000000);
  CuspOptions copt;
  copt.route = route_flag(route_s);
  std::vector<mpq_class> grid_L1;
  if (flags.given("--grid")) {
    if (!flags.given("--at")) throw InputError("--grid", "needs the slices of the figure with --at L1,L1,...");
    for (const auto& item : split_list(at_s, "--at")) grid_L1.push_back(parse_L1(item, "--at"));
    if (grid_L1.size() > 24) throw InputError("--grid", "at most 24 slices in one figure");
  }

  ProgressBar bar(progress_mode(progress_flag, no_progress));
  if (bar.enabled())
    opt.progress = [&](const SweepProgress& p) {
      bar.update(p.slices_total ? double(p.slices_done) / p.slices_total : 0, progress_text(p));
    };
  SweepResult r;
  {
    // The sampled route polls one flag: a watcher sets it on a signal or at the time limit.
    InterruptGuard sigint({SIGINT, SIGTERM});
    const StopToken token(sigint.stop_flag(), timeout_flag(flags, "--timeout", timeout_s));
    std::atomic<bool> stop_now{false}, finished{false};
    std::thread watcher([&] {
      while (!finished.load()) {
        if (token.requested()) {
          stop_now = true;
          return;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    });
    // Joined on every way out, an exception (bad input found by the sweep) included.
    struct Join {
      std::atomic<bool>& finished;
      std::thread& t;
      ~Join() {
        finished = true;
        t.join();
      }
    } join{finished, watcher};
    opt.stop = &stop_now;
    r = sweep(req, engine_counter(g, copt), box_prover(g, bopt), opt);
    r.stopped_by_time = r.interrupted && token.why() == StopToken::Why::Time;
  }
  bar.clear();

  SweepOutputInfo info;
  info.geometry = &g;
  info.from = from_text;
  info.to = to_text;
  info.route = copt.route;
  info.rel_tol = sweep_number(opt.rel_tol);
  for (int k = 1; k <= 30; ++k) {
    mpz_class p10;
    mpz_ui_pow_ui(p10.get_mpz_t(), 10, k);
    if (opt.rel_tol == mpq_class(mpz_class(1), p10)) info.rel_tol = "1e-" + std::to_string(k);
  }
  info.threads = opt.threads;
  std::string out;
  if (json)
    write_sweep_json(&out, r, info);
  else if (csv)
    write_sweep_csv(&out, r);
  else
    write_sweep_text(&out, r, info);
  std::cout << out << std::flush;
  if (!csv_prefix.empty()) {
    std::string slices, transitions, intervals;
    write_sweep_csv(&slices, r);
    write_sweep_transitions_csv(&transitions, r);
    write_sweep_intervals_csv(&intervals, r);
    for (const auto& [suffix, text] : {std::pair<std::string, const std::string*>{"-slices.csv", &slices},
                                       {"-transitions.csv", &transitions}, {"-intervals.csv", &intervals}}) {
      files::write_output_file(csv_prefix + suffix, "--csv-files", *text);
    }
  }

  if (!plot_path.empty()) {
    std::string why;
    const std::string name = preset_json(spec) ? spec : "custom geometry";
    if (!plot_sweep(r, "Cusp points against L1: " + name, plot_path, &why)) {
      std::cerr << "cuspidal sweep: --plot: " << why << "\n";
      return kExitInternal;
    }
  }
  if (!grid_path.empty() && !r.interrupted) {
    std::string why;
    if (!sweep_grid_figure(g, preset_json(spec) ? spec : "custom geometry", grid_L1, grid_path, &why)) {
      std::cerr << "cuspidal sweep: --grid: " << why << "\n";
      return kExitInternal;
    }
  }
  if (r.stopped_by_time) {
    std::cerr << "cuspidal sweep: stopped by --timeout; the output holds what was done\n";
    return kExitOk;
  }
  if (r.interrupted) {
    std::cerr << "cuspidal sweep: interrupted; the output holds what was done\n";
    return 130;
  }
  return kExitOk;
}

}  // namespace cuspidal
