#include "apps/frontends/cli/classification_run.hpp"

#include <iostream>
#include <optional>

#include "apps/analyses/mode_change/mode_change.hpp"

#include "apps/frontends/cli/commands.hpp"
#include "apps/frontends/cli/interrupt.hpp"
#include "apps/frontends/cli/progress.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "apps/analyses/sweep/sweep.hpp"
#include "apps/analyses/sweep/sweep_figures.hpp"
#include "apps/analyses/sweep/design_export.hpp"
#include "apps/edges/files/files.hpp"

namespace cuspidal {

ClassificationOptions classification_options(const FlagSet& flags, const ClassificationFlags& f) {
  ClassificationOptions opt;
  opt.digits = int_flag(flags, "--digits", f.digits, 12, 1, 1000);
  opt.threads = int_flag(flags, "--threads", f.threads, default_threads(), 1, 256);
  opt.route = route_flag(f.route);
  opt.at_events = f.at_events;
  opt.timeout_s = timeout_flag(flags, "--timeout", f.timeout);
  opt.limits = limits_flag(f.limits, f.spec);
  return opt;
}

int run_classification(const Geometry& g, ClassificationOptions opt, const ClassificationRun& run) {
  const std::string prefix = "cuspidal " + run.command + ": ";
  classification_range(opt, "--limits");  // bad input before any computation
  ExportFormat export_as = ExportFormat::Json;
  if (!run.export_path.empty()) {
    export_as = export_format(run.export_path, "--export");
    files::check_output(run.export_path, "--export");
    opt.keep_polynomials = true;
  }
  CuspOptions engine_options;
  engine_options.route = opt.route;
  ProgressBar bar(progress_mode(run.progress_flag, run.no_progress));
  bar.keep_alive();
  if (bar.enabled())
    opt.progress = [&](const std::string& phase, int done, int total) {
      bar.update(total ? double(done) / total : 0,
                 phase + " " + std::to_string(done) + (total ? "/" + std::to_string(total) : std::string()));
    };
  Classification c;
  {
    InterruptGuard sigint({SIGINT, SIGTERM});
    opt.stop = sigint.stop_flag();
    c = classify_over_L1(g, opt, counter_for(g, engine_options, opt.limits));
  }
  bar.clear();
  if (!run.export_path.empty())
    files::write_output_file(run.export_path, "--export",
                             export_text(design_export_document(c, g, run.command_line), export_as));
  // With limits, the designer's question (apps/analyses/mode_change): a change of assembly mode
  // around a cusp inside the limits, its certified example, or the certified fact that none is.
  std::optional<ModeChangeVerdict> verdict;
  if (opt.limits.any() && !c.interrupted) {
    const std::string range = std::string("[") + exact_string(c.range_from) + ", " +
                              (c.range_to ? exact_string(*c.range_to) + "]" : std::string("inf)"));
    verdict = mode_change_within_limits(g, opt.limits, slices_with_cusps_inside(c), certified_no_cusp_inside(c), range);
  }
  std::string out;
  if (run.json)
    write_classification_json(&out, c, g, run.command, opt, [&](json::Writer& w) {
      if (!verdict) return;
      w.key("mode_change_within_limits");
      write_mode_change_json(w, *verdict);
    });
  else if (run.csv)
    write_classification_csv(&out, c);
  else write_classification_text(&out, c, g);
  if (!run.json && !run.csv && verdict) out += mode_change_text(*verdict);
  std::cout << out << std::flush;
  if (!run.plot_path.empty()) {
    std::string why;
    const std::string name = preset_json(run.spec) ? run.spec : "custom geometry " + run.spec;
    if (!plot_classification(c, "Cusp points against L1: " + name, run.plot_path, &why)) {
      std::cerr << prefix << "--plot: " << why << "\n";
      return kExitInternal;
    }
  }
  if (c.interrupted) {
    std::cerr << prefix << "interrupted; the output holds what was done\n";
    return 130;
  }
  if (c.stopped_by_time) std::cerr << prefix << "stopped by --timeout; the output says what is undecided\n";
  return kExitOk;
}

}  // namespace cuspidal
