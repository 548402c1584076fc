// The batch runner. One parent process, single-threaded, owns the output file and is the only
// writer: it forks up to `threads` long-lived worker processes, hands each a slice at a time
// (its index on a pipe), reads the one-line answer from another pipe, and appends it to the
// output with one write(2) of the whole line. A worker past the timeout is killed (SIGKILL) and
// a `timeout` line written; a worker that crashes yields an `error` line; either is replaced by
// a fresh worker. Workers die with the parent (PR_SET_PDEATHSIG).
// Every descriptor and child process is owned by an object, so an exception leaks neither.
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <set>
#include <stdexcept>

#include "algebra/parallel.hpp"
#include "algebra/exact_number.hpp"
#include "algebra/stopwatch.hpp"
#include "apps/analyses/batch/batch.hpp"
#include "apps/analyses/batch/csv_output.hpp"
#include "apps/analyses/batch/design_records.hpp"
#include "apps/analyses/batch/lines_output.hpp"
#include "apps/edges/files/files.hpp"

#include <flint/flint.h>
#include <gmp.h>

namespace cuspidal {
namespace batch {

using namespace files;

namespace {

using Clock = std::chrono::steady_clock;


const char* run_input_name(RunInput which) {
  switch (which) {
    case RunInput::InputFile: return "input file";
    case RunInput::OutputFile: return "output file";
    case RunInput::Resume: return "resume";
  }
  return "?";
}

// Each JSON line is written as its CSV row for a CSV output (csv_output.hpp); the file itself is
// the shared appended output of lines_output.hpp.
class OutputFile {
 public:
  // csv: each JSON line is written as its CSV row (csv_output.hpp), under the header of columns.
  OutputFile(Fd fd, FsyncPolicy policy, bool regular, bool csv, CsvColumns columns)
      : file_(std::move(fd), policy, regular), csv_(csv), columns_(columns) {}
  int fd() const { return file_.fd(); }
  void append(std::string line) {
    if (csv_) line = csv_output_row(line, columns_);
    file_.append(std::move(line));
  }
  // A line as it is (the CSV header).
  void append_raw(std::string line) { file_.append(std::move(line)); }
  void maybe_sync() { file_.maybe_sync(); }
  void sync() { file_.sync(); }

