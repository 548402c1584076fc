#include "apps/frontends/cli/args.hpp"

#include <algorithm>
#include <iostream>

#include "apps/frontends/cli/commands.hpp"
#include "algebra/parallel.hpp"
#include "apps/edges/files/files.hpp"
#include "apps/edges/io/geometry_input.hpp"
#include "apps/edges/io/limits_input.hpp"
#include "apps/edges/plot/plot.hpp"

namespace cuspidal {

const char* const kLimitsHelp =
    "joint limits: A..B for the three legs, or L1=A..B,L2=C..D,L3=E..F (a leg left out is free, inf as an upper "
    "bound); default: the geometry file's \"limits\", else none";

JointLimits limits_flag(const std::string& text, const std::string& geometry_spec) {
  return resolve_limits(text, geometry_spec, "--limits");
}

FlagSet::FlagSet(const std::string& name) : CLI::App(summary_of(name), "cuspidal " + name) {
  // A flag given twice is a mistake (which one did the user mean?), not "the last wins".
  option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::Throw);
  allow_extras();  // reported by parse_args as "unknown flag", naming it
}

CLI::Option* FlagSet::text(const std::string& flag, std::string& value, const std::string& help, const std::string& def) {
  value = def;
  CLI::Option* o = add_option(flag, value, help);
  if (!def.empty()) o->default_str(def);
  return o;
}

CLI::Option* FlagSet::boolean(const std::string& flag, bool& value, const std::string& help) {
  return add_flag(flag, value, help)->disable_flag_override();  // no --flag=value
}

bool FlagSet::parse_args(const std::vector<std::string>& argv) {
  std::vector<std::string> reversed(argv.rbegin(), argv.rend());  // CLI11 takes them last first
  try {
    parse(reversed);
  } catch (const CLI::CallForHelp&) {
    std::cout << help();
    return false;
  } catch (const CLI::ParseError& e) {
    throw_unknown();  // a misspelt flag explains a "required" error best
    // CLI11's messages start with the flag: "--L1: 1 required TEXT missing", "--L1 is required",
    // "json was given a disallowed flag override".
    std::string what = e.what();
    // MultiOptionPolicy::Throw says "--L1: At Most 1 required but received 2".
    const size_t twice = what.find(": At Most 1 required but received ");
    if (twice != std::string::npos && what.rfind("--", 0) == 0)
      throw InputError(what.substr(0, twice), "given " + what.substr(twice + 34) + " times; give it once");
    const size_t end = std::min(what.size(), what.find_first_of(": "));
    std::string flag = what.substr(0, end);
    if (flag.rfind("--", 0) != 0) flag = "--" + flag;
    if (!get_option_no_throw(flag)) throw InputError("arguments", what);
    throw InputError(flag, what.substr(std::min(what.size(), what.find_first_not_of(": ", end))));
  }
  throw_unknown();
  return true;
}

void FlagSet::throw_unknown() const {
  for (const std::string& a : remaining()) {
    if (a.rfind("--", 0) != 0) throw InputError(a, "unexpected argument (flags start with --)");
    throw InputError(a.substr(0, a.find('=')), "unknown flag (see " + get_name() + " --help)");
  }
}

int default_threads() { return std::min(available_cpus(), kDefaultThreadsMax); }

int int_flag(const FlagSet& flags, const std::string& flag, const std::string& v, int fallback, int lo, int hi) {
  if (!flags.given(flag)) return fallback;
  if (!all_digits(v)) throw InputError(flag, "'" + shown(v) + "' is not a positive integer");
  const int n = v.size() > 9 ? -1 : std::stoi(v);
  if (n < lo || n > hi)
    throw InputError(flag, "must be between " + std::to_string(lo) + " and " + std::to_string(hi) + ", got " + shown(v));
  return n;
}

double timeout_flag(const FlagSet& flags, const std::string& flag, const std::string& text) {
  if (!flags.given(flag)) return 0;
  const mpq_class s = parse_exact_number(text, flag);
  if (s < 0) throw InputError(flag, "must be >= 0 seconds (0: no limit), got " + shown(text));
  if (s > 1000000000) throw InputError(flag, "more than 10^9 seconds, got " + shown(text));
  // Compared exactly: get_d truncates, and 1/1000 would come out just below 0.001.
  if (s > 0 && s < mpq_class(1, 1000)) throw InputError(flag, "below a millisecond, got " + shown(text));
  return s.get_d();
}

void check_figure_path(const std::string& path, const std::string& flag) {
  const std::string format = plot::format_of(path);
  if (format.empty()) throw InputError(flag, "expected a file name ending in .svg or .png, got '" + shown(path) + "'");
  if (format == "png" && !plot::available())
    throw InputError(flag, "PNG output needs Cairo, which this build does not have; use .svg");
  files::check_output(path, flag);
}

JointPoint parse_joint_point(const std::string& text) {
  const std::vector<std::string> parts = split_fields(text, ',');
  if (parts.size() != 3)
    throw InputError("--L", "expected three leg lengths L1,L2,L3 (e.g. 14.98,15.38,12), got " +
                                std::to_string(parts.size()) + " value(s) in '" + shown(text) + "'");
  JointPoint p;
  for (int i = 0; i < 3; ++i) {
    p.text[i] = parts[i];
    p.L[i] = parse_leg_length(parts[i], "--L (L" + std::to_string(i + 1) + ")");
  }
  return p;
}

RouteChoice route_flag(const std::string& text) {
  if (auto r = parse_route_choice(text)) return *r;
  throw InputError("--route", "expected auto, paper or whitney, got '" + text + "'");
}

std::vector<std::string> split_fields(const std::string& s, char sep) {
  std::vector<std::string> parts(1);
  for (char c : s) {
    if (c == sep) parts.emplace_back();
    else parts.back() += c;
  }
  return parts;
}

}  // namespace cuspidal
