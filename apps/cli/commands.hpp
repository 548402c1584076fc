// The sub-commands. Each is int run(args); run_guarded turns InputError into exit status 2
// with the field named, and anything else into status 1, so that nothing crashes.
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
int run_guarded(const Command& c, const std::vector<std::string>& args);

// One per file apps/cmd_<name>.cpp.
int run_cusps(const std::vector<std::string>& args);
int run_dk(const std::vector<std::string>& args);
int run_curves(const std::vector<std::string>& args);
int run_sweep(const std::vector<std::string>& args);
int run_batch(const std::vector<std::string>& args);
int run_merge(const std::vector<std::string>& args);
int run_generate(const std::vector<std::string>& args);

}  // namespace cuspidal
