// The appended, locked, resumable JSON Lines output of batch and family (lines_output.hpp).
#include "apps/analyses/batch/lines_output.hpp"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <memory>
#include <set>
#include <stdexcept>

#include "algebra/exact_number.hpp"

namespace cuspidal {
namespace batch {

using namespace files;
using Clock = std::chrono::steady_clock;

Fd open_locked(const std::string& path, bool create) {
  Fd fd(::open(path.c_str(), O_RDWR | O_APPEND | O_CLOEXEC | (create ? O_CREAT : 0), 0644));
  if (!fd) throw RunInputError(RunInput::OutputFile, "cannot open '" + path + "': " + errno_text());
  for (int attempt = 0;; ++attempt) {
    if (::flock(fd.get(), LOCK_EX | LOCK_NB) == 0) {
      // Locked, but is it still the file the path names? A resume that rewrote the output
      // renamed a new file over it (locked before the rename); that one must be locked instead,
      // or this run would append to a file nobody sees.
      struct stat by_fd, by_path;
      if (::fstat(fd.get(), &by_fd) != 0) throw RunInputError(RunInput::OutputFile, "cannot stat '" + path + "': " + errno_text());
      const bool regular = S_ISREG(by_fd.st_mode);
      if (!regular || (::stat(path.c_str(), &by_path) == 0 && by_path.st_dev == by_fd.st_dev &&
                       by_path.st_ino == by_fd.st_ino))
        return fd;
      fd = Fd(::open(path.c_str(), O_RDWR | O_APPEND | O_CLOEXEC | (create ? O_CREAT : 0), 0644));
      if (!fd) throw RunInputError(RunInput::OutputFile, "cannot open '" + path + "': " + errno_text());
      continue;
    }
    if (errno == EINTR) continue;
    if ((errno != EWOULDBLOCK && errno != EAGAIN) || attempt >= 20) {
      const std::string why = errno == EWOULDBLOCK || errno == EAGAIN ? "is in use by another running batch (locked)"
                                                                      : "cannot be locked: " + errno_text();
      throw RunInputError(RunInput::OutputFile, "'" + path + "' " + why);
    }
    ::usleep(50000);
  }
}

void remove_stale_rewrites(const std::string& output) {
  const size_t slash = output.rfind('/');
  const std::string dir = dir_of(output);
  const std::string prefix = (slash == std::string::npos ? output : output.substr(slash + 1)) + ".resume-";
  const std::unique_ptr<DIR, int (*)(DIR*)> d(::opendir(dir.c_str()), ::closedir);
  if (!d) return;
  while (const dirent* e = ::readdir(d.get())) {
    const std::string name = e->d_name;
    if (name.compare(0, prefix.size(), prefix) == 0 && all_digits(name.substr(std::min(name.size(), prefix.size()))))
      ::unlink((dir + "/" + name).c_str());
  }
}

Fd rewrite_locked(const std::string& output, const std::vector<std::string>& lines) {
  ReplacementFile file(output, ".resume-");
  for (const std::string& l : lines) file.append(l + '\n');
  Fd locked;
  file.commit([&](const std::string& tmp) { locked = open_locked(tmp, false); });
  return locked;
}

LineAppender::LineAppender(Fd fd, FsyncPolicy policy, bool regular)
    : fd_(std::move(fd)), policy_(policy), regular_(regular) {}

void LineAppender::append(std::string line) {
  line += '\n';
  if (!write_all(fd(), line.data(), line.size())) throw std::runtime_error("cannot write the output: " + errno_text());
  dirty_ = true;
  if (policy_ == FsyncPolicy::Always) sync();
  else maybe_sync();
}

void LineAppender::maybe_sync() {
  if (policy_ == FsyncPolicy::Periodic && dirty_ && Clock::now() - last_sync_ >= std::chrono::seconds(1)) sync();
}

void LineAppender::sync() {
  if (dirty_ && regular_ && policy_ != FsyncPolicy::Never && ::fdatasync(fd()) != 0 && errno != EINVAL)
    throw std::runtime_error("cannot sync the output: " + errno_text());
  dirty_ = false;
  last_sync_ = Clock::now();
}

namespace {

struct Scanned {
  KeptLines kept;
  std::vector<std::pair<unsigned long long, size_t>> spans;  // of the kept lines: offset, length
  unsigned long long complete_bytes = 0;
  bool torn = false;
};

Scanned scan(const std::string& path, const LineKey& key_of) {
  Scanned s;
  std::set<std::string> seen;
  try {
    LineReader lines(open_input(path, "output file"), "output file", kMaxLineBytes, kMaxOutputFileBytes);
    std::string line;
    bool complete = true, too_long = false;
    while (lines.next(line, &complete, &too_long)) {
      if (!complete) {  // the last bytes, without a newline: a torn (or never finished) line
        s.torn = true;
        s.kept.dropped_torn_bytes = long(lines.line_bytes());
        break;
      }
      const unsigned long long at = s.complete_bytes;
      s.complete_bytes += lines.line_bytes() + 1;
      const std::optional<std::string> key = too_long ? std::nullopt : key_of(line);
      if (!key) ++s.kept.invalid_lines;
      else if (!seen.insert(*key).second) ++s.kept.duplicate_lines;
      else {
        s.kept.keys.push_back(*key);
        s.spans.emplace_back(at, lines.line_bytes());
      }
    }
  } catch (const InputError& e) {
    throw RunInputError(RunInput::OutputFile, "cannot read '" + path + "' to resume: " + e.problem());
  }
  return s;
}

// The kept lines, read back from the old file a line at a time, into the file that replaces it.
Fd rewrite_spans(const std::string& path, const std::vector<std::pair<unsigned long long, size_t>>& spans) {
  ReplacementFile file(path, ".resume-");
  Fd in = open_input(path, "output file");
  std::string line;
  for (const auto& [at, n] : spans) {
    line.resize(n);
    size_t done = 0;
    while (done < n) {
      const ssize_t k = ::pread(in.get(), &line[done], n - done, off_t(at + done));
      if (k < 0 && errno == EINTR) continue;
      if (k <= 0) throw std::runtime_error("cannot read back '" + path + "' to rewrite it: " + errno_text());
      done += size_t(k);
    }
    file.append(line + '\n');
  }
  Fd locked;
  file.commit([&](const std::string& tmp) { locked = open_locked(tmp, false); });
  return locked;
}

}  // namespace

AppendedOutput open_appended_output(const std::string& given, bool resume, FsyncPolicy policy, const LineKey& key_of) {
  std::string path;
  try {
    path = check_output(given, "output file", !resume).path;
  } catch (const InputError& e) {
    throw RunInputError(resume ? RunInput::Resume : RunInput::OutputFile, e.problem());
  }
  Fd fd = open_locked(path, true);
  struct stat st;
  if (::fstat(fd.get(), &st) != 0) throw RunInputError(RunInput::OutputFile, "cannot stat '" + path + "': " + errno_text());
  const bool regular = S_ISREG(st.st_mode);
  if (!regular && resume) throw RunInputError(RunInput::Resume, "needs a regular output file, '" + path + "' is not");
  remove_stale_rewrites(path);
  KeptLines kept;
  if (!resume) {
    if (regular && ::ftruncate(fd.get(), 0) != 0)
      throw RunInputError(RunInput::OutputFile, "cannot truncate '" + path + "': " + errno_text());
  } else {
    Scanned s = scan(path, key_of);
    kept = std::move(s.kept);
    if (kept.invalid_lines > 0 || kept.duplicate_lines > 0) {
      fd = rewrite_spans(path, s.spans);
    } else if (s.torn) {
      if (::ftruncate(fd.get(), off_t(s.complete_bytes)) != 0 || ::fsync(fd.get()) != 0)
        throw std::runtime_error("cannot truncate the torn last line of '" + path + "': " + errno_text());
    }
  }
  return AppendedOutput{LineAppender(std::move(fd), policy, regular), std::move(kept)};
}

}  // namespace batch
}  // namespace cuspidal
