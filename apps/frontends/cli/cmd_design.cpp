// cuspidal design: the complete certified classification of a design over L1 in (0, inf):
// the critical values of L1, exactly, and the certified count in every gap (docs/sweep.md).
#include "apps/frontends/cli/args.hpp"
#include "apps/frontends/cli/classification_run.hpp"
#include "apps/frontends/cli/commands.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "apps/analyses/sweep/sweep_figures.hpp"

namespace cuspidal {

int run_design(const std::vector<std::string>& argv) {
  FlagSet flags("design");
  std::string spec;
  ClassificationFlags shared;
  ClassificationRun run;
  run.command = "design";
  flags.text("--geometry", spec, "preset name, six numbers a2,a3x,a3y,d1,d2,d3 or a JSON file")->required();
  flags.text("--digits", shared.digits, "relative width 10^-digits of the critical values' intervals, 1 to 1000", "12");
  flags.text("--threads", shared.threads, "threads, 1 to 256", std::to_string(default_threads()));
  flags.text("--route", shared.route, "elimination route: auto, paper or whitney", "auto");
  flags.text("--plot", run.plot_path, "the count chart on a warped axis (every window visible), a .svg or .png file");
  flags.text("--timeout", shared.timeout, "seconds before the run stops and reports what is undecided, 0: no limit", "0");
  flags.text("--limits", shared.limits, kLimitsHelp);
  flags.text("--export", run.export_path,
             "write Q(t1, L1), the loci and the critical polynomials exactly to FILE (.json, .py, .mpl or .m)");
  flags.boolean("--json", run.json, "write the result as JSON");
  flags.boolean("--csv", run.csv, "write the intervals of L1 as CSV (decimal and exact ends, the count, certified)");
  flags.boolean("--at-events", shared.at_events, "also the count at each critical value (certified only at rational ones)");
  flags.boolean("--no-progress", run.no_progress, "no progress report (as --progress none)");
  flags.text("--progress", run.progress_flag, "auto (a bar on a terminal, else a line every 5 s), bar, lines or none",
             "auto");
  if (!flags.parse_args(argv)) return kExitOk;
  if (run.json && run.csv) throw InputError("--csv", "give either --json or --csv, not both");
  const Geometry g = resolve_geometry(spec, "--geometry");
  shared.spec = spec;
  const ClassificationOptions opt = classification_options(flags, shared);
  if (flags.given("--plot")) check_figure_path(run.plot_path, "--plot");
  run.spec = spec;
  run.command_line = "cuspidal design";
  for (const auto& a : argv) run.command_line += " " + a;
  return run_classification(g, opt, run);
}

}  // namespace cuspidal
