// cuspidal design: the complete certified classification of a design over L1 in (0, inf):
// the critical values of L1, exactly, and the certified count in every gap (docs/sweep.md).
#include <iostream>

#include "apps/cli/args.hpp"
#include "apps/cli/commands.hpp"
#include "apps/cli/interrupt.hpp"
#include "apps/cli/progress.hpp"
#include "apps/io/geometry_input.hpp"
#include "apps/sweep/classification.hpp"
#include "apps/sweep/sweep_figures.hpp"

namespace cuspidal {

int run_design(const std::vector<std::string>& argv) {
  FlagSet flags("design");
  std::string spec, digits_s, threads_s, route_s, plot_path, timeout_s;
  bool json = false, at_events = false, no_progress = false;
  std::string progress_flag;
  flags.text("--geometry", spec, "preset name, six numbers a2,a3x,a3y,d1,d2,d3 or a JSON file")->required();
  flags.text("--digits", digits_s, "relative width 10^-digits of the critical values' intervals, 1 to 1000", "12");
  flags.text("--threads", threads_s, "threads, 1 to 256", "1");
  flags.text("--route", route_s, "elimination route: auto, paper or whitney", "auto");
  flags.text("--plot", plot_path, "the count chart on a warped axis (every window visible), a .svg or .png file");
  flags.text("--timeout", timeout_s, "seconds before the run stops and reports what is undecided, 0: no limit", "0");
  flags.boolean("--json", json, "write the result as JSON");
  flags.boolean("--at-events", at_events, "also the count at each critical value (certified only at rational ones)");
  flags.boolean("--no-progress", no_progress, "no progress report (as --progress none)");
  flags.text("--progress", progress_flag, "auto (a bar on a terminal, else a line every 5 s), bar, lines or none", "auto");
  if (!flags.parse_args(argv)) return kExitOk;
  const Geometry g = resolve_geometry(spec, "--geometry");
  ClassificationOptions opt;
  opt.digits = int_flag(flags, "--digits", digits_s, 12, 1, 1000);
  opt.threads = int_flag(flags, "--threads", threads_s, 1, 1, 256);
  opt.route = route_flag(route_s);
  opt.at_events = at_events;
  opt.timeout_s = timeout_flag(flags, "--timeout", timeout_s);
  if (flags.given("--plot")) check_figure_path(plot_path, "--plot");
  CuspOptions copt;
  copt.route = opt.route;
  ProgressBar bar(progress_mode(progress_flag, no_progress));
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
    c = classify_over_L1(g, opt, engine_counter(g, copt));
  }
  bar.clear();
  std::string out;
  if (json) write_classification_json(&out, c, g, "design", opt);
  else write_classification_text(&out, c, g);
  std::cout << out << std::flush;
  if (!plot_path.empty()) {
    std::string why;
    const std::string name = preset_json(spec) ? spec : "custom geometry " + spec;
    if (!plot_classification(c, "Cusp points against L1: " + name, plot_path, &why)) {
      std::cerr << "cuspidal design: --plot: " << why << "\n";
      return kExitInternal;
    }
  }
  if (c.interrupted) {
    std::cerr << "cuspidal design: interrupted; the output holds what was done\n";
    return 130;
  }
  if (c.stopped_by_time) std::cerr << "cuspidal design: stopped by --timeout; the output says what is undecided\n";
  return kExitOk;
}

}  // namespace cuspidal
