// The output of a run that appends one JSON line per finished item and may be killed at any
// instant and resumed (`batch`, `family`; docs/batch.md, "Guarantees: what survives a kill"):
// one writer, every line handed to the kernel whole by one write(2), the file locked for the
// run, and a resume that drops a torn last line (ftruncate) and, when the file holds lines that
// are not the run's own or a key twice, replaces it atomically by its good lines (a temporary
// OUTPUT.resume-PID file, synced, renamed over it; the stale ones of killed runs removed).
#pragma once
#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "apps/analyses/batch/batch.hpp"
#include "apps/edges/files/files.hpp"

namespace cuspidal {
namespace batch {

// Opens `path` to append (creating it when asked) and locks it (flock). Processes of a run killed
// an instant ago may still hold the descriptor for a moment, so it waits up to a second; a file
// another run holds is RunInputError(OutputFile) ("in use by another running batch"). When a
// resume has just renamed a new file over the path, that file is the one locked.
files::Fd open_locked(const std::string& path, bool create);

// Removes the OUTPUT.resume-PID files of runs killed while rewriting OUTPUT (call it holding the
// lock: no live run can own one then).
void remove_stale_rewrites(const std::string& output);

// `lines` (each without its newline) into a new file that replaces `output` all or nothing;
// returns the new file, locked before the rename so that no other run takes it in between.
files::Fd rewrite_locked(const std::string& output, const std::vector<std::string>& lines);

// Whole lines appended to a locked output, synced by the policy. Not thread-safe: one caller at
// a time (the batch's parent; the family's writer under its lock).
class LineAppender {
 public:
  LineAppender(files::Fd fd, FsyncPolicy policy, bool regular);
  int fd() const { return fd_.get(); }
  // line + '\n' by one write(2) (continued only after an error); std::runtime_error on failure.
  void append(std::string line);
  // Periodic: fdatasync when lines were added and a second has passed.
  void maybe_sync();
  void sync();

 private:
  files::Fd fd_;
  FsyncPolicy policy_;
  bool regular_;
  bool dirty_ = false;
  std::chrono::steady_clock::time_point last_sync_ = std::chrono::steady_clock::now();
};

// The key of one output line; nullopt when the line is not one of the run's own (it is dropped
// on resume, and counted invalid).
using LineKey = std::function<std::optional<std::string>(const std::string& line)>;

// What a resume kept of an existing output: its complete lines that have a key, the first of
// each key, in file order, by their keys (the lines themselves stay in the file: an output of
// 10^4 rows of 50 KB is not held in memory; key_of sees each line once and may keep what it needs).
struct KeptLines {
  std::vector<std::string> keys;
  long dropped_torn_bytes = 0;  // a last line without its newline
  long invalid_lines = 0;       // complete lines without a key (or longer than a line may be)
  long duplicate_lines = 0;     // complete lines whose key came earlier
};

struct AppendedOutput {
  LineAppender file;
  KeptLines kept;  // empty without resume
};

// Checks the output (files::check_output: a symlink followed, a folder refused; a device or a
// FIFO written in place, but not with resume), opens and locks it; without resume truncates a
// regular file; with resume reads it back a line at a time (lines of at most files::kMaxLineBytes,
// files::kMaxOutputFileBytes in all) and repairs it as above. RunInputError(OutputFile or Resume)
// for an output that cannot serve.
AppendedOutput open_appended_output(const std::string& path, bool resume, FsyncPolicy policy, const LineKey& key_of);

}  // namespace batch
}  // namespace cuspidal
