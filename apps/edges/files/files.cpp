#include "apps/edges/files/files.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <limits.h>
#include <sched.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "algebra/exact_number.hpp"

namespace cuspidal {
namespace files {

namespace {

// Output names stay well under NAME_MAX (255) with the temporary suffix of ReplacementFile.
constexpr size_t kMaxOutputNameBytes = 200;
constexpr size_t kMaxPathBytes = 4000;

std::string quoted(const std::string& path) { return "'" + shown(path) + "'"; }

// The last component's symlinks followed (the kernel resolves the folders): the file a write
// must reach so that the link itself stays.
std::string follow_links(const std::string& path, const std::string& field) {
  std::string p = path;
  for (int hops = 0; hops < 40; ++hops) {
    struct stat st;
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    char buf[PATH_MAX];
    const ssize_t n = ::readlink(p.c_str(), buf, sizeof buf - 1);
    if (n <= 0) return p;
    const std::string to(buf, size_t(n));
    p = to[0] == '/' ? to : dir_of(p) + "/" + to;
  }
  throw InputError(field, quoted(path) + ": too many levels of symbolic links");
}

void check_name_lengths(const std::string& path, const std::string& field) {
  if (path.size() > kMaxPathBytes)
    throw InputError(field, "a path of " + std::to_string(path.size()) + " bytes is longer than the limit of " +
                                std::to_string(kMaxPathBytes));
  size_t start = 0;
  while (start <= path.size()) {
    size_t end = path.find('/', start);
    if (end == std::string::npos) end = path.size();
    if (end - start > kMaxOutputNameBytes)
      throw InputError(field, "the file name " + quoted(path.substr(start, end - start)) + " is longer than " +
                                  std::to_string(kMaxOutputNameBytes) + " bytes");
    start = end + 1;
  }
}

void check_writable_folder(const std::string& dir, const std::string& field, const std::string& path) {
  struct stat st;
  if (::stat(dir.c_str(), &st) != 0)
    throw InputError(field, "cannot write " + quoted(path) + ": the folder " + quoted(dir) + " " +
                                (errno == ENOENT ? std::string("does not exist") : errno_text()));
  if (!S_ISDIR(st.st_mode)) throw InputError(field, "cannot write " + quoted(path) + ": " + quoted(dir) + " is not a folder");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError(field, "cannot write " + quoted(path) + ": the folder " + quoted(dir) + " is not writable");
}

}  // namespace

Fd& Fd::operator=(Fd&& o) noexcept {
  std::swap(fd_, o.fd_);
  return *this;
}

Fd::~Fd() {
  if (fd_ >= 0) ::close(fd_);
}

std::string errno_text() { return std::strerror(errno); }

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

std::string dir_of(const std::string& path) {
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
}

void fsync_dir_of(const std::string& path) {
  const Fd d(::open(dir_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (d) ::fsync(d.get());
}

std::string bytes_text(size_t n) {
  if (n >= kGiB && n % kGiB == 0) return std::to_string(n / kGiB) + " GiB";
  if (n >= kMiB && n % kMiB == 0) return std::to_string(n / kMiB) + " MiB";
  if (n >= kKiB && n % kKiB == 0) return std::to_string(n / kKiB) + " KiB";
  return std::to_string(n) + " bytes";
}

// ---------------------------------------------------------------- reading

Fd open_input(const std::string& path, const std::string& field) {
  if (path.empty()) throw InputError(field, "empty file name");
  // O_NONBLOCK: opening a FIFO nobody writes returns at once (it then reads as empty).
  Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY));
  if (!fd) throw InputError(field, "cannot read " + quoted(path) + ": " + errno_text());
  struct stat st;
  if (::fstat(fd.get(), &st) != 0) throw InputError(field, "cannot read " + quoted(path) + ": " + errno_text());
  if (S_ISDIR(st.st_mode)) throw InputError(field, quoted(path) + " is a directory, not a file");
  if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode))
    throw InputError(field, quoted(path) + " is a device, not a file");
  if (S_ISSOCK(st.st_mode)) throw InputError(field, quoted(path) + " is a socket, not a file");
  const int flags = ::fcntl(fd.get(), F_GETFL);
  if (flags >= 0) ::fcntl(fd.get(), F_SETFL, flags & ~O_NONBLOCK);
  return fd;
}

