// The batch runner. One parent process, single-threaded, owns the output file and is the only
// writer: it forks one worker process per slice (at most --threads at a time), reads the
// worker's one-line answer from a pipe, and appends it to the output with one write(2) of the
// whole line. A worker past --timeout is killed (SIGKILL) and a `timeout` line written; a worker
// that crashes yields an `error` line. Workers die with the parent (PR_SET_PDEATHSIG).
#include <errno.h>
#include <dirent.h>
#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <stdexcept>

#include "apps/batch/batch.hpp"

namespace cuspidal {
namespace batch {

namespace {

using Clock = std::chrono::steady_clock;

volatile sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int sig) { g_stop_signal = sig; }

double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// The whole buffer, resuming after partial writes and EINTR.
bool write_all(int fd, const char* p, size_t n) {
  while (n > 0) {
    const ssize_t k = ::write(fd, p, n);
    if (k < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += k;
    n -= size_t(k);
  }
  return true;
}

std::string errno_text() { return std::strerror(errno); }

void fsync_dir_of(const std::string& path) {
  const size_t slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const int d = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (d >= 0) {
    ::fsync(d);
    ::close(d);
  }
}

// Opens (creating) and locks the output. Worker processes of a run killed an instant ago may
// still hold the descriptor for a moment (between fork and their close, or until the kernel
// has delivered their PR_SET_PDEATHSIG), so wait up to a second.
int open_locked(const std::string& path, bool create) {
  const int fd = ::open(path.c_str(), O_RDWR | O_APPEND | O_CLOEXEC | (create ? O_CREAT : 0), 0644);
  if (fd < 0) throw InputError("--output", "cannot open '" + path + "': " + errno_text());
  for (int attempt = 0;; ++attempt) {
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return fd;
    if (errno == EINTR) continue;
    if ((errno != EWOULDBLOCK && errno != EAGAIN) || attempt >= 20) {
      const std::string why = errno == EWOULDBLOCK || errno == EAGAIN ? "is in use by another running batch (locked)"
                                                                      : "cannot be locked: " + errno_text();
      ::close(fd);
      throw InputError("--output", "'" + path + "' " + why);
    }
    ::usleep(50000);
  }
}

class OutputFile {
 public:
  OutputFile(int fd, FsyncPolicy policy, bool regular) : fd_(fd), policy_(policy), regular_(regular) {}
  ~OutputFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  int fd() const { return fd_; }
  void append(std::string line) {
    line += '\n';
    if (!write_all(fd_, line.data(), line.size()))
      throw std::runtime_error("cannot write the output: " + errno_text());
    dirty_ = true;
    if (policy_ == FsyncPolicy::Always) sync();
    else maybe_sync();
  }
  void maybe_sync() {
    if (policy_ == FsyncPolicy::Periodic && dirty_ && Clock::now() - last_sync_ >= std::chrono::seconds(1)) sync();
  }
  void sync() {
    if (dirty_ && regular_ && policy_ != FsyncPolicy::Never && ::fdatasync(fd_) != 0 && errno != EINVAL)
      throw std::runtime_error("cannot sync the output: " + errno_text());
    dirty_ = false;
    last_sync_ = Clock::now();
  }
  bool dirty() const { return dirty_; }

 private:
  int fd_;
  FsyncPolicy policy_;
  bool regular_;
  bool dirty_ = false;
  Clock::time_point last_sync_ = Clock::now();
};

struct Task {
  const Record* rec;
  const Slice* slice;  // null: the record's own error line
};

struct Job {
  pid_t pid;
  int fd;
  Task task;
  Clock::time_point start;
  std::string out;
  bool eof = false;
};

class SignalGuard {
 public:
  SignalGuard() {
    g_stop_signal = 0;
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: poll returns EINTR
    for (int i = 0; i < 3; ++i) sigaction(kSignals[i], &sa, &old_[i]);
  }
  ~SignalGuard() {
    for (int i = 0; i < 3; ++i) sigaction(kSignals[i], &old_[i], nullptr);
  }
  static constexpr int kSignals[3] = {SIGINT, SIGTERM, SIGHUP};

 private:
  struct sigaction old_[3];
};

std::string signal_name(int sig) {
  const char* s = strsignal(sig);
  return "signal " + std::to_string(sig) + (s ? std::string(" (") + s + ")" : "");
}

std::string fmt_duration(double s) {
  if (!(s >= 0) || s > 1e8) return "?";
  const long t = long(s + 0.5);
  char buf[32];
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

// OUTPUT.resume-PID files of runs killed while rewriting. Holding the lock on the output, no
// live run can own one (a rewriting run holds the lock until its rename is done).
void remove_stale_rewrites(const std::string& output) {
  const size_t slash = output.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : output.substr(0, slash));
  const std::string prefix = (slash == std::string::npos ? output : output.substr(slash + 1)) + ".resume-";
  DIR* d = ::opendir(dir.c_str());
  if (!d) return;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name.size() > prefix.size() && name.compare(0, prefix.size(), prefix) == 0 &&
        name.find_first_not_of("0123456789", prefix.size()) == std::string::npos)
      ::unlink((dir + "/" + name).c_str());
  }
  ::closedir(d);
}

void tally(Stats& st, const OutputLine& o) {
  switch (o.kind) {
    case Kind::Result:
      ++st.out_results;
      if (o.certified) ++st.out_certified;
      ++st.histogram[o.count];
      break;
    case Kind::Error: ++st.out_errors; break;
    case Kind::Timeout: ++st.out_timeouts; break;
  }
}

}  // namespace