 private:
  LineAppender file_;
  bool csv_;
  CsvColumns columns_;
};

void tally(Stats& st, const OutputLine& o) {
  if (o.design) ++st.out_designs;
  switch (o.kind) {
    case Kind::Result:
      ++st.out_results;
      if (o.certified) ++st.out_certified;
      ++(o.design ? st.design_histogram : st.histogram)[o.count];
      break;
    case Kind::Error: ++st.out_errors; break;
    case Kind::Timeout: ++st.out_timeouts; break;
  }
}

// ---------------------------------------------------------------- step 1: the output

struct OpenedOutput {
  Fd fd;
  bool regular;
};

// Opens and locks the output; it must not be the input (truncating it would lose the batch).
OpenedOutput open_output(const Options& opt) {
  struct stat in_st, out_st;
  if (::stat(opt.input.c_str(), &in_st) == 0 && ::stat(opt.output.c_str(), &out_st) == 0 &&
      in_st.st_dev == out_st.st_dev && in_st.st_ino == out_st.st_ino)
    throw RunInputError(RunInput::OutputFile, "'" + opt.output + "' is the input file");
  Fd fd = open_locked(opt.output, true);
  struct stat fst;
  if (::fstat(fd.get(), &fst) != 0)
    throw RunInputError(RunInput::OutputFile, "cannot stat '" + opt.output + "': " + errno_text());
  const bool regular = S_ISREG(fst.st_mode);
  if (!regular && opt.resume)
    throw RunInputError(RunInput::Resume, "needs a regular output file, '" + opt.output + "' is not");
  remove_stale_rewrites(opt.output);
  return OpenedOutput{std::move(fd), regular};
}

// ---------------------------------------------------------------- step 2: resume

struct Resumed {
  std::set<Key> done;
  std::vector<OutputLine> kept;
};

// The kept lines into a new file, synced, then renamed over the old one (atomic: a crash leaves
// either the old file or the new one, never a mix). Returns the new file, locked before the
// rename so that no other run can take it in between.
Fd rewrite_output(const std::string& output, const std::vector<const ScannedLine*>& keep, const CsvColumns& columns) {
  const bool csv = is_csv_output(output);
  std::vector<std::string> lines;
  if (csv) lines.push_back(csv_output_header(columns));
  for (const ScannedLine* l : keep) lines.push_back(csv ? csv_output_row(l->text, columns) : l->text);
  return rewrite_locked(output, lines);
}

// Reads the existing output and leaves in it only whole lines that are kept (not torn, not
// invalid, not duplicates, not retried); may replace out.fd by a rewritten file. A CSV output
// keeps the optional columns its header has (added to *columns), and gets those *columns asks
// for (some record of this run has limits, or is a design record), rewritten.
Resumed resume_output(const Options& opt, OpenedOutput& out, Stats& st, CsvColumns* columns) {
  ExistingOutput ex;
  std::optional<CsvColumns> header;
  if (is_csv_output(opt.output)) {
    // A row at a time, the JSON line it carries (a row that is not one of ours goes through as
    // it is, and is counted invalid); the torn tail is the CSV file's own.
    OutputScan scan;
    ExistingOutput& out = scan.output();
    try {
      LineReader rows(open_input(opt.output, "output file"), "output file", kMaxLineBytes, kMaxOutputFileBytes);
      std::string row;
      bool complete = true, too_long = false;
      while (rows.next(row, &complete, &too_long)) {
        if (!complete) {
          out.total_bytes += rows.line_bytes();
          break;
        }
        out.total_bytes += rows.line_bytes() + 1;
        out.complete_bytes = out.total_bytes;
        if (too_long) {
          ++out.invalid_lines;
          continue;
        }
        if (const auto h = csv_output_header_columns(row)) {
          if (!header) header = h;
          continue;
        }
        const auto json_line = json_line_of_csv_row(row);
        scan.add(json_line ? *json_line : row);
      }
    } catch (const InputError& e) {
      throw RunInputError(RunInput::OutputFile, "cannot read '" + opt.output + "' to resume: " + e.problem());
    }
    ex = std::move(out);
  } else {
    std::ifstream f(opt.output, std::ios::binary);
    if (!f) throw RunInputError(RunInput::OutputFile, "cannot read '" + opt.output + "' to resume: " + errno_text());
    ex = scan_output(f);
  }
  const auto retried = [&](const OutputLine& o) {
    return (opt.retry_timeouts && o.kind == Kind::Timeout) || (opt.retry_errors && o.kind == Kind::Error);
  };
  Resumed r;
  std::vector<const ScannedLine*> keep;
  for (const auto& l : ex.lines) {
    if (retried(l.parsed)) continue;
    keep.push_back(&l);
    r.done.insert(l.parsed.key);
    r.kept.push_back(l.parsed);
  }
  st.dropped_torn_bytes = long(ex.total_bytes - ex.complete_bytes);
  st.dropped_invalid_lines = ex.invalid_lines;
  st.dropped_duplicate_lines = ex.duplicate_lines;
  const bool header_short = header && *header != header->with(*columns);
  if (header) *columns = header->with(*columns);
  if (!ex.clean() || keep.size() < ex.lines.size() || header_short) {
    out.fd = rewrite_output(opt.output, keep, *columns);
  } else if (ex.torn_tail()) {
    if (::ftruncate(out.fd.get(), off_t(ex.complete_bytes)) != 0 || ::fsync(out.fd.get()) != 0)
      throw std::runtime_error("cannot truncate the torn last line of '" + opt.output + "': " + errno_text());
  }
  return r;
}

// ---------------------------------------------------------------- step 3: the plan

struct Task {
  const Record* rec;
  const Slice* slice;  // null: the record's own error line
};

// The work of this shard, minus what the output already holds; counts the shard in st.
std::vector<Task> plan_work(const Input& input, const Options& opt, const Resumed& resumed, Stats& st) {
  std::vector<Task> tasks;
  std::set<Key> all_keys;
  for (const auto& r : input.records) {
    if (!opt.shard.contains(r.line)) continue;
    ++st.records;
    if (!r.ok()) {
      ++st.bad_records;
      const Key k = record_key(r);
      all_keys.insert(k);
      if (!resumed.done.count(k)) tasks.push_back(Task{&r, nullptr});
      continue;
    }
    if (r.design) ++st.designs;
    for (const auto& s : r.slices) {
      ++st.slices;
      const Key k = slice_key(r, s);
      all_keys.insert(k);
      if (resumed.done.count(k)) ++st.already_done;
      else tasks.push_back(Task{&r, &s});
    }
  }
  for (const auto& o : resumed.kept) {
    tally(st, o);
    if (!all_keys.count(o.key)) ++st.stale_lines;
  }
  return tasks;
}

// ---------------------------------------------------------------- step 4: the workers

std::string signal_name(int sig) {
  const char* s = strsignal(sig);
  return "signal " + std::to_string(sig) + (s ? std::string(" (") + s + ")" : "");
}

// One long-lived worker process: the write end of its task pipe (task indices, one per line),
// the read end of its answer pipe (one JSON line per task), and the task it is on. Destroying a
// worker that was not reaped kills and reaps its process.
struct Worker {
  pid_t pid = -1;
  Fd tasks_fd, answers_fd;
  long task = -1;  // index into the plan; -1: idle
  Clock::time_point start = Clock::now();
  std::string buffer;  // answer bytes not yet split into lines
  bool eof = false;