std::string read_input_file(const std::string& path, const std::string& field, size_t max_bytes) {
  const Fd fd = open_input(path, field);
  std::string text;
  char buf[65536];
  for (;;) {
    const ssize_t k = ::read(fd.get(), buf, sizeof buf);
    if (k < 0) {
      if (errno == EINTR) continue;
      throw InputError(field, "cannot read " + quoted(path) + ": " + errno_text());
    }
    if (k == 0) break;
    if (text.size() + size_t(k) > max_bytes)
      throw InputError(field, quoted(path) + " is larger than the limit of " + bytes_text(max_bytes) +
                                  " (docs/architecture.md, input limits)");
    text.append(buf, size_t(k));
  }
  return text;
}

LineReader::LineReader(Fd fd, std::string field, size_t max_line, size_t max_total, bool strip_cr)
    : fd_(std::move(fd)), field_(std::move(field)), max_line_(max_line), max_total_(max_total), strip_cr_(strip_cr) {}

bool LineReader::fill() {
  if (eof_) return false;
  if (at_ > 0) {
    buf_.erase(0, at_);
    at_ = 0;
  }
  char chunk[65536];
  for (;;) {
    const ssize_t k = ::read(fd_.get(), chunk, sizeof chunk);
    if (k < 0) {
      if (errno == EINTR) continue;
      throw InputError(field_, "cannot read: " + errno_text());
    }
    if (k == 0) {
      eof_ = true;
      return false;
    }
    total_ += size_t(k);
    if (total_ > max_total_)
      throw InputError(field_, "larger than the limit of " + bytes_text(max_total_) +
                                   " (docs/architecture.md, input limits)");
    buf_.append(chunk, size_t(k));
    return true;
  }
}

bool LineReader::next(std::string& line, bool* complete, bool* too_long) {
  line.clear();
  // The line's bytes are taken as they come, block by block: the first max_line + 1 kept (one
  // more: a '\r' to strip), the rest only counted.
  const size_t keep = max_line_ + 1;
  size_t bytes = 0;
  char last = 0;
  bool any = false;
  for (;;) {
    const size_t nl = buf_.find('\n', at_);
    const size_t end = nl == std::string::npos ? buf_.size() : nl;
    if (end > at_) {
      if (line.size() < keep) line.append(buf_, at_, std::min(end - at_, keep - line.size()));
      bytes += end - at_;
      last = buf_[end - 1];
      any = true;
    }
    at_ = end;
    if (nl != std::string::npos) {
      ++at_;
      *complete = true;
      break;
    }
    if (!fill()) {
      *complete = false;
      if (!any) return false;
      break;
    }
  }
  if (strip_cr_ && last == '\r') {
    --bytes;
    if (line.size() > bytes) line.pop_back();
  }
  line_bytes_ = bytes;
  *too_long = bytes > max_line_;
  if (*too_long) line.resize(max_line_);
  return true;
}

// ---------------------------------------------------------------- writing

