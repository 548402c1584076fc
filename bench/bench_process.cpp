// Issue 11's whole-process target: `cuspidal cusps --geometry zein2006 --L1 14.98 --json` from
// exec to exit, what a script pays per call, beside `cuspidal --version` (the floor: loading
// the binary and its libraries, nothing computed) and one `dk` call. The binary is the
// `cuspidal` next to this program. Usage: bench_process [runs=31]
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <string>
#include <vector>

#include "harness.hpp"

extern char** environ;

namespace {

std::string sibling(const char* name) {
  char self[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) return name;
  std::string path(self, size_t(n));
  return path.substr(0, path.rfind('/') + 1) + name;
}

// One process, its output to /dev/null; false when it does not exit with status 0.
bool run(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t io;
  posix_spawn_file_actions_init(&io);
  posix_spawn_file_actions_addopen(&io, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &io, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&io);
  if (rc != 0) return false;
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::atoi(argv[1]) : 31;
  const std::string bin = sibling("cuspidal");
  bool ok = true;
  auto timed = [&](const std::string& name, const std::vector<std::string>& args) {
    cuspidal_bench::measure(name, runs, [&] { ok = run(args) && ok; });
  };
  timed("process: cuspidal --version", {bin, "--version"});
  timed("process: cusps zein2006 L1=14.98 --json", {bin, "cusps", "--geometry", "zein2006", "--L1", "14.98", "--json"});
  timed("process: same, --threads 1",
        {bin, "cusps", "--geometry", "zein2006", "--L1", "14.98", "--json", "--threads", "1"});
  timed("process: dk zein2006 L=(14.98,15.38,12) --json",
        {bin, "dk", "--geometry", "zein2006", "--L", "14.98,15.38,12", "--json"});
  if (!ok) std::printf("a process did not exit with status 0\n");
  std::printf("target (issue 11): the cusps process <= 25 ms\n");
  return ok ? 0 : 1;
}
