// The one progress bar of the command line: a line on stderr, redrawn at most ten times a
// second, only when stderr is a terminal. Thread-safe (the sweep reports from its workers).
#pragma once
#include <chrono>
#include <mutex>
#include <string>

namespace cuspidal {

class ProgressBar {
 public:
  // enabled: the user did not turn it off; it is drawn only if stderr is also a terminal.
  explicit ProgressBar(bool enabled);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  bool enabled() const { return enabled_; }
  // fraction in [0, 1]; text follows the bar. force: draw even if drawn an instant ago.
  void update(double fraction, const std::string& text, bool force = false);
  void clear();

 private:
  const bool enabled_;
  std::mutex m_;
  std::chrono::steady_clock::time_point last_{};
  bool drawn_ = false;
};

// "1:05" or "2:03:04"; "?" when unknown (negative or absurd).
std::string format_duration(double seconds);

}  // namespace cuspidal
