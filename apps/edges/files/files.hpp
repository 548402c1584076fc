// The file system at the edge: every file the engine reads is bounded, every file it writes is
// checked before any computation and then written safely.
//
// Reading: a regular file, a pipe or a FIFO (opened without blocking on a FIFO nobody writes);
// directories, devices (/dev/zero, /dev/urandom) and sockets are refused at once, and no more
// than a stated number of bytes is read (docs/architecture.md, "Input limits").
//
// Writing: an output that is a symlink is followed (its target is written, the link stays); a
// regular file is replaced all or nothing (a temporary file in the target's own folder, synced,
// renamed over it); a character device or a FIFO the user named (/dev/null, /dev/stdout, a pipe)
// is written in place, never replaced; a directory, a socket, a missing folder, an unwritable
// folder or a name too long is refused up front naming the flag.
#pragma once
#include <cstddef>
#include <functional>
#include <memory>
#include <string>

namespace cuspidal {
namespace files {

// ---------------------------------------------------------------- limits
constexpr size_t kKiB = 1024, kMiB = 1024 * kKiB, kGiB = 1024 * kMiB;
// A geometry file holds six numbers: a few hundred bytes.
constexpr size_t kMaxGeometryFileBytes = 64 * kKiB;
// A batch input: about 9 million records of 120 bytes; one run parses only its shard's lines
// (at most batch::kMaxRecordsPerRun of them), so a big input is run as shards (docs/batch.md).
constexpr size_t kMaxRecordsFileBytes = 1 * kGiB;
// One line of a batch input or output (a record is ~120 bytes, a result line a few KB).
constexpr size_t kMaxLineBytes = 1 * kMiB;
// An output file read back (resume, merge).
constexpr size_t kMaxOutputFileBytes = 4 * kGiB;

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
// "64 KiB", "256 MiB": a limit as the messages say it.
std::string bytes_text(size_t n);

// ---------------------------------------------------------------- reading
// Opens `path` to read (InputError(field) for a directory, a device, a socket or an unreadable
// path). A FIFO is opened without waiting for a writer.
Fd open_input(const std::string& path, const std::string& field);
// The whole file; InputError(field) when it holds more than max_bytes.
std::string read_input_file(const std::string& path, const std::string& field, size_t max_bytes);

// Lines of a descriptor, each at most max_line bytes (a longer one is reported, not stored),
// at most max_total bytes in all (InputError(field) beyond). The memory is one line and one
// block of the file, however many lines there are.
class LineReader {
 public:
  // strip_cr: one '\r' before the '\n' (or at the end) is not part of the line (CRLF files).
  LineReader(Fd fd, std::string field, size_t max_line, size_t max_total, bool strip_cr = false);
  // The next line without its '\n'. False at the end. *complete is false for a last line
  // without '\n' (a torn tail); *too_long is true when the line was longer than max_line (its
  // text is then its first max_line bytes).
  bool next(std::string& line, bool* complete, bool* too_long);
  // The length of the line next() gave last, a too-long one's whole length too.
  size_t line_bytes() const { return line_bytes_; }
  size_t bytes_read() const { return total_; }

 private:
  bool fill();
  Fd fd_;
  std::string field_;
  size_t max_line_, max_total_, total_ = 0;
  bool strip_cr_;
  std::string buf_;
  size_t at_ = 0;
  size_t line_bytes_ = 0;
  bool eof_ = false;
};

// ---------------------------------------------------------------- writing
struct OutputTarget {
  std::string path;       // what is written: symlinks followed
  bool in_place = false;  // a character device or a FIFO: written as it is, never replaced
};

// Checks an output path before any computation (InputError(field) with the reason).
// allow_in_place = false refuses devices and FIFOs too (an output that must be read back).
OutputTarget check_output(const std::string& path, const std::string& field, bool allow_in_place = true);
// The bytes into the target: all or nothing for a regular file, in place otherwise.
// std::runtime_error on an I/O error (a full disk).
void write_output(const OutputTarget& target, const std::string& bytes);
// check_output and write_output in one: for outputs produced after the check was done.
void write_output_file(const std::string& path, const std::string& field, const std::string& bytes);

// A new version of a regular file `target`, written to a temporary file in the same folder and
// renamed over it by commit(). Destroyed without commit (an exception, an early return), the
// temporary file is removed; a signal that ends the process meanwhile removes it too (through
// remove_temporary_files, below). Made, it first removes the temporary files of the same target
// and tag that processes no longer alive left behind (killed by SIGKILL, a crash: see
// remove_stale_temporaries). std::runtime_error when it cannot be created or written.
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
  int slot_ = -1;  // in the table of temporary files being written
};

// A streamed output to a checked target: a regular file through a ReplacementFile (nothing
// appears under the name until commit()), a device or a FIFO written as the bytes come.
class OutputWriter {
 public:
  explicit OutputWriter(const OutputTarget& target);
  void append(const std::string& bytes);
  void commit();

 private:
  OutputTarget target_;
  std::unique_ptr<ReplacementFile> file_;
  Fd fd_;
};

// The suffix of the temporary files ReplacementFile makes: tag + pid.
std::string temporary_name(const std::string& target, const std::string& tag);

// Removes the temporary files of this process's live ReplacementFiles: for the handler of a
// signal that ends the process (apps/frontends/cli/interrupt.hpp). Async-signal-safe: a fixed table read
// with atomics, unlink(2) and getpid(2) only, no allocation, no lock. (A child made by fork
// leaves its parent's files alone.)
void remove_temporary_files() noexcept;

// Removes TARGET + tag + PID files whose process is gone (kill(PID, 0) fails with ESRCH): what a
// run killed while writing TARGET left (SIGKILL, a crash, a power cut). The files of live
// processes (or of processes this one may not signal) stay, and so does anything that is not a
// regular file. A process of another machine sharing the folder is not seen: its PID is read as
// this machine's. Best effort: an unreadable folder is left as it is.
void remove_stale_temporaries(const std::string& target, const std::string& tag);

}  // namespace files
}  // namespace cuspidal
