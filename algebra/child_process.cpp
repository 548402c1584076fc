#include "algebra/child_process.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "algebra/parallel.hpp"
#include "algebra/stop.hpp"

namespace cuspidal {
namespace {

void write_all(int fd, const std::string& s) {
  size_t done = 0;
  while (done < s.size()) {
    const ssize_t n = ::write(fd, s.data() + done, s.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += size_t(n);
  }
}

// Frames on the pipe: a type byte ('P' a report, 'K' the answer, 'E' a failure), 8 bytes of
// length, the text.
void write_frame(int fd, char type, const std::string& text) {
  std::string frame(1, type);
  const unsigned long long n = text.size();
  frame.append(reinterpret_cast<const char*>(&n), sizeof n);
  frame += text;
  write_all(fd, frame);
}

}  // namespace

std::string run_in_child(const std::function<std::string(const ChildReport& report)>& work,
                         const ChildReport& on_report) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("run_in_child: pipe failed");
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error("run_in_child: fork failed");
  }
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the caller
    if (::getppid() == 1) ::_exit(0);
    ::close(fds[0]);
    WorkerPool::forget_in_child();
    const int fd = fds[1];
    // Descriptors of the caller's other threads are not the child's: the pipe of a child another
    // thread forked at the same moment (whose reader would wait for this child's end as well as
    // its own), an output a family run holds locked. Only stdio and this pipe stay.
    if (fd > 3) ::close_range(3, unsigned(fd) - 1, 0);
    ::close_range(unsigned(fd) + 1, ~0U, 0);
    const ChildReport report = [fd](const std::string& text) { write_frame(fd, 'P', text); };
    try {
      write_frame(fd, 'K', work(report));
    } catch (const std::exception& e) {
      write_frame(fd, 'E', e.what());
    } catch (...) {
      write_frame(fd, 'E', "unknown failure");
    }
    ::close(fd);
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string got;
  char buf[1 << 16];
  bool stopped = false;
  StopToken::Why why = StopToken::Why::None;
  for (;;) {
    if (const StopToken* t = current_stop_token(); t && (why = t->why()) != StopToken::Why::None) {
      stopped = true;
      ::kill(pid, SIGKILL);
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int r = ::poll(&p, 1, 20);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) continue;
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // end of file: the child is done
    got.append(buf, size_t(n));
    // Hand on the complete reports; keep the answer (and any partial frame) in `got`.
    while (got.size() >= 9 && got[0] == 'P') {
      unsigned long long len = 0;
      std::memcpy(&len, got.data() + 1, sizeof len);
      if (got.size() < 9 + len) break;
      if (on_report) on_report(got.substr(9, len));
      got.erase(0, 9 + len);
    }
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (stopped) throw Stopped(why);
  unsigned long long len = 0;
  if (got.size() >= 9) std::memcpy(&len, got.data() + 1, sizeof len);
  if (got.size() < 9 || got.size() != 9 + len || (got[0] != 'K' && got[0] != 'E'))
    throw std::runtime_error("run_in_child: the child process died (status " + std::to_string(status) + ")");
  if (got[0] == 'E') throw std::runtime_error(got.substr(9));
  return got.substr(9);
}

}  // namespace cuspidal