  Worker(pid_t p, Fd t, Fd a) : pid(p), tasks_fd(std::move(t)), answers_fd(std::move(a)) {}
  Worker(Worker&& o) noexcept
      : pid(o.pid), tasks_fd(std::move(o.tasks_fd)), answers_fd(std::move(o.answers_fd)), task(o.task),
        start(o.start), buffer(std::move(o.buffer)), eof(o.eof) {
    o.pid = -1;
  }
  Worker& operator=(Worker&& o) noexcept {
    std::swap(pid, o.pid);
    tasks_fd = std::move(o.tasks_fd);
    answers_fd = std::move(o.answers_fd);
    task = o.task;
    start = o.start;
    buffer = std::move(o.buffer);
    eof = o.eof;
    return *this;
  }
  ~Worker() {
    if (pid > 0) wait(true);
  }
  // The exit status; kill: SIGKILL first.
  int wait(bool kill) {
    int status = 0;
    if (kill) ::kill(pid, SIGKILL);
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    pid = -1;
    return status;
  }
};

// ---------------------------------------------------------------- a worker out of memory
// GMP and FLINT print a message of their own and abort when an allocation fails; under
// --memory-limit that is an expected answer, so a worker's allocators write the slice's error
// line (made before the slice starts, when memory is still there) and end the worker.
namespace out_of_memory {

int answer_fd = -1;
const std::string* answer = nullptr;

[[noreturn]] void answer_and_exit() {
  if (answer_fd >= 0 && answer) write_all(answer_fd, answer->data(), answer->size());
  ::_exit(0);
}
void* gmp_allocate(size_t n) {
  void* p = std::malloc(n);
  if (!p) answer_and_exit();
  return p;
}
void* gmp_reallocate(void* p, size_t, size_t n) {
  void* q = std::realloc(p, n);
  if (!q && n > 0) answer_and_exit();
  return q;
}
void gmp_free(void* p, size_t) { std::free(p); }
void* flint_allocate(size_t n) { return gmp_allocate(n); }
void* flint_allocate_zeroed(size_t n, size_t size) {
  void* p = std::calloc(n, size);
  if (!p && n > 0 && size > 0) answer_and_exit();
  return p;
}
void* flint_reallocate(void* p, size_t n) { return gmp_reallocate(p, 0, n); }
void flint_free(void* p) { std::free(p); }

void install(int fd) {
  answer_fd = fd;
  mp_set_memory_functions(gmp_allocate, gmp_reallocate, gmp_free);
  __flint_set_memory_functions(flint_allocate, flint_allocate_zeroed, flint_reallocate, flint_free);
}

}  // namespace out_of_memory

std::string out_of_memory_text(const Options& opt) {
  return opt.memory_limit_mb > 0 ? "out of memory (memory limit " + std::to_string(opt.memory_limit_mb) + " MB)"
                                 : std::string("out of memory");
}

// One slice (or a design record's classification), computed in a worker: its answer line
// (never throws).
std::string slice_answer(const Options& opt, const Task& task) {
  const Record& r = *task.rec;
  const Slice& s = *task.slice;
  const auto start = Clock::now();
  try {
    if (r.design) return compute_design_line(r, opt.cusp, opt.timeout_s);
    if (r.limits) {
      // A slice whose L1 is outside L1's range is an error line naming L1; the batch goes on.
      require_within(*r.limits, 0, s.L1, s.L1_text, "L1");
      const BoundedCuspReport b = compute_cusps_within_limits(*r.geometry, s.L1, s.L1_text, opt.cusp, *r.limits);
      return result_line(r, s, b.report, ms_since(start), &b.limits);
    }
    const CuspReport rep = compute_cusps(*r.geometry, s.L1, s.L1_text, opt.cusp);
    return result_line(r, s, rep, ms_since(start));
  } catch (const InputError& e) {
    return error_line(r.line, r.id_json, &s.L1_text, e.what());
  } catch (const std::bad_alloc&) {
    return error_line(r.line, r.id_json, &s.L1_text, out_of_memory_text(opt));
  } catch (const std::exception& e) {
    return error_line(r.line, r.id_json, &s.L1_text, std::string("internal error: ") + e.what());
  } catch (...) {
    return error_line(r.line, r.id_json, &s.L1_text, "internal error: unknown exception");
  }
}

// The worker's loop (never returns, never touches the output): a task index per line on its
// task pipe, the answer line on its answer pipe, until the task pipe closes. One process serves
// many slices, so the cost of a process start is paid once per worker, not once per slice; a
// slice that crashes or hangs still takes only its worker with it (the parent starts another).
// Workers keep the parent's signal dispositions: under a handler that only sets the stop flag,
// a Ctrl-C to the process group leaves them running, the parent kills them, and no worker is
// mistaken for a crashed slice.
[[noreturn]] void work(const Options& opt, const std::vector<Task>& tasks, int out_fd,
                       const std::vector<Worker>& others, Fd task_read, Fd task_write, Fd answer_read,
                       Fd answer_write, pid_t parent) {
  ::close(out_fd);
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(99);
  for (const auto& w : others) {
    ::close(w.tasks_fd.get());
    ::close(w.answers_fd.get());
  }
  ::close(task_write.get());
  ::close(answer_read.get());
  if (opt.memory_limit_mb > 0) {
    struct rlimit rl;
    rl.rlim_cur = rl.rlim_max = rlim_t(opt.memory_limit_mb) * 1024 * 1024;
    ::setrlimit(RLIMIT_AS, &rl);
  }
  out_of_memory::install(answer_write.get());
  std::string oom_answer;
  std::string pending;
  char buf[256];
  for (;;) {
    const size_t nl = pending.find('\n');
    if (nl == std::string::npos) {
      const ssize_t k = ::read(task_read.get(), buf, sizeof buf);
      if (k < 0 && errno == EINTR) continue;
      if (k <= 0) ::_exit(0);  // the parent closed the pipe: no more work
      pending.append(buf, size_t(k));
      continue;
    }
    const long index = std::strtol(pending.substr(0, nl).c_str(), nullptr, 10);
    pending.erase(0, nl + 1);
    if (index < 0 || size_t(index) >= tasks.size()) ::_exit(4);
    const Task& task = tasks[size_t(index)];
    oom_answer = error_line(task.rec->line, task.rec->id_json, &task.slice->L1_text, out_of_memory_text(opt)) + '\n';
    out_of_memory::answer = &oom_answer;
    std::string line = slice_answer(opt, task);
    out_of_memory::answer = nullptr;
    line += '\n';
    if (!write_all(answer_write.get(), line.data(), line.size())) ::_exit(3);
  }
}

class Pool {
 public:
  Pool(const Options& opt, OutputFile& out, Stats& st, long total) : opt_(opt), out_(out), st_(st), total_(total) {}

