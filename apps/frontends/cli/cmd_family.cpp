// cuspidal family: one number of a design over exact values, each member classified over L1 as
// `design` does (a row each, exact in L1, nothing claimed between rows), resumable rows, a
// summary and a map (docs/families.md).
#include <iostream>
#include <memory>
#include <optional>

#include "apps/analyses/family/family.hpp"
#include "apps/analyses/family/column.hpp"
#include "apps/frontends/cli/args.hpp"
#include "apps/frontends/cli/classification_run.hpp"
#include "apps/frontends/cli/commands.hpp"
#include "apps/frontends/cli/interrupt.hpp"
#include "apps/frontends/cli/progress.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "kinematics/scaled_slice.hpp"

namespace cuspidal {
namespace {

const char* flag_of(batch::RunInput which) {
  switch (which) {
    case batch::RunInput::InputFile: return "--geometry";
    case batch::RunInput::OutputFile: return "--output";
    case batch::RunInput::Resume: return "--resume";
  }
  return "?";
}

// --L1 A..B: 0 <= A < B, B may be inf.
void parse_L1_range(const std::string& text, ClassificationOptions* opt) {
  const size_t dots = text.find("..");
  if (dots == std::string::npos)
    throw InputError("--L1", "expected FROM..TO with 0 <= FROM < TO, TO a number or inf (e.g. 0..inf, 2..40), got '" +
                                 shown(text) + "'");
  const std::string a = text.substr(0, dots), b = text.substr(dots + 2);
  const mpq_class from = parse_exact_number(a, "--L1");
  if (from < 0) throw InputError("--L1", "FROM must be >= 0, got " + a);
  opt->from = from;
  if (b == "inf") {
    opt->to.reset();
    return;
  }
  const mpq_class to = parse_exact_number(b, "--L1");
  if (!(from < to)) throw InputError("--L1", "FROM must be below TO, got " + a + ".." + b);
  opt->to = to;
}

}  // namespace

int run_family(const std::vector<std::string>& argv) {
  FlagSet flags("family");
  std::string spec, vary, output, threads, timeout, digits, route, plot_path, L1 = "0..inf", progress_flag, at_L1,
      limits;
  bool json = false, resume = false, retry_timeouts = false, no_progress = false;
  flags.text("--geometry", spec, "the base design: preset name, six numbers a2,a3x,a3y,d1,d2,d3 or a JSON file")->required();
  flags.text("--vary", vary, "NAME=FROM..TO:N: N exact values of a2, a3x, a3y, d1, d2, d3 or scale (d1, d2, d3 times it)")
      ->required();
  flags.text("--output", output, "rows, one JSON line per member, written as each is done (JSON Lines)");
  flags.boolean("--resume", resume, "keep the rows already in --output and compute the others");
  flags.boolean("--retry-timeouts", retry_timeouts, "with --resume: compute again the rows stopped by --timeout");
  flags.text("--threads", threads, "rows side by side, 1 to 256", std::to_string(default_threads()));
  flags.text("--limits", limits, std::string(kLimitsHelp) + "; every row counts the cusps inside them (not with --at-L1)");
  flags.text("--timeout", timeout, "seconds each row may take before it stops and says what is undecided, 0: no limit",
             "0");
  flags.text("--L1", L1, "the range of L1 of every row, FROM..TO (TO may be inf)", "0..inf");
  flags.text("--digits", digits, "relative width 10^-digits of the critical values' intervals, 1 to 1000", "12");
  flags.text("--route", route, "elimination route: auto, paper or whitney", "auto");
  flags.text("--plot", plot_path, "the map: x = L1, y = the parameter, colour = the count, a .svg or .png file");
  flags.text("--at-L1", at_L1, "X: the column at L1 = X, exact in the parameter (a2, a3x, a3y or scale)");
  flags.boolean("--json", json, "write the summary as JSON");
  flags.boolean("--no-progress", no_progress, "no progress report (as --progress none)");
  flags.text("--progress", progress_flag, "auto (a bar on a terminal, else a line every 5 s), bar, lines or none",
             "auto");
  if (!flags.parse_args(argv)) return kExitOk;
  family::Request req;
  req.base = resolve_geometry(spec, "--geometry");
  req.base_spec = spec;
  req.vary = family::parse_vary(vary, "--vary");
  ClassificationFlags shared;
  shared.digits = digits;
  shared.threads = threads;
  shared.route = route;
  shared.timeout = timeout;
  shared.limits = limits;
  shared.spec = spec;
  req.classification = classification_options(flags, shared);
  req.threads = req.classification.threads;
  parse_L1_range(L1, &req.classification);
  classification_range(req.classification, "--limits");  // L1's joint range must leave an interval
  if (flags.given("--output") && output.empty()) throw InputError("--output", "empty file name");
  req.output = output;
  req.resume = resume;
  if (resume && output.empty()) throw InputError("--resume", "needs --output (the rows to resume)");
  if (retry_timeouts && !resume) throw InputError("--retry-timeouts", "only makes sense with --resume");
  req.retry_timeouts = retry_timeouts;
  if (flags.given("--plot")) check_figure_path(plot_path, "--plot");
  // The column is checked before any row is computed: a parameter it cannot take is bad input.
  std::optional<family::ColumnRequest> column;
  if (flags.given("--at-L1") && req.classification.limits.any())
    throw InputError("--limits", "the column (--at-L1) counts every cusp: joint limits apply to the rows only, "
                                 "run the column without --limits");
  if (flags.given("--at-L1")) {
    family::ColumnRequest c(req.base);
    c.parameter = req.vary.parameter;
    std::string why_not;
    if (!family::column_variable(c.parameter, &why_not)) throw InputError("--at-L1", "with --vary " + why_not);
    c.L1 = parse_exact_number(at_L1, "--at-L1");
    if (c.L1 <= 0) throw InputError("--at-L1", "X must be > 0, got " + at_L1);
    check_length_ratio(req.base, c.L1, "--at-L1");
    if (req.vary.members < 2) throw InputError("--vary", "a column needs a range FROM..TO with FROM < TO (N >= 2)");
    if (c.parameter == family::Parameter::Scale && req.vary.from <= 0)
      throw InputError("--vary", "a column over scale needs FROM > 0 (the platform scaled by s > 0)");
    c.from = req.vary.from;
    c.to = req.vary.to;
    c.digits = req.classification.digits;
    c.threads = req.threads;
    c.route = req.classification.route;
    column = c;
  }
  ProgressBar bar(progress_mode(progress_flag, no_progress));
  bar.keep_alive();
  if (bar.enabled())
    req.progress = [&](long done, long total) {
      bar.update(total ? double(done) / double(total) : 1.0,
                 "rows " + std::to_string(done) + "/" + std::to_string(total), done == total);
    };
  family::Result res;
  {
    // Ctrl-C, SIGTERM (scancel) and a closed terminal stop the rows in flight; whole rows stay.
    InterruptGuard guard({SIGINT, SIGTERM, SIGHUP});
    req.classification.stop = guard.stop_flag();
    try {
      res = family::run(req);
    } catch (const batch::RunInputError& e) {
      throw InputError(flag_of(e.which()), e.problem());
    }
  }
  if (column && !res.interrupted) {
    InterruptGuard guard({SIGINT, SIGTERM, SIGHUP});
    column->stop = guard.stop_flag();
    res.column = std::make_shared<family::Column>(family::classify_column(*column));
    res.interrupted = res.interrupted || res.column->c.interrupted;
  }
  bar.clear();
  std::string out;
  if (json) family::write_summary_json(&out, req, res);
  else family::write_summary_text(&out, req, res);
  std::cout << out << std::flush;
  if (!plot_path.empty()) {
    std::string why;
    if (!family::plot_family(req, res, plot_path, &why)) {
      std::cerr << "cuspidal family: --plot: " << why << "\n";
      return kExitInternal;
    }
  }
  if (res.interrupted) {
    std::cerr << "cuspidal family: interrupted; " << res.missing << " rows missing"
              << (output.empty() ? "" : " (rerun with --resume to finish)") << "\n";
    return 130;
  }
  return kExitOk;
}

}  // namespace cuspidal
