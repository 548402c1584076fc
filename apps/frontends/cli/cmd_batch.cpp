// cuspidal batch: the certified cusp count of many geometries and slices (docs/batch.md).
#include <cstdio>

#include "apps/frontends/cli/args.hpp"
#include "apps/frontends/cli/commands.hpp"
#include "apps/frontends/cli/interrupt.hpp"
#include "apps/frontends/cli/progress.hpp"
#include "apps/analyses/batch/batch.hpp"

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
  std::fprintf(e, "  records     %ld (%ld bad", s.records, s.bad_records);
  if (s.designs) std::fprintf(e, ", %ld design records", s.designs);
  std::fprintf(e, ")\n");
  std::fprintf(e, "  slices      %ld (%ld already in the output, %ld computed now)\n", s.slices, s.already_done,
               s.computed);
  std::fprintf(e, "  output      %ld results (%ld certified), %ld errors, %ld timeouts", s.out_results, s.out_certified,
               s.out_errors, s.out_timeouts);
  if (s.stale_lines) std::fprintf(e, "; %ld lines match no record of this input/shard", s.stale_lines);
  std::fprintf(e, "\n  counts      ");
  if (s.histogram.empty()) std::fprintf(e, "-");
  for (const auto& [c, n] : s.histogram) std::fprintf(e, "%ld cusps: %ld   ", c, n);
  std::fprintf(e, "\n");
  // Design records: the maximum count over L1 of each (-1: no interval certified).
  if (s.out_designs) {
    std::fprintf(e, "  designs     %ld lines; max count ", s.out_designs);
    if (s.design_histogram.empty()) std::fprintf(e, "-");
    for (const auto& [c, n] : s.design_histogram)
      if (c < 0) std::fprintf(e, "none certified: %ld   ", n);
      else std::fprintf(e, "%ld: %ld   ", c, n);
    std::fprintf(e, "\n");
  }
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
  FlagSet flags("batch");
  batch::Options opt;
  std::string threads, timeout, shard, format, fsync, memory_limit, digits, route;
  bool quiet = false, no_progress = false;
  std::string progress_flag;
  flags.text("--input", opt.input, "records, JSON Lines or CSV (docs/batch.md)")->required();
  flags.text("--output", opt.output, "output: one line per slice or bad record, JSON Lines (CSV when the name ends in .csv)")->required();
  flags.text("--threads", threads, "worker processes, 1 to 4096", std::to_string(batch::available_cpus()));
  flags.text("--timeout", timeout,
             "seconds per slice before a timeout line (a design record: its time limit), 0: no limit", "0");
  flags.text("--shard", shard, "K/N: only the input lines k with (k - 1) mod N = K - 1", "1/1");
  flags.text("--format", format, "input format: auto, jsonl or csv", "auto");
  flags.text("--fsync", fsync, "sync the output: always, periodic (each second) or never", "periodic");
  flags.text("--memory-limit", memory_limit, "address space of each worker in MB (default: no limit)");
  flags.text("--digits", digits, "significant digits of the cusp coordinates, 1 to 1000", "15");
  flags.text("--route", route, "elimination route: auto, paper or whitney", "auto");
  flags.boolean("--resume", opt.resume, "keep the lines already in the output and compute the rest");
  flags.boolean("--retry-timeouts", opt.retry_timeouts, "with --resume: compute the timeouts again");
  flags.boolean("--retry-errors", opt.retry_errors, "with --resume: compute the errors again");
  flags.boolean("--no-progress", no_progress, "no progress report (as --progress none)");
  flags.text("--progress", progress_flag, "auto (a bar on a terminal, else a line every 5 s), bar, lines or none", "auto");
  flags.boolean("--quiet", quiet, "no progress bar and no summary");
  if (!flags.parse_args(argv)) return kExitOk;
  if (opt.input.empty()) throw InputError("--input", "empty file name");
  if (opt.output.empty()) throw InputError("--output", "empty file name");
  opt.threads = int_flag(flags, "--threads", threads, batch::available_cpus(), 1, 4096);
  if (flags.given("--timeout")) {
    const mpq_class s = parse_exact_number(timeout, "--timeout");
    if (s < 0) throw InputError("--timeout", "must be >= 0 seconds (0: no limit), got " + timeout);
    if (s > 1000000000) throw InputError("--timeout", "more than 10^9 seconds, got " + timeout);
    opt.timeout_s = s.get_d();
    if (s > 0 && opt.timeout_s < 0.001) throw InputError("--timeout", "below a millisecond, got " + timeout);
  }
  if (flags.given("--shard")) opt.shard = batch::parse_shard(shard, "--shard");
  opt.format = batch::parse_format(format, "--format");
  if (fsync == "always") opt.fsync = batch::FsyncPolicy::Always;
  else if (fsync == "periodic") opt.fsync = batch::FsyncPolicy::Periodic;
  else if (fsync == "never") opt.fsync = batch::FsyncPolicy::Never;
  else throw InputError("--fsync", "expected always, periodic or never, got '" + fsync + "'");
  opt.memory_limit_mb = int_flag(flags, "--memory-limit", memory_limit, 0, 1, 100000000);
  opt.cusp.digits = int_flag(flags, "--digits", digits, 15, 1, 1000);
  opt.cusp.route = route_flag(route);
  if (opt.retry_timeouts && !opt.resume) throw InputError("--retry-timeouts", "only makes sense with --resume");
  if (opt.retry_errors && !opt.resume) throw InputError("--retry-errors", "only makes sense with --resume");
  const bool summary = !quiet;
  ProgressBar bar(summary ? progress_mode(progress_flag, no_progress) : ProgressMode::None);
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
