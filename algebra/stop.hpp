// Stopping a long computation: a Ctrl-C (SIGINT/SIGTERM), a time budget (--timeout) or a caller
// (Python's KeyboardInterrupt) asks, and the computation stops at its next stop point, within a
// fraction of a second. A stop never changes an answer: what was stopped is reported as undecided
// (`stopped_by_time` / `interrupted`), never guessed.
//
// The request travels with the thread: a StopScope installs a StopToken on the calling thread,
// parallel_for hands it to the threads that run its items, and stop_point() anywhere below throws
// Stopped once the token asks. Code that can return what it has done so far catches Stopped (or
// polls stop_requested()) and says what is left.
#pragma once
#include <atomic>
#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>

namespace cuspidal {

class StopToken {
 public:
  StopToken() = default;
  // flag: set by a signal handler or another thread (may be null); timeout_s <= 0: no deadline.
  StopToken(const std::atomic<bool>* flag, double timeout_s);

  enum class Why { None, Signal, Time };
  Why why() const;  // None while the computation may go on
  bool requested() const { return why() != Why::None; }
  bool has_deadline() const { return deadline_.has_value(); }

 private:
  const std::atomic<bool>* flag_ = nullptr;
  std::optional<std::chrono::steady_clock::time_point> deadline_;
};

// Thrown by stop_point(): not an error of the input or of the mathematics.
struct Stopped : std::runtime_error {
  StopToken::Why why;
  explicit Stopped(StopToken::Why w);
};

// The token of the calling thread (null: none, never stops).
const StopToken* current_stop_token();

// Installs `token` on this thread for the scope's lifetime (nesting restores the outer one).
class StopScope {
 public:
  explicit StopScope(const StopToken* token);
  ~StopScope();
  StopScope(const StopScope&) = delete;
  StopScope& operator=(const StopScope&) = delete;

 private:
  const StopToken* outer_;
};

// Throws Stopped when this thread's token asks to stop.
void stop_point();
// The same as a test, for loops that return what they have done.
bool stop_requested();

// "stopped by the time limit" / "interrupted by a signal".
std::string stop_reason(StopToken::Why why);

}  // namespace cuspidal