OutputTarget check_output(const std::string& path, const std::string& field, bool allow_in_place) {
  if (path.empty()) throw InputError(field, "empty file name");
  check_name_lengths(path, field);
  OutputTarget t;
  t.path = follow_links(path, field);
  if (t.path != path) check_name_lengths(t.path, field);
  struct stat st;
  if (::stat(t.path.c_str(), &st) != 0) {
    if (errno != ENOENT) throw InputError(field, "cannot write " + quoted(path) + ": " + errno_text());
    check_writable_folder(dir_of(t.path), field, path);
    return t;
  }
  if (S_ISDIR(st.st_mode)) throw InputError(field, quoted(path) + " is a directory, not a file");
  if (S_ISSOCK(st.st_mode)) throw InputError(field, quoted(path) + " is a socket, not a file");
  if (S_ISBLK(st.st_mode)) throw InputError(field, quoted(path) + " is a block device, never an output");
  if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
    if (!allow_in_place)
      throw InputError(field, quoted(path) + " is a device or a FIFO; this output must be a regular file");
    if (::access(t.path.c_str(), W_OK) != 0) throw InputError(field, "cannot write " + quoted(path) + ": " + errno_text());
    t.in_place = true;
    return t;
  }
  if (!S_ISREG(st.st_mode)) throw InputError(field, quoted(path) + " is not a regular file");
  if (::access(t.path.c_str(), W_OK) != 0) throw InputError(field, quoted(path) + " is not writable");
  check_writable_folder(dir_of(t.path), field, path);
  return t;
}

OutputWriter::OutputWriter(const OutputTarget& target) : target_(target) {
  if (!target.in_place) {
    file_ = std::make_unique<ReplacementFile>(target.path, ".tmp-");
    return;
  }
  // O_NONBLOCK only for the open: a FIFO nobody reads is an error, not a hang.
  fd_ = Fd(::open(target.path.c_str(), O_WRONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY));
  if (!fd_) throw std::runtime_error("cannot write '" + target.path + "': " + errno_text());
  const int flags = ::fcntl(fd_.get(), F_GETFL);
  if (flags >= 0) ::fcntl(fd_.get(), F_SETFL, flags & ~O_NONBLOCK);
}

void OutputWriter::append(const std::string& bytes) {
  if (file_) return file_->append(bytes);
  if (!write_all(fd_.get(), bytes.data(), bytes.size()))
    throw std::runtime_error("cannot write '" + target_.path + "': " + errno_text());
}

void OutputWriter::commit() {
  if (file_) file_->commit();
}

void write_output(const OutputTarget& target, const std::string& bytes) {
  OutputWriter w(target);
  w.append(bytes);
  w.commit();
}

void write_output_file(const std::string& path, const std::string& field, const std::string& bytes) {
  write_output(check_output(path, field), bytes);
}

std::string temporary_name(const std::string& target, const std::string& tag) {
  return target + tag + std::to_string(::getpid());
}

namespace {

// The temporary files being written, for remove_temporary_files in a signal handler. A slot is
// free (0), taken by one thread for a moment (1: being filled, or read by the handler) or a live
// temporary file (2). A slot is filled before its file is created and freed after the file is
// renamed or removed, so that the handler never misses a file (it may unlink a name already gone).
constexpr int kSlotFree = 0, kSlotBusy = 1, kSlotLive = 2;
constexpr size_t kTemporarySlots = 32;
constexpr size_t kTemporaryPathBytes = kMaxPathBytes + 64;  // the path, the tag and a PID
struct TemporarySlot {
  std::atomic<int> state{kSlotFree};
  pid_t owner = 0;
  char path[kTemporaryPathBytes];
};
static_assert(std::atomic<int>::is_always_lock_free, "a signal handler needs lock-free atomics");
TemporarySlot g_temporaries[kTemporarySlots];

// -1 when the table is full or the path too long (the file is then removed on exceptions only).
int register_temporary(const std::string& path) {
  if (path.size() >= kTemporaryPathBytes) return -1;
  for (size_t i = 0; i < kTemporarySlots; ++i) {
    TemporarySlot& s = g_temporaries[i];
    int expected = kSlotFree;
    if (!s.state.compare_exchange_strong(expected, kSlotBusy)) continue;
    std::memcpy(s.path, path.c_str(), path.size() + 1);
    s.owner = ::getpid();
    s.state.store(kSlotLive);
    return int(i);
  }
  return -1;
}

void unregister_temporary(int slot) {
  if (slot < 0) return;
  std::atomic<int>& state = g_temporaries[slot].state;
  // Busy: a handler on another thread is reading the slot (and will end the process).
  for (int expected = kSlotLive; !state.compare_exchange_weak(expected, kSlotFree); expected = kSlotLive)
    sched_yield();
}

}  // namespace

