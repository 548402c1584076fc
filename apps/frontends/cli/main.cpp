// cuspidal: certified singularity analysis of planar 3-RPR parallel manipulators.
#include <algorithm>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "apps/frontends/cli/args.hpp"
#include "apps/frontends/cli/commands.hpp"
#include "apps/frontends/cli/interrupt.hpp"

namespace {

void usage(std::ostream& out) {
  out << "usage: cuspidal <command> [flags]   (cuspidal <command> --help lists its flags)\n"
         "       cuspidal --version\n"
         "commands:\n";
  for (const auto& c : cuspidal::commands()) out << "  " << c.name << "  " << c.summary << "\n";
  out << "presets: zein2006, zein2006b (data/presets)\n";
}

// Levenshtein distance: a mistyped command is answered with the nearest one.
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// " (did you mean 'cusps'?)" when one command is within two edits, else "".
std::string nearest_command(const std::string& typed) {
  std::string best;
  size_t best_d = 3;
  for (const auto& c : cuspidal::commands()) {
    const size_t d = edit_distance(typed, c.name);
    if (d < best_d) best_d = d, best = c.name;
  }
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

}  // namespace

// batch and family stop on SIGINT, SIGTERM (scancel) and SIGHUP with whole lines written and
// their summary;
// design, path, cusps, dk and curves on SIGINT and SIGTERM with an answer that says what is
// undecided. The signals are held from the program's first own instruction (an ELF constructor,
// which glibc calls with argc and argv, before the other static initialisers and main) until the
// command's handler is installed; only the dynamic loader's few milliseconds come before.
__attribute__((constructor(101))) void hold_stop_signals(int argc, char** argv, char**) {
  if (argc < 2 || !argv || !argv[1]) return;
  if (std::strcmp(argv[1], "batch") == 0 || std::strcmp(argv[1], "family") == 0) {
    cuspidal::block_stop_signals({SIGINT, SIGTERM, SIGHUP});
    return;
  }
  for (const char* cmd : {"design", "path", "cusps", "dk", "curves"})
    if (std::strcmp(argv[1], cmd) == 0) cuspidal::block_stop_signals({SIGINT, SIGTERM});
}

int main(int argc, char** argv) {
  // A Ctrl-C, a SIGTERM or a SIGHUP outside a command's own guard (batch, sweep, design) ends the
  // process as usual, without leaving the temporary file of a write behind.
  cuspidal::end_with_temporaries_removed({SIGINT, SIGTERM, SIGHUP});
  if (argc < 2) {
    usage(std::cerr);
    return cuspidal::kExitBadInput;
  }
  const std::string cmd = argv[1];
  if (cmd == "help" && argc >= 3) {
    // cuspidal help CMD: the command's own --help.
    for (const auto& c : cuspidal::commands())
      if (c.name == std::string(argv[2])) return cuspidal::run_guarded(c, {"--help"});
    std::cerr << "cuspidal help: unknown command '" << argv[2] << "'\n";
    usage(std::cerr);
    return cuspidal::kExitBadInput;
  }
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    usage(std::cout);
    return cuspidal::kExitOk;
  }
  if (cmd == "--version") {
    std::cout << "cuspidal " << CUSPIDAL_VERSION << "\n";
    return cuspidal::kExitOk;
  }
  std::vector<std::string> args(argv + 2, argv + argc);
  for (const auto& c : cuspidal::commands()) {
    if (cmd != c.name) continue;
    // `cuspidal cusps --version` as `cuspidal --version`.
    if (args.size() == 1 && args[0] == "--version") {
      std::cout << "cuspidal " << CUSPIDAL_VERSION << "\n";
      return cuspidal::kExitOk;
    }
    return cuspidal::run_guarded(c, args);
  }
  std::cerr << "cuspidal: unknown command '" << cmd << "'" << nearest_command(cmd) << "\n";
  usage(std::cerr);
  return cuspidal::kExitBadInput;
}
