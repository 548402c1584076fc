// The file-system pieces of batch and merge: an owned descriptor, whole writes, and the
// all-or-nothing replacement of a file (a temporary file in the same folder, synced, renamed
// over the target; a crash leaves the old file or the new one, never a mix).
#pragma once
#include <functional>
#include <string>

namespace cuspidal {
namespace batch {

// A file descriptor, closed by its destructor.
class Fd {
 public:
  explicit Fd(int fd = -1) : fd_(fd) {}
  Fd(Fd&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  Fd& operator=(Fd&& o) noexcept;
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd();
  int get() const { return fd_; }
  explicit operator bool() const { return fd_ >= 0; }

 private:
  int fd_;
};

// strerror(errno).
std::string errno_text();
// The whole buffer, resuming after partial writes and EINTR; false on an error (errno set).
bool write_all(int fd, const char* p, size_t n);
// The folder holding `path` ("." for a bare name).
std::string dir_of(const std::string& path);
// fsync of the folder holding `path` (makes a rename durable); best effort.
void fsync_dir_of(const std::string& path);

// A new version of `target`, written to `target + tag + pid` and renamed over it by commit().
// Destroyed without commit (an exception, an early return), the temporary file is removed.
// Throws RunInputError(OutputFile) when the temporary file cannot be created (a bad output
// path), std::runtime_error when it cannot be written.
class ReplacementFile {
 public:
  ReplacementFile(const std::string& target, const std::string& tag);
  ReplacementFile(const ReplacementFile&) = delete;
  ReplacementFile& operator=(const ReplacementFile&) = delete;
  ~ReplacementFile();
  // Buffered; flushed in large blocks.
  void append(const std::string& bytes);
  // Flush, fsync, (before_rename(temporary path), e.g. to lock it,) rename over the target,
  // fsync the folder.
  void commit(const std::function<void(const std::string&)>& before_rename = {});
  const std::string& temporary_path() const { return tmp_; }

 private:
  void flush();
  std::string target_, tmp_, buf_;
  Fd fd_;
  bool committed_ = false;
};

}  // namespace batch
}  // namespace cuspidal
