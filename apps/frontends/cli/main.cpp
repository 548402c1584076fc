// cuspidal: certified singularity analysis of planar 3-RPR parallel manipulators.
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

}  // namespace

// batch stops on SIGINT, SIGTERM (scancel) and SIGHUP with whole lines written and its summary;
// design, path, cusps, dk and curves on SIGINT and SIGTERM with an answer that says what is
// undecided. The signals are held from the program's first own instruction (an ELF constructor,
// which glibc calls with argc and argv, before the other static initialisers and main) until the
// command's handler is installed; only the dynamic loader's few milliseconds come before.
__attribute__((constructor(101))) void hold_stop_signals(int argc, char** argv, char**) {
  if (argc < 2 || !argv || !argv[1]) return;
  if (std::strcmp(argv[1], "batch") == 0) {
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
  for (const auto& c : cuspidal::commands())
    if (cmd == c.name) return cuspidal::run_guarded(c, args);
  std::cerr << "cuspidal: unknown command '" << cmd << "'\n";
  usage(std::cerr);
  return cuspidal::kExitBadInput;
}