int available_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) {
    const int n = CPU_COUNT(&set);
    if (n > 0) return n;
  }
  const long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? int(n) : 1;
}

Stats run(const Options& opt) {
  Stats st;
  const Input input = read_input(opt.input, opt.format);

  // The output must not be the input (truncating it would lose the batch).
  struct stat in_st, out_st;
  if (::stat(opt.input.c_str(), &in_st) == 0 && ::stat(opt.output.c_str(), &out_st) == 0 &&
      in_st.st_dev == out_st.st_dev && in_st.st_ino == out_st.st_ino)
    throw InputError("--output", "'" + opt.output + "' is the input file");

  int fd = open_locked(opt.output, true);
  struct stat fst;
  if (::fstat(fd, &fst) != 0) {
    ::close(fd);
    throw InputError("--output", "cannot stat '" + opt.output + "': " + errno_text());
  }
  const bool regular = S_ISREG(fst.st_mode);
  if (!regular && opt.resume) {
    ::close(fd);
    throw InputError("--resume", "needs a regular output file, '" + opt.output + "' is not");
  }

  remove_stale_rewrites(opt.output);
  std::set<Key> done;
  std::vector<OutputLine> kept;
  if (opt.resume) {
    ExistingOutput ex;
    {
      std::ifstream f(opt.output, std::ios::binary);
      if (!f) {
        ::close(fd);
        throw InputError("--output", "cannot read '" + opt.output + "' to resume: " + errno_text());
      }
      ex = scan_output(f);
    }
    auto dropped = [&](const OutputLine& o) {
      return (opt.retry_timeouts && o.kind == Kind::Timeout) || (opt.retry_errors && o.kind == Kind::Error);
    };
    bool drop_some = false;
    for (const auto& l : ex.lines) drop_some = drop_some || dropped(l.parsed);
    st.dropped_torn_bytes = long(ex.total_bytes - ex.complete_bytes);
    st.dropped_invalid_lines = ex.invalid_lines;
    st.dropped_duplicate_lines = ex.duplicate_lines;
    if (!ex.clean() || drop_some) {
      // Rewrite: the good lines into a new file, synced, then renamed over the old one (atomic:
      // a crash leaves either the old file or the new one, never a mix).
      const std::string tmp = opt.output + ".resume-" + std::to_string(::getpid());
      const int t = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (t < 0) {
        ::close(fd);
        throw InputError("--output", "cannot create '" + tmp + "': " + errno_text());
      }
      std::string buf;
      for (const auto& l : ex.lines) {
        if (dropped(l.parsed)) continue;
        buf += l.text;
        buf += '\n';
        if (buf.size() > (1u << 20)) {
          if (!write_all(t, buf.data(), buf.size())) throw std::runtime_error("cannot write '" + tmp + "': " + errno_text());
          buf.clear();
        }
      }
      if (!write_all(t, buf.data(), buf.size()) || ::fsync(t) != 0)
        throw std::runtime_error("cannot write '" + tmp + "': " + errno_text());
      ::close(t);
      const int nfd = open_locked(tmp, false);
      if (::rename(tmp.c_str(), opt.output.c_str()) != 0) {
        ::close(nfd);
        ::unlink(tmp.c_str());
        throw std::runtime_error("cannot replace '" + opt.output + "': " + errno_text());
      }
      fsync_dir_of(opt.output);
      ::close(fd);
      fd = nfd;
    } else if (ex.torn_tail()) {
      if (::ftruncate(fd, off_t(ex.complete_bytes)) != 0 || ::fsync(fd) != 0)
        throw std::runtime_error("cannot truncate the torn last line of '" + opt.output + "': " + errno_text());
    }
    for (const auto& l : ex.lines) {
      if (dropped(l.parsed)) continue;
      done.insert(l.parsed.key);
      kept.push_back(l.parsed);
    }
  } else if (regular && ::ftruncate(fd, 0) != 0) {
    ::close(fd);
    throw InputError("--output", "cannot truncate '" + opt.output + "': " + errno_text());
  }
  OutputFile out(fd, opt.fsync, regular);

  // The work of this shard, minus what the output already holds.
  std::vector<Task> tasks;
  std::set<Key> all_keys;
  for (const auto& r : input.records) {
    if (!opt.shard.contains(r.line)) continue;
    ++st.records;
    if (!r.ok()) {
      ++st.bad_records;
      const Key k = record_key(r);
      all_keys.insert(k);
      if (!done.count(k)) tasks.push_back(Task{&r, nullptr});
      continue;
    }
    for (const auto& s : r.slices) {
      ++st.slices;
      const Key k = slice_key(r, s);
      all_keys.insert(k);
      if (done.count(k)) ++st.already_done;
      else tasks.push_back(Task{&r, &s});
    }
  }
  for (const auto& o : kept) {
    tally(st, o);
    if (!all_keys.count(o.key)) ++st.stale_lines;
  }

  SignalGuard signals;
  const pid_t parent = ::getpid();
  std::vector<Job> jobs;
  size_t next = 0;
  long finished = 0;
  const auto t0 = Clock::now();
  auto last_progress = Clock::now() - std::chrono::seconds(1);
  bool fork_failed = false;

  auto emit = [&](const std::string& line) {
    out.append(line);
    if (const auto p = parse_output_line(line)) tally(st, *p);
    ++finished;
  };
  auto progress = [&](bool force) {
    if (!opt.progress) return;
    const auto now = Clock::now();
    if (!force && now - last_progress < std::chrono::milliseconds(200)) return;
    last_progress = now;
    const long total = long(tasks.size());
    const double frac = total ? double(finished) / double(total) : 1.0;
    const int width = 28, filled = int(frac * width);
    const double secs = ms_since(t0) / 1000;
    const double rate = secs > 0 ? double(st.computed) / secs : 0;
    const double eta = rate > 0 ? double(total - finished) / rate : -1;
    std::fprintf(stderr, "\r\x1b[K[%s%s] %ld/%ld  %.1f slices/s  ETA %s  errors %ld  timeouts %ld",
                 std::string(size_t(filled), '#').c_str(), std::string(size_t(width - filled), '.').c_str(), finished,
                 total, rate, fmt_duration(eta).c_str(), st.out_errors, st.out_timeouts);
    std::fflush(stderr);
  };

  auto spawn = [&](const Task& task) -> bool {
    int p[2];
    if (::pipe2(p, O_CLOEXEC) != 0) return false;
    const pid_t pid = ::fork();
    if (pid < 0) {
      ::close(p[0]);
      ::close(p[1]);
      return false;
    }
    if (pid == 0) {
      // The worker: one slice, its line on the pipe, _exit. Nothing here touches the output.
      ::close(out.fd());
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(99);
      // Stop signals are for the parent (Ctrl-C, scancel): it kills the workers itself, so a
      // worker never dies of them and is never mistaken for a crashed slice.
      for (int s : SignalGuard::kSignals) ::signal(s, SIG_IGN);
      ::signal(SIGPIPE, SIG_DFL);
      ::close(p[0]);
      for (const auto& j : jobs) ::close(j.fd);
      if (opt.memory_limit_mb > 0) {
        struct rlimit rl;
        rl.rlim_cur = rl.rlim_max = rlim_t(opt.memory_limit_mb) * 1024 * 1024;
        ::setrlimit(RLIMIT_AS, &rl);
      }
      const Record& r = *task.rec;
      const Slice& s = *task.slice;
      std::string line;
      const auto start = Clock::now();
      try {
        const CuspReport rep = compute_cusps(*r.geometry, s.L1, s.L1_text, opt.cusp);
        line = result_line(r, s, rep, ms_since(start));
      } catch (const InputError& e) {
        line = error_line(r.line, r.id_json, &s.L1_text, e.what());
      } catch (const std::bad_alloc&) {
        line = error_line(r.line, r.id_json, &s.L1_text,
                          opt.memory_limit_mb > 0
                              ? "out of memory (--memory-limit " + std::to_string(opt.memory_limit_mb) + " MB)"
                              : std::string("out of memory"));
      } catch (const std::exception& e) {
        line = error_line(r.line, r.id_json, &s.L1_text, std::string("internal error: ") + e.what());
      } catch (...) {
        line = error_line(r.line, r.id_json, &s.L1_text, "internal error: unknown exception");
      }
      ::_exit(write_all(p[1], line.data(), line.size()) ? 0 : 3);
    }
    ::close(p[1]);
    ::fcntl(p[0], F_SETFL, ::fcntl(p[0], F_GETFL) | O_NONBLOCK);
    jobs.push_back(Job{pid, p[0], task, Clock::now(), std::string(), false});
    return true;
  };

  auto reap = [&](Job& j, bool timed_out) {
    int status = 0;
    if (timed_out) ::kill(j.pid, SIGKILL);
    while (::waitpid(j.pid, &status, 0) < 0 && errno == EINTR) {
    }
    ::close(j.fd);
    ++st.computed;
    const Record& r = *j.task.rec;
    const Slice& s = *j.task.slice;
    if (timed_out) {
      emit(timeout_line(r, s, opt.timeout_s, ms_since(j.start)));
    } else if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && parse_output_line(j.out)) {
      emit(j.out);
    } else if (WIFSIGNALED(status)) {
      emit(error_line(r.line, r.id_json, &s.L1_text, "worker process killed by " + signal_name(WTERMSIG(status))));
    } else {
      emit(error_line(r.line, r.id_json, &s.L1_text,
                      "worker process exited with status " + std::to_string(WEXITSTATUS(status)) + " without a result"));
    }
  };

  while (true) {
    if (g_stop_signal) break;
    while (!fork_failed && int(jobs.size()) < opt.threads && next < tasks.size()) {
      const Task& t = tasks[next];
      if (!t.slice) {  // a bad record: its error line needs no worker
        emit(error_line(t.rec->line, t.rec->id_json, nullptr, t.rec->error));
        ++next;
        continue;
      }
      if (!spawn(t)) {
        if (jobs.empty()) throw std::runtime_error("cannot start a worker process: " + errno_text());
        fork_failed = true;  // retry when a worker has finished
        break;
      }
      ++next;
    }
    if (jobs.empty() && next >= tasks.size()) break;

    int wait_ms = 1000;
    if (opt.progress) wait_ms = 200;
    if (opt.timeout_s > 0) {
      for (const auto& j : jobs) {
        const double left = opt.timeout_s * 1000 - ms_since(j.start);
        wait_ms = std::min(wait_ms, std::max(0, int(left) + 1));
      }
    }
    std::vector<pollfd> fds;
    for (const auto& j : jobs) fds.push_back(pollfd{j.fd, POLLIN, 0});
    const int n = ::poll(fds.data(), nfds_t(fds.size()), wait_ms);
    if (n < 0 && errno != EINTR) throw std::runtime_error("poll failed: " + errno_text());
    if (g_stop_signal) break;
    if (n > 0) {
      for (size_t i = 0; i < fds.size(); ++i) {
        if (!fds[i].revents) continue;
        Job& j = jobs[i];
        char buf[65536];
        while (true) {
          const ssize_t k = ::read(j.fd, buf, sizeof buf);
          if (k > 0) {
            j.out.append(buf, size_t(k));
            continue;
          }
          if (k == 0) j.eof = true;
          else if (errno == EINTR) continue;
          else if (errno != EAGAIN && errno != EWOULDBLOCK) j.eof = true;
          break;
        }
      }
    }
    for (size_t i = 0; i < jobs.size();) {
      Job& j = jobs[i];
      bool finish = j.eof, timed_out = false;
      if (!finish && opt.timeout_s > 0 && ms_since(j.start) >= opt.timeout_s * 1000) finish = timed_out = true;
      if (finish) {
        reap(j, timed_out);
        jobs.erase(jobs.begin() + long(i));
        fork_failed = false;
      } else {
        ++i;
      }
    }
    out.maybe_sync();
    progress(false);
  }

  if (g_stop_signal) {
    st.interrupted = true;
    for (auto& j : jobs) {
      ::kill(j.pid, SIGKILL);
      int status;
      while (::waitpid(j.pid, &status, 0) < 0 && errno == EINTR) {
      }
      ::close(j.fd);
    }
    jobs.clear();
  }
  out.sync();
  if (opt.progress) {
    progress(true);
    std::fprintf(stderr, "\r\x1b[K");
  }
  st.seconds = ms_since(t0) / 1000;
  return st;
}