  // Until every task has its line or the stop flag is set.
  void run(const std::vector<Task>& tasks) {
    tasks_ = &tasks;
    // A worker that died leaves a broken task pipe: a write to it must fail (EPIPE), not kill
    // the parent. Restored on return.
    struct IgnoreSigpipe {
      struct sigaction old {};
      IgnoreSigpipe() {
        struct sigaction ign {};
        ign.sa_handler = SIG_IGN;
        ::sigaction(SIGPIPE, &ign, &old);
      }
      ~IgnoreSigpipe() { ::sigaction(SIGPIPE, &old, nullptr); }
    } ignore_sigpipe;
    size_t next = 0;
    while (!stopped()) {
      // Bad records need no worker; every idle worker gets the next slice.
      while (next < tasks.size() && !tasks[next].slice) {
        const Task& t = tasks[next++];
        emit(error_line(t.rec->line, t.rec->id_json, nullptr, t.rec->error));
      }
      if (next < tasks.size() && !assign_idle(&next))
        throw std::runtime_error("cannot start a worker process: " + errno_text());
      if (busy() == 0 && next >= tasks.size()) break;
      poll_workers();
      if (stopped()) break;
      collect();
      out_.maybe_sync();
      report();
    }
    if (stopped()) st_.interrupted = true;
    workers_.clear();  // closes the task pipes, kills and reaps
    report();
  }

