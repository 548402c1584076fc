// The sub-commands. Each is int run(args), called through run_guarded.
//
// The error policy, for every module:
// - Bad input (a flag, a file, a record, a number) is an InputError naming the field: the core
//   modules name it in their own terms (a JSON key, batch::RunInput), apps/frontends/cli names the flag.
//   It is caught only here, in run_guarded: "cuspidal <cmd>: bad input: <field>: ...", exit 2.
//   (A batch record's InputError becomes its error line; the batch goes on.)
// - Mathematics that cannot be decided is not an error: the result says `certified: false`
//   with a reason, and the command succeeds.
// - Anything else is a bug: run_guarded reports "internal error" and exits 1.
#pragma once
#include <string>
#include <vector>

namespace cuspidal {

struct Command {
  const char* name;
  const char* summary;
  int (*run)(const std::vector<std::string>& args);
};

const std::vector<Command>& commands();
// The summary of the command `name` (its --help starts with it).
std::string summary_of(const std::string& name);
int run_guarded(const Command& c, const std::vector<std::string>& args);

// One per file apps/frontends/cli/cmd_<name>.cpp (design and sweep share apps/frontends/cli/classification_run.cpp).
int run_cusps(const std::vector<std::string>& args);
int run_dk(const std::vector<std::string>& args);
int run_curves(const std::vector<std::string>& args);
int run_path(const std::vector<std::string>& args);
int run_sweep(const std::vector<std::string>& args);
int run_design(const std::vector<std::string>& args);
int run_family(const std::vector<std::string>& args);
int run_batch(const std::vector<std::string>& args);
int run_merge(const std::vector<std::string>& args);
int run_generate(const std::vector<std::string>& args);

}  // namespace cuspidal
