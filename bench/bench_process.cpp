// Issue 11's whole-process target: `cuspidal cusps --geometry zein2006 --L1 14.98 --json` from
// exec to exit, what a script pays per call, beside `cuspidal --version` (the floor: loading
// the binary and its libraries, nothing computed) and one `dk` call. The binary is the
// `cuspidal` next to this program; then the slice's own time in those fresh processes (the
// report's timings_ms.total), so that the process's share is the difference. Usage:
// bench_process [runs=31]
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <climits>
#include <fstream>
#include <iterator>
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

// One process, its output to `out` (/dev/null unless asked); false when it does not exit with
// status 0.
bool run(const std::vector<std::string>& args, const char* out = "/dev/null") {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t io;
  posix_spawn_file_actions_init(&io);
  posix_spawn_file_actions_addopen(&io, STDOUT_FILENO, out, O_WRONLY | O_CREAT | O_TRUNC, 0600);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &io, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&io);
  if (rc != 0) return false;
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

// The slice's own time inside a fresh process: the report's timings_ms.total (0 if absent).
double reported_total_ms(const std::string& path) {
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = text.find("\"total\":", text.find("\"timings_ms\""));
  return at == std::string::npos ? 0 : std::atof(text.c_str() + at + 8);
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
  // The same fresh processes, the slice's own time as the report gives it: what the process
  // adds around a cold slice (loading, reading, writing) is the difference.
  char out[] = "/tmp/cuspidal-bench-process-XXXXXX";
  const int fd = mkstemp(out);
  if (fd >= 0) {
    close(fd);
    for (const char* threads : {"2", "1"}) {
      std::vector<double> totals;
      for (int i = 0; i < runs; ++i) {
        ok = run({bin, "cusps", "--geometry", "zein2006", "--L1", "14.98", "--json", "--threads", threads}, out) && ok;
        totals.push_back(reported_total_ms(out));
      }
      std::printf("%-48s median %9.2f ms  (n=%d, timings_ms.total of each fresh process)\n",
                  (std::string("in process, cold slice, --threads ") + threads).c_str(), cuspidal_bench::median(totals),
                  runs);
    }
    unlink(out);
  }
  if (!ok) std::printf("a process did not exit with status 0\n");
  std::printf("target (issue 11): the cusps process <= 25 ms\n");
  return ok ? 0 : 1;
}