 private:
  const Options& opt_;
  OutputFile& out_;
  Stats& st_;
  const long total_;
  const std::vector<Task>* tasks_ = nullptr;
  long finished_ = 0;
  const pid_t parent_ = ::getpid();
  const Clock::time_point t0_ = Clock::now();
  std::vector<Worker> workers_;

  bool stopped() const { return opt_.stop && opt_.stop->load(); }

  // Seconds a task may run before its worker is killed (0: no limit). A design record's
  // classification has --timeout as its own time limit and stops itself; its worker is killed
  // only when it has not answered some time after.
  double kill_after_s(long task) const {
    if (opt_.timeout_s <= 0) return 0;
    return (*tasks_)[size_t(task)].rec->design ? opt_.timeout_s + design_kill_after_s(opt_.timeout_s) : opt_.timeout_s;
  }

  int busy() const {
    int n = 0;
    for (const auto& w : workers_) n += w.task >= 0;
    return n;
  }

  void emit(const std::string& line) {
    out_.append(line);
    if (const auto p = parse_output_line(line)) tally(st_, *p);
    ++finished_;
  }

  void report() const {
    if (opt_.progress)
      opt_.progress(Progress{finished_, total_, st_.computed, st_.out_errors, st_.out_timeouts, ms_since(t0_) / 1000});
  }

  // Hands slices to idle workers, starting workers up to `threads`. False only when no worker
  // can be started at all (fork or pipe failing with none running: nothing could progress).
  bool assign_idle(size_t* next) {
    const std::vector<Task>& tasks = *tasks_;
    for (size_t i = 0; i < workers_.size();) {
      Worker& w = workers_[i];
      if (w.task < 0 && w.eof) {  // died while idle: reaped, replaced below
        workers_.erase(workers_.begin() + long(i));
        continue;
      }
      if (*next >= tasks.size()) return true;
      if (w.task >= 0 || !tasks[*next].slice) {
        ++i;
        continue;
      }
      // A worker that cannot take the task (it died: EPIPE) is replaced; the task stays next.
      if (!give(w, long(*next))) {
        workers_.erase(workers_.begin() + long(i));
        continue;
      }
      ++*next;
      ++i;
    }
    while (int(workers_.size()) < opt_.threads && *next < tasks.size() && tasks[*next].slice) {
      if (!spawn()) return !workers_.empty();
      if (!give(workers_.back(), long(*next))) {  // a fresh worker gone at once: like a failed fork
        workers_.pop_back();
        return !workers_.empty();
      }
      ++*next;
    }
    return true;
  }

