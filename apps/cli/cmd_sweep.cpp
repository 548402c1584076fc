// cuspidal sweep: the certified cusp count as a function of L1 over [from, to], with located
// transitions and intervals of constant count proved for every L1 (docs/sweep.md).
#include <cstdio>
#include <iostream>
#include <sstream>

#include "apps/cli/args.hpp"
#include "apps/cli/commands.hpp"
#include "apps/cli/interrupt.hpp"
#include "apps/cli/progress.hpp"
#include "apps/sweep/sweep.hpp"
#include "apps/sweep/sweep_figures.hpp"
#include "apps/sweep/sweep_output.hpp"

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
  Args args(argv,
            {"geometry", "from", "to", "slices", "step", "plot", "threads", "at", "grid", "route", "tolerance",
             "certify-budget", "box-max-boxes"},
            {"json", "csv", "no-certify", "no-progress"});
  const std::string spec = args.get("geometry");
  const Geometry g = resolve_geometry(spec);

  if (args.flag("json") && args.flag("csv")) throw InputError("--csv", "give either --json or --csv, not both");
  if (args.has("slices") && args.has("step")) throw InputError("--step", "give either --slices or --step, not both");
  if (args.has("from") != args.has("to"))
    throw InputError(args.has("from") ? "--to" : "--from", "is required with " + std::string(args.has("from") ? "--from" : "--to"));

  SweepRequest req;
  std::string from_text, to_text;
  if (args.has("from")) {
    const mpq_class from = parse_L1(args.get("from"), "--from");
    const mpq_class to = parse_L1(args.get("to"), "--to");
    if (from >= to) throw InputError("--to", "must be greater than --from (" + args.get("from") + " >= " + args.get("to") + ")");
    from_text = sweep_number(from);
    to_text = sweep_number(to);
    std::vector<mpq_class> grid;
    if (args.has("step")) {
      const mpq_class step = parse_exact_number(args.get("step"), "--step");
      if (step <= 0) throw InputError("--step", "must be positive, got " + args.get("step"));
      grid = sweep_grid_step(from, to, step, 1000000);
    } else {
      if (args.has("slices") && args.get("slices") == "0") throw InputError("--slices", "zero slices: need at least 2");
      grid = sweep_grid(from, to, args.get_int("slices", 100, 2, 1000000));
    }
    for (const auto& x : grid) {
      req.L1.push_back(x);
      req.source.push_back("grid");
    }
  } else if (!args.has("at")) {
    throw InputError("--from", "is required (or give the slices with --at)");
  } else if (args.has("slices") || args.has("step")) {
    throw InputError(args.has("slices") ? "--slices" : "--step", "needs --from and --to");
  }
  if (args.has("at"))
    for (const auto& item : split_list(args.get("at"), "--at")) {
      req.L1.push_back(parse_L1(item, "--at"));
      req.source.push_back("at");
    }

  SweepOptions opt;
  opt.threads = args.get_int("threads", 1, 1, 256);
  if (args.has("tolerance")) {
    opt.rel_tol = parse_exact_number(args.get("tolerance"), "--tolerance");
    if (opt.rel_tol <= 0 || opt.rel_tol >= 1) throw InputError("--tolerance", "must be in (0, 1), got " + args.get("tolerance"));
  }
  opt.certify_intervals = !args.flag("no-certify");
  if (args.has("certify-budget")) {
    const mpq_class b = parse_exact_number(args.get("certify-budget"), "--certify-budget");
    if (b < 0) throw InputError("--certify-budget", "must be a number of seconds >= 0, got " + args.get("certify-budget"));
    opt.certify_budget_ms = b.get_d() * 1000;
    if (b == 0) opt.certify_intervals = false;  // 0: interval proofs off
  }
  BoxProverOptions bopt;
  if (args.has("box-max-boxes")) bopt.max_boxes = args.get_int("box-max-boxes", 400000, 1, 1000000000);
  CuspOptions copt;
  copt.route = route_flag(args);
  std::string plot_path = args.get_or("plot", "");
  if (args.has("plot")) {
    const auto lower = [](std::string s) {
      for (auto& ch : s) ch = char(std::tolower(ch));
      return s;
    }(plot_path);
    const bool svg = lower.size() > 4 && lower.substr(lower.size() - 4) == ".svg";
    const bool png = lower.size() > 4 && lower.substr(lower.size() - 4) == ".png";
    if (!svg && !png) throw InputError("--plot", "expected a file name ending in .svg or .png, got '" + plot_path + "'");
#ifndef CUSPIDAL_HAVE_CAIRO
    if (png) throw InputError("--plot", "PNG output needs Cairo, which this build does not have; use .svg");
#endif
  }
  std::vector<mpq_class> grid_L1;
  const std::string grid_path = args.get_or("grid", "");
  if (args.has("grid")) {
    if (!args.has("at")) throw InputError("--grid", "needs the slices of the figure with --at L1,L1,...");
    const auto lower = [](std::string s) {
      for (auto& ch : s) ch = char(std::tolower(ch));
      return s;
    }(grid_path);
    if (!(lower.size() > 4 && (lower.substr(lower.size() - 4) == ".svg" || lower.substr(lower.size() - 4) == ".png")))
      throw InputError("--grid", "expected a file name ending in .svg or .png, got '" + grid_path + "'");
    for (const auto& item : split_list(args.get("at"), "--at")) grid_L1.push_back(parse_L1(item, "--at"));
    if (grid_L1.size() > 24) throw InputError("--grid", "at most 24 slices in one figure");
  }

  ProgressBar bar(!args.flag("no-progress"));
  if (bar.enabled())
    opt.progress = [&](const SweepProgress& p) {
      bar.update(p.slices_total ? double(p.slices_done) / p.slices_total : 0, progress_text(p));
    };
  SweepResult r;
  {
    InterruptGuard sigint({SIGINT});
    opt.stop = sigint.stop_flag();
    r = sweep(req, engine_counter(g, copt), box_prover(g, bopt), opt);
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
  if (args.flag("json"))
    write_sweep_json(&out, r, info);
  else if (args.flag("csv"))
    write_sweep_csv(&out, r);
  else
    write_sweep_text(&out, r, info);
  std::cout << out << std::flush;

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
  if (r.interrupted) {
    std::cerr << "cuspidal sweep: interrupted; the output holds what was done\n";
    return 130;
  }
  return kExitOk;
}

}  // namespace cuspidal