void print_summary(const Options& opt, const Stats& s) {
  FILE* e = stderr;
  std::fprintf(e, "cuspidal batch: %s -> %s", opt.input.c_str(), opt.output.c_str());
  if (opt.shard.n > 1) std::fprintf(e, "  (shard %ld/%ld)", opt.shard.k, opt.shard.n);
  std::fprintf(e, "%s\n", s.interrupted ? "  INTERRUPTED (rerun with --resume to finish)" : "");
  std::fprintf(e, "  records     %ld (%ld bad)\n", s.records, s.bad_records);
  std::fprintf(e, "  slices      %ld (%ld already in the output, %ld computed now)\n", s.slices, s.already_done,
               s.computed);
  std::fprintf(e, "  output      %ld results (%ld certified), %ld errors, %ld timeouts", s.out_results, s.out_certified,
               s.out_errors, s.out_timeouts);
  if (s.stale_lines) std::fprintf(e, "; %ld lines match no record of this input/shard", s.stale_lines);
  std::fprintf(e, "\n  counts      ");
  if (s.histogram.empty()) std::fprintf(e, "-");
  for (const auto& [c, n] : s.histogram) std::fprintf(e, "%ld cusps: %ld   ", c, n);
  std::fprintf(e, "\n");
  if (s.computed > 0 && s.seconds > 0)
    std::fprintf(e, "  throughput  %.2f slices/s (%ld slices in %.2f s, %d workers)\n", double(s.computed) / s.seconds,
                 s.computed, s.seconds, opt.threads);
  else
    std::fprintf(e, "  throughput  - (nothing computed, %.2f s)\n", s.seconds);
  if (s.dropped_torn_bytes || s.dropped_invalid_lines || s.dropped_duplicate_lines)
    std::fprintf(e, "  resume      dropped a torn last line of %ld bytes, %ld invalid and %ld duplicate lines\n",
                 s.dropped_torn_bytes, s.dropped_invalid_lines, s.dropped_duplicate_lines);
}

}  // namespace batch
}  // namespace cuspidal