  // False when the worker's task pipe is broken (the worker is gone); the task is not given.
  bool give(Worker& w, long index) {
    const std::string line = std::to_string(index) + "\n";
    if (!write_all(w.tasks_fd.get(), line.data(), line.size())) return false;
    w.task = index;
    w.start = Clock::now();
    return true;
  }

  bool spawn() {
    int t[2], a[2];
    if (::pipe2(t, O_CLOEXEC) != 0) return false;
    Fd task_read(t[0]), task_write(t[1]);
    if (::pipe2(a, O_CLOEXEC) != 0) return false;
    Fd answer_read(a[0]), answer_write(a[1]);
    const pid_t pid = ::fork();
    if (pid < 0) return false;
    if (pid == 0)
      work(opt_, *tasks_, out_.fd(), workers_, std::move(task_read), std::move(task_write), std::move(answer_read),
           std::move(answer_write), parent_);
    ::fcntl(answer_read.get(), F_SETFL, ::fcntl(answer_read.get(), F_GETFL) | O_NONBLOCK);
    workers_.emplace_back(pid, std::move(task_write), std::move(answer_read));
    return true;
  }

  // Waits for an answer of any busy worker, at most until the next timeout (or report) is due.
  void poll_workers() {
    int wait_ms = opt_.progress ? 200 : 1000;
    for (const auto& w : workers_)
      if (w.task >= 0 && kill_after_s(w.task) > 0)
        wait_ms = std::min(wait_ms, std::max(0, int(kill_after_s(w.task) * 1000 - ms_since(w.start)) + 1));
    std::vector<pollfd> fds;
    std::vector<size_t> of;
    for (size_t i = 0; i < workers_.size(); ++i)
      if (workers_[i].task >= 0 && !workers_[i].eof) {
        fds.push_back(pollfd{workers_[i].answers_fd.get(), POLLIN, 0});
        of.push_back(i);
      }
    if (fds.empty()) return;
    const int n = ::poll(fds.data(), nfds_t(fds.size()), wait_ms);
    if (n < 0 && errno != EINTR) throw std::runtime_error("poll failed: " + errno_text());
    for (size_t i = 0; n > 0 && i < fds.size(); ++i)
      if (fds[i].revents) drain(workers_[of[i]]);
  }

  static void drain(Worker& w) {
    char buf[65536];
    while (true) {
      const ssize_t k = ::read(w.answers_fd.get(), buf, sizeof buf);
      if (k > 0) {
        w.buffer.append(buf, size_t(k));
        continue;
      }
      if (k < 0 && errno == EINTR) continue;
      if (k == 0 || (errno != EAGAIN && errno != EWOULDBLOCK)) w.eof = true;
      return;
    }
  }

