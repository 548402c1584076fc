// cuspidal batch: the certified cusp count of many geometries and slices (docs/batch.md).
#include <cstdio>

#include "apps/cli/args.hpp"
#include "apps/cli/commands.hpp"
#include "apps/cli/interrupt.hpp"
#include "apps/cli/progress.hpp"
#include "apps/batch/batch.hpp"

namespace cuspidal {
namespace {

const char* flag_of(batch::RunInput which) {
  switch (which) {
    case batch::RunInput::InputFile: return "--input";
    case batch::RunInput::OutputFile: return "--output";
    case batch::RunInput::Resume: return "--resume";
  }
  return "?";
}

std::string progress_text(const batch::Progress& p) {
  const double rate = p.seconds > 0 ? double(p.computed) / p.seconds : 0;
  const double eta = rate > 0 ? double(p.total - p.finished) / rate : -1;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%ld/%ld  %.1f slices/s  ETA %s  errors %ld  timeouts %ld", p.finished, p.total, rate,
                format_duration(eta).c_str(), p.errors, p.timeouts);
  return buf;
}

void print_summary(const batch::Options& opt, const batch::Stats& s) {
  FILE* e = stderr;
  std::fprintf(e, "cuspidal batch: %s -> %s", opt.input.c_str(), opt.output.c_str());
  if (opt.shard.n > 1) std::fprintf(e, "  (shard %ld/%ld)", opt.shard.k, opt.shard.n);
  std::fprintf(e, "%s\n", s.interrupted ? "  INTERRUPTED (rerun with --resume to finish)" : "");
  std::fprintf(e, "  records     %ld (%ld bad)\n", s.records, s.bad_records);
  std::fprintf(e, "  slices      %ld (%ld already in the output, %ld computed now)\n", s.slices, s.already_done,
               s.computed);
  std::fprintf(e, "  output      %ld results (%ld certified), %ld errors, %ld timeouts", s.out_results, s.out_certified,
               s.out_errors, s.out_timeouts);
  if (s.stale_lines) std::fprintf(e, "; %ld lines match no record of this input/shard", s.stale_lines);
  std::fprintf(e, "\n  counts      ");
  if (s.histogram.empty()) std::fprintf(e, "-");
  for (const auto& [c, n] : s.histogram) std::fprintf(e, "%ld cusps: %ld   ", c, n);
  std::fprintf(e, "\n");
  if (s.computed > 0 && s.seconds > 0)
    std::fprintf(e, "  throughput  %.2f slices/s (%ld slices in %.2f s, %d workers)\n", double(s.computed) / s.seconds,
                 s.computed, s.seconds, opt.threads);
  else
    std::fprintf(e, "  throughput  - (nothing computed, %.2f s)\n", s.seconds);
  if (s.dropped_torn_bytes || s.dropped_invalid_lines || s.dropped_duplicate_lines)
    std::fprintf(e, "  resume      dropped a torn last line of %ld bytes, %ld invalid and %ld duplicate lines\n",
                 s.dropped_torn_bytes, s.dropped_invalid_lines, s.dropped_duplicate_lines);
}

}  // namespace

int run_batch(const std::vector<std::string>& argv) {
  Args args(argv,
            {"input", "output", "threads", "timeout", "shard", "format", "fsync", "memory-limit", "digits", "route"},
            {"resume", "retry-timeouts", "retry-errors", "no-progress", "quiet"});
  batch::Options opt;
  opt.input = args.get("input");
  opt.output = args.get("output");
  if (opt.input.empty()) throw InputError("--input", "empty file name");
  if (opt.output.empty()) throw InputError("--output", "empty file name");
  opt.threads = args.get_int("threads", batch::available_cpus(), 1, 4096);
  if (args.has("timeout")) {
    const std::string t = args.get("timeout");
    const mpq_class s = parse_exact_number(t, "--timeout");
    if (s < 0) throw InputError("--timeout", "must be >= 0 seconds (0: no limit), got " + t);
    if (s > 1000000000) throw InputError("--timeout", "more than 10^9 seconds, got " + t);
    opt.timeout_s = s.get_d();
    if (s > 0 && opt.timeout_s < 0.001) throw InputError("--timeout", "below a millisecond, got " + t);
  }
  if (args.has("shard")) opt.shard = batch::parse_shard(args.get("shard"), "--shard");
  opt.format = batch::parse_format(args.get_or("format", "auto"), "--format");
  const std::string fs = args.get_or("fsync", "periodic");
  if (fs == "always") opt.fsync = batch::FsyncPolicy::Always;
  else if (fs == "periodic") opt.fsync = batch::FsyncPolicy::Periodic;
  else if (fs == "never") opt.fsync = batch::FsyncPolicy::Never;
  else throw InputError("--fsync", "expected always, periodic or never, got '" + fs + "'");
  opt.memory_limit_mb = args.get_int("memory-limit", 0, 1, 100000000);
  opt.cusp.digits = args.get_int("digits", 15, 1, 1000);
  opt.cusp.route = route_flag(args);
  opt.resume = args.flag("resume");
  opt.retry_timeouts = args.flag("retry-timeouts");
  opt.retry_errors = args.flag("retry-errors");
  if (opt.retry_timeouts && !opt.resume) throw InputError("--retry-timeouts", "only makes sense with --resume");
  if (opt.retry_errors && !opt.resume) throw InputError("--retry-errors", "only makes sense with --resume");
  const bool summary = !args.flag("quiet");
  ProgressBar bar(summary && !args.flag("no-progress"));
  if (bar.enabled()) opt.progress = [&](const batch::Progress& p) {
    bar.update(p.total ? double(p.finished) / double(p.total) : 1.0, progress_text(p), p.finished == p.total);
  };
  // Ctrl-C, scancel (SIGTERM) and a closed terminal stop the run with whole lines written.
  InterruptGuard guard({SIGINT, SIGTERM, SIGHUP});
  opt.stop = guard.stop_flag();
  batch::Stats s;
  try {
    s = batch::run(opt);
  } catch (const batch::RunInputError& e) {
    throw InputError(flag_of(e.which()), e.problem());
  }
  bar.clear();
  if (summary) print_summary(opt, s);
  return s.interrupted ? 130 : kExitOk;
}

}  // namespace cuspidal
