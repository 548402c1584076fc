// The command line's own pieces: flags on CLI11 and the exit-status convention (2 = bad input,
// named field). Each sub-command declares its flags on a CLI::App; valued flags are read as
// text and checked by the command, so that every message names the flag. Geometry and number
// input live in apps/edges/io/geometry_input.hpp.
#pragma once
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "algebra/exact_number.hpp"
#include "elimination/route.hpp"
#include "kinematics/joint_limits.hpp"

namespace cuspidal {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;

// A sub-command's flags: `cuspidal <name>`, --key value, --key=value, boolean --key,
// -h/--help; a flag given twice is an error naming it.
class FlagSet : public CLI::App {
 public:
  explicit FlagSet(const std::string& name);
  // A valued flag kept as text; def is its value when absent, shown by --help.
  CLI::Option* text(const std::string& flag, std::string& value, const std::string& help, const std::string& def = "");
  CLI::Option* boolean(const std::string& flag, bool& value, const std::string& help);
  bool given(const std::string& flag) const { return count(flag) > 0; }
  // Parses argv (without the program and command names). False when --help was printed;
  // InputError naming the flag for anything unknown, missing or malformed.
  bool parse_args(const std::vector<std::string>& argv);

 private:
  void throw_unknown() const;
};

// The default of --threads for the threads of one computation (cusps, design, sweep, family): the
// CPUs this process may use, at most kDefaultThreadsMax (the parallel steps of one slice or one
// classification gain little beyond it). batch's --threads counts worker processes: one per CPU.
constexpr int kDefaultThreadsMax = 8;
int default_threads();

// A flag's integer in [lo, hi] (fallback when the flag is absent); InputError(flag) otherwise.
int int_flag(const FlagSet& flags, const std::string& flag, const std::string& text, int fallback, int lo, int hi);

// --timeout S: seconds (an exact number, 0: no limit, at most 10^9); InputError(flag) otherwise.
double timeout_flag(const FlagSet& flags, const std::string& flag, const std::string& text);

// A figure's output path: .svg or .png (PNG only with Cairo), writable (apps/edges/files): checked
// before any computation. InputError(flag) otherwise.
void check_figure_path(const std::string& path, const std::string& flag);

// --L L1,L2,L3: three positive exact leg lengths (InputError naming "--L" and the leg).
struct JointPoint {
  mpq_class L[3];
  std::string text[3];  // as the user wrote them
};
JointPoint parse_joint_point(const std::string& text);

// --limits A..B | L1=A..B,L2=C..D,L3=E..F: the run's joint limits, the flag's, else the
// geometry file's "limits", else none (apps/edges/io/limits_input.hpp); InputError naming
// --limits (or the file's key) otherwise.
extern const char* const kLimitsHelp;
JointLimits limits_flag(const std::string& text, const std::string& geometry_spec);

// --route auto|paper|whitney (default auto).
RouteChoice route_flag(const std::string& text);

// The fields of a separated list, empty ones included: "a,,b" -> {"a", "", "b"}, "" -> {""}.
std::vector<std::string> split_fields(const std::string& s, char sep);

}  // namespace cuspidal