  // Writes the line of every worker that has answered, died or run out of time. A worker that
  // answered goes back to idle; one that died or was killed is replaced on the next assignment.
  void collect() {
    for (size_t i = 0; i < workers_.size();) {
      Worker& w = workers_[i];
      if (w.task < 0) {
        ++i;
        continue;
      }
      const Task& task = (*tasks_)[size_t(w.task)];
      const size_t nl = w.buffer.find('\n');
      if (nl != std::string::npos) {
        std::string line = w.buffer.substr(0, nl);
        w.buffer.erase(0, nl + 1);
        ++st_.computed;
        // A line the resume could not read back (longer than a line may be: a design with
        // thousands of critical values) would be computed again on every resume: an error instead.
        if (line.size() > kMaxLineBytes)
          line = error_line(task.rec->line, task.rec->id_json, &task.slice->L1_text,
                            "the answer has " + std::to_string(line.size()) + " bytes, more than the limit of " +
                                bytes_text(kMaxLineBytes) + " for a line");
        emit(parse_output_line(line) ? line
                                     : error_line(task.rec->line, task.rec->id_json, &task.slice->L1_text,
                                                  "worker process answered a malformed line"));
        w.task = -1;
        if (w.eof) {  // answered, then gone: reaped now, replaced on the next assignment
          workers_.erase(workers_.begin() + long(i));
          continue;
        }
        ++i;
        continue;
      }
      const double limit_s = kill_after_s(w.task);
      const bool timed_out = !w.eof && limit_s > 0 && ms_since(w.start) >= limit_s * 1000;
      if (!w.eof && !timed_out) {
        ++i;
        continue;
      }
      const int status = w.wait(timed_out);
      ++st_.computed;
      emit(failure(task, w, status, timed_out, limit_s));
      workers_.erase(workers_.begin() + long(i));
    }
  }

  std::string failure(const Task& task, const Worker& w, int status, bool timed_out, double limit_s) const {
    const Record& r = *task.rec;
    const Slice& s = *task.slice;
    if (timed_out) return timeout_line(r, s, limit_s, ms_since(w.start));
    if (WIFSIGNALED(status))
      return error_line(r.line, r.id_json, &s.L1_text, "worker process killed by " + signal_name(WTERMSIG(status)));
    return error_line(r.line, r.id_json, &s.L1_text,
                      "worker process exited with status " + std::to_string(WEXITSTATUS(status)) + " without a result");
  }
};

}  // namespace

RunInputError::RunInputError(RunInput which, const std::string& problem)
    : InputError(run_input_name(which), problem), which_(which), problem_(problem) {}

int available_cpus() { return cuspidal::available_cpus(); }

Stats run(const Options& given) {
  Stats st;
  // The output checked before anything is read: a symlink's target is the file written (the
  // link stays), a folder or a socket is refused, a device or a FIFO is written in place
  // (never with --resume, which reads it back).
  Options opt = given;
  try {
    opt.output = check_output(given.output, "output file", !given.resume).path;
  } catch (const InputError& e) {
    throw RunInputError(given.resume ? RunInput::Resume : RunInput::OutputFile, e.problem());
  }
  const Input input = read_input(opt.input, opt.format, opt.stop, &opt.shard);
  if (input.interrupted) {  // stopped while reading: the output is not touched
    st.interrupted = true;
    return st;
  }
  OpenedOutput opened = open_output(opt);
  // A CSV output has the count_within_limits column when some slice record has joint limits,
  // the design columns when some record is a design record.
  CsvColumns columns;
  for (const auto& r : input.records) {
    columns.limits = columns.limits || (r.limits.has_value() && !r.design);
    columns.design = columns.design || r.design.has_value();
  }
  Resumed resumed;
  if (opt.resume) resumed = resume_output(opt, opened, st, &columns);
  else if (opened.regular && ::ftruncate(opened.fd.get(), 0) != 0)
    throw RunInputError(RunInput::OutputFile, "cannot truncate '" + opt.output + "': " + errno_text());
  const bool csv = is_csv_output(opt.output);
  OutputFile out(std::move(opened.fd), opt.fsync, opened.regular, csv, columns);
  // A CSV output starts with its header (a resumed one has it already, or was rewritten with it).
  if (csv) {
    struct stat st_out;
    if (::fstat(out.fd(), &st_out) == 0 && st_out.st_size == 0)
      out.append_raw(csv_output_header(columns));
  }
  const std::vector<Task> tasks = plan_work(input, opt, resumed, st);
  const auto t0 = Clock::now();
  Pool(opt, out, st, long(tasks.size())).run(tasks);
  out.sync();
  st.seconds = ms_since(t0) / 1000;
  return st;
}

}  // namespace batch
}  // namespace cuspidal
