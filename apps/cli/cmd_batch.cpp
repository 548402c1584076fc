// cuspidal batch: the certified cusp count of many geometries and slices (docs/batch.md).
#include <unistd.h>

#include <iostream>

#include "apps/cli/args.hpp"
#include "apps/cli/commands.hpp"
#include "apps/batch/batch.hpp"

namespace cuspidal {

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
  if (args.has("shard")) opt.shard = batch::parse_shard(args.get("shard"));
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
  opt.summary = !args.flag("quiet");
  opt.progress = opt.summary && !args.flag("no-progress") && ::isatty(STDERR_FILENO);
  const batch::Stats s = batch::run(opt);
  if (opt.summary) batch::print_summary(opt, s);
  return s.interrupted ? 130 : kExitOk;
}

}  // namespace cuspidal