void remove_temporary_files() noexcept {
  const pid_t self = ::getpid();
  for (TemporarySlot& s : g_temporaries) {
    int expected = kSlotLive;
    if (!s.state.compare_exchange_strong(expected, kSlotBusy)) continue;
    if (s.owner == self) ::unlink(s.path);
    s.state.store(kSlotLive);
  }
}

void remove_stale_temporaries(const std::string& target, const std::string& tag) {
  const std::string dir = dir_of(target);
  const size_t slash = target.rfind('/');
  const std::string prefix = (slash == std::string::npos ? target : target.substr(slash + 1)) + tag;
  const std::unique_ptr<DIR, int (*)(DIR*)> d(::opendir(dir.c_str()), ::closedir);
  if (!d) return;
  const pid_t self = ::getpid();
  while (const dirent* e = ::readdir(d.get())) {
    const std::string name = e->d_name;
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    // A PID as getpid() spells it (no sign, no leading zero, at most 4194304 on Linux).
    if (!all_digits(digits) || digits[0] == '0' || digits.size() > 9) continue;
    const pid_t pid = pid_t(std::stol(digits));
    if (pid == self || ::kill(pid, 0) == 0 || errno != ESRCH) continue;
    const std::string path = (dir == "/" ? "" : dir) + "/" + name;
    struct stat st;
    if (::lstat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode)) ::unlink(path.c_str());
  }
}

ReplacementFile::ReplacementFile(const std::string& target, const std::string& tag)
    : target_(target), tmp_(temporary_name(target, tag)) {
  remove_stale_temporaries(target_, tag);
  slot_ = register_temporary(tmp_);
  // O_EXCL | O_NOFOLLOW: never through a link planted under the temporary name.
  const int flags = O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC;
  fd_ = Fd(::open(tmp_.c_str(), flags, 0644));
  if (!fd_ && errno == EEXIST && ::unlink(tmp_.c_str()) == 0) fd_ = Fd(::open(tmp_.c_str(), flags, 0644));
  if (!fd_) {
    const std::string why = errno_text();
    unregister_temporary(slot_);
    throw std::runtime_error("cannot create '" + tmp_ + "': " + why);
  }
  struct stat st;  // the replacement keeps the permissions of the file it replaces
  if (::stat(target_.c_str(), &st) == 0 && S_ISREG(st.st_mode)) ::fchmod(fd_.get(), st.st_mode & 07777);
}

ReplacementFile::~ReplacementFile() {
  if (!committed_) ::unlink(tmp_.c_str());
  unregister_temporary(slot_);
}

void ReplacementFile::append(const std::string& bytes) {
  buf_ += bytes;
  if (buf_.size() > (1u << 20)) flush();
}

void ReplacementFile::flush() {
  if (!write_all(fd_.get(), buf_.data(), buf_.size()))
    throw std::runtime_error("cannot write '" + tmp_ + "': " + errno_text());
  buf_.clear();
}

void ReplacementFile::commit(const std::function<void(const std::string&)>& before_rename) {
  flush();
  if (::fsync(fd_.get()) != 0) throw std::runtime_error("cannot write '" + tmp_ + "': " + errno_text());
  fd_ = Fd();
  if (before_rename) before_rename(tmp_);
  if (::rename(tmp_.c_str(), target_.c_str()) != 0)
    throw std::runtime_error("cannot replace '" + target_ + "': " + errno_text());
  committed_ = true;
  unregister_temporary(slot_);
  slot_ = -1;
  fsync_dir_of(target_);
}

}  // namespace files
}  // namespace cuspidal
